"""Ray-cast depth, disparity and point clouds from Python (issue 3: sensor stage)."""

from __future__ import annotations

import math

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import core, scene, sensor


def _box_scene() -> scene.Scene:
    return scene.Scene("box", scene.TriangleMesh.box([-0.43, -0.33, 0.53], [0.37, 0.27, 1.33]))


def _camera(width: int = 80, height: int = 60, **kw) -> sensor.StereoCamera:
    k = sensor.StereoCamera.hrp2_default().intrinsics.scaled(width, height)
    return sensor.StereoCamera(k, **kw)


def test_hrp2_default_camera() -> None:
    cam = sensor.StereoCamera.hrp2_default()
    k = cam.intrinsics
    assert (k.width, k.height) == (320, 240)
    assert k.horizontal_fov_deg == pytest.approx(25.0)
    assert k.fx == pytest.approx(160 / math.tan(math.radians(12.5)))
    assert cam.baseline == 0.12 and cam.noise_sigma == 0.0
    assert cam.focal_baseline == pytest.approx(k.fx * 0.12)


def test_depth_is_z_along_the_optical_axis() -> None:
    s = _box_scene()
    caster = sensor.RayCaster(s)
    cam = _camera()
    # Looking along −x at the face x = 0.37 from x = 3.37: Z = 3 on the whole face.
    pose = hn.CameraPose([3.37, -0.03, 0.93], [0, 0, math.pi])
    img = caster.render(pose, cam.intrinsics)
    assert img.depth.shape == (60, 80) and img.triangle_ids.shape == (60, 80)
    face = img.triangle_ids >= 0
    assert face.sum() > 500
    np.testing.assert_allclose(img.depth[face], 3.0, atol=1e-9)
    # Elsewhere: the ground (rays going down) or nothing (+inf).
    other = img.triangle_ids[~face]
    assert set(np.unique(other)) <= {sensor.GROUND_HIT, sensor.NO_HIT}
    assert np.isinf(img.depth[img.triangle_ids == sensor.NO_HIT]).all()
    t, ids = caster.cast([[3.37, -0.03, 0.93]], [[-1, 0, 0], [0, 0, -1]])
    np.testing.assert_allclose(t, [3.0, 0.93])
    assert ids[1] == sensor.GROUND_HIT


def test_disparity_and_point_cloud() -> None:
    s = _box_scene()
    cam = _camera(disparity_step=0.0)
    sens = sensor.StereoSensor(s, cam)
    pose = hn.CameraPose([3.37, -0.03, 0.93], [0, 0, math.pi])
    d = sens.disparity(pose)
    ids = d.triangle_ids
    np.testing.assert_allclose(d.disparity[ids >= 0], cam.focal_baseline / 3.0)
    pc = sens.capture(pose)
    on_face = pc.triangle_ids >= 0
    np.testing.assert_allclose(pc.points[on_face, 0], 0.37, atol=1e-9)
    np.testing.assert_allclose(pc.normals[on_face], [[1, 0, 0]] * on_face.sum(), atol=1e-12)
    assert len(pc) + pc.free_ray_ends.shape[0] == 80 * 60
    # The ray cast on two threads (what the modeling loop uses) gives the same cloud.
    two = sens.capture(pose, threads=2)
    np.testing.assert_array_equal(two.points, pc.points)
    np.testing.assert_array_equal(two.triangle_ids, pc.triangle_ids)
    with pytest.raises(ValueError, match="render threads must be 1 or 2, got 3"):
        sens.capture(pose, threads=3)
    # Quantisation: every disparity a multiple of the step.
    quant = sensor.StereoSensor(s, _camera()).disparity(pose).disparity
    valid = quant[quant > 0]
    np.testing.assert_allclose(np.round(valid * 16) / 16, valid, atol=1e-12)
    # Seeded noise.
    noisy = sensor.StereoSensor(s, _camera(noise_sigma=0.5))
    a, b = noisy.disparity(pose, seed=4).disparity, noisy.disparity(pose, seed=4).disparity
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, noisy.disparity(pose, seed=5).disparity)


def test_to_point_cloud_from_arrays_round_trip() -> None:
    cam = _camera(disparity_step=0.0)
    pose = hn.CameraPose([0, 0, 1], [0, 0, 0])
    disparity = np.full((60, 80), cam.focal_baseline / 2.0)  # a wall at Z = 2
    disparity[0, :] = 0.0  # free rays
    disparity[1, :] = np.nan  # no measurement
    pc = sensor.to_point_cloud(sensor.DisparityMap(disparity), pose, cam)
    assert len(pc) == 58 * 80 and pc.free_ray_ends.shape == (80, 3)
    np.testing.assert_allclose(pc.points[:, 0], 2.0)
    np.testing.assert_allclose(pc.free_ray_ends[:, 0], cam.max_range)


def test_sensor_bad_inputs() -> None:
    cam = _camera()
    with pytest.raises(ValueError, match="NaN"):
        hn.CameraPose([0, float("nan"), 1], [0, 0, 0])
    with pytest.raises(ValueError, match="empty"):
        sensor.DisparityMap(np.zeros((0, 80)))
    with pytest.raises(ValueError, match="camera is 80×60"):
        sensor.to_point_cloud(
            sensor.DisparityMap(np.zeros((10, 10))), hn.CameraPose([0, 0, 1], [0, 0, 0]), cam
        )
    with pytest.raises(ValueError, match="baseline"):
        sensor.StereoCamera(cam.intrinsics, baseline=-0.1)
    with pytest.raises(ValueError, match="camera.max_range"):
        sensor.StereoCamera(cam.intrinsics, min_range=2.0, max_range=1.0)
    with pytest.raises(ValueError, match="field of view"):
        core.CameraIntrinsics.from_horizontal_fov(0.0, 320, 240)
