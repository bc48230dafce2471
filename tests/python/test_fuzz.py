"""Property tests over the constructors and evaluators (issue 18, fuzzing in the suite).

Hypothesis draws arbitrary values, NaN, infinities and huge numbers included; every call must
either raise ValueError (a clear error naming what was wrong) or return a result that holds the
documented invariants — never crash, hang or return garbage. The number of examples comes from
the Hypothesis profile (tests/python/conftest.py): "ci" (default, bounded, seconds) or "nightly"
(HYPOTHESIS_PROFILE=nightly, scripts/fuzz_nightly.sh).
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv, render, sensor

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True, width=64)
SANE = st.floats(min_value=-50.0, max_value=50.0, allow_nan=False)
VEC3 = st.lists(ANY_FLOAT, min_size=3, max_size=3)


def _finite(values) -> bool:
    return all(math.isfinite(v) for v in values)


@given(VEC3, VEC3)
def test_camera_pose_is_a_rotation_or_an_error(position, angles) -> None:
    try:
        pose = hn.CameraPose(position, angles)
    except ValueError:
        assert not (_finite(position) and _finite(angles))
        return
    if _finite(angles):
        r = pose.matrix()[:3, :3]
        np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-9)


@given(
    st.integers(-10, 10000),
    st.integers(-10, 10000),
    ANY_FLOAT,
    ANY_FLOAT,
    ANY_FLOAT,
    ANY_FLOAT,
    VEC3,
)
def test_intrinsics_project_inverts_ray_direction_or_refuse(w, h, fx, fy, cx, cy, point) -> None:
    try:
        k = hn.core.CameraIntrinsics(w, h, fx, fy, cx, cy)
    except ValueError:
        return
    assert k.width > 0 and k.height > 0 and k.fx > 0 and k.fy > 0
    assert 0 < k.horizontal_fov_deg < 180 and 0 < k.vertical_fov_deg < 180
    try:
        uv = k.project(point)
    except ValueError:
        assert not _finite(point) or point[0] <= 0
        return
    assert point[0] > 0
    ray = k.ray_direction(*uv)
    # The round trip loses digits when a focal length or the point's depth is tiny or huge
    # (u = cx − fx·y/x rounds away fx·y/x): check it where it is well conditioned.
    conditioned = all(1e-3 < abs(v) < 1e6 for v in (k.fx, k.fy, point[0])) and all(
        abs(v) < 1e6 * abs(point[0]) for v in point[1:]
    )
    if conditioned and np.all(np.isfinite(ray)):
        np.testing.assert_allclose(ray * point[0], point, rtol=1e-6, atol=1e-6 * abs(point[0]))


@given(
    st.lists(st.integers(-300, 300), min_size=1, max_size=60),
    st.tuples(st.integers(1, 4), st.integers(1, 4), st.integers(1, 4)),
    ANY_FLOAT,
)
def test_snapshot_accepts_exactly_the_three_states(values, shape, resolution) -> None:
    n = shape[0] * shape[1] * shape[2]
    states = np.resize(np.array(values, np.int64), n).reshape(shape)
    try:
        snap = grid.GridSnapshot([0.0, 0.0, 0.0], resolution, states)
    except ValueError:
        assert not (np.all((states >= 0) & (states <= 2)) and resolution > 0) or not math.isfinite(
            resolution
        )
        return
    assert np.all((states >= 0) & (states <= 2)) and resolution > 0
    c = snap.counts()
    assert c["free"] + c["unknown"] + c["occupied"] == n
    np.testing.assert_array_equal(snap.states, states)


@given(VEC3)
def test_snapshot_and_distance_field_at_any_point(point) -> None:
    states = np.zeros((4, 4, 4), np.uint8)
    states[1:3, 1:3, 1:3] = 2
    snap = grid.GridSnapshot([0.0, 0.0, 0.0], 0.5, states)
    field = grid.DistanceField(snap)
    if not _finite(point):
        with pytest.raises(ValueError):
            snap.state_at(point)
        with pytest.raises(ValueError):
            field.distance([point])
        return
    assert snap.state_at(point) in (
        grid.VoxelState.FREE,
        grid.VoxelState.UNKNOWN,
        grid.VoxelState.OCCUPIED,
    )
    d = field.distance([point])[0]
    assert d >= 0.0 and not math.isnan(d)


@given(VEC3, VEC3, ANY_FLOAT)
def test_occupancy_grid_constructor(lo, hi, resolution) -> None:
    try:
        g = grid.OccupancyGrid(lo, hi, resolution)
    except ValueError:
        return
    assert g.num_voxels == int(np.prod(g.dims)) and 0 < g.num_voxels <= 1 << 26
    assert g.counts()["unknown"] == g.num_voxels


@given(
    st.integers(-5, 9000),
    st.integers(-5, 9000),
    st.one_of(st.none(), ANY_FLOAT),
    ANY_FLOAT,
    st.one_of(st.none(), ANY_FLOAT),
)
def test_render_options(width, height, scale, near, far) -> None:
    try:
        o = render.RenderOptions(
            width=width, height=height, scale=scale, near_plane=near, far_plane=far
        )
    except ValueError:
        return
    k = o.render_intrinsics(sensor.StereoCamera.hrp2_default().intrinsics)
    assert 1 <= k.width <= 8192 and 1 <= k.height <= 8192


@pytest.fixture(scope="module")
def window():
    states = np.full((16, 16, 16), 2, np.uint8)
    states[1:11, 2:14, 1:14] = 0
    states[11:15, 2:14, 1:14] = 1
    states[0, 6:10, 5:8] = 0
    snap = grid.GridSnapshot([0.0, -1.6, 0.0], 0.2, states)
    k = hn.core.CameraIntrinsics.from_horizontal_fov(25.0, 32, 24)
    lm = grid.Landmark(0, [0, 4, 6], snap.center(0, 4, 6), [-1.0, 0.0, 0.0], 2.0, 0)
    counter = render.make_visibility_counter("raycast", snap, [lm], k, render.RenderOptions(32, 24))
    f = nbv.EvaluationFunction(counter, grid.DistanceField(snap), [lm], [], nbv.NbvParameters())
    return counter, f, k


@given(st.lists(ANY_FLOAT, min_size=6, max_size=6))
def test_counter_and_evaluation_at_any_pose(window, pose) -> None:
    counter, f, k = window
    if not _finite(pose):  # no CameraPose holds NaN/inf: every entry refuses it
        for call in (
            lambda: hn.CameraPose(pose[:3], pose[3:]),
            lambda: f.evaluate_many(np.array([pose])),
            lambda: counter.count(np.array(pose)),
        ):
            with pytest.raises(ValueError, match="NaN or infinity"):
                call()
        return
    value = f(hn.CameraPose(pose[:3], pose[3:]))
    assert math.isfinite(value) and value <= nbv.EvaluationFunction.MAX_VALUE
    assert f.evaluate_many(np.array([pose]))["f_e"].shape == (1,)
    c = counter.count(np.array(pose))
    assert 0 <= c.unknown_voxels <= c.unknown_pixels <= k.width * k.height
    assert len(c.landmark_pixels) == 1 and 0 <= c.landmark_pixels[0] <= k.width * k.height


@given(
    st.lists(SANE, min_size=3, max_size=3), st.lists(st.floats(-3.2, 3.2), min_size=3, max_size=3)
)
def test_posture_solve_gives_a_result_and_never_raises(position, angles) -> None:
    g = _generator()
    r = g.solve(hn.CameraPose(position, angles))
    assert isinstance(r.success, bool) and r.reason
    assert np.all(np.isfinite(r.q)) and len(r.q) == g.model.nq


_GENERATOR = []


def _generator():
    from humanoid_nbv import posture, robot

    if not _GENERATOR:
        _GENERATOR.append(posture.PostureGenerator(robot.RobotModel.hrp2_default()))
    return _GENERATOR[0]


@given(
    st.dictionaries(st.sampled_from(sorted(nbv.NbvParameters().to_dict())), ANY_FLOAT, max_size=4)
)
def test_nbv_parameters_from_any_dict(values) -> None:
    try:
        p = nbv.NbvParameters.from_dict(values)
    except (ValueError, TypeError):
        return
    p.validate()


def test_random_corruptions_of_grid_files_never_crash(tmp_path) -> None:
    # Seeded byte corruptions of a real .ot and .bt, loaded in a child process (a crash there
    # fails this test instead of the suite), under a 1.5 GB address-space limit.
    g = grid.OccupancyGrid([-0.6, -0.5, 0.0], [0.6, 0.5, 1.4], 0.1)
    cam = sensor.StereoCamera.hrp2_default()
    from humanoid_nbv import scene

    s = scene.Scene("box", scene.TriangleMesh.box([-0.3, -0.2, 0.3], [0.3, 0.2, 1.0]))
    stereo = sensor.StereoSensor(s, sensor.StereoCamera(cam.intrinsics.scaled(80, 60)))
    g.carve(stereo.capture(hn.CameraPose([-3.0, 0.0, 0.8], [0.0, 0.0, 0.0])))
    for ext in (".ot", ".bt"):
        g.save(str(tmp_path / f"good{ext}"))
    n = 2000 if os.environ.get("HYPOTHESIS_PROFILE") == "nightly" else 60
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            textwrap.dedent(
                f"""
                import random, resource
                resource.setrlimit(resource.RLIMIT_AS, (1536 << 20, 1536 << 20))
                from humanoid_nbv import grid
                rng = random.Random(18)
                outcomes = {{}}
                for ext in (".ot", ".bt"):
                    good = open({str(tmp_path)!r} + "/good" + ext, "rb").read()
                    start = good.index(b"data\\n") + 5
                    for i in range({n}):
                        b = bytearray(good)
                        kind = rng.randrange(3)
                        if kind == 0:
                            b = b[: rng.randrange(len(b))]
                        else:
                            for _ in range(rng.randrange(1, 40)):
                                b[rng.randrange(start, len(b))] = rng.randrange(256)
                        path = {str(tmp_path)!r} + "/bad" + ext
                        open(path, "wb").write(bytes(b))
                        try:
                            grid.OccupancyGrid.load(path)
                            outcomes["loaded"] = outcomes.get("loaded", 0) + 1
                        except (ValueError, RuntimeError) as e:
                            outcomes["refused"] = outcomes.get("refused", 0) + 1
                print(outcomes)
                """
            ),
        ],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert "refused" in done.stdout
