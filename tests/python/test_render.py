"""The visibility counter from Python (issue 4): backends, batch API, id images, errors, and
several worker processes at once (ParallelCounter)."""

from __future__ import annotations

import numpy as np
import pytest
from humanoid_nbv import core, grid, render


def _hand_built():
    """The hand-built grid of tests/cpp/render/test_render.cpp (1 m voxels): unknown A behind
    the wall W, B in plain view, C partly hidden by O; the camera at the origin looking along
    +x sees N_uv = 2, 40 unknown pixels and 25 pixels of the landmark (a voxel of W)."""
    states = np.zeros((20, 20, 20), np.uint8)
    states[10, 6:10, 7:13] = 2  # W: y ∈ [−4, 0), z ∈ [−3, 3)
    states[12, 8, 10] = 1  # A
    states[10, 11, 11] = 1  # B
    states[12, 14, 11] = 1  # C
    states[10, 14, 11] = 2  # O
    snapshot = grid.GridSnapshot([0.0, -10.0, -10.0], 1.0, states)
    landmark = grid.Landmark(0, [10, 9, 10], [10.5, -0.5, 0.5], [-1.0, 0.0, 0.0])
    intrinsics = core.CameraIntrinsics(100, 100, 50.0, 50.0, 50.0, 50.0)
    return snapshot, [landmark], intrinsics, render.RenderOptions(100, 100)


def _counters(gl: bool):
    snapshot, landmarks, intrinsics, options = _hand_built()
    names = ["raycast"]  # the OctoMap baselines are C++ test/benchmark code only
    if gl:
        names += [b for b in ("osmesa", "egl") if render.gl_available(b)]
    return [
        render.make_visibility_counter(n, snapshot, landmarks, intrinsics, options) for n in names
    ]


ORIGIN = core.CameraPose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])


def _check_hand_built(counter) -> None:
    counts = counter.count(ORIGIN)
    assert counts.unknown_voxels == 2
    assert counts.unknown_pixels == 40
    np.testing.assert_array_equal(counts.landmark_pixels, [25])
    voxels = counter.visible_unknown_voxels(ORIGIN)
    assert sorted(map(tuple, voxels)) == [(10, 11, 11), (12, 14, 11)]
    image = counter.render_ids(ORIGIN)
    assert image.shape == (100, 100) and image.dtype == np.uint32
    ids = counter.visible_unknown_ids(ORIGIN)
    unknown_in_image = np.unique(image[image > counter.voxel_ids.landmark_id_count])
    np.testing.assert_array_equal(unknown_in_image, ids)
    assert (image == counter.voxel_ids.id_of_landmark(0)).sum() == 25
    assert image[42, 42] == ids[0]  # row v = 42, column u = 42: B's front face


def test_cpu_backends_exact_counts() -> None:
    for counter in _counters(gl=False):
        _check_hand_built(counter)


@pytest.mark.gl
def test_gl_backends_exact_counts() -> None:
    if not render.gl_available():
        pytest.skip("no off-screen GL context starts here")
    counters = [c for c in _counters(gl=True) if isinstance(c, render.GLVisibilityCounter)]
    assert counters
    for counter in counters:
        assert counter.backend_name in ("osmesa", "egl")
        assert "/" in counter.renderer
        assert counter.face_count > 0 and counter.mesh_bytes > 0
        _check_hand_built(counter)


def _random_poses(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    poses = np.zeros((n, 6))
    poses[:, 0] = rng.uniform(-2.0, 2.0, n)
    poses[:, 1] = rng.uniform(-2.0, 2.0, n)
    poses[:, 2] = rng.uniform(-1.0, 1.0, n)
    poses[:, 3] = rng.uniform(-0.2, 0.2, n)
    poses[:, 4] = rng.uniform(-0.3, 0.3, n)
    poses[:, 5] = rng.uniform(-0.4, 0.4, n)
    return poses


def test_count_batch_matches_count() -> None:
    poses = _random_poses(20, 1)
    for counter in _counters(gl=render.gl_available()):
        batch = counter.count_batch(poses)
        assert set(batch) == {"unknown_voxels", "unknown_pixels", "landmark_pixels"}
        assert batch["unknown_voxels"].shape == (20,)
        assert batch["landmark_pixels"].shape == (20, 1)
        assert batch["landmark_pixels"].dtype == np.int32
        for k in (0, 7, 19):
            one = counter.count(poses[k])
            assert batch["unknown_voxels"][k] == one.unknown_voxels
            assert batch["unknown_pixels"][k] == one.unknown_pixels
            np.testing.assert_array_equal(batch["landmark_pixels"][k], one.landmark_pixels)
        assert batch["unknown_voxels"].max() > 0
        empty = counter.count_batch(np.zeros((0, 6)))
        assert empty["unknown_voxels"].shape == (0,)


@pytest.mark.gl
def test_gl_agrees_with_raycast_on_random_poses() -> None:
    if not render.gl_available():
        pytest.skip("no off-screen GL context starts here")
    counters = _counters(gl=True)
    ray = counters[0]
    poses = _random_poses(30, 2)
    for gl in (c for c in counters if c.backend_name in ("osmesa", "egl")):
        same = sum(
            np.array_equal(gl.visible_unknown_ids(p), ray.visible_unknown_ids(p)) for p in poses
        )
        assert same >= 29, gl.backend_name


def test_bad_input_is_a_value_error() -> None:
    snapshot, landmarks, intrinsics, options = _hand_built()
    with pytest.raises(ValueError, match="'egl', 'raycast'$"):
        render.make_visibility_counter("vulkan", snapshot, landmarks, intrinsics, options)
    counter = render.RaycastVisibilityCounter(snapshot, landmarks, intrinsics, options)
    with pytest.raises(ValueError, match=r"poses must have shape \(N, 6\)"):
        counter.count_batch(np.zeros((3, 5)))
    with pytest.raises(ValueError, match="near"):
        render.RenderOptions(near_plane=-1.0)
    outside = grid.Landmark(0, [50, 0, 0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="outside the snapshot"):
        render.RaycastVisibilityCounter(snapshot, [outside], intrinsics, options)


def test_no_gl_is_a_runtime_error_naming_what_was_tried(monkeypatch, no_gl) -> None:
    snapshot, landmarks, intrinsics, options = _hand_built()
    # Every GL backend compiled in is named (a build without OSMesa has only EGL).
    with pytest.raises(RuntimeError, match=".*".join(render.compiled_gl_backends())):
        render.make_visibility_counter("gl", snapshot, landmarks, intrinsics, options)
    with pytest.raises(RuntimeError, match="disabled: test"):
        render.GLVisibilityCounter(snapshot, landmarks, intrinsics, options, render.GLBackend.EGL)
    assert not render.gl_available()
    assert "OctomapVisibilityCounter" not in dir(render)  # a benchmark baseline, not a backend
    assert set(render.visibility_backend_names()) == {"gl", "osmesa", "egl", "raycast"}
    monkeypatch.setenv("HNBV_GL", "directx")
    with pytest.raises(ValueError, match="HNBV_GL"):
        render.default_gl_backend()


def test_mesh_and_ids() -> None:
    snapshot, landmarks, _, _ = _hand_built()
    mesh = render.VoxelFaceMesh(snapshot, landmarks)
    # Free 6-neighbours of every non-free voxel.
    states = snapshot.states
    padded = np.pad(states, 1)
    faces = 0
    for axis in range(3):
        for shift in (1, -1):
            neighbour = np.roll(padded, shift, axis)[1:-1, 1:-1, 1:-1]
            faces += int(((states != 0) & (neighbour == 0)).sum())
    ids = mesh.ids
    assert ids.landmark_id_count == 1
    assert mesh.voxel_faces == faces and mesh.face_count <= faces
    assert ids.id_count == 2 + states.size
    unknown = np.argwhere(states == 1)
    got = ids.ids_of_voxels(snapshot, unknown)
    flat = np.ravel_multi_index(unknown.T, states.shape)
    np.testing.assert_array_equal(got, ids.unknown_id_base + flat)
    np.testing.assert_array_equal(ids.voxels_of_ids(got.astype(np.int64)), unknown)


@pytest.mark.gl
@pytest.mark.slow
def test_parallel_counter_matches_one_counter() -> None:
    if not render.gl_available():
        pytest.skip("no off-screen GL context starts here")
    snapshot, landmarks, intrinsics, options = _hand_built()
    poses = _random_poses(64, 3)
    single = render.make_visibility_counter("gl", snapshot, landmarks, intrinsics, options)
    expected = single.count_batch(poses)
    with render.ParallelCounter(snapshot, landmarks, intrinsics, options, workers=2) as pool:
        assert pool.backend_name in ("osmesa", "egl")
        got = pool.count_batch(poses)
        for key, value in expected.items():
            np.testing.assert_array_equal(got[key], value)
        one = pool.count(poses[5])
        assert one["unknown_voxels"][0] == expected["unknown_voxels"][5]


def test_render_options_default_to_the_sensor_intrinsics() -> None:
    sensor = core.CameraIntrinsics(320, 240, 300.0, 300.0, 160.0, 120.0)
    k = render.RenderOptions().render_intrinsics(sensor)
    assert (k.width, k.height, k.fx, k.cx) == (320, 240, 300.0, 160.0)
    half = render.RenderOptions(scale=0.5).render_intrinsics(sensor)
    assert (half.width, half.height, half.fx) == (160, 120, 150.0)
    small = render.RenderOptions(80, 60).render_intrinsics(sensor)
    assert (small.width, small.height, small.fx) == (80, 60, 75.0)
    # None (not a 0 sentinel) is the sensor's size; a size is ≥ 1 px, and both or neither.
    assert render.RenderOptions().width is None and render.RenderOptions().height is None
    with pytest.raises(ValueError, match="render.width must be in"):
        render.RenderOptions(0, 120)
    with pytest.raises(ValueError, match="both be set or both None"):
        render.RenderOptions(width=80)
    back = render.RenderOptions.from_dict(render.RenderOptions().to_dict())
    assert back == render.RenderOptions() and back.width is None


def test_gain_counters_reference_and_fast_agree_and_drive_f_e() -> None:
    """Issue 16: every metric through make_gain_counter; the fast engine equals the exact one;
    f_e's unknown term is the criterion's metric."""
    from humanoid_nbv import nbv

    snapshot, landmarks, intrinsics, _ = _hand_built()
    options = render.RenderOptions(40, 40)
    pose = core.CameraPose([0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
    fast = render.make_gain_counter("oa", "raycast", snapshot, landmarks, intrinsics, options)
    ref = render.make_gain_counter(
        render.GainMetric.OCCLUSION_AWARE,
        "raycast",
        snapshot,
        landmarks,
        intrinsics,
        options,
        implementation="reference",
    )
    a, b = fast.gains(pose), ref.gains(pose)
    assert set(render.gain_metric_names()) <= set(a)
    for name in render.gain_metric_names():
        assert a[name] == pytest.approx(b[name], rel=1e-9, abs=1e-12), name
    assert a["rear_side_voxel"] == b["rear_side_voxel"]
    counts = fast.count(pose)
    assert counts.gain_metric == render.GainMetric.OCCLUSION_AWARE
    assert counts.gain == pytest.approx(a["occlusion_aware"]) and counts.gain > 0
    assert counts.unknown_voxels == 2  # N_uv from the inner ray-cast backend, as before
    field = grid.DistanceField(snapshot)
    params = nbv.NbvParameters(criterion="occlusion_aware", nlm_min=1.0)
    f = nbv.EvaluationFunction(fast, field, landmarks, [], params)
    assert f.evaluate(pose).unknown == pytest.approx(a["occlusion_aware"])
    plain = render.make_visibility_counter("raycast", snapshot, landmarks, intrinsics, options)
    g = nbv.EvaluationFunction(plain, field, landmarks, [], params)
    with pytest.raises(RuntimeError, match="occlusion_aware"):
        g.evaluate(pose)
    with pytest.raises(ValueError, match="valid names"):
        render.make_gain_counter("nuv", "raycast", snapshot, landmarks, intrinsics, options)
    with pytest.raises(ValueError, match="proximity_distance"):
        render.GainOptions(proximity_distance=-1.0)
