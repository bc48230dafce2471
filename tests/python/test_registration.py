"""Odometry drift and landmark registration (issue 17) from Python: the options section, RANSAC
against false matches, a run with drift and registration (log schema, paths, resume bit for bit),
and the default-off run unchanged.

Small sizes: the "small" scene, the exact ray-cast counter at 40×30, a 160×120 sensor.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]

hn = pytest.importorskip("humanoid_nbv")
registration = pytest.importorskip("humanoid_nbv.registration")
from humanoid_nbv import config, modeling  # noqa: E402

SMALL = {
    "modeling": {
        "max_views": 3,
        "min_expected_gain": 1.0,
        "landmarks_per_view": 15,
        "backend": "raycast",
        "render_width": 40,
        "render_height": 30,
        "ring_starts": 0,
        "framing_starts": 0,
        "workers": 1,
    },
    "nbv": {"d_min": 0.5, "max_restarts": 0, "max_evaluations_per_run": 30},
    "posture": {"time_limit": 10.0},
    "camera": {"width": 160, "height": 120},
    "observable": {"position_spacing": 1.0, "heights": 1, "reach": 3.0, "points_per_voxel": 1},
}
DRIFT = {"drift": True, "register_views": True, "drift_position_per_metre": 0.1}


@pytest.fixture(autouse=True)
def _cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("HNBV_CACHE_DIR", str(tmp_path_factory.getbasetemp() / "hnbv_cache"))


def _config(registration_section=None) -> modeling.RunConfig:
    p = json.loads(json.dumps(SMALL))
    return modeling.RunConfig(
        scene="small", seed=4, pictures=False, registration=dict(registration_section or {}), **p
    )


@pytest.fixture(scope="module")
def drift_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("drift")
    return modeling.run_modeling(_config(DRIFT), out, progress=False)


def test_options_are_a_section_off_by_default() -> None:
    o = registration.RegistrationOptions()
    assert not o.drift and not o.register_views and not o.active
    assert "registration" in config.SECTIONS
    assert config.RunConfig().to_dict()["registration"] == o.to_dict()
    assert registration.RegistrationOptions(drift=True).active
    with pytest.raises(ValueError, match=r"registration\.min_inliers must be in \[3, 100000\]"):
        registration.RegistrationOptions(min_inliers=2)
    with pytest.raises(ValueError, match=r"registration\.false_match_fraction"):
        _config({"false_match_fraction": -0.1}).options("registration")


def test_ransac_rejects_false_matches() -> None:
    rng = np.random.default_rng(0)
    src = rng.uniform(-4, 4, (30, 3))
    rot = hn.rotation_from_euler([0.05, -0.1, 1.2])
    dst = src @ rot.T + [1.0, -2.0, 0.3] + rng.normal(0, 0.003, (30, 3))
    wrong = np.arange(0, 30, 4)
    dst[wrong] = dst[(wrong + 5) % 30]
    fit = registration.ransac_rigid(src, dst, inlier_threshold=0.03, seed=1)
    assert fit.success, fit.reason
    assert [i for i, ok in enumerate(fit.inlier) if not ok] == list(wrong)
    np.testing.assert_allclose(fit.transform[:3, :3], rot, atol=2e-3)
    with pytest.raises(ValueError, match=r"src must have shape \(N, 3\)"):
        registration.ransac_rigid(src[:, :2], dst)


def test_drift_run_logs_true_believed_corrected(drift_run) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    log = drift_run.log
    assert log["schema_version"] == 4
    schema = json.loads((REPO / "docs" / "run_log.schema.json").read_text(encoding="utf-8"))
    errors = [e.message for e in jsonschema.Draft202012Validator(schema).iter_errors(log)]
    assert not errors, errors
    assert log["config"]["registration"]["drift"] is True
    views = log["views"]
    assert len(views) >= 2
    first = views[0]["registration"]
    assert first["true_pose"] == first["believed_pose"] == views[0]["achieved"]
    later = [v["registration"] for v in views[1:]]
    assert all(r["attempted"] for r in later)
    assert any(r["believed_position_error"] > 1e-3 for r in later)
    for r in later:
        if r["success"]:
            assert r["inliers"] >= log["config"]["registration"]["min_inliers"]
            assert r["position_error"] < r["believed_position_error"]
    paths = registration.paths_from_log(log)
    assert paths["true"].shape == paths["believed"].shape == (len(views), 3)
    np.testing.assert_array_equal(paths["believed"], [v["achieved"]["position"] for v in views])


def test_drift_run_resumes_bit_for_bit(drift_run, tmp_path) -> None:
    class Stop(Exception):
        pass

    def stop(view):
        raise Stop

    with pytest.raises(Stop):
        modeling.run_modeling(_config(DRIFT), tmp_path, progress=False, after_view=stop)
    resumed = modeling.run_modeling(_config(DRIFT), tmp_path, resume=True, progress=False)
    assert json.dumps(modeling.strip_timings(resumed.log)) == json.dumps(
        modeling.strip_timings(drift_run.log)
    )


def test_default_run_has_no_registration_records(tmp_path) -> None:
    with pytest.raises(ValueError, match="no registration records"):
        registration.paths_from_log({"views": [{"registration": None}]})
    config_off = _config()
    config_off.modeling["max_views"] = 1
    log = modeling.run_modeling(config_off, tmp_path, progress=False).log
    assert [v["registration"] for v in log["views"]] == [None]


FEATURES = {"register_views": True, "landmarks": "features", "drift": True}


def _feature_config() -> modeling.RunConfig:
    c = _config(FEATURES)
    c.camera = {}  # the 320×240 sensor: enough pixels for the features
    return c


@pytest.fixture(scope="module")
def feature_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("features")
    try:
        return modeling.run_modeling(_feature_config(), out, progress=False)
    except RuntimeError as e:  # no GL context on this machine
        pytest.skip(f"the feature path needs GL: {e}")


def test_feature_options_are_checked() -> None:
    o = registration.RegistrationOptions()
    assert o.landmarks == "synthetic" and o.feature_detector == "orb"
    assert registration.RegistrationOptions(landmarks="FEATURES").landmarks == "features"
    with pytest.raises(
        ValueError, match=r"registration\.landmarks 'orb' \(choose synthetic, features\)"
    ):
        registration.RegistrationOptions(landmarks="orb")
    with pytest.raises(ValueError, match=r"registration\.feature_detector 'surf'"):
        registration.RegistrationOptions(feature_detector="surf")
    with pytest.raises(ValueError, match=r"registration\.max_features must be in \[1, 100000\]"):
        registration.RegistrationOptions(max_features=0)
    with pytest.raises(ValueError, match=r"registration\.texture_cell"):
        _config({"texture_cell": -1.0}).options("registration")


def test_sweep_tasks_set_registration_keys() -> None:
    from humanoid_nbv import run_tasks

    assert "registration" in run_tasks.OPTION_SECTIONS
    c = run_tasks.task_config({}, "small", 1, {"registration": {"drift": True, "min_inliers": 4}})
    assert c.registration == {"drift": True, "min_inliers": 4}
    assert c.options("registration").min_inliers == 4
    with pytest.raises(ValueError, match=r"registration\.min_inliers"):
        run_tasks.task_config({}, "small", 1, {"registration": {"min_inliers": 1}}).options(
            "registration"
        )


def test_feature_run_logs_features_and_resumes_bit_for_bit(feature_run, tmp_path) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    log = feature_run.log
    schema = json.loads((REPO / "docs" / "run_log.schema.json").read_text(encoding="utf-8"))
    errors = [e.message for e in jsonschema.Draft202012Validator(schema).iter_errors(log)]
    assert not errors, errors
    records = [v["registration"] for v in log["views"]]
    assert all(r["keypoints"] > 0 and r["stereo_features"] > 0 for r in records)
    assert all(r["map_features"] > 0 for r in records[1:])
    assert all(t["registration"] > 0 for t in log["timings"]["views"])

    class Stop(Exception):
        pass

    def stop(view):
        raise Stop

    with pytest.raises(Stop):
        modeling.run_modeling(_feature_config(), tmp_path, progress=False, after_view=stop)
    state = json.loads((tmp_path / "checkpoint" / "state.json").read_text(encoding="utf-8"))
    features = state["state"]["registration"]["features"]
    assert features and len(bytes.fromhex(features[0]["descriptor"])) == 32
    resumed = modeling.run_modeling(_feature_config(), tmp_path, resume=True, progress=False)
    assert json.dumps(modeling.strip_timings(resumed.log)) == json.dumps(
        modeling.strip_timings(log)
    )


def test_checkpoint_of_another_schema_is_refused_clearly(tmp_path) -> None:
    from humanoid_nbv.checkpoint import CheckpointError

    c = _config()
    c.modeling["max_views"] = 2

    class Stop(Exception):
        pass

    def stop(view):
        raise Stop

    with pytest.raises(Stop):
        modeling.run_modeling(c, tmp_path, progress=False, after_view=stop)
    path = tmp_path / "checkpoint" / "state.json"
    saved = json.loads(path.read_text(encoding="utf-8"))
    # What a checkpoint of the previous version looks like: run log schema 2, no registration
    # section in its configuration (so its configuration key differs too).
    saved["log_header"]["schema_version"] = 2
    del saved["log_header"]["config"]["registration"]
    path.write_text(json.dumps(saved), encoding="utf-8")
    with pytest.raises(
        CheckpointError, match=r"another humanoid_nbv version \(run log schema 2; this one"
    ) as e:
        modeling.run_modeling(c, tmp_path, resume=True, progress=False)
    assert "start afresh without --resume" in str(e.value)
    assert "another configuration" not in str(e.value)
