"""Issue 18 on a whole run: full disks, tampered checkpoints, killed CLIs, dead picture workers.

The small scene with the exact ray cast at 40×30 and few NBV evaluations, as test_modeling.py
(the same configuration).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

hn = pytest.importorskip("humanoid_nbv")
modeling = pytest.importorskip("humanoid_nbv.modeling")
from humanoid_nbv.checkpoint import CheckpointError  # noqa: E402

PARAMS = {
    "modeling": {
        "max_views": 3,
        "coverage_target": 1.0,
        "min_expected_gain": 1.0,
        "landmarks_per_view": 5,
        "backend": "raycast",
        "render_width": 40,
        "render_height": 30,
        "ring_starts": 0,
        "centre_starts": 0,
        "inner_ring_starts": 0,
        "max_posture_attempts": 8,
    },
    "nbv": {
        "d_min": 0.5,
        "max_restarts": 1,
        "max_evaluations_per_run": 60,
        "start_offsets": [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [1.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-1.5, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.5, 0.0, 0.0, 0.0, 0.0],
            [0.0, -1.5, 0.0, 0.0, 0.0, 0.0],
        ],
    },
    "posture": {"time_limit": 10.0},
    "camera": {"width": 160, "height": 120},
    "observable": {"position_spacing": 1.0, "heights": 1, "reach": 3.0, "points_per_voxel": 1},
}


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("HNBV_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "hnbv_cache"))
    monkeypatch.delenv("HNBV_FAULT_ENOSPC", raising=False)


def _config(pictures: bool = False) -> modeling.RunConfig:
    p = json.loads(json.dumps(PARAMS))
    return modeling.RunConfig(scene="small", seed=3, pictures=pictures, **p)


def _cli_args(tmp_path: Path, out: Path, *extra: str) -> list[str]:
    params = tmp_path / "params.json"
    params.write_text(json.dumps(PARAMS))
    return [
        sys.executable, "-m", "humanoid_nbv", "model", "--scene", "small", "--seed", "3",
        "--params", str(params), "--out", str(out), "--quiet", *extra,
    ]  # fmt: skip


def _cli(args: list[str], env_extra: dict[str, str] | None = None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "HNBV_FAULT_ENOSPC"}
    return subprocess.run(
        args, capture_output=True, text=True, timeout=300, env={**env, **(env_extra or {})}
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    os.environ.setdefault("HNBV_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "hnbv_cache"))
    return modeling.run_modeling(_config(), tmp_path_factory.mktemp("reference"), progress=False)


@pytest.fixture(scope="module")
def stopped(tmp_path_factory, reference):
    """A run stopped after view 0's checkpoint (its view 1 checkpoint hit a full disk)."""
    out = tmp_path_factory.mktemp("stopped")
    os.environ["HNBV_FAULT_ENOSPC"] = "grid_01.ot"
    try:
        with pytest.raises(OSError, match="No space left on device"):
            modeling.run_modeling(_config(), out, progress=False)
    finally:
        del os.environ["HNBV_FAULT_ENOSPC"]
    return out


@pytest.fixture(scope="module")
def check(reference):
    """check(out): humanoid_nbv.checkpoint.read_checkpoint of run folder `out` with the keys of
    `_config()` — what run_modeling(resume=True) checks first, without building a session
    for each case (test_out_of_range_indices... shows run_modeling refusing)."""
    from humanoid_nbv import checkpoint, runner

    config = _config()
    full = config.to_dict()
    session = modeling.build_session(config)
    keys = (
        runner.config_digest(full),
        checkpoint.scene_digest(
            session.scene, session.grid_origin, session.grid_resolution, session.grid_dims
        ),
        int(full["modeling"]["max_views"]),
        int(session.robot.nq),
    )
    return lambda out: checkpoint.read_checkpoint(out / "checkpoint", *keys)


def _state(out: Path) -> dict:
    return json.loads((out / "checkpoint" / "state.json").read_text())


def test_full_disk_on_a_checkpoint_stops_with_one_line_and_resume_continues(
    tmp_path, reference
) -> None:
    out = tmp_path / "run"
    args = _cli_args(tmp_path, out, "--no-pictures")
    full = _cli(args, {"HNBV_FAULT_ENOSPC": "grid_01.ot"})
    assert full.returncode == 2, full.stderr
    lines = full.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("humanoid-nbv: error:"), full.stderr
    assert "No space left on device" in lines[0] and "grid_01.ot" in lines[0]
    # The previous checkpoint is intact: view 0's, whose grid is still there and verified.
    state = _state(out)
    assert state["state"]["next_view"] == 1 and state["grid_file"] == "grid_00.ot"
    assert sorted(p.name for p in (out / "checkpoint").iterdir()) == [
        "grid_00.ot",
        "log",
        "state.json",
    ]
    # view 1's log file was written before its grid failed; the state names view 0's only.
    assert state["manifest"]["log_views"]["count"] == 1
    # Space freed: --resume continues from view 1 and ends with the uninterrupted run's log.
    resumed = _cli([*args, "--resume"])
    assert resumed.returncode == 0, resumed.stderr
    log = json.loads((out / "run_log.json").read_text())
    assert log["timings"]["runs"] == [{"resumed_at_view": 1}]
    assert modeling.strip_timings(log) == modeling.strip_timings(reference.log)


def test_full_disk_on_the_state_file_keeps_the_previous_checkpoint(tmp_path) -> None:
    out = tmp_path / "run"
    calls = []

    def after_view(view):
        calls.append(view["index"])
        if view["index"] == 0:  # view 1's state.json write will fail
            os.environ["HNBV_FAULT_ENOSPC"] = "state.json"

    try:
        with pytest.raises(OSError, match="state.json"):
            modeling.run_modeling(_config(), out, progress=False, after_view=after_view)
    finally:
        os.environ.pop("HNBV_FAULT_ENOSPC", None)
    state = _state(out)
    assert calls == [0] and state["state"]["next_view"] == 1
    # The grid the state names survived (the new grid_01.ot is only removed on success).
    assert (out / "checkpoint" / state["grid_file"]).is_file()
    assert not [p for p in (out / "checkpoint").iterdir() if ".tmp." in p.name]


def _copy_run(src: Path, dst: Path) -> Path:
    import shutil

    shutil.copytree(src, dst)
    return dst


def _rewrite_state(out: Path, change, rehash: bool = False) -> None:
    """Edit state.json; with `rehash` the manifest's body hash is recomputed (so that the
    index checks behind it are what refuses the edit)."""
    from humanoid_nbv import checkpoint

    path = out / "checkpoint" / "state.json"
    saved = json.loads(path.read_text())
    change(saved)
    if rehash:
        body = checkpoint.body_sha256(saved["state"], saved["log_header"])
        saved["manifest"]["body_sha256"] = body
    path.write_text(json.dumps(saved))


def _old_format(saved: dict) -> None:
    """state.json as humanoid_nbv wrote it before the manifest: the whole log embedded."""
    saved.clear()
    saved.update(config_key="0" * 64, grid_file="grid_00.ot", state={}, log={"views": []})


@pytest.mark.parametrize(
    "tamper, message",
    [
        (lambda s: s["state"]["next_q"].__setitem__(0, s["state"]["next_q"][0] + 0.01), "changed"),
        (lambda s: s["state"]["next_pose"]["position"].__setitem__(2, 1.0), "changed"),
        (lambda s: s["log_header"]["result"].update(views=7), "changed"),
        (lambda s: s["manifest"].update(scene_sha256="0" * 64), "another scene"),
        (lambda s: s["manifest"].update(version=1), "format version 1 is not supported"),
        (lambda s: s.pop("manifest"), "no manifest"),
        (_old_format, "older humanoid_nbv"),
    ],
)
def test_tampered_checkpoints_are_refused(tmp_path, stopped, check, tamper, message) -> None:
    out = _copy_run(stopped, tmp_path / "run")
    check(out)  # untouched, it reads
    _rewrite_state(out, tamper)
    with pytest.raises(CheckpointError, match=message):
        check(out)


def test_out_of_range_indices_are_refused_even_with_a_matching_manifest(tmp_path, stopped) -> None:
    # W5: next_view = 2^31 − 1 wrapped to negative view indices and wrote view_-2147483648.bt.
    out = _copy_run(stopped, tmp_path / "run")
    _rewrite_state(out, lambda s: s["state"].__setitem__("next_view", 2**31 - 1), rehash=True)
    with pytest.raises(CheckpointError, match=r"next_view must be an integer in \[0, 3\]"):
        modeling.run_modeling(_config(), out, resume=True, progress=False)
    assert not list((out / "grids").glob("view_-*"))


def test_next_view_must_match_the_logged_views(tmp_path, stopped, check) -> None:
    out = _copy_run(stopped, tmp_path / "run")
    _rewrite_state(out, lambda s: s["state"].__setitem__("next_view", 0), rehash=True)
    with pytest.raises(CheckpointError, match="lists 1 log views but next_view is 0"):
        check(out)


def test_checkpoints_store_the_log_once_as_one_file_per_view(reference) -> None:
    # Issue 14: each checkpoint re-embedded the whole log. Now state.json holds the log's
    # header only, and each view's entry is written once, in checkpoint/log/view_NN.json.
    ckpt = reference.out / "checkpoint"
    saved = json.loads((ckpt / "state.json").read_text())
    assert "log" not in saved
    assert saved["log_header"]["views"] == [] and saved["log_header"]["timings"]["views"] == []
    views = reference.log["views"]
    files = sorted((ckpt / "log").iterdir())
    assert [p.name for p in files] == [f"view_{i:02d}.json" for i in range(len(views))]
    for i, p in enumerate(files):
        entry = json.loads(p.read_text())
        assert entry["index"] == i and entry["view"] == views[i]
        assert entry["timing"] == reference.log["timings"]["views"][i]
    assert saved["manifest"]["log_views"]["count"] == len(views)

    # state.json holds no view record: its size does not grow with the views' records.
    def keys(d) -> set:
        if isinstance(d, dict):
            return set(d).union(*(keys(v) for v in d.values()))
        if isinstance(d, list):
            return set().union(*(keys(v) for v in d))
        return set()

    assert not keys(saved) & {"posture_attempts", "predicted_unknown", "sense", "carve"}
    assert {"posture_attempts", "sense"} <= keys(json.loads(files[0].read_text()))


@pytest.mark.parametrize("damage", ["edit", "drop", "swap"])
def test_edited_dropped_or_reordered_log_views_are_refused(
    tmp_path, reference, check, damage
) -> None:
    out = _copy_run(reference.out, tmp_path / "run")
    grid, state, log, _ = check(out)
    # The whole log, rebuilt from the header and the view files (the final log's timings
    # differ: the final pictures come after the last checkpoint).
    final = json.loads((out / "run_log.json").read_text())
    assert modeling.strip_timings(log) == modeling.strip_timings(final)
    assert log["timings"]["views"] == final["timings"]["views"]
    log = out / "checkpoint" / "log"
    v0, v1 = log / "view_00.json", log / "view_01.json"
    if damage == "edit":
        entry = json.loads(v0.read_text())
        entry["view"]["revealed"] += 1
        v0.write_text(json.dumps(entry, indent=1) + "\n")
        message = "hash chain does not match"
    elif damage == "drop":
        v1.unlink()
        message = "view_01.json is missing"
    else:
        a, b = v0.read_bytes(), v1.read_bytes()
        v0.write_bytes(b)
        v1.write_bytes(a)
        message = "not the log entry of view 0"
    with pytest.raises(CheckpointError, match=message):
        check(out)


def test_a_grid_from_elsewhere_or_truncated_is_refused(tmp_path, stopped, check) -> None:
    out = _copy_run(stopped, tmp_path / "run")
    grid_file = out / "checkpoint" / _state(out)["grid_file"]
    other = hn.grid.OccupancyGrid([-2.0, -2.0, 0.0], [2.0, 2.0, 2.0], 0.1)
    other.save(str(grid_file))  # a valid grid of another region
    with pytest.raises(CheckpointError, match="not the grid this checkpoint wrote"):
        check(out)
    out2 = _copy_run(stopped, tmp_path / "run2")
    g2 = out2 / "checkpoint" / _state(out2)["grid_file"]
    g2.write_bytes(g2.read_bytes()[:-100])
    with pytest.raises(CheckpointError, match="not the grid this checkpoint wrote"):
        check(out2)


def test_malformed_state_file_is_one_line_on_the_command_line(tmp_path, stopped) -> None:
    out = _copy_run(stopped, tmp_path / "run")
    path = out / "checkpoint" / "state.json"
    path.write_text(path.read_text()[:200])
    done = _cli(_cli_args(tmp_path, out, "--no-pictures", "--resume"))
    assert done.returncode == 2
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "cannot be read as JSON" in lines[0], done.stderr


def _processes_in_group(pgid: int) -> list[int]:
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if int(fields[2]) == pgid and fields[0] != "Z":  # state, ppid, pgrp
            found.append(int(entry.name))
    return found


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="uses /proc and PDEATHSIG")
def test_killing_the_cli_leaves_no_process_of_it(tmp_path) -> None:
    # W2: the picture worker and multiprocessing's resource tracker outlived a killed CLI by
    # half an hour, holding its stdout/stderr open (a caller never saw EOF).
    out = tmp_path / "run"
    env = {k: v for k, v in os.environ.items() if k != "HNBV_FAULT_ENOSPC"}
    cli = subprocess.Popen(
        _cli_args(tmp_path, out),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,  # its own process group: everything it starts is findable
        env=env,
    )
    try:
        deadline = time.monotonic() + 240
        while not (out / "checkpoint" / "state.json").is_file():  # the picture worker is up
            assert cli.poll() is None, cli.stderr.read()
            assert time.monotonic() < deadline, "the run did not reach its first checkpoint"
            time.sleep(0.1)
        assert len(_processes_in_group(cli.pid)) >= 2  # the CLI and its picture worker
        os.kill(cli.pid, signal.SIGKILL)
        killed = time.monotonic()
        cli.communicate(timeout=10)  # EOF on both pipes: nobody holds them any more
        while _processes_in_group(cli.pid) and time.monotonic() - killed < 2.0:
            time.sleep(0.05)
        left = _processes_in_group(cli.pid)
        assert not left, f"still alive 2 s after the kill: {left}"
    finally:
        for pid in _processes_in_group(cli.pid):
            os.kill(pid, signal.SIGKILL)


def _picture_worker_pids() -> list[int]:
    pids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:
            continue
        ppid = int(stat[stat.rindex(")") + 2 :].split()[1])
        if ppid == os.getpid() and b"spawn_main" in cmdline:
            pids.append(int(entry.name))
    return pids


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="uses /proc")
def test_dead_picture_worker_fails_clearly_and_resume_redraws(tmp_path, reference) -> None:
    # W3: a dead picture worker made the run exit 1, and --resume then returned 0 with PNGs
    # missing; pictures of checkpointed views were never drawn again.
    out = tmp_path / "run"

    def after_view(view):
        if view["index"] == 0:
            for pid in _picture_worker_pids():
                os.kill(pid, signal.SIGKILL)

    with pytest.raises(RuntimeError, match="the picture worker died"):
        modeling.run_modeling(_config(pictures=True), out, progress=False, after_view=after_view)
    done = modeling.run_modeling(_config(pictures=True), out, resume=True, progress=False)
    names = sorted(p.name for p in (out / "views").iterdir())
    assert names == [f"view_{v['index']:02d}.png" for v in done.log["views"]]
    assert (
        modeling.strip_timings(done.log)["views"] == modeling.strip_timings(reference.log)["views"]
    )
    # A picture deleted later is drawn again by a resume of the finished run.
    (out / "views" / "view_00.png").unlink()
    modeling.run_modeling(_config(pictures=True), out, resume=True, progress=False)
    assert (out / "views" / "view_00.png").is_file()
    png = (out / "views" / "view_00.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 1000
    assert np.all([(out / v["files"]["grid"]).is_file() for v in done.log["views"]])


@pytest.mark.parametrize(
    "extra, params, message",
    [
        (["--seed", "-5"], None, "invalid seed -5"),
        (["--seed", "x"], None, "invalid seed 'x'"),
        ([], "[modeling]\nmax_views = true\n", "max_views"),
        ([], "[nbv]\nmax_restarts = false\n", "max_restarts"),
    ],
)
def test_bad_seed_and_boolean_counts_are_one_line_errors(tmp_path, extra, params, message) -> None:
    # W8: --seed -5 was a traceback, max_views = true ran one view.
    args = [sys.executable, "-m", "humanoid_nbv", "model", "--scene", "small"]
    if params is not None:
        (tmp_path / "p.toml").write_text(params)
        args += ["--params", str(tmp_path / "p.toml")]
    done = _cli([*args, *extra, "--out", str(tmp_path / "run"), "--quiet"])
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], done.stderr
    assert not (tmp_path / "run").exists()
    with pytest.raises(ValueError, match="seed"):
        modeling.build_session(modeling.RunConfig(scene="small", seed=-5))
