"""The NBV stage from Python: parameters, breakdown, search, landscapes (humanoid_nbv.nbv)."""

from __future__ import annotations

import math
import pickle

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv


def _free_field() -> grid.DistanceField:
    snapshot = grid.GridSnapshot([0.0, 0.0, 0.0], 0.5, np.zeros((4, 4, 4), np.uint8))
    return grid.DistanceField(snapshot, include_ground=False)


def _bump_counter(centre: tuple[float, float]) -> nbv.CallbackCounter:
    """N_uv = a smooth bump of the camera's XY position (no landmarks)."""

    def count(pose: hn.CameraPose) -> tuple[int, int, list[int]]:
        x, y = pose.position[0] - centre[0], pose.position[1] - centre[1]
        n = int(round(1000.0 * math.exp(-(x * x + y * y) / 4.0)))
        return n, 4 * n, []

    return nbv.CallbackCounter(count)


def test_parameters_defaults_repr_and_round_trip() -> None:
    p = nbv.NbvParameters()
    assert p.method == "newuoa" and p.criterion == "unknown_voxels"
    assert p.z_min < p.z_max and p.pitch_min < p.pitch_max and p.d_min > 0
    assert p.start_offsets.shape == (5, 6)
    assert "delta=2.0" in repr(p) and "method='newuoa'" in repr(p)
    p.method = nbv.Method.NELDER_MEAD  # the bound enums are accepted too
    assert p.method == "nelder_mead"
    q = nbv.NbvParameters(delta=0.5, method="cobyla", criterion="unknown_pixels", seed=7)
    d = q.to_dict()
    assert d["method"] == "cobyla" and d["criterion"] == "unknown_pixels" and d["seed"] == 7
    assert nbv.NbvParameters.from_dict(d) == q
    assert pickle.loads(pickle.dumps(q)) == q
    assert list(d) == [f["name"] for f in nbv.NbvParameters.fields()]


@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"lambda_q": 1.0}, "unknown nbv parameter 'lambda_q'"),
        ({"z_min": 2.0, "z_max": 1.0}, "z_min"),
        ({"nlm_min": 0.0}, "nlm_min"),
        ({"method": "lbfgs"}, "unknown nbv.method 'lbfgs'"),
        ({"max_restarts": 1.5}, "max_restarts must be an integer"),
        ({"d_min": float("nan")}, "d_min must be finite"),
        ({"start_offsets": np.zeros((2, 5))}, r"start_offsets must have shape \(N, 6\)"),
    ],
)
def test_parameters_reject_bad_values(values: dict, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        nbv.NbvParameters.from_dict(values)


def test_breakdown_terms_from_python() -> None:
    f = nbv.EvaluationFunction(_bump_counter((1.0, 1.0)), _free_field())
    b = f.evaluate(hn.CameraPose([1.0, 1.0, 1.8], [0.0, 0.0, 0.0]))
    assert b.unknown_voxels == 1000 and b.unknown_pixels == 4000
    assert b.k_cz == pytest.approx(4.0)  # (0.2 / 0.1)²
    assert b.k_l == pytest.approx(1.0)  # no landmark: lv = −Nlm_min
    assert b.f_e == pytest.approx(1000 * 4.0 + f.parameters.lambda_l * 1.0 - 1000)
    assert b.to_dict()["weighted_unknown"] == -1000
    assert f(hn.CameraPose([1.0, 1.0, 1e300], [0, 0, 0])) == nbv.EvaluationFunction.MAX_VALUE
    many = f.evaluate_many(np.array([[1.0, 1.0, 1.3, 0, 0, 0], [5.0, 1.0, 1.3, 0, 0, 0]]))
    assert many["unknown_voxels"].shape == (2,) and many["unknown_voxels"][0] == 1000


def test_search_finds_the_bump_and_reports_progress() -> None:
    f = nbv.EvaluationFunction(_bump_counter((2.0, -1.0)), _free_field())
    seen: list[nbv.SearchProgress] = []
    r = nbv.search_next_best_view(f, hn.CameraPose([0.0, 0.0, 1.3], [0, 0, 0]), None, seen.append)
    assert abs(r.best.position[0] - 2.0) < 0.3 and abs(r.best.position[1] + 1.0) < 0.3
    assert r.breakdown.unknown_voxels >= 990
    assert len(r.starts) == 5 and seen and seen[-1].evaluations <= r.evaluations
    assert r.history.shape[0] == r.evaluations - 1
    assert np.all(np.diff(r.history) <= 0)


def test_landscape_arrays() -> None:
    f = nbv.EvaluationFunction(_bump_counter((0.0, 0.0)), _free_field())
    xs, ys = [-1.0, 0.0, 1.0], [0.0, 2.0]
    land = nbv.compute_landscape(f, xs, ys, 1.3, nbv.NbvParameters(max_restarts=0))
    assert land.f_e.shape == (2, 3) and land.unknown_voxels[0, 1] == 1000
    part = nbv.compute_landscape(f, xs, ys, 1.3, None, nbv.LandscapeOptions(), 2, 4)
    assert np.isnan(part.f_e[0, 0]) and not np.isnan(part.f_e[0, 2])
    assert pickle.loads(pickle.dumps(part)).begin == 2


_WORKER_MODULE = """
import math
import numpy as np
from humanoid_nbv import grid, nbv


def count(pose):
    x, y = pose.position[0], pose.position[1]
    n = int(round(1000.0 * math.exp(-(x * x + y * y) / 4.0)))
    return n, 4 * n, []


def make():
    snapshot = grid.GridSnapshot([0.0, 0.0, 0.0], 0.5, np.zeros((4, 4, 4), np.uint8))
    field = grid.DistanceField(snapshot, include_ground=False)
    return nbv.EvaluationFunction(nbv.CallbackCounter(count), field)
"""


def test_landscape_over_processes_equals_one_process(tmp_path, monkeypatch) -> None:
    (tmp_path / "nbv_worker_factory.py").write_text(_WORKER_MODULE)
    monkeypatch.syspath_prepend(str(tmp_path))
    import nbv_worker_factory  # type: ignore[import-not-found]

    xs, ys = [-2.0, -1.0, 0.0, 1.0], [-1.0, 0.5, 2.0]
    params = nbv.NbvParameters(max_restarts=0, max_evaluations_per_run=60)
    serial = nbv.compute_landscape_parallel(
        nbv_worker_factory.make, xs, ys, 1.3, params, processes=0
    )
    parallel = nbv.compute_landscape_parallel(
        nbv_worker_factory.make, xs, ys, 1.3, params, processes=2, chunks_per_process=2
    )
    assert parallel.begin == 0 and parallel.end == 12
    np.testing.assert_array_equal(parallel.f_e, serial.f_e)
    np.testing.assert_array_equal(parallel.yaw, serial.yaw)
    assert parallel.total_evaluations == serial.total_evaluations
    with pytest.raises(ValueError, match="processes"):
        nbv.compute_landscape_parallel(nbv_worker_factory.make, xs, ys, 1.3, processes=-1)


class _DuckLandmark:
    def __init__(self, position, normal, min_pixels):
        self.position, self.normal, self.min_pixels = position, normal, min_pixels


def test_landmarks_forbidden_poses_and_errors() -> None:
    def count(pose: hn.CameraPose) -> tuple[int, int, list[int]]:
        return 10, 40, [50, 50]

    lms = [_DuckLandmark([5.0, 0, 1.3], [-1.0, 0, 0], 2.0)] * 2
    counter = nbv.CallbackCounter(count)
    forbidden = [np.array([0.0, 0.0, 1.3, 0, 0, 0]), hn.CameraPose([9.0, 9, 1.3], [0, 0, 0])]
    f = nbv.EvaluationFunction(counter, _free_field(), lms, forbidden, nbv.NbvParameters())
    assert f.landmark_count == 2 and len(f.forbidden) == 2
    b = f.evaluate(hn.CameraPose([0.0, 0.0, 1.3], [0, 0, 0]))
    assert b.landmark_pixels == [50, 50]
    assert b.k_f == pytest.approx(1.0 + math.exp(-5.0 * 18.0))
    ln = 1 / (1 + math.exp(10 * (-1 + 0.3)))
    lv = 2 * ln / (1 + math.exp(2.0 - 50.0)) - 3.0
    assert b.landmark_visibility == pytest.approx(lv)
    assert b.k_l == pytest.approx((lv / 3.0) ** 2)
    with pytest.raises(ValueError, match="landmark 0 must have attributes"):
        nbv.EvaluationFunction(counter, _free_field(), [object()])
    with pytest.raises(ValueError, match=r"forbidden pose must have shape \(6,\)"):
        nbv.EvaluationFunction(counter, _free_field(), None, [[1.0, 2.0]])
    bad = nbv.EvaluationFunction(nbv.CallbackCounter(lambda pose: (1, 2, [3])), _free_field())
    with pytest.raises(RuntimeError, match="1 landmark pixel counts for 0 landmarks"):
        bad.evaluate(hn.CameraPose([0.0, 0.0, 1.3], [0, 0, 0]))
    with pytest.raises(ValueError, match="must return"):
        nbv.CallbackCounter(lambda pose: (1, 2)).count(hn.CameraPose())


def test_an_exception_in_a_python_counter_propagates_from_the_search() -> None:
    calls = []

    def count(pose: hn.CameraPose) -> tuple[int, int, list[int]]:
        calls.append(1)
        if len(calls) > 20:
            raise KeyError("counter broke")
        return 1, 1, []

    f = nbv.EvaluationFunction(nbv.CallbackCounter(count), _free_field())
    with pytest.raises(KeyError, match="counter broke"):
        nbv.search_next_best_view(f, hn.CameraPose([0.0, 0.0, 1.3], [0, 0, 0]))
    with pytest.raises(KeyError):
        nbv.compute_landscape(f, [0.0], [0.0], 1.3)


def _window_snapshot():
    """A wall with a window (known occupied) hiding an unknown block (see the C++ tests)."""
    states = np.full((16, 16, 16), 2, np.uint8)
    states[1:11, 2:14, 1:14] = 0  # free gap behind the wall
    states[11:15, 2:14, 1:14] = 1  # unknown block
    states[0, 6:10, 5:8] = 0  # the window
    return grid.GridSnapshot([0.0, -1.6, 0.0], 0.2, states)


def test_search_with_the_render_stage_counter_and_a_planner_for_worker_processes() -> None:
    render = pytest.importorskip("humanoid_nbv.render")
    snapshot = _window_snapshot()
    intrinsics = hn.core.CameraIntrinsics.from_horizontal_fov(25.0, 32, 24)
    options = render.RenderOptions(32, 24)
    counter = render.make_visibility_counter("raycast", snapshot, [], intrinsics, options)
    params = nbv.NbvParameters(nlm_min=1.0)
    params.start_offsets = params.start_offsets * np.array([0.5, 0.5, 1, 1, 1, 1])
    f = nbv.EvaluationFunction(counter, grid.DistanceField(snapshot), [], [], params)
    current = hn.CameraPose([-3.0, 1.5, 1.3], [0.0, 0.0, 0.0])
    assert f.evaluate(current).unknown_voxels == 0
    result = nbv.search_next_best_view(f, current)
    assert result.breakdown.unknown_voxels >= 55  # the C++ test's dense best is 63
    assert result.best.position[0] < 0.0
    # The planner holds the same problem; pickled (e.g. to a worker process) it rebuilds its
    # counter and gives the same values.
    planner = nbv.NbvPlanner(
        snapshot, intrinsics=intrinsics, parameters=params, backend="raycast", render=options
    )
    again = pickle.loads(pickle.dumps(planner))
    assert again.evaluation_function(result.best) == pytest.approx(f(result.best))
    assert again.plan(current).best.vector() == pytest.approx(planner.plan(current).best.vector())
    land = nbv.compute_landscape_parallel(
        planner, [-3.0, -2.0], [0.0, 1.0], 1.3, nbv.NbvParameters(max_restarts=0), processes=2
    )
    serial = nbv.compute_landscape(
        f, [-3.0, -2.0], [0.0, 1.0], 1.3, nbv.NbvParameters(max_restarts=0)
    )
    np.testing.assert_array_equal(land.unknown_voxels, serial.unknown_voxels)
