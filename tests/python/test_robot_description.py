"""Public humanoids from PyPI `example-robot-data` (TALOS, Romeo): kinematics, centre of mass
and Jacobians equal Pinocchio's to 1e-9 with the <mimic> joints folded in; capsules fitted to
their STL and Collada collision meshes enclose every vertex and are much tighter than the
bounding-box capsules. Skipped (with the reason) where `example-robot-data` or `pin` is
missing."""

from __future__ import annotations

import math
from pathlib import Path

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import robot

try:
    import pinocchio as pin  # PyPI `pin`, a test-only dependency
except ImportError:  # pragma: no cover
    pin = None


def _example_robot_data() -> Path | None:
    """The robots/ folder of the installed `example-robot-data` (a cmeel package)."""
    for share in robot.installed_share_dirs():
        if (share / "example-robot-data" / "robots").is_dir():
            return share / "example-robot-data" / "robots"
    return None


ERD = _example_robot_data()
DATA = Path(robot.default_urdf_path()).parent
needs_erd = pytest.mark.skipif(
    ERD is None, reason="PyPI `example-robot-data` is not installed (test extra)"
)

#: (URDF relative to robots/, camera link, left sole, right sole)
ROBOTS = {
    "talos": (
        "talos_data/robots/talos_reduced.urdf",
        "rgbd_link",
        "left_sole_link",
        "right_sole_link",
    ),
    # The full TALOS: 88 movable joints of which 12 are revolute mimics (the grippers).
    "talos_full": (
        "talos_data/robots/talos_full_v2.urdf",
        "rgbd_link",
        "left_sole_link",
        "right_sole_link",
    ),
    "romeo": ("romeo_description/urdf/romeo.urdf", "gaze", "l_sole", "r_sole"),
}


def _load(name: str, samples: int = 0) -> robot.RobotModel:
    urdf, camera, left, right = ROBOTS[name]
    frames = robot.RobotFrames()
    frames.camera, frames.left_sole, frames.right_sole = camera, left, right
    frames.self_collision_samples = samples
    return robot.RobotModel.from_urdf_file(str(ERD / urdf), frames)


def _euler_rate_columns(rpy: np.ndarray) -> np.ndarray:
    _, p, y = rpy
    rz = hn.rotation_from_euler([0, 0, y])
    rzy = hn.rotation_from_euler([0, p, y])
    return np.column_stack([rzy[:, 0], rz[:, 1], [0.0, 0.0, 1.0]])


@needs_erd
@pytest.mark.skipif(pin is None, reason="pinocchio (PyPI `pin`) is not installed")
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_kinematics_with_mimic_joints_equal_pinocchio(name: str) -> None:
    ours = _load(name)
    mimics = ours.mimic_joints
    if name != "talos":  # talos_reduced's mimic tags sit on fixed joints
        assert len(mimics) >= 12
    assert ours.nq == 6 + ours.num_joints
    assert not set(mimics) & set(ours.joint_names)  # mimic joints are not coordinates
    ref = pin.buildModelFromUrdf(str(ERD / ROBOTS[name][0]), pin.JointModelFreeFlyer())
    data = ref.createData()

    # Pinocchio 2 reads mimic joints as independent ones: give them multiplier·master + offset
    # and fold their Jacobian columns into the master's.
    def jid(j: str) -> int:
        i = ref.getJointId(j)
        assert i < ref.njoints, j
        return i

    rng = np.random.default_rng(3)
    lo, hi = ours.lower_limits, ours.upper_limits
    frames = [ref.getFrameId(n) for n in ours.link_names]
    for _ in range(20):
        q = np.empty(ours.nq)
        q[:3] = rng.uniform(-1, 1, 3)
        q[3:6] = rng.uniform([-1, -1, -3], [1, 1, 3])
        q[6:] = rng.uniform(np.maximum(lo[6:], -3), np.minimum(hi[6:], 3))
        qp = pin.neutral(ref)
        qp[:3] = q[:3]
        quat = pin.Quaternion(hn.rotation_from_euler(q[3:6]))
        qp[3:7] = [quat.x, quat.y, quat.z, quat.w]
        values = {n: q[6 + k] for k, n in enumerate(ours.joint_names)}
        for n, m in mimics.items():
            values[n] = m.multiplier * values[m.master] + m.offset
        for n, v in values.items():
            j = ref.joints[jid(n)]
            if j.nq == 2:  # continuous: (cos, sin)
                qp[j.idx_q : j.idx_q + 2] = [math.cos(v), math.sin(v)]
            else:
                qp[j.idx_q] = v
        pin.forwardKinematics(ref, data, qp)
        pin.updateFramePlacements(ref, data)
        pin.computeJointJacobians(ref, data, qp)
        rot = hn.rotation_from_euler(q[3:6])

        def to_ours(jv: np.ndarray, q=q, rot=rot) -> np.ndarray:
            out = np.zeros((jv.shape[0], ours.nq))
            out[:, 0:3] = jv[:, 0:3] @ rot.T
            out[:, 3:6] = jv[:, 3:6] @ rot.T @ _euler_rate_columns(q[3:6])
            for k, n in enumerate(ours.joint_names):
                out[:, 6 + k] += jv[:, ref.joints[jid(n)].idx_v]
            for n, m in mimics.items():
                out[:, ours.joint_index(m.master)] += m.multiplier * jv[:, ref.joints[jid(n)].idx_v]
            return out

        for index, fid in enumerate(frames):
            assert fid < ref.nframes
            np.testing.assert_allclose(
                ours.frame_pose(q, index), data.oMf[fid].homogeneous, atol=1e-9
            )
        for index in (ours.camera_frame, ours.left_sole_frame, ours.right_sole_frame):
            jac = pin.getFrameJacobian(ref, data, frames[index], pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(ours.frame_jacobian(q, index), to_ours(jac), atol=1e-9)
        np.testing.assert_allclose(
            ours.center_of_mass(q), pin.centerOfMass(ref, data, qp), atol=1e-9
        )
        jcom = pin.jacobianCenterOfMass(ref, data, qp)
        np.testing.assert_allclose(ours.center_of_mass_jacobian(q), to_ours(jcom), atol=1e-9)


@needs_erd
@pytest.mark.parametrize("name", ["talos", "romeo"])
def test_mesh_capsules_enclose_and_are_tight(name: str) -> None:
    """Each capsule encloses its mesh's vertices (read here through the same Assimp reader,
    placed by the URDF's collision origin and scale) and the fitted capsules' total volume is
    well under that of the bounding-box capsules."""
    model = _load(name)
    assert len(model.capsules) > 10
    urdf_path = ERD / ROBOTS[name][0]
    import xml.etree.ElementTree as ET

    fit_volume = box_volume = 0.0
    count = 0
    for link in ET.parse(urdf_path).getroot().iter("link"):
        for col in link.iter("collision"):
            mesh = col.find("geometry/mesh")
            if mesh is None:
                continue
            path = robot.resolve_mesh_filename(mesh.get("filename"), str(urdf_path.parent))
            assert path, mesh.get("filename")
            v = robot.mesh_vertices(path) * np.array(
                [float(s) for s in (mesh.get("scale") or "1 1 1").split()]
            )
            origin = col.find("origin")
            xyz = np.array(
                [
                    float(s)
                    for s in (origin.get("xyz", "0 0 0") if origin is not None else "0 0 0").split()
                ]
            )
            rpy = np.array(
                [
                    float(s)
                    for s in (origin.get("rpy", "0 0 0") if origin is not None else "0 0 0").split()
                ]
            )
            pts = v @ hn.rotation_from_euler(rpy).T + xyz
            caps = [c for c in model.capsules if c.link == link.get("name")]
            assert caps, link.get("name")
            assert min(robot.capsule_excess(c, pts) for c in caps) <= 1e-9 or all(
                min(robot.capsule_excess(c, p[None]) for c in caps) <= 1e-9 for p in pts
            )
            fit = robot.fit_capsule(pts)
            fit_volume += robot.capsule_volume(fit)
            box_volume += robot.capsule_volume(robot.bounding_box_capsule(pts))
            count += 1
    assert count > 10
    assert fit_volume < 0.6 * box_volume, (fit_volume, box_volume)


@needs_erd
@pytest.mark.parametrize("name", ["talos", "romeo"])
def test_capsule_sets_enclose_every_face_and_fit_the_half_sitting(name: str) -> None:
    """Several capsules per mesh (robot.fit_capsules): each link's capsules enclose every
    vertex and points sampled on every face of its mesh; at the SRDF half-sitting, where the
    real meshes do not touch, the robot file's capsules leave the thighs nearly apart (one
    capsule per mesh overlapped them by > 10 cm), and the pairs still in contact there are
    reported as MoveIt's "default" pairs, few (TALOS: thighs, knees, feet, pelvis–thigh,
    upper arm–forearm; Romeo: fingers)."""
    import xml.etree.ElementTree as ET

    from humanoid_nbv import posture_check
    from humanoid_nbv import posture_targets as pt

    model = robot.load_robot(DATA / f"{name}.toml")
    urdf_path = ERD / ROBOTS[name][0]
    rng = np.random.default_rng(5)
    meshes = 0
    for link in ET.parse(urdf_path).getroot().iter("link"):
        caps = [c for c in model.capsules if c.link == link.get("name")]
        for col in link.iter("collision"):
            mesh = col.find("geometry/mesh")
            if mesh is None:
                continue
            path = robot.resolve_mesh_filename(mesh.get("filename"), str(urdf_path.parent))
            scale = np.array([float(s) for s in (mesh.get("scale") or "1 1 1").split()])
            v = robot.mesh_vertices(path) * scale
            origin = col.find("origin")
            attrs = origin.attrib if origin is not None else {}
            xyz = np.array([float(s) for s in attrs.get("xyz", "0 0 0").split()])
            rpy = np.array([float(s) for s in attrs.get("rpy", "0 0 0").split()])
            v = v @ hn.rotation_from_euler(rpy).T + xyz
            faces = [f for f in robot.mesh_faces(path) if len(f) >= 3]
            pick = rng.choice(len(faces), size=min(len(faces), 300), replace=False)
            w = rng.dirichlet(np.ones(3), size=len(pick))
            on_faces = np.array([w[k] @ v[faces[f][:3]] for k, f in enumerate(pick)])
            assert robot.capsule_set_excess(caps, v) <= 1e-9, link.get("name")
            assert robot.capsule_set_excess(caps, on_faces) <= 1e-9, link.get("name")
            meshes += 1
    assert meshes > 10
    assert len(model.capsules) > meshes  # some meshes were split

    q = model.half_sitting()
    seg, caps = model.capsule_segments(q), model.capsules
    radii = np.array([c.radius for c in caps])
    pairs = pt.checked_capsule_pairs(model)
    clearance = posture_check._segment_distances(
        seg[pairs[:, 0], 0], seg[pairs[:, 0], 1], seg[pairs[:, 1], 0], seg[pairs[:, 1], 1]
    ) - (radii[pairs[:, 0]] + radii[pairs[:, 1]])
    assert clearance.min() >= 0.0  # every pair the check tests is apart at half-sitting
    default = [r for r in model.self_collision_report if r.reason == "default"]
    assert len(default) <= 10, default  # of ~570 body pairs
    if name == "talos":
        thighs = [
            (i, j)
            for i, c in enumerate(caps)
            for j, d in enumerate(caps)
            if c.link == "leg_left_3_link" and d.link == "leg_right_3_link"
        ]
        worst = min(
            posture_check._segment_distance(seg[i, 0], seg[i, 1], seg[j, 0], seg[j, 1])
            - radii[i]
            - radii[j]
            for i, j in thighs
        )
        assert worst > -0.03  # one capsule per mesh: −0.153 m
