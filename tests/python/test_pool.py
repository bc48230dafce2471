"""The planning worker pool (issue 20): the same best pose, bit for bit, for 1 and 2 workers and
for the one-process search; the same views in a modeling run; worker errors and deaths raised,
never a hang; workers die with their parent; the sweep schedule.

Small sizes: the "small" scene at 0.1 m, the OSMesa/EGL counter at 80×60 where GL starts, the
exact ray cast otherwise.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

hn = pytest.importorskip("humanoid_nbv")
from humanoid_nbv import grid, nbv, render, scene, sensor  # noqa: E402
from humanoid_nbv.pool import (  # noqa: E402
    PlanningPool,
    WorkerError,
    longest_first,
    resolve_workers,
)
from humanoid_nbv.sweeps import sweep_schedule, task_key  # noqa: E402

REPO = Path(__file__).resolve().parents[2]

STARTS = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [-1.5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [0.0, 1.5, 0.0, 0.0, 0.0, 0.8],
    [0.0, -1.5, 0.0, 0.0, 0.0, -0.8],
    [1.0, 1.0, 0.0, 0.0, 0.0, 1.57],
]


def _small_problem(backend: str = "auto"):
    """(planner, current pose) after one view of the small scene, on `backend`."""
    small, camera = scene.builtin_scene("small"), sensor.StereoCamera.hrp2_default()
    g = grid.OccupancyGrid.for_scene(small, resolution=0.1, margin=0.5)
    pose = hn.CameraPose([0.0, -3.0, 1.2], [0.0, 0.2, np.pi / 2])
    cloud = sensor.StereoSensor(small, camera).capture(pose, seed=0)
    g.carve(cloud)
    planner = nbv.NbvPlanner.from_view(
        g,
        cloud,
        pose,
        intrinsics=camera.intrinsics,
        landmarks=10,
        parameters=nbv.NbvParameters(start_offsets=STARTS, max_restarts=2),
        backend=backend,
        render=render.RenderOptions(width=80, height=60, far_plane=camera.max_range),
        starts=[(2.0, 2.0, -2.3)],  # a world start too
    )
    return planner, pose


@pytest.fixture(scope="module")
def problem():
    return _small_problem()


@pytest.fixture(scope="module")
def pool3():
    with PlanningPool(3) as pool:  # this process and 2 worker processes
        yield pool


def _same_search(a, b) -> None:
    assert np.array_equal(a.best.vector(), b.best.vector())
    assert a.breakdown.f_e == b.breakdown.f_e
    assert a.breakdown.unknown_voxels == b.breakdown.unknown_voxels
    assert a.evaluations == b.evaluations
    assert a.non_finite_evaluations == b.non_finite_evaluations
    assert a.stop_reason == b.stop_reason
    assert np.array_equal(a.history, b.history)
    assert len(a.starts) == len(b.starts)
    for s, t in zip(a.starts, b.starts):
        assert np.array_equal(s.best.vector(), t.best.vector())
        assert s.value == t.value and s.runs == t.runs and s.evaluations == t.evaluations


def test_same_best_pose_for_1_and_2_workers(problem, pool3):
    planner, pose = problem
    reference = planner.plan(pose)
    assert len(reference.starts) == len(STARTS) + 1
    assert reference.breakdown.unknown_voxels > 0
    _same_search(nbv.plan_with_executor(planner, nbv.SerialStartExecutor(), pose), reference)
    for workers in (1, 2):  # 1: this process only; 2: and one worker process
        with PlanningPool(workers) as pool:
            assert len(pool.pids) == workers - 1
            _same_search(pool.plan(planner, pose), reference)
    _same_search(pool3.plan(planner, pose), reference)
    # A forbidden pose changes the problem: the workers rebuild it, and still agree.
    planner.add_forbidden(reference.best)
    after = planner.plan(pose)
    _same_search(pool3.plan(planner, pose), after)
    assert not np.array_equal(after.best.vector(), reference.best.vector()) or (
        after.breakdown.f_e > reference.breakdown.f_e
    )


def test_egl_planner_searches_on_the_pool_as_in_one_process() -> None:
    """EGL refuses a context made current on a second thread (EGL_BAD_ACCESS): the pool must
    run this process's share of the starts on the thread that built the planner. Before, a
    modeling run without OSMesa (as Debian may ship Mesa) failed at its first search with the
    default two workers."""
    try:
        planner, pose = _small_problem("egl")
    except RuntimeError as e:
        pytest.skip(f"no EGL here: {e}")
    assert planner.backend_used == "egl"
    reference = planner.plan(pose)
    with PlanningPool(2) as pool:
        _same_search(pool.plan(planner, pose), reference)
        xs, ys = [-3.0, 1.0], [-3.0, 2.5]
        here = nbv.compute_landscape(planner.evaluation_function, xs, ys, 1.2)
        np.testing.assert_array_equal(pool.compute_landscape(planner, xs, ys, 1.2).f_e, here.f_e)
    _same_search(planner.plan(pose), reference)  # still usable here afterwards


def test_longest_start_first_same_result(problem):
    assert longest_first([5, 9, 5, 12], 4) == [3, 1, 0, 2]
    assert longest_first([5, 9], 3) is None  # another search: task order
    assert longest_first([], 0) == []
    planner, pose = problem
    reference = planner.plan(pose)
    with PlanningPool(2) as pool:
        first = pool.plan(planner, pose)  # in start order
        assert pool._start_costs == [s.evaluations for s in first.starts]
        assert longest_first(pool._start_costs, len(first.starts)) != list(range(len(STARTS) + 1))
        second = pool.plan(planner, pose)  # longest first: the same search
    _same_search(first, reference)
    _same_search(second, reference)


def test_progress_once_per_start(problem, pool3):
    planner, pose = problem
    seen = []
    result = pool3.plan(planner, pose, progress=lambda p: seen.append((p.start, p.starts)))
    assert sorted(s for s, _ in seen) == list(range(len(result.starts)))
    assert {n for _, n in seen} == {len(result.starts)}


def test_landscape_on_the_pool_equals_one_process(problem, pool3):
    planner, _ = problem
    xs, ys = [-3.0, -1.0, 1.0], [-3.0, 2.5]
    here = nbv.compute_landscape(planner.evaluation_function, xs, ys, 1.2)
    there = pool3.compute_landscape(planner, xs, ys, 1.2)
    assert np.array_equal(here.f_e, there.f_e)
    assert np.array_equal(here.yaw, there.yaw)
    assert np.array_equal(here.evaluations, there.evaluations)


def test_studies_landscape_on_a_pool_equals_one_process(pool3):
    from humanoid_nbv import studies

    setup = studies.CarvingSetup(
        scene="small",
        carving_pose=(-2.5, 0.0, 1.3, 0.0, 0.3, 0.0),
        landmarks=8,
        render_width=32,
        render_height=24,
    ).with_parameters(max_restarts=0, max_evaluations_per_run=30)
    xs, ys = [-2.0, 2.0], [0.0, 2.0]
    one = studies.compute_landscape(setup, xs, ys, processes=0)
    there = studies.compute_landscape(setup, xs, ys, pool=pool3, chunks_per_process=1)
    np.testing.assert_array_equal(one.f_e, there.f_e)
    np.testing.assert_array_equal(one.unknown_voxels, there.unknown_voxels)
    with pytest.raises(TypeError, match="needs an NbvPlanner"):
        nbv.compute_landscape_parallel(lambda: 3, xs, ys, 1.3, pool=pool3)


def test_worker_error_is_raised_with_its_traceback(problem):
    planner, pose = problem
    with PlanningPool(1, local=False) as pool:  # one worker process, nothing here
        assert len(pool.pids) == 1
        with pytest.raises(ValueError, match="worker traceback"):
            pool.compute_landscape(planner, [0.0], [float("nan")], 1.2)  # NaN position
        # The pool starts a fresh worker and goes on.
        _same_search(pool.plan(planner, pose), planner.plan(pose))
    with PlanningPool(2) as pool, pytest.raises(ValueError):  # wherever the chunk runs
        pool.compute_landscape(planner, [0.0, 1.0], [float("nan")], 1.2)


def test_dead_worker_is_an_error_not_a_hang(problem):
    planner, pose = problem
    with PlanningPool(2, timeout=60.0) as pool:
        pool.plan(planner, pose)
        os.kill(pool.pids[0], signal.SIGKILL)
        t0 = time.monotonic()
        with pytest.raises(WorkerError, match=r"planning worker 0 .*killed by signal 9"):
            pool.plan(planner, pose)
        assert time.monotonic() - t0 < 30.0
        _same_search(pool.plan(planner, pose), planner.plan(pose))  # restarted


def test_workers_die_with_their_parent(tmp_path):
    script = tmp_path / "parent.py"
    script.write_text(
        textwrap.dedent(
            """
            import os, sys, time
            from humanoid_nbv.pool import PlanningPool
            pool = PlanningPool(3)
            print(" ".join(str(p) for p in pool.pids), flush=True)
            time.sleep(60)
            """
        )
    )
    parent = subprocess.Popen(
        [sys.executable, str(script)], stdout=subprocess.PIPE, text=True, cwd=str(tmp_path)
    )
    try:
        pids = [int(p) for p in parent.stdout.readline().split()]
        assert len(pids) == 2
        time.sleep(0.5)
        parent.kill()  # SIGKILL: no clean-up code of the parent runs
        parent.wait(timeout=10)
        deadline = time.monotonic() + 20.0
        alive = pids
        while alive and time.monotonic() < deadline:
            alive = [p for p in pids if _alive(p)]
            time.sleep(0.1)
        assert not alive, f"workers {alive} outlived their parent"
    finally:
        if parent.poll() is None:
            parent.kill()
            parent.wait(timeout=10)
        parent.stdout.close()


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split(")")[-1].split()[0] != "Z"
    except FileNotFoundError:
        return False


def test_one_caller_at_a_time_and_closed(problem):
    planner, pose = problem
    pool = PlanningPool(1)
    pool._busy.acquire()  # as if another thread were inside
    try:
        with pytest.raises(RuntimeError, match="one caller at a time"):
            pool.plan(planner, pose)
    finally:
        pool._busy.release()
    pool.close()
    with pytest.raises(RuntimeError, match="closed"):
        pool.plan(planner, pose)
    with pytest.raises(ValueError, match="workers must be"):
        resolve_workers(-1)


@pytest.mark.parametrize("coarse", [1, 2])
def test_modeling_run_same_views_for_1_and_2_workers(tmp_path, monkeypatch, coarse):
    from humanoid_nbv import modeling

    monkeypatch.setenv("HNBV_CACHE_DIR", str(tmp_path / "cache"))
    params = {
        "modeling": {
            "max_views": 3,
            "coverage_target": 1.0,
            "min_expected_gain": 1.0,
            "landmarks_per_view": 5,
            "render_width": 40,
            "render_height": 30,
            "ring_starts": 4,
            "coarse_render_factor": coarse,  # 2: the search at 20×15, recounted at 40×30
        },
        "nbv": {"d_min": 0.5, "max_restarts": 1, "max_evaluations_per_run": 60},
        "posture": {"time_limit": 10.0},
        "camera": {"width": 160, "height": 120},
        "observable": {"position_spacing": 1.0, "heights": 1, "reach": 3.0},
    }
    logs = {}
    for workers in (1, 2):
        params["modeling"]["workers"] = workers
        config = modeling.config_from_parameters(params, scene="small", seed=3, pictures=False)
        logs[workers] = modeling.run_modeling(config, tmp_path / f"w{workers}", progress=False).log
    # The view records hold no wall-clock time (that is the log's "timings" section).
    views = {w: log["views"] for w, log in logs.items()}
    assert len(views[1]) == 3 and views[1][1]["nbv_evaluations"] > 0
    # Every pose, count and posture of every view, bit for bit (JSON floats round-trip).
    assert json.dumps(views[1], sort_keys=True) == json.dumps(views[2], sort_keys=True)
    # The worker count is not part of the run's identity: either resumes the other's run.
    keys = [
        json.loads((tmp_path / f"w{w}" / "checkpoint" / "state.json").read_text())["config_key"]
        for w in (1, 2)
    ]
    assert keys[0] == keys[1]


def test_sweep_schedule_fills_the_cores():
    assert sweep_schedule({}, runs=54, cores=2) == (2, 1)  # whole runs first
    assert sweep_schedule({}, runs=1, cores=2) == (1, 2)  # the last run gets both cores
    assert sweep_schedule({"modeling": {"workers": 2}}, runs=54, cores=2) == (1, 2)
    assert sweep_schedule({"modeling": {"workers": 2}}, runs=54, cores=8) == (4, 2)
    assert sweep_schedule({"modeling": {"workers": 1}}, runs=3, cores=8) == (3, 1)
    # The worker count is not part of a task's cache key (same outcome).
    a = task_key("m.f", {}, "small", 0, {"modeling": {"max_views": 2, "workers": 2}})
    assert a == task_key("m.f", {}, "small", 0, {"modeling": {"max_views": 2}})
