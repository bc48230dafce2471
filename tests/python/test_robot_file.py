"""Robot files (TOML + URDF + SRDF, humanoid_nbv.robot.load_robot): the shipped HRP-2-like file
is the built-in robot; TALOS loads from its file alone (SRDF half-sitting, optical camera, sole
size from the feet's meshes); every bad file fails at load with one line naming the file and
the field."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from humanoid_nbv import robot

DATA = Path(robot.default_urdf_path()).parent
ERD = next(
    (
        d / "example-robot-data" / "robots"
        for d in robot.installed_share_dirs()
        if (d / "example-robot-data" / "robots").is_dir()
    ),
    None,
)
needs_erd = pytest.mark.skipif(
    ERD is None, reason="PyPI `example-robot-data` is not installed (test extra)"
)


def test_shipped_file_is_the_builtin_robot() -> None:
    from_file = robot.load_robot(robot.default_robot_path())
    builtin = robot.RobotModel.hrp2_default()
    assert from_file.joint_names == builtin.joint_names
    np.testing.assert_array_equal(from_file.half_sitting(), builtin.half_sitting())
    assert from_file.self_collision_pairs == builtin.self_collision_pairs
    assert from_file.frames.sole_length == builtin.frames.sole_length == 0.2172
    for a, b in zip(from_file.capsules, builtin.capsules):
        assert a.link == b.link and a.radius == b.radius
    # A bare URDF still loads (default frame names, which the shipped URDF uses).
    assert robot.load_robot(robot.default_urdf_path()).nq == 36


def test_self_collision_report_names_every_pair() -> None:
    model = robot.RobotModel.hrp2_default()
    report = model.self_collision_report
    reasons = {r.reason for r in report}
    assert reasons <= {"checked", "adjacent", "disabled", "never", "always"}
    checked = {(r.link_a, r.link_b) for r in report if r.reason == "checked"}
    names = {
        tuple(sorted((model.capsules[i].link, model.capsules[j].link)))
        for i, j in model.self_collision_pairs
    }
    assert {tuple(sorted(p)) for p in checked} == names
    for r in report:
        if r.reason == "never":
            assert r.contact_fraction == 0.0
        if r.reason == "checked":
            assert 0.0 < r.contact_fraction < 1.0


def _write(tmp_path: Path, text: str, urdf: str | None = None) -> Path:
    shutil.copy(urdf or robot.default_urdf_path(), tmp_path / "robot.urdf")
    p = tmp_path / "robot.toml"
    p.write_text(text)
    return p


GOOD = """[robot]
urdf = "robot.urdf"
camera = "camera"
left_sole = "l_sole"
right_sole = "r_sole"
sole_size = [0.2172, 0.138]
"""


@pytest.mark.parametrize(
    ("edit", "fieldname"),
    [
        (lambda s: s.replace('camera = "camera"', 'camera = "eye"'), "camera"),
        (lambda s: s.replace('left_sole = "l_sole"\n', ""), "left_sole"),
        (lambda s: s + 'reference_posture = "crouch"\n', "reference_posture"),
        (lambda s: s.replace("robot.urdf", "gone.urdf"), "urdf"),
        (lambda s: s + "colour = 3\n", "colour"),
        (lambda s: s.replace("[0.2172, 0.138]", "[0.2]"), "sole_size"),
        (lambda s: s + "[robot.joints]\nl_knee = 'bent'\n", "joints.l_knee"),
        (lambda s: s + "[robot.joints]\nnope = 0.1\n", "joints.nope"),
        (
            lambda s: (
                s
                + "[[robot.capsules]]\nlink = 'nope'\na = [0, 0, 0]\nb = [0, 0, 0]\nradius = 0.1\n"
            ),
            "capsules[0]",
        ),
    ],
)
def test_bad_files_fail_with_one_line_naming_the_field(tmp_path: Path, edit, fieldname) -> None:
    path = _write(tmp_path, edit(GOOD))
    with pytest.raises(robot.RobotFileError) as info:
        robot.load_robot(path)
    message = str(info.value)
    assert "\n" not in message
    assert str(path) in message
    assert f"field '{fieldname}'" in message, message


def test_unreadable_mesh_and_capsule_that_does_not_enclose(tmp_path: Path) -> None:
    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "foot.dae").write_text("<COLLADA/>")
    urdf = (
        "<robot name='r'><link name='base'><inertial><mass value='2'/><inertia ixx='0.1' "
        "ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial><collision><geometry>"
        "<box size='0.1 0.1 0.4'/></geometry></collision></link>"
        "<link name='foot'><collision><geometry><mesh filename='meshes/foot.dae'/></geometry>"
        "</collision></link><joint name='j' type='revolute'><parent link='base'/>"
        "<child link='foot'/><axis xyz='0 1 0'/>"
        "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint>"
        "<link name='camera'/><joint name='c' type='fixed'><parent link='base'/>"
        "<child link='camera'/></joint><link name='r_sole'/><joint name='rs' type='fixed'>"
        "<parent link='base'/><child link='r_sole'/></joint></robot>"
    )
    (tmp_path / "r.urdf").write_text(urdf)
    text = GOOD.replace("robot.urdf", "r.urdf").replace('"l_sole"', '"foot"')
    path = tmp_path / "r.toml"
    path.write_text(text)
    with pytest.raises(robot.RobotFileError, match=r"field 'urdf \(collision mesh\)'.*foot\.dae"):
        robot.load_robot(path)
    # Explicit capsules replace the mesh (an unreadable file is still an error when present).
    (tmp_path / "meshes" / "foot.dae").unlink()
    small = (
        "\n[[robot.capsules]]\nlink = 'base'\na = [0, 0, -0.1]\nb = [0, 0, 0.1]\nradius = 0.05\n"
    )
    path.write_text(text + small)
    with pytest.raises(robot.RobotFileError, match=r"field 'capsules'.*'base' do not enclose"):
        robot.load_robot(path)
    big = small.replace("0.05", "0.08").replace("-0.1]", "-0.2]").replace("0.1]\nr", "0.2]\nr")
    path.write_text(text + big)
    assert len(robot.load_robot(path).capsules) == 1


@needs_erd
def test_talos_from_its_file_alone() -> None:
    model = robot.load_robot(DATA / "talos.toml")
    assert model.nq == 6 + 32
    # SRDF half-sitting: knees bent 0.859 rad, soles on the ground.
    assert model.half_sitting()[model.joint_index("leg_left_4_joint")] == pytest.approx(0.859395)
    q = model.half_sitting()
    for sole in (model.left_sole_frame, model.right_sole_frame):
        assert abs(model.frame_pose(q, sole)[2, 3]) < 1e-12
    # Optical camera: the body-convention camera frame looks along the optical frame's z.
    optical = model.frame_pose(q, "rgbd_optical_frame")
    cam = model.camera_pose(q)
    np.testing.assert_allclose(cam.view_direction(), optical[:3, 2], atol=1e-12)
    np.testing.assert_allclose(cam.matrix()[:3, 2], -optical[:3, 1], atol=1e-12)  # z up
    assert cam.view_direction()[0] > 0.9  # the head looks ahead at half-sitting
    # Sole size from the feet's meshes: TALOS's foot is about 0.2 × 0.1 m.
    assert 0.15 < model.frames.sole_length < 0.25
    assert 0.08 < model.frames.sole_width < 0.15
    # SRDF pairs are disabled; the report says why each pair is or is not checked.
    reasons = {r.reason for r in model.self_collision_report}
    assert "disabled" in reasons and "checked" in reasons
    assert ERD is not None


@needs_erd
def test_cli_models_with_talos_from_its_robot_file_alone(tmp_path: Path) -> None:
    """`humanoid-nbv model --robot talos.toml`: no URDF or frame option, the robot file is all
    the CLI needs; every view's posture is TALOS's (nq 38) and passes check_posture (and the
    mesh check on its own meshes when Pinocchio is installed)."""
    import json
    import os
    import subprocess
    import sys

    import humanoid_nbv as hn
    from humanoid_nbv import posture_targets as pt

    out = tmp_path / "talos_run"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    args = ["--scene", "small", "--robot", str(DATA / "talos.toml"), "--max-views", "1"]
    r = subprocess.run(
        [sys.executable, "-m", "humanoid_nbv", "model", *args, "--workers", "1"]
        + ["--no-pictures", "--out", str(out), "--quiet"],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    assert r.returncode == 0, r.stderr
    log = json.loads((out / "run_log.json").read_text())
    model = robot.load_robot(DATA / "talos.toml")
    assert len(log["views"]) == 1
    try:
        import pinocchio  # noqa: F401

        meshes = pt.MeshChecker(
            model,
            str(ERD / "talos_data/robots/talos_reduced.urdf"),
            str(ERD / "talos_data/srdf/talos.srdf"),
        )
    except ImportError:
        meshes = None
    opts = log["config"]["posture"]
    for view in log["views"]:
        q = np.asarray(view["q"])
        assert q.shape == (model.nq,) == (38,)
        target = hn.CameraPose(view["achieved"]["position"], view["achieved"]["angles"])
        check = pt.check_posture(
            model,
            q,
            target=target,
            support_margin=opts["support_margin"],
            self_collision_margin=opts["self_collision_margin"],
        )
        assert check.ok, check.failures
        if meshes is not None:
            assert meshes.check(q) == []


@needs_erd
def test_mesh_checker_uses_the_real_meshes_and_soles() -> None:
    """TALOS's SRDF half-sitting passes the independent mesh check; a leg swung across the other
    collides mesh on mesh; the body tipped over the toes puts the CoM outside the feet."""
    pytest.importorskip("pinocchio", reason="pinocchio (PyPI `pin`) is not installed")
    from humanoid_nbv import posture_targets as pt

    model = robot.load_robot(DATA / "talos.toml")
    checker = pt.MeshChecker(
        model,
        str(ERD / "talos_data/robots/talos_reduced.urdf"),
        str(ERD / "talos_data/srdf/talos.srdf"),
    )
    q = model.half_sitting()
    assert checker.check(q) == []
    crossed = q.copy()
    crossed[model.joint_index("leg_left_2_joint")] = model.lower_limits[
        model.joint_index("leg_left_2_joint")
    ]
    assert any("mesh self-collision" in f for f in checker.check(crossed))
    leaning = q.copy()  # both hips pitched 0.6 rad further: the body tips over the toes
    for joint in ("leg_left_3_joint", "leg_right_3_joint"):
        leaning[model.joint_index(joint)] -= 0.6
    assert any("outside the feet" in f for f in checker.check(leaning))


def test_mesh_checker_on_the_hrp2_like_robot_skips_geometry_less_links_and_uses_its_sole() -> None:
    """The HRP-2-like waist and thighs are joined through the geometry-less hip-yaw and
    hip-roll links, the shanks and feet through the ankle-pitch link: adjacent (MoveIt's rule,
    as RobotModel's), so not mesh-checked; the same 91 body pairs as check_posture. With the
    robot file's stated sole (0.2172 × 0.138 m; the URDF's foot collision geometry is a
    cylinder) the CoM test uses that rectangle: a CoM 7.5 cm behind the sole centre is inside
    the real sole (±10.9 cm), outside the cylinders' footprint (±7 cm)."""
    pytest.importorskip("pinocchio", reason="pinocchio (PyPI `pin`) is not installed")
    from humanoid_nbv import posture_targets as pt

    model = robot.RobotModel.hrp2_default()
    checker = pt.MeshChecker(model, robot.default_urdf_path(), sole_size=(0.2172, 0.138))
    objs = checker.geom.geometryObjects
    pairs = {
        frozenset((objs[p.first].name, objs[p.second].name)) for p in checker.geom.collisionPairs
    }
    for a, b in (("waist_0", "l_thigh_0"), ("waist_0", "r_thigh_0"), ("l_shank_0", "l_foot_0")):
        assert frozenset((a, b)) not in pairs
    assert frozenset(("l_thigh_0", "r_thigh_0")) in pairs
    caps = model.capsules
    bodies = {
        frozenset((model.body_frame(caps[i].link_index), model.body_frame(caps[j].link_index)))
        for i, j in pt.checked_capsule_pairs(model)
    }
    assert len(pairs) == len(bodies) == 91
    assert checker.check(model.half_sitting()) == []
    # Hips pitched back and ankles forward by 0.2 rad: soles still flat, CoM behind them.
    back = model.half_sitting()
    for joint, sign in (("hip_pitch", -1.0), ("ankle_pitch", 1.0)):
        for side in "lr":
            back[model.joint_index(f"{side}_{joint}")] += sign * 0.2
    sole_x = model.frame_pose(back, model.left_sole_frame)[0, 3]
    assert 0.05 < sole_x - model.center_of_mass(back)[0] < 0.1
    on_cylinders = pt.MeshChecker(model, robot.default_urdf_path())
    assert any("outside the feet" in f for f in on_cylinders.check(back))
    assert not any("outside the feet" in f for f in checker.check(back))
    with pytest.raises(ValueError, match="sole_size"):
        pt.MeshChecker(model, robot.default_urdf_path(), sole_size=(0.2, -1.0))


def test_check_posture_broad_phase_equals_every_pair_exactly() -> None:
    """check_posture computes segment distances only for the pairs whose bounding spheres can
    matter; its worst self-collision excess equals the one over every pair computed exactly
    (HRP-2-like; TALOS too when example-robot-data is installed), also when the fall-back to
    the remaining pairs is needed (exact_count 1)."""
    from humanoid_nbv import posture_check as pc

    models = [robot.RobotModel.hrp2_default()]
    if ERD is not None:
        models.append(robot.load_robot(DATA / "talos.toml"))
    rng = np.random.default_rng(3)
    for model in models:
        pairs = pc.checked_capsule_pairs(model)
        radii = np.array([c.radius for c in model.capsules])
        lo = np.where(np.isfinite(model.lower_limits), model.lower_limits, -np.pi)
        hi = np.where(np.isfinite(model.upper_limits), model.upper_limits, np.pi)
        for _ in range(5):
            q = rng.uniform(lo, hi)
            q[:6] = 0.0
            seg = model.capsule_segments(q)
            i, j = pairs[:, 0], pairs[:, 1]
            d = pc._segment_distances(seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1])
            brute = float(np.max(radii[i] + radii[j] + 0.01 - d))
            for count in (1, 256):
                assert pc._worst_pair_excess(seg, radii, pairs, 0.01, count) == pytest.approx(
                    brute, abs=1e-12
                )
            check = pc.check_posture(model, q, self_collision_margin=0.01)
            assert check.self_collision == pytest.approx(brute, abs=1e-12)


def test_first_view_sees_the_object_when_the_camera_is_mounted_looking_down(tmp_path) -> None:
    """The HRP-2-like robot with its neck pitched fully down (0.785 rad) would see only the
    floor from the default first posture; the session starts from a posture looking at the
    object's centre instead (issue 12, item 5)."""
    from humanoid_nbv import config as hconfig
    from humanoid_nbv import modeling

    path = _write(tmp_path, GOOD + "[robot.joints]\nneck_pitch = 0.785398\n")
    cfg = modeling.RunConfig(scene="small", seed=3, pictures=False, robot_urdf=str(path))
    session = hconfig.build_session(cfg)
    model = robot.load_robot(path)
    scene = hconfig.make_scene(cfg.scene, cfg.obstacles)
    camera = cfg.options("camera")
    lo, hi = np.asarray(scene.object_bounds()[0]), np.asarray(scene.object_bounds()[1])
    centre = 0.5 * (lo + hi)
    half = 0.5 * np.radians(
        min(camera.intrinsics.horizontal_fov_deg, camera.intrinsics.vertical_fov_deg)
    )

    def angle(q) -> float:
        pose = model.camera_pose(np.asarray(q))
        d = centre - np.asarray(pose.position)
        return float(np.arccos(np.clip(d @ pose.view_direction() / np.linalg.norm(d), -1, 1)))

    default = session.default_initial_posture(scene, model, camera, cfg.options("nbv"))
    assert angle(default) > half  # the default posture looks past the object
    assert angle(session.state.next_q) <= half + 1e-6


@needs_erd
def test_mesh_checker_treats_overlaps_at_the_reference_posture_as_structural() -> None:
    """Romeo's left wrist mesh and a finger mesh overlap at its own half-sitting: MoveIt's
    Default rule (pairs in contact in the reference posture are structural) keeps the check
    from rejecting every posture; the pair is listed."""
    pytest.importorskip("pinocchio", reason="pinocchio (PyPI `pin`) is not installed")
    from humanoid_nbv import posture_targets as pt

    model = robot.load_robot(DATA / "romeo.toml")
    checker = pt.MeshChecker(
        model,
        str(ERD / "romeo_description/urdf/romeo.urdf"),
        str(ERD / "romeo_description/srdf/romeo.srdf"),
    )
    assert checker.check(model.half_sitting()) == []
    assert ("l_wrist_0", "LFinger33Link_0") in checker.default_pairs
    assert len(checker.default_pairs) <= 5
