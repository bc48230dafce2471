"""The modeling run (issue 7): determinism, kill + resume, the forbidden-pose path, CLI errors.

Small sizes throughout: the "small" scene, the exact ray-cast counter at 40×30, a 160×120
sensor, few NBV evaluations, a coarse observable sampling.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]

hn = pytest.importorskip("humanoid_nbv")
modeling = pytest.importorskip("humanoid_nbv.modeling")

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
        "framing_starts": 0,
        "centre_starts": 0,
        "inner_ring_starts": 0,
        "max_posture_attempts": 8,
    },
    # The paper's local start pattern (the C++ default: the current pose and ±1.5 m); z_max
    # stays the C++ default 1.6 m, which the session lowers to the robot's reach (about 1.3 m).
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


def _config(**changes) -> modeling.RunConfig:
    p = json.loads(json.dumps(PARAMS))
    for section, values in changes.items():
        p.setdefault(section, {}).update(values)
    obstacles = p.pop("scene", {}).get("obstacles", [])
    return modeling.RunConfig(scene="small", seed=3, pictures=False, obstacles=obstacles, **p)


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([p for p in sys.path if p])
    return env


def _cli(
    *args: str, timeout: float = 120, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess:
    """`humanoid-nbv *args` in a child process; `env`: variables set on top of _env()."""
    return subprocess.run(
        [sys.executable, "-m", "humanoid_nbv", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**_env(), **(env or {})},
    )


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """One uninterrupted run of the small configuration."""
    os.environ.setdefault("HNBV_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "hnbv_cache"))
    out = tmp_path_factory.mktemp("reference")
    return modeling.run_modeling(_config(), out, progress=False)


def test_run_writes_log_grids_and_checkpoint(reference):
    log = reference.log
    assert log["schema"] == modeling.SCHEMA
    assert log["result"]["finished"]
    assert log["result"]["stop_reason"] in ("coverage_target", "low_gain", "max_views")
    views = log["views"]
    assert 1 <= len(views) <= 3
    for v in views:
        assert (reference.out / v["files"]["grid"]).is_file()
        # The view is sensed from the achieved pose (forward kinematics), which differs from the
        # desired one only by the posture tolerance.
        d, a = np.array(v["desired"]["position"]), np.array(v["achieved"]["position"])
        assert np.linalg.norm(d - a) < 5e-3
    assert views[0]["predicted_unknown"] == -1
    assert all(v["predicted_unknown"] > 0 for v in views[1:])
    assert 0 < views[-1]["coverage_observable"] <= 1
    assert views[-1]["observable_covered"] <= views[-1]["surface_covered"]
    assert 0 < log["ground_truth"]["observable_voxels"] <= log["ground_truth"]["surface_voxels"]
    state = json.loads((reference.out / "checkpoint" / "state.json").read_text())
    assert state["state"]["finished"]
    assert (reference.out / "checkpoint" / state["grid_file"]).is_file()
    assert "timings" in log and len(log["timings"]["views"]) == len(views)


def test_same_seed_gives_the_same_log(reference, tmp_path):
    again = modeling.run_modeling(_config(), tmp_path / "again", progress=False)
    assert modeling.strip_timings(again.log) == modeling.strip_timings(reference.log)
    assert json.dumps(modeling.strip_timings(again.log)) == json.dumps(
        modeling.strip_timings(reference.log)
    )


def _final_grid(out: Path) -> np.ndarray:
    from humanoid_nbv.grid import OccupancyGrid

    log = json.loads((out / "run_log.json").read_text())
    g = OccupancyGrid.load(str(out / log["views"][-1]["files"]["grid"]))
    return np.asarray(g.snapshot().states)


# The child of the kill test: the run of `_config()` (same configuration as the CLI's with
# --scene small --seed 3 --params), killed by SIGKILL right after view KILL_AFTER's checkpoint
# and log were written (after_view is called there), before the next view starts.
_KILLED_CHILD = """
import json, os, signal, sys
from humanoid_nbv import modeling
params, out, kill_after = json.loads(sys.argv[1]), sys.argv[2], int(sys.argv[3])
def after_view(view):
    if view["index"] == kill_after:
        os.kill(os.getpid(), signal.SIGKILL)
config = modeling.RunConfig(scene="small", seed=3, pictures=False, **params)
modeling.run_modeling(config, out, progress=False, after_view=after_view)
"""


def test_killed_run_resumes_to_the_same_result(reference, tmp_path):
    kill_after = 0  # the reference run has at least 2 views (see the obstacle test)
    assert len(reference.log["views"]) > kill_after + 1
    params = tmp_path / "params.json"
    params.write_text(json.dumps(PARAMS))
    out = tmp_path / "killed"
    child = subprocess.run(
        [sys.executable, "-c", _KILLED_CHILD, json.dumps(PARAMS), str(out), str(kill_after)],
        capture_output=True,
        text=True,
        timeout=120,
        env=_env(),
    )
    assert child.returncode == -signal.SIGKILL, child.stderr
    state = json.loads((out / "checkpoint" / "state.json").read_text())
    assert state["state"]["next_view"] == kill_after + 1
    assert not state["state"]["finished"]
    args = ["model", "--scene", "small", "--seed", "3", "--params", str(params)]
    resumed = _cli(*args, "--out", str(out), "--no-pictures", "--quiet", "--resume")
    assert resumed.returncode == 0, resumed.stderr
    log = json.loads((out / "run_log.json").read_text())
    assert log["timings"]["runs"] == [{"resumed_at_view": kill_after + 1}]
    assert modeling.strip_timings(log) == modeling.strip_timings(reference.log)
    np.testing.assert_array_equal(_final_grid(out), _final_grid(reference.out))


def test_obstacle_blocking_the_legs_exercises_forbidden_poses(reference, tmp_path):
    # A low, non-occluding box (the sensor and the grid never see it) around the ground spot
    # under the first next-best view that the robot reached in the obstacle-free run: the NBV
    # searches are the same up to that pose, whose posture now fails (the feet would stand in
    # the box, while the camera sees over it); the pose becomes forbidden and the next search
    # finds another one.
    reached = reference.log["views"][1]["desired"]
    x, y, _ = reached["position"]
    obstacle = {"min": [x - 0.4, y - 0.4, 0.0], "max": [x + 0.4, y + 0.4, 0.6]}
    result = modeling.run_modeling(
        _config(scene={"obstacles": [obstacle]}), tmp_path / "obstacle", progress=False
    )
    first = result.views[0]["posture_attempts"]
    blocked = [a for a in first if a["desired"] == reached]
    assert len(blocked) == 1 and not blocked[0]["posture_success"]
    assert first[-1]["posture_success"]
    assert first[-1]["desired"] != reached
    attempts = [a for v in result.views for a in v["posture_attempts"]]
    failed = [a for a in attempts if not a["posture_success"]]
    assert result.log["result"]["posture_failures"] == len(failed) >= 1
    assert result.log["result"]["forbidden_poses"] == len(failed)
    # ... and the run still completes.
    assert result.log["result"]["finished"]
    assert result.log["result"]["stop_reason"] != "posture_failed"
    # The searches after a failure avoided the forbidden poses.
    accepted = [a["desired"]["position"] for a in attempts if a["posture_success"]]
    for f in failed:
        assert all(np.linalg.norm(np.subtract(p, f["desired"]["position"])) > 0.1 for p in accepted)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--scene", "no_such_scene"], "unknown scene"),
        (["--scene", "missing_mesh.obj"], "mesh file not found"),
        (["--robot", "missing_robot.urdf"], "robot file not found"),
        (["--params", "missing_params.toml"], "parameter file not found"),
        (["--max-views", "0"], "--max-views"),
        (["--backend", "no_such_backend"], "--backend"),
    ],
)
def test_cli_bad_input_is_one_line_and_exit_code_2(tmp_path, args, message):
    r = _cli("model", "--out", str(tmp_path / "out"), "--quiet", *args)
    assert r.returncode == 2
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert message in lines[0]
    assert "Traceback" not in r.stderr


def test_cli_bad_files_and_parameters(tmp_path):
    bad_mesh = tmp_path / "bad.obj"
    bad_mesh.write_text("this is not a mesh\n")
    bad_urdf = tmp_path / "bad.urdf"
    bad_urdf.write_text("<robot name='x'><link name='a'/></oops>")
    bad_toml = tmp_path / "bad.toml"
    bad_toml.write_text("[nbv]\nd_min = 'far'\n")
    unknown_key = tmp_path / "unknown.json"
    unknown_key.write_text(json.dumps({"nbv": {"no_such_parameter": 1}}))
    bad_value = tmp_path / "bad_value.json"
    bad_value.write_text(json.dumps({"modeling": {"coverage_target": 2.0}}))
    for args in (
        ["--scene", str(bad_mesh)],
        ["--robot", str(bad_urdf)],
        ["--params", str(bad_toml)],
        ["--params", str(unknown_key)],
        ["--params", str(bad_value)],
    ):
        r = _cli("model", "--out", str(tmp_path / "out"), "--quiet", *args)
        assert r.returncode == 2, (args, r.stderr)
        assert len(r.stderr.strip().splitlines()) == 1, (args, r.stderr)
        assert "Traceback" not in r.stderr


@pytest.mark.parametrize(
    "params, message",
    [
        ({"modeling": {"backend": "nope"}}, "unknown modeling.backend 'nope' (choose one of auto"),
        # Heights the shipped robot cannot reach at all: the fit of z_max names the way out.
        ({"nbv": {"z_min": 1.8, "z_max": 1.9}}, "fit_camera_height_to_robot"),
    ],
)
def test_cli_parameters_beyond_the_backends_or_the_robot(tmp_path, params, message):
    p = tmp_path / "params.json"
    p.write_text(json.dumps(params))
    r = _cli(
        "model", "--scene", "small", "--params", str(p), "--out", str(tmp_path / "o"), "--quiet"
    )
    assert r.returncode == 2, r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], r.stderr


def test_cli_robot_file_and_robot_section(tmp_path):
    """The shipped robot as a [robot] section of the parameter file (paths relative to it) runs;
    a bad robot file or section fails with one line naming the file and the field."""
    import shutil

    from humanoid_nbv import robot

    shutil.copy(robot.default_urdf_path(), tmp_path / "hrp2.urdf")
    table = (Path(robot.default_robot_path()).read_text()).replace("hrp2_like.urdf", "hrp2.urdf")
    p = tmp_path / "params.toml"
    p.write_text(table + "\n[modeling]\nmax_views = 1\n")
    r = _cli(
        "model", "--scene", "small", "--params", str(p), "--out", str(tmp_path / "o"), "--quiet"
    )
    assert r.returncode == 0, r.stderr
    log = json.loads((tmp_path / "o" / "run_log.json").read_text())
    assert log["config"]["robot"]["urdf"] == "hrp2.urdf"
    bad = tmp_path / "bad_robot.toml"
    bad.write_text(table.replace('camera = "camera"', 'camera = "eye"'))
    for args in (["--robot", str(bad)], ["--params", str(bad)]):
        r = _cli("model", "--scene", "small", *args, "--out", str(tmp_path / "b"), "--quiet")
        assert r.returncode == 2, r.stderr
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and "field 'camera'" in lines[0] and "bad_robot.toml" in lines[0]


def test_help_explains_the_command():
    r = _cli("model", "--help")
    assert r.returncode == 0
    for word in ("--scene", "--robot", "--params", "--resume", "run_log.json", "checkpoint"):
        assert word in r.stdout


def test_parameter_file_round_trip(tmp_path):
    p = tmp_path / "p.toml"
    p.write_text("[modeling]\nmax_views = 2\n[nbv]\nd_min = 0.6\n")
    params = modeling.load_parameter_file(p)
    assert params["modeling"] == {"max_views": 2}
    assert params["nbv"] == {"d_min": 0.6}
    with pytest.raises(ValueError, match="unknown section"):
        (tmp_path / "q.json").write_text(json.dumps({"oops": {}}))
        modeling.load_parameter_file(tmp_path / "q.json")


def test_auto_backend_falls_back_explicitly_when_no_gl_starts(tmp_path):
    # HNBV_GL_DISABLE makes every GL backend fail to start, as on a machine without them.
    params = json.loads(json.dumps(PARAMS))
    params["modeling"].update({"backend": "auto", "max_views": 2})
    p = tmp_path / "params.json"
    p.write_text(json.dumps(params))
    out = tmp_path / "run"
    r = _cli(
        *("model", "--scene", "small", "--seed", "3", "--params", str(p), "--out", str(out)),
        *("--no-pictures", "--quiet"),
        env={"HNBV_GL_DISABLE": "osmesa,egl"},
    )
    assert r.returncode == 0, r.stderr
    log = json.loads((out / "run_log.json").read_text())
    assert log["backend"] == "raycast"
    message = log["backend_fallback"]
    assert "no GL context started" in message and "'raycast'" in message
    # One line on stderr: the GL probe's warning (render.isolate_gl) says it; the session's own
    # note of the fallback (the humanoid_nbv.runner logger) is kept in the log, not repeated.
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "GL backend unusable" in lines[0], r.stderr
    assert "ray-cast" in lines[0]


def test_a_machine_without_osmesa_models_on_egl_with_the_same_views(tmp_path):
    """Mesa may stop shipping OSMesa: with it switched off, `auto` takes EGL, and the default
    run (two NBV workers: this process and one worker process) gives the same views. Before,
    the pool ran this process's share of the starts on a helper thread, which EGL refuses
    (EGL_BAD_ACCESS), and the run failed at its first search."""
    params = json.loads(json.dumps(PARAMS))
    params["modeling"].update({"backend": "auto", "max_views": 2, "workers": 2})
    p = tmp_path / "params.json"
    p.write_text(json.dumps(params))
    logs = {}
    for disabled in ("", "osmesa"):
        out = tmp_path / f"run_{disabled or 'all'}"
        r = _cli(
            *("model", "--scene", "small", "--seed", "3", "--params", str(p), "--out", str(out)),
            *("--no-pictures", "--quiet"),
            timeout=180,
            env={"HNBV_GL_DISABLE": disabled},
        )
        assert r.returncode == 0, r.stderr
        logs[disabled] = json.loads((out / "run_log.json").read_text())
    if logs[""]["backend"] != "osmesa" or logs["osmesa"]["backend"] != "egl":
        pytest.skip(f"GL here: {logs['']['backend']} / {logs['osmesa']['backend']}")
    assert len(logs[""]["views"]) == 2
    # The view records hold no wall-clock time (that is the log's "timings" section).
    assert logs["osmesa"]["views"] == logs[""]["views"]


def test_run_logs_follow_the_json_schema(reference):
    jsonschema = pytest.importorskip("jsonschema")
    from humanoid_nbv import config

    schema = json.loads((REPO / "docs" / "run_log.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    log = json.loads((reference.out / "run_log.json").read_text())
    errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(log)]
    assert not errors, errors
    # The config sections are the option types' field tables, key for key.
    for section, cls in config.SECTIONS.items():
        assert list(log["config"][section]) == [f["name"] for f in cls.fields()], section
    # The texts of the typed values are the C++ enums' (modeling/records.h), written once.
    views_def = schema["$defs"]["view"]["properties"]
    assert views_def["stop_reason"]["anyOf"][0]["enum"] == modeling.StopReason.names()
    result_def = schema["properties"]["result"]["anyOf"][0]["properties"]
    assert result_def["stop_reason"]["anyOf"][0]["enum"] == modeling.StopReason.names()
    attempt_def = schema["$defs"]["attempt"]["properties"]
    assert attempt_def["posture_status"]["enum"] == modeling.PostureStatus.names()
    statuses = [a["posture_status"] for v in log["views"] for a in v["posture_attempts"]]
    assert statuses and set(statuses) <= set(modeling.PostureStatus.names())
    assert (
        str(modeling.StopReason.parse(log["result"]["stop_reason"])) == log["result"]["stop_reason"]
    )
    with pytest.raises(ValueError, match="low_gain"):
        modeling.StopReason.parse("tired")
    bad = json.loads(json.dumps(log))
    bad["views"][-1]["stop_reason"] = "tired"
    del bad["views"][0]["revealed"]
    assert len(list(validator.iter_errors(bad))) == 2


def test_session_state_and_its_lists_are_copies_that_outlive_later_views() -> None:
    """session.state is a copy, and the lists it hands out own their elements: before, `state`
    was a view of the live session and each landmark of a kept list pointed into the C++
    vector, which reallocates as views add landmarks — a list kept from view 0 then read freed
    memory (garbage ids and voxels)."""
    session = modeling.build_session(_config())
    session.step()
    state = session.state
    kept = session.state.landmarks  # the temporary state is gone after this line
    first = [(lm.id, tuple(int(x) for x in lm.voxel), lm.min_pixels) for lm in kept]
    pose, q = state.next_pose, state.next_q.copy()
    assert first and state.next_view == 1
    while not session.finished:
        session.step()
    later = session.state.landmarks
    assert len(later) > len(kept)  # the vector grew (and moved) since
    assert [(lm.id, tuple(int(x) for x in lm.voxel), lm.min_pixels) for lm in kept] == first
    assert [(lm.id, tuple(int(x) for x in lm.voxel)) for lm in later[: len(first)]] == [
        f[:2] for f in first
    ]
    assert state.next_view == 1  # a copy: the session moved on without it
    assert (state.next_pose.vector() == pose.vector()).all() and (state.next_q == q).all()
    # Assigning a list field does not touch the lists handed out before.
    state.landmarks = []
    assert [lm.id for lm in kept] == [f[0] for f in first] and state.landmarks == []
    # The session's settings are copies too: setting an attribute of one changes no session.
    width, eta = session.camera.intrinsics.width, session.nbv_parameters.eta
    session.camera.intrinsics.width = width + 1
    session.nbv_parameters.eta = 2 * eta
    views = session.options.max_views
    session.options.max_views = views + 1
    assert session.camera.intrinsics.width == width and session.nbv_parameters.eta == eta
    assert session.options.max_views == views
