"""The paper-reproduction pieces (issue 15): the search's restart loop seen from Python, the
converged Fig. 3 landscapes and `humanoid-nbv reproduce --quick`."""

from __future__ import annotations

import math

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv


def _window_snapshot():
    """A wall with a window (known occupied) hiding an unknown block (as in test_nbv.py): a
    step-like f_e, where a few ULPs of a pose can change a local run's path."""
    states = np.full((16, 16, 16), 2, np.uint8)
    states[1:11, 2:14, 1:14] = 0  # free gap behind the wall
    states[11:15, 2:14, 1:14] = 1  # unknown block
    states[0, 6:10, 5:8] = 0  # the window
    return grid.GridSnapshot([0.0, -1.6, 0.0], 0.2, states)


def _window_function(params):
    render = pytest.importorskip("humanoid_nbv.render")
    snapshot = _window_snapshot()
    intrinsics = hn.core.CameraIntrinsics.from_horizontal_fov(25.0, 32, 24)
    counter = render.make_visibility_counter(
        "raycast", snapshot, [], intrinsics, render.RenderOptions(32, 24)
    )
    return nbv.EvaluationFunction(counter, grid.DistanceField(snapshot), [], [], params)


def test_a_python_restart_loop_reproduces_the_cpp_one() -> None:
    params = nbv.NbvParameters(nlm_min=1.0, max_restarts=5, max_evaluations_per_run=60)
    params.start_offsets = params.start_offsets[:4] * np.array([0.5, 0.5, 1, 1, 1, 1])
    f = _window_function(params)
    current = hn.CameraPose([-3.0, 1.5, 1.3], [0.0, 0.2, 0.4])
    full = nbv.search_next_best_view(f, current, params)

    # One local run from a pose: a search with one zero start offset and no restart.
    single = nbv.NbvParameters.from_dict(
        {**params.to_dict(), "max_restarts": 0, "start_offsets": [[0.0] * 6]}
    )
    restarted_runs = 0
    for start in full.starts:
        origin, best, value, runs = start.start, None, math.inf, 0
        for run in range(params.max_restarts + 1):
            r = nbv.search_next_best_view(f, origin, single).starts[0]
            runs += 1
            agree = run > 0 and nbv.poses_agree(r.best, origin, params)
            if r.value <= value:
                best, value = r.best, r.value
            if agree:
                break
            origin = r.best  # StartResult.best: the pose exactly as found, as in C++
        restarted_runs += runs - 1
        assert runs == start.runs
        assert value == start.value
        assert np.array_equal(best.vector(), start.best.vector())
        assert f(start.best) == start.value  # value is f_e at best exactly
        assert np.array_equal(start.best_wrapped.vector(), start.best.wrapped().vector())
    assert restarted_runs > 0  # the loop was exercised
    winner = min(full.starts, key=lambda s: s.value)
    assert np.array_equal(full.best.vector(), winner.best_wrapped.vector())
    assert nbv.poses_agree(full.best, winner.best, params)


# --- Fig. 3 with a converged per-position search ------------------------------------------

_SMALL = dict(
    scene="small",
    carving_pose=(-2.5, 0.0, 1.3, 0.0, 0.3, 0.0),
    landmarks=8,
    render_width=32,
    render_height=24,
)


def test_fig3_is_monotone_after_the_searches_share_their_starts() -> None:
    from humanoid_nbv import studies

    setup = studies.CarvingSetup(**_SMALL).with_parameters(
        max_restarts=1, max_evaluations_per_run=30
    )
    xs = ys = [-2.0, -1.0, 0.0, 1.0, 2.0]
    study = studies.fig3_study(setup, xs, ys, 1.3, forbidden_xy=(2.0, 0.0), delta=2.0, processes=0)
    before, after = np.asarray(study.before.f_e), np.asarray(study.after.f_e)
    assert np.all(np.isfinite(before)) and np.all(np.isfinite(after))
    # The Fig. 3 monotonicity test: adding a non-negative term never lowers f_e (tolerance 0).
    assert study.tolerance == 0.0 and study.violations == 0
    assert np.all(after >= before)
    assert study.rounds >= 1 and study.evaluations > 0
    # The constraint acts at the forbidden position (its own pose costs λf there).
    iy, ix = 2, 4
    assert after[iy, ix] > before[iy, ix]
    assert study.forbidden[:3].tolist() == [2.0, 0.0, 1.3]
    # Independently of the study's bookkeeping: each stored orientation is the pose its f_e was
    # evaluated at, and "before" is at least as good as the orientation "after" found.
    f_before = studies.make_evaluation_function(setup.with_parameters(delta=2.0))
    f_after = studies.make_evaluation_function(
        setup.with_parameters(delta=2.0).with_forbidden(study.forbidden)
    )
    for iy in range(len(ys)):
        for ix in range(len(xs)):
            o = [study.after.roll[iy, ix], study.after.pitch[iy, ix], study.after.yaw[iy, ix]]
            pose = hn.CameraPose([xs[ix], ys[iy], 1.3], o)
            assert f_after.evaluate(pose).f_e == after[iy, ix]
            assert f_before.evaluate(pose).f_e >= before[iy, ix]
    # Without the refinement (max_rounds = 0) the pair is the independent one.
    independent = studies.fig3_study(
        setup, xs, ys, 1.3, forbidden=study.forbidden, delta=2.0, max_rounds=0, processes=0
    )
    assert independent.rounds == 0
    assert independent.independent_violations == study.independent_violations


def test_refine_landscape_rejects_other_axes() -> None:
    from humanoid_nbv import studies

    setup = studies.CarvingSetup(**_SMALL).with_parameters(max_restarts=0)
    a = studies.compute_landscape(setup, [0.0, 1.0], [0.0], processes=0)
    b = studies.compute_landscape(setup, [0.0, 2.0], [0.0], processes=0)
    f = studies.make_evaluation_function(setup)
    with pytest.raises(ValueError, match="different axes"):
        nbv.refine_landscape(f, a, b)
    with pytest.raises(ValueError, match="not inside"):
        nbv.refine_landscape(f, a, a, None, 0, 5)


# --- humanoid-nbv reproduce --------------------------------------------------------------


def test_reproduce_quick_writes_the_table_and_its_figures(tmp_path) -> None:
    import json

    from humanoid_nbv import cli

    out = tmp_path / "docs" / "paper_reproduction.md"
    argv = ["reproduce", "--quick", "--out", str(out), "--processes", "0", "--scene", "small"]
    argv += ["--half", "2", "--step", "1", "--deltas", "0.3,10", "--criterion-seeds", "1"]
    argv += ["--no-full-size"]  # test_full_size_study_rows_and_tables runs them, smaller
    assert cli.main(argv) == 0
    text = out.read_text()
    assert "| claim | paper | this engine | how measured |" in text
    assert "quick configuration" in text
    table = [line for line in text.splitlines() if line.startswith("| ")]
    claims = [line.split("|")[1].strip() for line in table]
    for claim in (
        "Fig. 2: f_e over XY",
        "Fig. 2: the landmark term",
        "Fig. 3: adding a forbidden pose",
        "Fig. 3: with a large δ",
        "§III-A: 'setting δ",
        "§II-E: restarting NEWUOA",
        "§III-B: voxel criterion",
        "§III-B: the house",
    ):
        assert any(c.startswith(claim) for c in claims), claim
    record = json.loads(out.with_suffix(".json").read_text())
    assert record["quick"] is True and record["fig3"]["violations"] == 0
    assert [r["delta"] for r in record["delta_sweep"]] == [0.3, 10.0]
    assert record["fig2"]["positions"] == 25 and len(record["restarts"]) == 4
    assert [r["criterion"] for r in record["criteria"]] == [
        "voxels",
        "pixels, λn = 1",
        "pixels, λn = 1/ppv",
    ]
    assert record["criteria"][0]["pixels_per_voxel"] > 1.0
    assert "## Voxel against pixel criterion" in text
    for name in ("fig2_landscape.png", "fig3_forbidden_pose.png", "delta_sweep.png"):
        assert (tmp_path / "docs" / "images" / "paper" / name).stat().st_size > 10_000
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--step", "-1"]) == 2
    assert cli.main(["reproduce", "--quick", "--out", str(out), "--full-size-seeds", "-1"]) == 2
    assert "not run (full_size off)" in text


def test_full_size_study_rows_and_tables(tmp_path) -> None:
    """Issue 15 items 2-3 on a tiny configuration: every criterion row per seed, λn = 1/ppv
    from the pixel run's first view, the range rows with their bound, the report's tables, and
    a second call read back from the run cache."""
    from humanoid_nbv import paper
    from humanoid_nbv.paper.report import (
        _full_size_criterion_summary,
        _full_size_tables,
        _range_summary,
    )

    config = paper.FullSizeConfig(
        scenes=("small",),
        resolutions=(0.1,),
        seeds=1,
        max_views=(("small", 3),),
        ranges=(4.0, 10.0),
        range_resolutions=(0.1,),
        range_scene="small",
        range_max_views=3,
        processes=1,
    )
    full = paper.full_size_study(config, cache=tmp_path / "cache")
    criteria, ranges = full["criteria"], full["ranges"]
    assert [r["criterion"] for r in criteria] == list(paper.full_size.CRITERIA)
    ppv = criteria[1]["pixels_per_voxel"]
    assert ppv > 1.0 and criteria[2]["lambda_n"] == pytest.approx(1.0 / ppv, rel=1e-3)
    for r in criteria + ranges:
        assert 1 <= r["views"] <= 3 and 0.0 < r["final_coverage"] <= 1.0
        assert r["coverage_after_8"] is None  # 3 views only
    assert [r["max_range"] for r in ranges] == [4.0, 10.0]
    # The frustum's cross-section grows with the range squared; the bound shrinks with it.
    assert ranges[1]["frustum_area_m2"] == pytest.approx(ranges[0]["frustum_area_m2"] * 6.25, 0.02)
    assert ranges[1]["views_bound_90"] <= ranges[0]["views_bound_90"]
    text = "\n".join(_full_size_tables(full))
    assert text.count("| small | 0.1 |") == 5 and "bound on views to 90 %" in text
    summary = _full_size_criterion_summary(criteria, {"small": 3})
    assert summary.startswith("small at 0.1 m, views to 30/50/70/90 % — voxels: ")
    assert "Closest to 8 poses" in _range_summary(ranges, 3)
    again = paper.full_size_study(config, cache=tmp_path / "cache")  # read back, not rerun
    assert again["criteria"] == criteria and again["ranges"] == ranges


def test_carving_setup_far_plane() -> None:
    from humanoid_nbv import studies

    setup = studies.CarvingSetup(**_SMALL)
    camera = studies.carve_once(setup).camera
    assert studies._far_plane(setup, camera) == camera.max_range  # the loop's default
    assert studies._far_plane(setup.__class__(**_SMALL, render_far_plane=math.inf), camera) == 0
    assert studies._far_plane(setup.__class__(**_SMALL, render_far_plane=4.0), camera) == 4.0
    with pytest.raises(ValueError, match="render_far_plane must be"):
        studies.make_evaluation_function(setup.__class__(**_SMALL, render_far_plane=-1.0))
    # The far plane is applied: beyond it nothing is counted.
    near = studies.make_evaluation_function(setup.__class__(**_SMALL, render_far_plane=1.0))
    far = studies.make_evaluation_function(setup)
    pose = hn.CameraPose([2.5, 0.0, 1.3], [0.0, 0.3, math.pi])
    assert far.evaluate(pose).unknown_voxels > 20 and near.evaluate(pose).unknown_voxels == 0


def test_cache_folder_is_created_and_keyed_on_the_build(tmp_path, monkeypatch) -> None:
    """`reproduce --cache DIR` with a DIR that does not exist yet used to compute Fig. 2 and
    then fail to write it; and a pickle from another build was read back as current."""
    from humanoid_nbv import paper, sweeps

    calls: list[int] = []

    def compute() -> int:
        calls.append(1)
        return len(calls)

    folder = tmp_path / "new" / "cache"
    assert paper.cached(folder, "fig2", paper.QUICK, compute) == (1, False)
    assert folder.is_dir() and paper.cached(folder, "fig2", paper.QUICK, compute) == (1, True)
    monkeypatch.setattr(sweeps, "build_identity", lambda: "0" * 16)  # another build
    assert paper.cached(folder, "fig2", paper.QUICK, compute) == (2, False)
