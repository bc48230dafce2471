"""Occupancy grid, carving, landmarks, ground truth, files and plots from Python (issue 3)."""

from __future__ import annotations

import math

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, scene, sensor, viz

CENTRE = np.array([0.03, -0.02, 1.03])  # sphere centre, off the voxel lattice
RADIUS = 0.5


def _sphere_scene() -> scene.Scene:
    return scene.Scene("sphere", scene.TriangleMesh.sphere(CENTRE, RADIUS, 3))


def _sensor(s: scene.Scene) -> sensor.StereoSensor:
    k = sensor.StereoCamera.hrp2_default().intrinsics.scaled(160, 120)
    return sensor.StereoSensor(s, sensor.StereoCamera(k))


def _axis_poses(distance: float = 3.5) -> list[hn.CameraPose]:
    """Six views along ±x, ±y, ±z looking at the sphere centre."""
    poses = []
    for axis in range(3):
        for sign in (-1, 1):
            p = CENTRE.copy()
            p[axis] += sign * distance
            d = -np.eye(3)[axis] * sign  # view direction
            yaw = math.atan2(d[1], d[0]) if axis < 2 else 0.0
            pitch = -math.asin(d[2])
            poses.append(hn.CameraPose(p, [0.0, pitch, yaw]))
    return poses


@pytest.fixture(scope="module")
def carved():
    s = _sphere_scene()
    g = grid.OccupancyGrid.for_scene(s, resolution=0.1, margin=0.5)
    sens = _sensor(s)
    clouds = []
    for pose in _axis_poses():
        clouds.append(sens.capture(pose))
        g.carve(clouds[-1])
    return s, g, clouds


def test_six_axis_views_cover_the_sphere(carved) -> None:
    s, g, _ = carved
    truth = grid.SurfaceGroundTruth(s.object, g)
    assert truth.size > 300
    assert truth.coverage(g) >= 0.95
    assert grid.coverage(s.object, g) == pytest.approx(truth.coverage(g))
    # No occupied voxel farther than one voxel from the surface: dilate the intersected mask
    # by the 3×3×3 cube (separably, one axis after the other).
    near = truth.intersected_mask()
    cube = near.copy()
    for axis in range(3):
        cube = cube | np.roll(cube, 1, axis=axis) | np.roll(cube, -1, axis=axis)
    states = g.snapshot().states
    assert (states == 2).sum() > 300
    assert not ((states == 2) & ~cube).any()
    # Interior (inside the sphere, away from the surface) stays unknown.
    inside = ~truth.exterior_mask() & ~near
    assert inside.sum() > 100
    assert (states[inside] == 1).all()
    # Every voxel centre farther than r + 1 voxel from the centre that is known occupied? none.
    idx = np.argwhere(states == 2)
    centres = np.asarray(g.origin) + 0.1 * (idx + 0.5)
    dist = np.linalg.norm(centres - CENTRE, axis=1)
    assert (np.abs(dist - RADIUS) < 0.1 * (1 + math.sqrt(3) / 2)).all()


def test_behind_the_surface_stays_unknown_and_states_query() -> None:
    s = _sphere_scene()
    g = grid.OccupancyGrid.for_scene(s, resolution=0.1)
    g.carve(_sensor(s).capture(_axis_poses()[1]))  # from +x
    pts = np.array(
        [
            CENTRE + [-0.8, 0, 0],  # behind the sphere, in its shadow
            CENTRE,  # inside
            CENTRE + [0.8, 0, 0],  # in front: free
            CENTRE + [RADIUS - 0.02, 0, 0],  # on the near surface
            [50.0, 0.0, 1.0],  # outside the ROI: known free
            [0.0, 0.0, -0.5],  # the ground
        ]
    )
    np.testing.assert_array_equal(g.state(pts), [1, 1, 0, 2, 0, 2])


def test_carving_the_same_view_twice_changes_nothing() -> None:
    s = _sphere_scene()
    g = grid.OccupancyGrid.for_scene(s, resolution=0.1)
    pc = _sensor(s).capture(_axis_poses()[2])
    first = g.carve(pc)
    assert first["revealed"] == first["newly_free"] + first["newly_occupied"] > 0
    before = g.snapshot().states.copy()
    second = g.carve(pc)
    assert second["newly_free"] == second["newly_occupied"] == second["revealed"] == 0
    np.testing.assert_array_equal(g.snapshot().states, before)


def test_snapshot_is_zero_copy_and_on_the_grid_lattice(carved) -> None:
    _, g, _ = carved
    snap = g.snapshot()
    states = snap.states
    assert states.shape == tuple(g.dims) and states.dtype == np.uint8
    assert states.base is not None  # a view of the snapshot's memory
    np.testing.assert_allclose(snap.origin, g.origin)
    assert snap.counts() == g.counts()
    lo, hi = g.region
    np.testing.assert_allclose(np.round(lo / 0.1), lo / 0.1, atol=1e-9)  # lattice-aligned
    assert lo[2] == 0.0


def test_landmarks(carved) -> None:
    s, g0, clouds = carved
    g = g0.copy()
    pose = _axis_poses()[0]
    k = _sensor(s).camera.intrinsics
    first = grid.pick_landmarks(g, clouds[0], pose, k, count=8, seed=3)
    assert [lm.id for lm in first] == list(range(8))
    for lm in first:
        assert g.state([lm.position])[0] == 2
        out = lm.position - CENTRE
        assert np.dot(lm.normal, out / np.linalg.norm(out)) > 0.8  # outward
        assert lm.min_pixels > 1
    again = grid.pick_landmarks(g0.copy(), clouds[0], pose, k, count=8, seed=3)
    assert [tuple(lm.voxel) for lm in again] == [tuple(lm.voxel) for lm in first]
    more = grid.pick_landmarks(g, clouds[1], _axis_poses()[1], k, count=5, seed=3, view_index=1)
    assert [lm.view_index for lm in more] == [1] * 5
    assert [lm.id for lm in more] == list(range(8, 13))  # first_id None: the grid's count
    assert len(g.landmarks) == 13
    # Keyword-only: the count and seed cannot be passed by position.
    with pytest.raises(TypeError):
        grid.pick_landmarks(g, clouds[1], _axis_poses()[1], k, 5, 3)  # type: ignore[misc]
    with pytest.raises(ValueError, match="landmark count"):
        grid.pick_landmarks(g, clouds[1], _axis_poses()[1], k, count=-1, seed=0)
    assert len(g.landmarks) == 13


@pytest.mark.parametrize("suffix", [".bt", ".ot"])
def test_save_and_load(carved, tmp_path, suffix) -> None:
    _, g, _ = carved
    path = tmp_path / f"grid{suffix}"
    g.save(str(path))
    lo, hi = g.region
    back = grid.OccupancyGrid.load(str(path), lo, hi)
    np.testing.assert_array_equal(back.snapshot().states, g.snapshot().states)
    assert back.resolution == pytest.approx(g.resolution)
    assert grid.OccupancyGrid.load(str(path)).counts()["occupied"] == g.counts()["occupied"]


def test_octomap_baseline_agrees() -> None:
    s = _sphere_scene()
    a = grid.OccupancyGrid.for_scene(s, resolution=0.1)
    b = a.copy()
    pc = _sensor(s).capture(_axis_poses()[3])
    a.carve(pc)
    b.carve_with_octomap(pc)
    sa, sb = a.snapshot().states, b.snapshot().states
    # carve() leaves the voxels in the shadow of the view's points alone, OctoMap frees every
    # voxel a ray crosses: they agree on the voxels carve() knows.
    known = sa != 1
    assert known.sum() > 1000
    assert (sa[known] != sb[known]).sum() < 0.03 * known.sum()


def _corrupt(tmp_path, text: bytes):
    p = tmp_path / "corrupt.bt"
    p.write_bytes(text)
    return str(p)


def _truncated_ot(tmp_path) -> str:
    g = grid.OccupancyGrid.for_scene(_sphere_scene(), resolution=0.1)
    g.carve(_sensor(_sphere_scene()).capture(_axis_poses()[0]))
    path = tmp_path / "grid.ot"
    g.save(str(path))
    data = path.read_bytes()
    path.write_bytes(data[: len(data) * 3 // 4])
    return str(path)


BAD_INPUTS = {
    "degenerate mesh": lambda tmp: scene.TriangleMesh(
        [[0, 0, 0], [1, 1, 1], [2, 2, 2]], [[0, 1, 2]]
    ),
    "NaN mesh": lambda tmp: scene.TriangleMesh([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], [[0, 1, 2]]),
    "zero resolution": lambda tmp: grid.OccupancyGrid([0, 0, 0], [1, 1, 1], 0.0),
    "negative resolution": lambda tmp: grid.OccupancyGrid([0, 0, 0], [1, 1, 1], -0.1),
    "ROI below ground": lambda tmp: grid.OccupancyGrid([0, 0, -2], [1, 1, -1], 0.1),
    "ROI not containing the object": lambda tmp: grid.SurfaceGroundTruth(
        _sphere_scene().object, grid.OccupancyGrid([0, 0, 0], [0.3, 0.3, 0.3], 0.1)
    ),
    "NaN camera pose": lambda tmp: hn.CameraPose([0, 0, np.nan], [0, 0, 0]),
    "empty disparity map": lambda tmp: sensor.DisparityMap(np.zeros((0, 0))),
    "corrupt .bt": lambda tmp: grid.OccupancyGrid.load(
        _corrupt(tmp, b"# Octomap OcTree binary file\nid OcTree\nsize 5\nres 0.1\ndata\n\x03")
    ),
    "truncated .ot": lambda tmp: grid.OccupancyGrid.load(_truncated_ot(tmp)),
    "not an octree file": lambda tmp: grid.OccupancyGrid.load(_corrupt(tmp, b"hello")),
    "bad save extension": lambda tmp: grid.OccupancyGrid([0, 0, 0], [1, 1, 1]).save(
        str(tmp / "grid.png")
    ),
    "negative margin": lambda tmp: grid.OccupancyGrid.region_around(_sphere_scene(), -1.0),
    "NaN sensor origin": lambda tmp: grid.OccupancyGrid([0, 0, 0], [1, 1, 1]).carve(
        sensor.PointCloud([0, 0, 1], np.zeros((0, 3))), [np.nan, 0, 0]
    ),
    "wrong point shape": lambda tmp: grid.OccupancyGrid([0, 0, 0], [1, 1, 1]).state([1, 2]),
}


@pytest.mark.parametrize("case", sorted(BAD_INPUTS))
def test_bad_input_raises_a_clear_value_error(case, tmp_path) -> None:
    with pytest.raises(ValueError) as info:
        BAD_INPUTS[case](tmp_path)
    assert len(str(info.value)) > 15


def test_missing_grid_file_is_a_runtime_error(tmp_path) -> None:
    with pytest.raises(RuntimeError, match="cannot open"):
        grid.OccupancyGrid.load(str(tmp_path / "none.bt"))


@pytest.mark.parametrize("mode", ["slices", "3d"])
def test_plot_grid_writes_a_png(carved, tmp_path, mode) -> None:
    _, g, _ = carved
    path = tmp_path / f"grid_{mode}.png"
    fig = viz.plot_grid(g, path, mode=mode, poses=_axis_poses()[:2])
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert fig.axes
    viz.plot_grid(g.snapshot(), mode=mode)  # a snapshot works too, no file
    with pytest.raises(ValueError, match="slice indices"):
        viz.plot_grid(g, slices=[10_000])
    with pytest.raises(ValueError, match="mode"):
        viz.plot_grid(g, mode="movie")
    with pytest.raises(TypeError):
        viz.plot_grid(np.zeros((3, 3, 3)))


def test_house_door_lets_the_camera_carve_the_inside() -> None:
    house = scene.builtin_scene("house")
    g = grid.OccupancyGrid.for_scene(house, resolution=0.1)
    truth = grid.SurfaceGroundTruth(house.object, g)
    pose = hn.CameraPose([0.0, -9.0, 1.1], [0.0, 0.0, math.pi / 2])  # facing the door
    g.carve(_sensor(house).capture(pose))
    pts = [
        [0.0, -3.0, 1.1],  # in the doorway
        [0.0, 0.0, 1.1],  # inside the house, through the door
        [1.0, -3.05, 1.1],  # the front wall beside the door (its face y = −3.03)
        [1.0, -2.0, 1.1],  # behind the front wall: never seen
    ]
    np.testing.assert_array_equal(g.state(pts), [0, 0, 2, 1])
    assert 0 < truth.coverage(g) < 0.1


def test_snapshot_probabilities_from_log_odds(carved) -> None:
    """Each voxel's P from its log-odds with OctoMap's clamping; 0.5 where unknown (issue 16)."""
    _, g, _ = carved
    snap = g.snapshot()
    assert snap.has_probabilities
    p = snap.probabilities
    assert p.shape == tuple(snap.dims) and p.dtype == np.float32
    states = snap.states
    unknown = states == int(grid.VoxelState.UNKNOWN)
    assert np.all(p[unknown] == 0.5)
    known = ~unknown
    assert known.sum() > 100
    assert p[known].min() >= 0.1192 - 1e-6 and p[known].max() <= 0.9707 + 1e-6
    # Occupied iff P > 0.5 (OctoMap's occupancy threshold).
    np.testing.assert_array_equal(p[known] > 0.5, states[known] == int(grid.VoxelState.OCCUPIED))
    i, j, k = np.argwhere(known)[0]
    expected = 1.0 / (1.0 + math.exp(-float(g.log_odds()[i, j, k])))
    assert p[i, j, k] == pytest.approx(expected, abs=1e-6)


def test_snapshot_probabilities_defaults_and_errors() -> None:
    states = np.array([[[0, 1, 2]]], dtype=np.uint8)
    s = grid.GridSnapshot([0.0, 0.0, 0.0], 0.1, states)
    assert not s.has_probabilities
    np.testing.assert_allclose(s.probabilities[0, 0], [0.12, 0.5, 0.97], atol=1e-6)
    s.probabilities = np.array([[[0.2, 0.5, 0.9]]])
    assert s.has_probabilities
    np.testing.assert_allclose(s.probabilities[0, 0], [0.2, 0.5, 0.9], atol=1e-6)
    with pytest.raises(ValueError, match="shape"):
        s.probabilities = np.zeros((2, 2, 2))
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        s.probabilities = np.array([[[0.2, 1.5, 0.9]]])
    s.probabilities = None
    assert not s.has_probabilities
    t = grid.GridSnapshot([0.0, 0.0, 0.0], 0.1, states, probabilities=[[[0.3, 0.5, 0.6]]])
    assert t.probabilities[0, 0, 0] == pytest.approx(0.3)
