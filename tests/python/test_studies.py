"""Parameter studies (humanoid_nbv.studies) and the landscape figures (humanoid_nbv.viz)."""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv, studies, viz

pytestmark = pytest.mark.skipif(
    not hasattr(hn, "render"), reason="humanoid_nbv built without the render stage"
)

# --- sweep machinery (cheap tasks, no engine) ----------------------------------------------


def _square_task(parameters, scene, seed, options):
    """A cheap deterministic task with the sweep signature."""
    flag = (options or {}).get("fail_on")
    if flag is not None and parameters["a"] == flag and os.environ.get("HNBV_TEST_FAIL") == "1":
        raise RuntimeError(f"interrupted at a = {flag}")
    return {
        "value": parameters["a"] ** 2 + 10 * parameters.get("b", 0) + seed,
        "scene_length": len(scene),
        "curve": [1.0, 2.0],
    }


def test_parameter_grid_and_task_key() -> None:
    sets = studies.parameter_grid(eta=[0.1, 1.0], delta=[1, 2, 3])
    assert len(sets) == 6 and sets[0] == {"eta": 0.1, "delta": 1} and sets[-1]["delta"] == 3
    with pytest.raises(ValueError, match="'eta' has no values"):
        studies.parameter_grid(eta=[])
    k = studies.task_key(_square_task, {"a": 1, "b": 2}, "small", 0, {"x": 1})
    assert k == studies.task_key(_square_task, {"b": 2, "a": 1}, "small", 0, {"x": 1})
    assert k != studies.task_key(_square_task, {"a": 1, "b": 2}, "small", 1, {"x": 1})
    assert k != studies.task_key(_square_task, {"a": 1, "b": 2.5}, "small", 0, {"x": 1})
    with pytest.raises(ValueError, match="module-level"):
        studies.sweep([{"a": 1}], "s", 1, task=lambda p, s, seed, o: {}, progress=False)


def test_task_key_carries_the_build(tmp_path, monkeypatch) -> None:
    """Another build of the library (a code change without a version change) never reads a
    cache back as current: its key differs, so the sweep runs the task again."""
    from humanoid_nbv import sweeps

    ident = studies.build_identity()
    assert len(ident) == 16 and int(ident, 16) >= 0
    sweeps.build_identity.cache_clear()  # hashed again from the package files: the same
    assert studies.build_identity() == ident
    key = studies.task_key(_square_task, {"a": 1}, "small", 0, None)

    def run_once():
        with cf.ThreadPoolExecutor(1) as pool:
            return studies.sweep(
                [{"a": 1, "b": 0}],
                ["s1"],
                [0],
                None,
                cache_dir=tmp_path,
                task=_square_task,
                progress=False,
                executor=pool,
            )

    assert not run_once()["cached"].any()
    assert run_once()["cached"].all()  # the same build reads its cache back
    monkeypatch.setattr(sweeps, "build_identity", lambda: "0" * 16)
    assert studies.task_key(_square_task, {"a": 1}, "small", 0, None) != key
    assert not run_once()["cached"].any()  # the other build's file is not read back
    assert len(list(tmp_path.glob("*.json"))) == 2


def test_sweep_table_order_cache_and_resume(tmp_path, monkeypatch) -> None:
    sets = studies.parameter_grid(a=[1, 2, 3], b=[0, 1])
    options = {"fail_on": 3}
    monkeypatch.setenv("HNBV_TEST_FAIL", "1")
    with cf.ThreadPoolExecutor(2) as pool, pytest.raises(RuntimeError, match="a = 3"):
        studies.sweep(
            sets,
            ["s1", "scene2"],
            [0, 1],
            options,
            executor=pool,
            cache_dir=tmp_path,
            task=_square_task,
            progress=False,
        )
    done = len(list(tmp_path.glob("*.json")))
    assert 0 < done < 24 and not list(tmp_path.glob("*.tmp*"))
    monkeypatch.setenv("HNBV_TEST_FAIL", "0")
    with cf.ThreadPoolExecutor(2) as pool:
        table = studies.sweep(
            sets,
            ["s1", "scene2"],
            [0, 1],
            options,
            executor=pool,
            cache_dir=tmp_path,
            task=_square_task,
            progress=False,
        )
    assert len(table) == 24 and len(list(tmp_path.glob("*.json"))) == 24
    assert int(table["cached"].sum()) == done  # the finished tasks were not run again
    assert list(table.columns[:4]) == ["a", "b", "scene", "seed"] and "curve" not in table
    expected = [
        a * a + 10 * b + seed for a in (1, 2, 3) for b in (0, 1) for _ in (0, 1) for seed in (0, 1)
    ]
    assert table["value"].tolist() == expected
    record = json.loads((tmp_path / f"{table['key'][0]}.json").read_text())
    assert record["outcome"]["curve"] == [1.0, 2.0] and record["parameters"] == {"a": 1, "b": 0}
    # A damaged cache file is run again, not trusted.
    (tmp_path / f"{table['key'][5]}.json").write_text("{not json")
    with cf.ThreadPoolExecutor(1) as pool:
        again = studies.sweep(
            {"a": [1, 2, 3], "b": [0, 1]},
            ["s1", "scene2"],
            2,
            options,
            executor=pool,
            cache_dir=tmp_path,
            task=_square_task,
            progress=False,
            keep_curves=True,
        )
    assert again["cached"].sum() == 23 and not again["cached"][5]
    assert again["value"].tolist() == expected and again["curve"][0] == [1.0, 2.0]


# --- the engine: carving, landscapes, runs --------------------------------------------------

_SMALL_SETUP = studies.CarvingSetup(
    scene="small",
    carving_pose=(-2.5, 0.0, 1.3, 0.0, 0.3, 0.0),
    landmarks=8,
    render_width=32,
    render_height=24,
).with_parameters(max_restarts=0, max_evaluations_per_run=30)


def test_carve_once_and_evaluation_function() -> None:
    carved = studies.carve_once(_SMALL_SETUP)
    counts = carved.grid.counts()
    assert counts["free"] > 0 and counts["occupied"] > 0 and counts["unknown"] > 0
    assert len(carved.landmarks) == 8
    f = studies.make_evaluation_function(_SMALL_SETUP, carved)
    # Looking back at the object from behind sees unknown voxels; looking away sees none.
    behind = f.evaluate(hn.CameraPose([2.5, 0.0, 1.3], [0.0, 0.3, math.pi]))
    away = f.evaluate(hn.CameraPose([2.5, 0.0, 1.3], [0.0, 0.3, 0.0]))
    assert behind.unknown_voxels > 20 and away.unknown_voxels == 0
    assert f.parameters.max_restarts == 0
    assert studies.CarvingSetup().with_parameters(eta=0.5).nbv_parameters().eta == 0.5


def test_landscapes_fig3_and_plots(tmp_path) -> None:
    xs, ys = [-2.0, 0.0, 2.0], [-2.0, 2.0]
    before, after, forbidden = studies.fig3_landscapes(
        _SMALL_SETUP, xs, ys, 1.3, forbidden_xy=(2.0, 2.0), delta=5.0, processes=0
    )
    for land in (before, after):
        assert land.f_e.shape == (2, 3) and np.all(np.isfinite(land.f_e))
        assert np.all(land.unknown_voxels >= 0)
    assert np.all(before.k_f == 0.0)
    assert forbidden[:3].tolist() == [2.0, 2.0, 1.3]
    assert after.k_f[1, 2] > 0.0  # at the forbidden position, before re-optimisation: ≤ 1
    assert np.all(after.k_f <= 1.0 + 1e-12)
    carved = studies.carve_once(_SMALL_SETUP)
    fig = viz.plot_fig2(
        before, carved.scene, carved.grid, carved.carving_pose, tmp_path / "fig2.png"
    )
    assert len(fig.axes) >= 6
    image = _read_png(tmp_path / "fig2.png")
    assert image.shape[0] > 500 and image.shape[1] > 1000 and image.std() > 0.05
    fig = viz.plot_fig3(
        before, after, forbidden, tmp_path / "fig3.png", object_bounds=carved.scene.object_bounds()
    )
    assert _read_png(tmp_path / "fig3.png").std() > 0.05
    with pytest.raises(ValueError, match="same xs"):
        viz.plot_fig3(
            before, studies.compute_landscape(_SMALL_SETUP, [0.0], [0.0], processes=0), forbidden
        )
    with pytest.raises(ValueError, match="unknown landscape quantity 'N_uvw'"):
        viz.plot_landscape(before, "N_uvw")


def _read_png(path) -> np.ndarray:
    from matplotlib.image import imread

    image = imread(path)
    assert image.ndim == 3 and image.shape[2] in (3, 4) and np.all(np.isfinite(image))
    return image


def test_landscape_over_processes_equals_one_process() -> None:
    xs, ys = [-2.0, 2.0], [0.0, 2.0]
    one = studies.compute_landscape(_SMALL_SETUP, xs, ys, processes=0)
    two = studies.compute_landscape(_SMALL_SETUP, xs, ys, processes=2, chunks_per_process=1)
    np.testing.assert_array_equal(one.f_e, two.f_e)
    np.testing.assert_array_equal(one.unknown_voxels, two.unknown_voxels)


# Modeling-stage runs kept short (about 0.3 s each; see the preset's comment).
_RUN_OPTIONS = studies.QUICK_RUN_OPTIONS
_RUN_PARAMETERS = studies.QUICK_RUN_PARAMETERS

needs_modeling = pytest.mark.skipif(
    not hasattr(hn, "modeling"), reason="humanoid_nbv built without the modeling stage"
)


@pytest.fixture(scope="module", autouse=True)
def _observable_cache(tmp_path_factory):
    """The modeling stage's observable-mask cache in a temporary folder (set before any
    executor's workers start, so that they inherit it)."""
    mp = pytest.MonkeyPatch()
    mp.setenv("HNBV_CACHE_DIR", str(tmp_path_factory.mktemp("hnbv_cache")))
    yield
    mp.undo()


def test_outcomes_of_a_run_log() -> None:
    log = {
        "config": {"modeling": {"coverage_target": 0.95}},
        "views": [{"coverage_observable": c} for c in (0.3, 0.7, 0.96)],
        "result": {
            "coverage_observable": 0.96,
            "posture_failures": 2,
            "nbv_evaluations": 1234,
            "stop_reason": "coverage_target",
        },
        "timings": {"total_seconds": 4.5},
    }
    row = studies.outcomes_of_log(log)
    assert row == {
        "views": 3,
        "views_to_coverage": 3,
        "final_coverage": 0.96,
        "posture_failures": 2,
        "nbv_evaluations": 1234,
        "stop_reason": "coverage_target",
        "seconds": 4.5,
        "coverage_curve": [0.3, 0.7, 0.96],
    }
    log["config"]["modeling"]["coverage_target"] = 0.99
    assert studies.outcomes_of_log(log)["views_to_coverage"] is None
    assert set(studies.OUTCOME_COLUMNS) <= set(row)


@needs_modeling
def test_run_task_runs_the_modeling_stage(tmp_path) -> None:
    row = studies.run_task(_RUN_PARAMETERS, "small", 0, _RUN_OPTIONS)
    assert set(studies.OUTCOME_COLUMNS) | {"coverage_curve"} == set(row)
    curve = row["coverage_curve"]
    assert 1 <= row["views"] == len(curve) <= 4
    assert 0.0 < curve[0] and np.all(np.diff(curve) >= 0) and curve[-1] <= 1.0
    assert row["final_coverage"] == curve[-1] and row["nbv_evaluations"] > 0
    assert row["stop_reason"] in ("coverage_target", "low_gain", "max_views", "posture_failed")
    if row["views_to_coverage"] is not None:
        assert curve[row["views_to_coverage"] - 1] >= 0.55
    # The task is the modeling stage's run: the same configuration run directly gives the same
    # run log, hence the same row (timings aside).
    from humanoid_nbv import modeling

    config = modeling.RunConfig(
        scene="small",
        seed=0,
        nbv=_RUN_PARAMETERS,
        pictures=False,
        **_RUN_OPTIONS,
    )
    direct = studies.outcomes_of_log(modeling.run_modeling(config, tmp_path, progress=False).log)
    assert {k: v for k, v in direct.items() if k != "seconds"} == {
        k: v for k, v in row.items() if k != "seconds"
    }
    with pytest.raises(ValueError, match="lambda_q"):
        studies.run_task({"lambda_q": 1.0}, "small", 0, _RUN_OPTIONS)
    with pytest.raises(ValueError, match="option section"):
        studies.run_task({}, "small", 0, {"max_views": 4})


@needs_modeling
def test_sweep_3x3_process_pool_equals_dask(tmp_path) -> None:
    """A 3×3 sweep on the small scene: identical tables through a process pool and a Dask
    LocalCluster (every column but the wall time and the cache flag)."""
    distributed = pytest.importorskip("distributed")
    sets = studies.parameter_grid(lambda_l=[10.0, 100.0, 1000.0], eta=[0.0, 0.05, 1.0])
    sets = [{**_RUN_PARAMETERS, **s} for s in sets]
    with studies.default_executor(2) as pool:
        local = studies.sweep(
            sets, "small", [0], _RUN_OPTIONS, executor=pool, progress=False, keep_curves=True
        )
    with (
        distributed.LocalCluster(
            n_workers=1, threads_per_worker=2, processes=False, dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        remote = studies.sweep(
            sets,
            "small",
            [0],
            _RUN_OPTIONS,
            executor=client.get_executor(),
            cache_dir=tmp_path,
            progress=False,
            keep_curves=True,
        )
    compare = [c for c in local.columns if c not in ("seconds", "cached")]
    assert set(studies.OUTCOME_COLUMNS) <= set(local.columns)
    assert len(local) == 9 and local["final_coverage"].between(0.0, 1.0).all()
    assert (local["views"] >= 1).all() and (local["nbv_evaluations"] > 0).all()
    assert local[compare].equals(remote[compare])
    assert len(list(tmp_path.glob("*.json"))) == 9


def test_plot_grid_of_a_snapshot_still_works() -> None:
    snapshot = grid.GridSnapshot([0.0, 0.0, 0.0], 0.5, np.ones((4, 4, 4), np.uint8))
    assert viz.plot_grid(snapshot, slices=[1]).axes
    assert nbv.NbvParameters.from_dict({}) == nbv.NbvParameters()
