"""Issue 18 reproducers: threads, broken GL, bad indices and states, full disks, corrupt files.

Every case that once crashed the process runs its risky part in a child process, so that a
regression fails this test instead of killing the suite. The thread model these tests check is
docs/thread_model.md.
"""

from __future__ import annotations

import errno
import os
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv, render, scene, sensor

REPO = Path(__file__).resolve().parents[2]


def _run_child(
    code: str, env: dict[str, str] | None = None, timeout: float = 300
) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, **(env or {})},
    )


def _box_world():
    s = scene.Scene("box", scene.TriangleMesh.box([-0.4, -0.3, 0.5], [0.4, 0.3, 1.3]))
    k = sensor.StereoCamera.hrp2_default().intrinsics.scaled(80, 60)
    stereo = sensor.StereoSensor(s, sensor.StereoCamera(k))
    g = grid.OccupancyGrid.for_scene(s, resolution=0.1, margin=0.5)
    poses = [
        hn.CameraPose([-3.0, 0.0, 0.9], [0.0, 0.0, 0.0]),
        hn.CameraPose([0.0, -3.0, 0.9], [0.0, 0.0, np.pi / 2]),
        hn.CameraPose([3.0, 0.0, 0.9], [0.0, 0.0, np.pi]),
        hn.CameraPose([0.0, 3.0, 0.9], [0.0, 0.0, -np.pi / 2]),
    ]
    clouds = [stereo.capture(p, seed=i) for i, p in enumerate(poses)]
    return s, g, k, clouds, poses


# --- C1: the posture solver from several threads --------------------------------------------


def test_posture_solve_from_four_threads_is_serialised_and_exact() -> None:
    # Before: MUMPS "Instance Error 1 in DMUMPS_F77" / MPI_ABORT (exit 0!) or a heap abort in
    # 15 of 38 four-thread runs. The child prints OK only if every thread got the sequential
    # answer.
    done = _run_child(
        """
        import threading
        import humanoid_nbv as hn
        from humanoid_nbv import core, posture, robot
        model = robot.RobotModel.hrp2_default()
        shared = posture.PostureGenerator(model)
        targets = [hn.CameraPose([0.2 * i, 0.1, 1.15 + 0.02 * i], [0, 0.08 * i, 0.2])
                   for i in range(6)]
        expected = [shared.solve(t).q.tolist() for t in targets]
        wrong = []
        def work(k):
            own = posture.PostureGenerator(model)  # one per thread and one shared: both
            for _ in range(3):
                for g in (shared, own):
                    for t, e in zip(targets, expected):
                        if g.solve(t).q.tolist() != e:
                            wrong.append(k)
        threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
        [t.start() for t in threads]
        [t.join() for t in threads]
        print("OK" if not wrong else f"WRONG {len(wrong)}")
        """
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.strip().splitlines()[-1] == "OK", done.stdout + done.stderr[-2000:]
    assert "MUMPS" not in done.stdout + done.stderr


def test_posture_setters_refuse_to_race_a_solve() -> None:
    from humanoid_nbv import posture, robot

    g = posture.PostureGenerator(robot.RobotModel.hrp2_default())
    target = hn.CameraPose([0.0, 0.0, 1.2], [0.0, 0.2, 0.0])
    errors: list[str] = []
    stop = threading.Event()

    def solver() -> None:
        while not stop.is_set():
            g.solve(target)

    t = threading.Thread(target=solver)
    t.start()
    calls = 0
    try:
        # Until a few calls landed during a solve (solves take ~30 ms with the GIL released, a
        # setter microseconds); the sleeps let the solver thread take the GIL between solves.
        while len(errors) < 3 and calls < 5000:
            calls += 1
            try:
                g.set_obstacles([])
            except RuntimeError as e:
                errors.append(str(e))
            time.sleep(0.001)
    finally:
        stop.set()
        t.join()
    # Either refused (a solve was running) or done between two solves: never a race.
    assert errors, "no setter call overlapped a solve"
    assert all("PostureGenerator is in use by another thread" in e for e in errors)


# --- C2 / W4: counters, evaluation function, search, carve ------------------------------------


def _count_from_four_threads(counter, views) -> int:
    """Wrong counts when 4 threads count `views` 5 times each on one counter."""
    expected = [counter.count(p).unknown_voxels for p in views]
    batch = np.array([p.vector() for p in views])
    wrong: list[int] = []

    def work() -> None:
        for _ in range(5):
            got = counter.count_batch(batch)
            wrong.extend(np.flatnonzero(got["unknown_voxels"] != expected).tolist())

    threads = [threading.Thread(target=work) for _ in range(4)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    return len(wrong)


def test_one_cpu_counter_shared_by_four_threads_counts_exactly() -> None:
    # Before: 2 475 / 4 000 counts wrong, then "double free or corruption" in 7/13 runs.
    _, g, k, clouds, _ = _box_world()
    for c in clouds[:2]:
        g.carve(c)
    snap = g.snapshot()
    options = render.RenderOptions(80, 60)
    views = [
        hn.CameraPose([-2.5 + 0.1 * i, 0.2 * i, 1.0], [0, 0.05 * i, 0.1 * i]) for i in range(20)
    ]
    for backend in ("raycast",):  # the OctoMap baseline: tests/cpp/nbv/test_thread_model.cpp
        counter = render.make_visibility_counter(
            backend, snap, [], options.render_intrinsics(k), options
        )
        assert _count_from_four_threads(counter, views) == 0, backend


def _window_problem():
    states = np.full((16, 16, 16), 2, np.uint8)
    states[1:11, 2:14, 1:14] = 0
    states[11:15, 2:14, 1:14] = 1
    states[0, 6:10, 5:8] = 0
    snap = grid.GridSnapshot([0.0, -1.6, 0.0], 0.2, states)
    k = hn.core.CameraIntrinsics.from_horizontal_fov(25.0, 32, 24)
    counter = render.make_visibility_counter("raycast", snap, [], k, render.RenderOptions(32, 24))
    return snap, counter, grid.DistanceField(snap)


def _small_search_parameters(seed: int, lambda_n: float) -> nbv.NbvParameters:
    p = nbv.NbvParameters()
    p.max_restarts = 0
    p.max_evaluations_per_run = 40
    p.start_offsets = p.start_offsets[:2]
    p.seed = seed
    p.lambda_n = lambda_n
    return p


def test_search_on_one_evaluation_function_from_two_threads_is_exact_or_refused() -> None:
    # Before: 21/24 searches with per-thread parameters on one function were wrong.
    _, counter, field = _window_problem()
    f = nbv.EvaluationFunction(counter, field, [], [], nbv.NbvParameters())
    current = hn.CameraPose([-3.0, 1.5, 1.3], [0.0, 0.0, 0.0])
    params = [_small_search_parameters(7, 1.0), _small_search_parameters(8, 3.0)]
    expected = [nbv.search_next_best_view(f, current, p).best.vector().tolist() for p in params]
    outcome: list[str] = []

    def work(i: int) -> None:
        try:
            got = nbv.search_next_best_view(f, current, params[i]).best.vector().tolist()
            outcome.append("exact" if got == expected[i] else "wrong")
        except RuntimeError as e:
            assert "EvaluationFunction is in use by another thread" in str(e)
            outcome.append("refused")

    for _ in range(4):
        threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
        [t.start() for t in threads]
        [t.join() for t in threads]
    assert len(outcome) == 8 and "wrong" not in outcome and "exact" in outcome


def test_carve_from_four_threads_matches_the_order_it_ran_in() -> None:
    # Before: the state after 4 concurrent carves matched no sequential order in 4/10 runs.
    s, g, _, clouds, _ = _box_world()
    order: list[int] = []
    lock = threading.Lock()
    refusals: list[str] = []

    def work(i: int) -> None:
        for _ in range(20000):  # retry until it gets its turn (refusals do not wait)
            try:
                g.carve(clouds[i])
            except RuntimeError as e:
                refusals.append(str(e))
                time.sleep(0.001)
                continue
            with lock:
                order.append(i)
            return

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    [t.start() for t in threads]
    [t.join() for t in threads]
    assert sorted(order) == [0, 1, 2, 3]
    assert all("OccupancyGrid is in use by another thread" in r for r in refusals)
    sequential = grid.OccupancyGrid.for_scene(s, resolution=0.1, margin=0.5)
    for i in order:
        sequential.carve(clouds[i])
    np.testing.assert_array_equal(g.log_odds(), sequential.log_odds())


# --- C3: a GL driver that crashes ------------------------------------------------------------


@pytest.mark.parametrize("driver", ["bogus", "zink"])
def test_crashing_gl_driver_is_a_warning_and_the_cpu_fallback(tmp_path, driver) -> None:
    # Before: GALLIUM_DRIVER=zink (or one Mesa lacks) segfaulted in OSMesaCreateContextAttribs:
    # exit 139, nothing printed.
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "humanoid_nbv",
            "model",
            "--scene",
            "small",
            "--max-views",
            "2",
            "--no-pictures",
            "--quiet",
            "--out",
            str(tmp_path / "run"),
        ],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "GALLIUM_DRIVER": driver},
    )
    assert done.returncode == 0, done.stderr[-2000:]
    warnings = [ln for ln in done.stderr.splitlines() if "warning" in ln]
    if not warnings:  # this Mesa survives the driver: then GL simply worked
        return
    assert len(warnings) == 1 and render.compiled_gl_backends()[0] in warnings[0], done.stderr
    # ... and nothing else: one line on stderr (the session's own fallback note is not repeated).
    assert [ln for ln in done.stderr.splitlines() if ln.strip()] == warnings, done.stderr
    import json

    log = json.loads((tmp_path / "run" / "run_log.json").read_text())
    expected = "raycast" if "CPU ray-cast" in warnings[0] else "egl"
    assert log["backend"] == expected


def test_probe_reports_a_crash_in_words(monkeypatch) -> None:
    monkeypatch.setenv("GALLIUM_DRIVER", "bogus")
    why = render.probe_gl("osmesa")
    if why is None:
        pytest.skip("this Mesa does not crash on GALLIUM_DRIVER=bogus")
    assert "SIGSEGV" in why or "crash" in why or "OSMesa" in why
    with pytest.raises(ValueError, match="osmesa"):
        render.probe_gl("vulkan")


def test_an_explicit_gl_backend_that_cannot_start_is_a_clear_error(no_gl) -> None:
    with pytest.raises(RuntimeError, match="--backend raycast"):
        render.isolate_gl("osmesa")
    assert render.isolate_gl("raycast") is None


# --- C4 / C5: indices at the binding boundary ------------------------------------------------


def test_parent_frame_index_is_checked() -> None:
    from humanoid_nbv import robot

    m = robot.RobotModel.hrp2_default()
    assert m.parent_frame(0) == -1
    assert m.parent_frame(m.camera_frame) >= 0
    for bad in (-1, len(m.link_names), len(m.link_names) + 3, 10**6):
        with pytest.raises(ValueError, match="out of range"):
            m.parent_frame(bad)


def test_landmark_id_index_is_checked() -> None:
    _, g, k, clouds, poses = _box_world()
    g.carve(clouds[0])
    landmarks = grid.pick_landmarks(g, clouds[0], poses[0], k, count=3, seed=0)
    counter = render.make_visibility_counter("raycast", g.snapshot(), landmarks, k)
    ids = counter.voxel_ids
    assert ids.id_of_landmark(0) >= 1
    for bad in (-1, len(landmarks), len(landmarks) + 5, 10**9):
        with pytest.raises(ValueError, match="out of range"):
            ids.id_of_landmark(bad)


# --- W8: states and points ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "states, message",
    [
        (np.full((2, 2, 2), 1.9), "integer array"),
        (np.full((2, 2, 2), -254, np.int64), "got -254"),
        (np.full((2, 2, 2), 9, np.uint8), "got 9"),
        (np.full((2, 2, 2), 300, np.int32), "got 300"),
    ],
)
def test_snapshot_rejects_values_that_are_no_state(states, message) -> None:
    with pytest.raises(ValueError, match=message):
        grid.GridSnapshot([0, 0, 0], 0.1, states)


def test_snapshot_states_view_is_read_only() -> None:
    snap = grid.GridSnapshot([0, 0, 0], 0.1, np.ones((2, 2, 2), np.uint8))
    with pytest.raises(ValueError, match="read-only"):
        snap.states[0, 0, 0] = 9
    assert snap.counts()["unknown"] == 8
    edited = snap.states.copy()
    edited[0, 0, 0] = 0
    assert grid.GridSnapshot([0, 0, 0], 0.1, edited).counts()["free"] == 1


def test_nan_points_and_points_behind_the_camera_are_errors() -> None:
    snap = grid.GridSnapshot([0, 0, 0], 0.1, np.ones((2, 2, 2), np.uint8))
    with pytest.raises(ValueError, match="NaN"):
        snap.state_at([np.nan, 0, 0])
    assert snap.state_at([1e300, 0, 0]) == grid.VoxelState.FREE  # far outside: known free
    field = grid.DistanceField(snap)
    with pytest.raises(ValueError, match="NaN"):
        field.distance([[np.nan, 0, 0]])
    with pytest.raises(ValueError, match="NaN"):
        field.gradient([[0, np.inf, 0]])
    k = sensor.StereoCamera.hrp2_default().intrinsics
    np.testing.assert_allclose(k.project([1.0, 0.0, 0.0]), [k.cx, k.cy])
    for behind in ([-1.0, 0.0, 0.0], [0.0, 0.1, 0.1], [np.nan, 0, 0]):
        with pytest.raises(ValueError, match="in front of the camera"):
            k.project(behind)


# --- W1 / W6: durable grid files, corrupt grid files -----------------------------------------


def test_grid_save_on_a_full_disk_raises_and_keeps_the_previous_file(tmp_path, monkeypatch) -> None:
    _, g, _, clouds, _ = _box_world()
    g.carve(clouds[0])
    path = tmp_path / "view.bt"
    g.save(str(path))
    good = path.read_bytes()
    g.carve(clouds[1])
    monkeypatch.setenv("HNBV_FAULT_ENOSPC", "view.bt")
    with pytest.raises(OSError, match="No space left on device") as error:
        g.save(str(path))
    assert error.value.errno == errno.ENOSPC and error.value.filename == str(path)
    assert path.read_bytes() == good
    assert sorted(p.name for p in tmp_path.iterdir()) == ["view.bt"]
    monkeypatch.delenv("HNBV_FAULT_ENOSPC")
    g.save(str(path))
    assert path.read_bytes() != good


def test_write_file_durably_names_the_file() -> None:
    with pytest.raises(FileNotFoundError, match="/nonexistent_hnbv_dir/x"):
        hn.core.write_file_durably("/nonexistent_hnbv_dir/x", b"data")


@pytest.mark.parametrize("ext", [".ot", ".bt"])
def test_corrupt_grid_file_is_refused_before_any_large_allocation(tmp_path, ext) -> None:
    # Before: a 17-55 KB corrupted .ot cost 5.2-5.5 GB and 20-52 s before the error. The child
    # runs under a 1.5 GB address-space limit, so a regression fails fast instead of swapping.
    _, g, _, clouds, _ = _box_world()
    for c in clouds:
        g.carve(c)
    good = tmp_path / f"good{ext}"
    g.save(str(good))
    data = good.read_bytes()
    start = data.index(b"data\n") + 5
    bad = tmp_path / f"bad{ext}"
    bad.write_bytes(data[:start] + b"\xff" * (len(data) - start))  # every child bit set
    trunc = tmp_path / f"trunc{ext}"
    trunc.write_bytes(data[: start + (len(data) - start) // 2])
    done = _run_child(
        f"""
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (1536 << 20, 1536 << 20))
        from humanoid_nbv import grid
        for path in ({str(bad)!r}, {str(trunc)!r}):
            try:
                grid.OccupancyGrid.load(path)
            except ValueError as e:
                print("refused:", e)
        """,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr[-2000:]
    lines = done.stdout.strip().splitlines()
    assert len(lines) == 2 and all("corrupt or truncated" in ln for ln in lines), done.stdout
    assert grid.OccupancyGrid.load(str(good), *g.region).counts() == g.counts()


_PYTHON_GL_CHILD = """
import warnings
import numpy as np
from humanoid_nbv import core, grid, render
snap = grid.GridSnapshot([0.0, 0.0, 0.0], 0.1, np.ones((4, 4, 4), np.uint8))
k = core.CameraIntrinsics.from_horizontal_fov(60.0, 32, 24)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    try:
        c = render.make_visibility_counter("gl", snap, [], k, render.RenderOptions(32, 24))
        print("backend", c.backend_name)
    except RuntimeError as e:
        print("error", e)
for w in caught:
    print("warning", w.category.__name__, w.message)
"""


def test_make_visibility_counter_from_python_probes_gl_first() -> None:
    # issue 18: the GL probe guarded only `humanoid-nbv model`; a counter made from Python
    # loaded a crashing driver in-process (GALLIUM_DRIVER=bogus: SIGSEGV, nothing printed).
    done = subprocess.run(
        [sys.executable, "-c", _PYTHON_GL_CHILD],
        capture_output=True,
        text=True,
        timeout=300,
        env={**os.environ, "GALLIUM_DRIVER": "bogus"},
    )
    assert done.returncode == 0, done.stderr[-2000:]
    out = done.stdout.splitlines()
    assert out and out[0].split()[0] in ("backend", "error"), done.stdout
    if out[0] == f"backend {render.compiled_gl_backends()[0]}":
        return  # this Mesa survives the bogus driver: GL simply worked
    if out[0].startswith("backend"):  # the other GL backend, with a warning saying why
        assert out[0] == "backend egl"
        assert any(ln.startswith("warning RuntimeWarning GL backend unusable") for ln in out)
    else:  # none starts: one clear error naming each
        assert "'gl' cannot start" in out[0] and all(
            b in out[0] for b in render.compiled_gl_backends()
        ), out
    # A CPU backend needs no probe and never warns.
    assert render.isolate_gl("raycast") is None


# --- C3 from Python: every binding that makes a GL context probes first ---------------------
# Before: NbvPlanner built directly from Python (and its unpickling in a worker,
# GLVisibilityCounter, ModelingSession, default_gl_backend, ...) loaded a crashing driver
# in-process: GALLIUM_DRIVER=bogus killed the process with SIGSEGV (exit 139), nothing printed.
# One child process under the bogus driver tries each path in turn, as the first GL use of a
# fresh process (nothing probed, nothing switched off), and prints one line per path; a path
# that does not probe first kills the child, and its line and those after it are missing.

_GL_PATHS_CHILD = """
import os, pickle, sys, warnings
import numpy as np
from humanoid_nbv import core, grid, modeling, nbv, render, scene, sensor
from humanoid_nbv._core import render as core_render

snap = grid.GridSnapshot([0.0, 0.0, 0.0], 0.1, np.ones((4, 4, 4), np.uint8))
k = core.CameraIntrinsics.from_horizontal_fov(60.0, 32, 24)
opts = render.RenderOptions(32, 24)
small = scene.builtin_scene("small")
camera = sensor.StereoCamera.hrp2_default()
g = grid.OccupancyGrid.for_scene(small, resolution=0.2, margin=0.5)
pose = core.CameraPose([0.0, -3.0, 1.2], [0.0, 0.2, np.pi / 2])
cloud = sensor.StereoSensor(small, camera).capture(pose, seed=0)
g.carve(cloud)
with open(sys.argv[1], "rb") as f:
    pickled = f.read()
OSMESA, EGL = render.GLBackend.OSMESA, render.GLBackend.EGL

PATHS = {
    "NbvPlanner": lambda: nbv.NbvPlanner(snap, intrinsics=k, render=opts).backend_used,
    "NbvPlanner.from_view": lambda: nbv.NbvPlanner.from_view(
        g, cloud, pose, intrinsics=camera.intrinsics, render=opts
    ).backend_used,
    "pickle.loads(NbvPlanner)": lambda: pickle.loads(pickled).backend_used,
    "GLVisibilityCounter": lambda: render.GLVisibilityCounter(snap, [], k, opts).backend_name,
    "make_visibility_counter": lambda: render.make_visibility_counter(
        "gl", snap, [], k, opts
    ).backend_name,
    "_core.make_visibility_counter": lambda: core_render.make_visibility_counter(
        "gl", snap, [], k, opts
    ).backend_name,
    "make_gain_counter": lambda: render.make_gain_counter(
        "oa", "gl", snap, [], k, opts
    ).backend_name,
    "_counter_from_packed": lambda: render._counter_from_packed(
        render._pack_counter_inputs(snap, [], k, opts), "gl"
    ).backend_name,
    "ParallelCounter": lambda: render.ParallelCounter(snap, [], k, opts, workers=1).backend_name,
    "default_gl_backend": lambda: render.default_gl_backend().name,
    "gl_renderer": lambda: render.gl_renderer(OSMESA),
    "ModelingSession": lambda: modeling.build_session(
        modeling.RunConfig(scene="small")
    ).options.backend,  # GL is used only at step(): the probe must come at construction
}
for name, make in PATHS.items():
    render._probe_cache.clear()  # as in a fresh process: nothing probed or switched off
    os.environ.pop(render.GL_DISABLED_ENV, None)
    os.environ.pop(render.GL_PROBED_ENV, None)
    render.enable_gl_backend(OSMESA)
    render.enable_gl_backend(EGL)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            got = "ok " + str(make())
        except RuntimeError as e:
            got = "error " + str(e).splitlines()[0]
    ours = [w for w in caught if issubclass(w.category, RuntimeWarning)]
    where = ",".join(sorted({os.path.basename(w.filename) for w in ours}))
    why = render.gl_backend_disabled_reason(OSMESA) or "-"
    print(f"{name}|{got}|{len(ours)}|{where}|{why}", flush=True)
"""


@pytest.fixture(scope="module")
def gl_paths_under_a_crashing_driver(tmp_path_factory):
    """{path: (outcome, RuntimeWarnings, files they point at, why osmesa was switched off)}
    from the child above, or None when this Mesa survives GALLIUM_DRIVER=bogus."""
    import pickle

    if render.probe_gl("osmesa") is not None:
        pytest.skip("OSMesa does not start here even without the bogus driver")
    saved = os.environ.get("GALLIUM_DRIVER")
    os.environ["GALLIUM_DRIVER"] = "bogus"
    try:
        survives = render.probe_gl("osmesa") is None
    finally:
        os.environ.pop("GALLIUM_DRIVER")
        if saved is not None:
            os.environ["GALLIUM_DRIVER"] = saved
    if survives:
        pytest.skip("this Mesa survives GALLIUM_DRIVER=bogus: GL simply works there")
    folder = tmp_path_factory.mktemp("gl_paths")
    snap = grid.GridSnapshot([0.0, 0.0, 0.0], 0.1, np.ones((4, 4, 4), np.uint8))
    k = hn.core.CameraIntrinsics.from_horizontal_fov(60.0, 32, 24)
    planner = nbv.NbvPlanner(snap, intrinsics=k, render=render.RenderOptions(32, 24))
    (folder / "planner.pickle").write_bytes(pickle.dumps(planner))  # made where GL works
    script = folder / "gl_paths_child.py"
    script.write_text(_GL_PATHS_CHILD)
    env = {**os.environ, "GALLIUM_DRIVER": "bogus"}
    env.pop(render.GL_PROBED_ENV, None)
    env.pop(render.GL_DISABLED_ENV, None)
    done = subprocess.run(
        [sys.executable, str(script), str(folder / "planner.pickle")],
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
    )
    lines = dict(ln.split("|", 1) for ln in done.stdout.splitlines() if "|" in ln)
    out = {name: tuple(rest.split("|")) for name, rest in lines.items()}
    return done, out


_GL_PATHS = [
    "NbvPlanner",
    "NbvPlanner.from_view",
    "pickle.loads(NbvPlanner)",
    "GLVisibilityCounter",
    "make_visibility_counter",
    "_core.make_visibility_counter",
    "make_gain_counter",
    "_counter_from_packed",
    "ParallelCounter",
    "default_gl_backend",
    "gl_renderer",
    "ModelingSession",
]


@pytest.mark.parametrize("path", _GL_PATHS)
def test_every_python_path_to_a_gl_context_probes_the_driver_first(
    gl_paths_under_a_crashing_driver, path
) -> None:
    done, out = gl_paths_under_a_crashing_driver
    assert path in out, (
        f"the child died (rc {done.returncode}) before or at {path!r}: "
        f"{done.stdout[-1500:]}{done.stderr[-1500:]}"
    )
    outcome, warned, where, why = out[path]
    # The probe ran in a child and switched the crashing OSMesa off in this process (only
    # said, for gl_renderer, which starts one named backend) ...
    said = outcome if path == "gl_renderer" else why
    assert "crashed the probe process" in said or "OSMesa" in said, out[path]
    if outcome.startswith("ok "):  # ... and the object was built on what works, with a warning
        assert outcome.split()[1].lower() in ("raycast", "egl", "auto", "gl"), out[path]
        assert int(warned) == 1, out[path]
        # pointing at the line that called the binding (build_session's, for the session)
        assert where == ("config.py" if path == "ModelingSession" else "gl_paths_child.py")
    else:  # ... or, with no GL backend left for an object that needs one, one clear error
        assert "cannot start" in outcome or "no off-screen GL context" in outcome, out[path]
        assert int(warned) == 0, out[path]
    if path == "ModelingSession":  # GL is used at step(): the probe at construction switched
        assert outcome == "ok auto"  # the driver off before any step loads it


def test_a_worker_inherits_its_parents_probe_only_for_the_same_gl_environment(
    monkeypatch,
) -> None:
    # A worker process (the NBV pool's, ParallelCounter's) unpickling a planner would otherwise
    # probe again (1-4 s each); a changed GL environment (GALLIUM_DRIVER) must probe again.
    monkeypatch.setattr(render, "_probe_cache", {})
    env = render._gl_env()
    monkeypatch.setenv(render.GL_PROBED_ENV, f"osmesa,egl,vulkan@{render._env_key(env)}")
    render._inherit_probes()
    assert render._probe_cache == {("osmesa", env): None, ("egl", env): None}
    monkeypatch.setattr(render, "_probe_cache", {})
    monkeypatch.setenv("GALLIUM_DRIVER", "bogus")
    render._inherit_probes()
    assert render._probe_cache == {}
    # A probe passed here is passed on in the environment, for the children.
    monkeypatch.delenv("GALLIUM_DRIVER")
    monkeypatch.delenv(render.GL_PROBED_ENV)
    if render.probe_gl("osmesa") is None:
        names, _, key = os.environ[render.GL_PROBED_ENV].partition("@")
        assert "osmesa" in names.split(",") and key == render._env_key(render._gl_env())


# --- W1 for the benchmark scripts: their results written durably ----------------------------

_OWN_WRITERS = (".write_text(", ".write_bytes(", "json.dump(", "shutil.copy", "os.replace(")


def test_benchmark_scripts_write_their_results_through_the_durable_writer() -> None:
    # Before: benchmarks/*.py wrote their results with their own writers (Path.write_text, an
    # open/fsync/rename of their own, savefig to a temporary name, shutil.copy into docs/images);
    # a full disk left a truncated result. Now every write goes through humanoid_nbv._durable
    # (or viz._mpl.save_png, which does).
    found = []
    for script in sorted((REPO / "benchmarks").glob("*.py")):
        for n, line in enumerate(script.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            opened_for_writing = "open(" in code and any(
                f'"{m}' in code or f"'{m}" in code for m in ("w", "a", "x")
            )
            savefig_to_a_path = ".savefig(" in code and "buffer" not in code
            if any(w in code for w in _OWN_WRITERS) or opened_for_writing or savefig_to_a_path:
                found.append(f"{script.name}:{n}: {line.strip()}")
    assert not found, "\n".join(found)
    uses = [s.name for s in (REPO / "benchmarks").glob("*.py") if "durabl" in s.read_text()]
    assert len(uses) >= 8, uses


def test_parts_of_live_objects_are_handed_out_as_copies() -> None:
    """A getter of a part of a live object returns a copy (python/bindings/copy_property.h):
    pybind11's default for a property hands out a reference into the owner, so that a list kept
    while the owner's vector grew read freed memory (planner.forbidden after add_forbidden gave
    ~1e-310 positions), and an attribute set on the part changed the owner behind its setter's
    checks (planner.parameters.eta = 0.5 changed the planner's η)."""
    from humanoid_nbv import core, posture, robot

    s, g, k, clouds, poses = _box_world()
    for cloud in clouds:
        g.carve(cloud)
    grid.pick_landmarks(g, clouds[0], poses[0], k, count=4, seed=1)
    kept = g.landmarks
    first = [(lm.id, tuple(int(v) for v in lm.voxel), lm.min_pixels) for lm in kept]
    for i in range(1, 4):
        grid.pick_landmarks(g, clouds[i], poses[i], k, count=4, seed=i, view_index=i)
    assert first and len(g.landmarks) > len(kept)
    assert [(lm.id, tuple(int(v) for v in lm.voxel), lm.min_pixels) for lm in kept] == first
    kept[0].min_pixels = 12345.0
    assert g.landmarks[0].min_pixels == first[0][2]

    planner = nbv.NbvPlanner(g.snapshot(), intrinsics=k, landmarks=g.landmarks, backend="raycast")
    planner.add_forbidden(hn.CameraPose([1.0, 2.0, 3.0], [0.0, 0.0, 0.0]))
    forbidden = planner.forbidden
    f = planner.evaluation_function
    f_forbidden = f.forbidden
    for i in range(200):  # the vector moves many times
        planner.add_forbidden(hn.CameraPose([float(i), 0.0, 1.0], [0.0, 0.0, 0.0]))
    assert list(forbidden[0].position) == [1.0, 2.0, 3.0]
    assert list(f_forbidden[0].position) == [1.0, 2.0, 3.0] and len(f.forbidden) == 201
    eta = planner.parameters.eta
    planner.parameters.eta = 0.5
    f.parameters.eta = 0.5
    assert planner.parameters.eta == eta and f.parameters.eta == eta
    planner.landmarks[0].min_pixels = 1e6
    assert planner.landmarks[0].min_pixels == first[0][2]
    planner.intrinsics.width = 7
    planner.render.near_plane = 0.5
    assert planner.intrinsics.width == k.width and planner.render.near_plane != 0.5
    probabilities = planner.snapshot.probabilities
    planner.snapshot.probabilities = np.full(probabilities.shape, 0.9, np.float32)
    np.testing.assert_array_equal(planner.snapshot.probabilities, probabilities)

    stereo = sensor.StereoSensor(s, sensor.StereoCamera(k))
    stereo.camera.intrinsics.width = 7
    assert stereo.camera.intrinsics.width == k.width

    model = robot.RobotModel.hrp2_default()
    radius = model.capsules[0].radius
    model.capsules[0].radius = 9.0
    camera_frame = model.frames.camera
    model.frames.camera = "nowhere"
    assert model.capsules[0].radius == radius and model.frames.camera == camera_frame
    gen = posture.PostureGenerator(model)
    iterations = gen.options.max_iterations
    gen.options.max_iterations = iterations + 1
    assert gen.options.max_iterations == iterations

    walled = scene.Scene("walled", s.object, [core.ObstacleBox([2, 2, 0], [3, 3, 1])])
    walled.obstacles[0].occludes_view = False
    assert walled.obstacles[0].occludes_view
