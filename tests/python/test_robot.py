"""Robot model: kinematics against Pinocchio, the shipped URDF's figures, bad input."""

from __future__ import annotations

import math
from pathlib import Path

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import robot

try:
    import pinocchio as pin  # PyPI `pin`, a test-only dependency
except ImportError:  # pragma: no cover - only the Pinocchio comparison needs it
    pin = None


@pytest.fixture(scope="module")
def model() -> robot.RobotModel:
    return robot.RobotModel.from_urdf_file(robot.default_urdf_path(), robot.RobotFrames.hrp2())


def _rpy_matrix(rpy: np.ndarray) -> np.ndarray:
    return hn.rotation_from_euler(rpy)


def _euler_rate_columns(rpy: np.ndarray) -> np.ndarray:
    """World angular velocity per unit (roll, pitch, yaw) rate for R = Rz·Ry·Rx."""
    _, p, y = rpy
    rz = hn.rotation_from_euler([0, 0, y])
    rzy = hn.rotation_from_euler([0, p, y])
    return np.column_stack([rzy[:, 0], rz[:, 1], [0.0, 0.0, 1.0]])


class PinocchioReference:
    """Pinocchio model of the same URDF with a quaternion free-flyer, and the maps between its
    (q, v) and our (x, y, z, roll, pitch, yaw, joints) coordinates."""

    def __init__(self, ours: robot.RobotModel) -> None:
        self.model = pin.buildModelFromUrdf(robot.default_urdf_path(), pin.JointModelFreeFlyer())
        self.data = self.model.createData()
        self.ours = ours
        self.q_index = []  # our joint → pinocchio idx_q
        self.v_index = []
        for name in ours.joint_names:
            jid = self.model.getJointId(name)
            assert jid < self.model.njoints, name
            self.q_index.append(self.model.joints[jid].idx_q)
            self.v_index.append(self.model.joints[jid].idx_v)

    def configuration(self, q: np.ndarray) -> np.ndarray:
        qp = np.zeros(self.model.nq)
        qp[:3] = q[:3]
        quat = pin.Quaternion(_rpy_matrix(q[3:6]))
        qp[3:7] = [quat.x, quat.y, quat.z, quat.w]
        qp[self.q_index] = q[6:]
        return qp

    def to_ours(self, jac_v: np.ndarray, q: np.ndarray) -> np.ndarray:
        """Map a Jacobian w.r.t. Pinocchio's v (base twist in the base frame) to ours."""
        rot = _rpy_matrix(q[3:6])
        out = np.zeros((jac_v.shape[0], self.ours.nq))
        out[:, 0:3] = jac_v[:, 0:3] @ rot.T  # v_lin = Rᵀ ṗ
        out[:, 3:6] = jac_v[:, 3:6] @ rot.T @ _euler_rate_columns(q[3:6])  # ω_local = Rᵀ E ṙpy
        out[:, 6:] = jac_v[:, self.v_index]
        return out


def _random_configurations(model: robot.RobotModel, count: int, seed: int):
    rng = np.random.default_rng(seed)
    lo, hi = model.lower_limits, model.upper_limits
    for _ in range(count):
        q = np.empty(model.nq)
        q[:3] = rng.uniform(-2, 2, 3)
        q[3:6] = [rng.uniform(-1.2, 1.2), rng.uniform(-1.2, 1.2), rng.uniform(-3, 3)]
        q[6:] = rng.uniform(lo[6:], hi[6:])
        yield q


def test_kinematics_equal_pinocchio(model: robot.RobotModel) -> None:
    if pin is None:
        pytest.skip("pinocchio (PyPI `pin`) is not installed")
    ref = PinocchioReference(model)
    frames = [ref.model.getFrameId(name) for name in model.link_names]
    assert all(f < ref.model.nframes for f in frames)
    assert sum(i.mass for i in ref.model.inertias) == pytest.approx(model.total_mass, abs=1e-12)
    for q in _random_configurations(model, 100, seed=11):
        qp = ref.configuration(q)
        pin.forwardKinematics(ref.model, ref.data, qp)
        pin.updateFramePlacements(ref.model, ref.data)
        pin.computeJointJacobians(ref.model, ref.data, qp)
        for index, fid in enumerate(frames):
            expected = ref.data.oMf[fid].homogeneous
            np.testing.assert_allclose(model.frame_pose(q, index), expected, atol=1e-9)
            jac = pin.getFrameJacobian(ref.model, ref.data, fid, pin.LOCAL_WORLD_ALIGNED)
            np.testing.assert_allclose(
                model.frame_jacobian(q, index), ref.to_ours(jac, q), atol=1e-9
            )
        com = pin.centerOfMass(ref.model, ref.data, qp)
        np.testing.assert_allclose(model.center_of_mass(q), com, atol=1e-9)
        jcom = pin.jacobianCenterOfMass(ref.model, ref.data, qp)
        np.testing.assert_allclose(
            model.center_of_mass_jacobian(q), ref.to_ours(jcom, q), atol=1e-9
        )


def test_frames_by_name_and_camera_pose(model: robot.RobotModel) -> None:
    q = model.half_sitting()
    assert np.array_equal(model.frame_pose(q, "camera"), model.frame_pose(q, model.camera_frame))
    pose = model.camera_pose(q)
    np.testing.assert_allclose(pose.matrix(), model.frame_pose(q, "camera"), atol=1e-12)
    # Half-sitting looks straight ahead (+x), level, from about 1.39 m.
    np.testing.assert_allclose(pose.view_direction(), [1, 0, 0], atol=1e-12)
    assert 1.3 < pose.position[2] < 1.45


def test_shipped_urdf_figures(model: robot.RobotModel) -> None:
    assert model.num_joints == 30 and model.nq == 36
    assert model.total_mass == pytest.approx(58.0)
    zero = np.zeros(model.nq)
    zero[2] = 1.0

    def dist(a: str, b: str) -> float:
        return float(
            np.linalg.norm(model.frame_pose(zero, a)[:3, 3] - model.frame_pose(zero, b)[:3, 3])
        )

    for side in ("l_", "r_"):
        assert dist(side + "thigh", side + "shank") == pytest.approx(0.30)
        assert dist(side + "shank", side + "foot") == pytest.approx(0.30)
        assert dist(side + "foot", side + "sole") == pytest.approx(0.105)
        assert dist(side + "upper_arm", side + "forearm") == pytest.approx(0.25)
        assert dist(side + "forearm", side + "hand") == pytest.approx(0.25)
    assert model.frames.sole_length == pytest.approx(0.2172)
    assert model.frames.sole_width == pytest.approx(0.138)
    # Height: soles on the ground, legs straight, top of the head capsule.
    zero[2] -= model.frame_pose(zero, "l_sole")[2, 3]
    segments = model.capsule_segments(zero)
    top = max(s[:, 2].max() + c.radius for s, c in zip(segments, model.capsules))
    assert top == pytest.approx(1.54, abs=0.02)
    # Half-sitting: soles flat on z = 0 (the reference posture of the generator).
    hs = model.half_sitting()
    for sole in ("l_sole", "r_sole"):
        t = model.frame_pose(hs, sole)
        assert abs(t[2, 3]) < 1e-12 and t[2, 2] == pytest.approx(1.0)
    assert hs[model.joint_index("l_knee")] == pytest.approx(math.radians(50))
    assert len(model.capsules) == 15
    pairs = {
        tuple(sorted((model.capsules[i].link, model.capsules[j].link)))
        for i, j in model.self_collision_pairs
    }
    assert ("l_hand", "r_hand") in pairs and ("l_shank", "r_shank") in pairs
    assert ("l_shank", "l_thigh") not in pairs  # joined by the knee


def test_default_model_is_the_shipped_file(model: robot.RobotModel) -> None:
    builtin = robot.RobotModel.hrp2_default()
    assert Path(robot.default_urdf_path()).is_file()
    q = next(_random_configurations(model, 1, seed=2))
    np.testing.assert_array_equal(builtin.frame_pose(q, "camera"), model.frame_pose(q, "camera"))
    assert builtin.joint_names == model.joint_names


def test_capsules_from_collision_geometry() -> None:
    xml = """<robot name="r">
      <link name="base"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1"
        iyz="0" izz="1"/></inertial>
        <collision><origin xyz="0 0 0.5" rpy="0 0 0"/><geometry><box size="0.2 0.4 1.0"/>
        </geometry></collision></link>
      <link name="cam"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <link name="ls"/><link name="rs"/>
      <joint name="j" type="continuous"><parent link="base"/><child link="cam"/>
        <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
      <joint name="l" type="fixed"><parent link="base"/><child link="ls"/></joint>
      <joint name="r" type="prismatic"><parent link="base"/><child link="rs"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    </robot>"""
    frames = robot.RobotFrames()
    frames.camera, frames.left_sole, frames.right_sole = "cam", "ls", "rs"
    m = robot.RobotModel.from_urdf_string(xml, frames)
    assert m.nq == 8
    box, sphere = m.capsules
    # Box 0.2 × 0.4 × 1.0: capsule along z through its centre, radius = half cross diagonal.
    np.testing.assert_allclose(sorted([box.a[2], box.b[2]]), [0.0, 1.0])
    assert box.radius == pytest.approx(math.hypot(0.1, 0.2))
    assert sphere.radius == pytest.approx(0.1) and np.allclose(sphere.a, sphere.b)
    assert math.isinf(m.upper_limits[m.joint_index("j")])
    q = np.zeros(m.nq)
    q[m.joint_index("r")] = 0.3
    np.testing.assert_allclose(m.frame_pose(q, "rs")[:3, 3], [0, 0.3, 0])


def test_malformed_urdf_names_file_and_problem(tmp_path: Path) -> None:
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'></robot>")
    with pytest.raises(ValueError, match=r"broken\.urdf.*not a valid URDF: .+"):
        robot.RobotModel.from_urdf_file(str(bad))
    with pytest.raises(RuntimeError, match="cannot read"):
        robot.RobotModel.from_urdf_file(str(tmp_path / "missing.urdf"))
    with pytest.raises(ValueError, match="not a valid URDF"):
        robot.RobotModel.from_urdf_string("not xml at all")


def test_missing_frames_and_massless_robot() -> None:
    text = Path(robot.default_urdf_path()).read_text()
    frames = robot.RobotFrames.hrp2()
    frames.camera = "eye"
    with pytest.raises(ValueError, match="camera frame 'eye'"):
        robot.RobotModel.from_urdf_string(text, frames)
    frames = robot.RobotFrames.hrp2()
    frames.right_sole = "right_foot_sole"
    with pytest.raises(ValueError, match="right sole frame 'right_foot_sole'"):
        robot.RobotModel.from_urdf_string(text, frames)
    massless = """<robot name="ghost"><link name="a"/><link name="camera"/><link name="l_sole"/>
      <link name="r_sole"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="camera"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="k" type="fixed"><parent link="a"/><child link="l_sole"/></joint>
      <joint name="m" type="fixed"><parent link="a"/><child link="r_sole"/></joint></robot>"""
    with pytest.raises(ValueError, match="no mass"):
        robot.RobotModel.from_urdf_string(massless, robot.RobotFrames())


def test_bad_configurations(model: robot.RobotModel) -> None:
    with pytest.raises(ValueError, match=r"q must have shape \(36,\)"):
        model.frame_pose(np.zeros(35), "camera")
    q = model.half_sitting()
    q[7] = np.nan
    with pytest.raises(ValueError, match="finite"):
        model.center_of_mass(q)
    with pytest.raises(ValueError, match="no frame"):
        model.frame_pose(model.half_sitting(), "elbow_of_nobody")
    with pytest.raises(ValueError, match="out of range"):
        model.frame_jacobian(model.half_sitting(), 10_000)
