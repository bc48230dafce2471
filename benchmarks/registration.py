"""Odometry drift and landmark registration (issue 17): model quality against the ground truth,
final pose error and the share of views whose registration fails, for four configurations —
no drift; drift without registration; drift with registration; drift with registration and the
landmark term off (λl = 0) — on built-in scenes over seeds, and a sweep over λl and Nlm_min
(drift with registration: λl over --sweep-lambda at Nlm_min 3, then Nlm_min over
--sweep-nlm at λl 100). The default CLI configuration otherwise (scene presets: the house
preset on the house), one NBV worker, no pictures; the view budget is --views.

    .venv/bin/python benchmarks/registration.py [--scenes house sculpture] [--seeds 1 2 3]
        [--views 15] [--sweep-scene sculpture] [--sweep-lambda 0 10 100 1000]
        [--sweep-nlm 1 3 10] [--processes 1] [--out benchmarks/results/registration.json]
        [--set landmarks='"features"' ...]

(--set landmarks='"features"' runs the registering configurations on the feature path: textured
stereo renders, ORB, triangulation, descriptor matching; --sweep-lambda and --sweep-nlm with no
values skip the sweep.)

Writes the per-run outcomes and the tables to --out (durably) and prints the tables (markdown).
Keep --processes ≤ 2 on a shared machine.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import datetime
import json
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

#: name → (registration section, nbv overrides)
CONFIGS = {
    "no_drift": ({}, {}),
    "drift": ({"drift": True}, {}),
    "drift_registration": ({"drift": True, "register_views": True}, {}),
    "registration_lambda0": ({"drift": True, "register_views": True}, {"lambda_l": 0.0}),
}


def run_one(scene: str, seed: int, views: int, reg: dict, nbv: dict) -> dict:
    """One modeling run; the outcomes of the run log."""
    from humanoid_nbv import config as cfg
    from humanoid_nbv import modeling

    params = cfg.load_preset("house") if scene == "house" else {}
    sections = {k: dict(v) for k, v in params.items() if k in cfg.SECTIONS}
    sections.setdefault("modeling", {}).update({"max_views": views, "workers": 1})
    sections.setdefault("nbv", {}).update(nbv)
    sections["registration"] = dict(reg)
    config = modeling.RunConfig(scene=scene, seed=seed, pictures=False, **sections)
    t0 = time.perf_counter()
    r0 = resource.getrusage(resource.RUSAGE_SELF)
    with tempfile.TemporaryDirectory() as tmp:
        log = modeling.run_modeling(config, tmp, progress=False).log
        seconds = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_SELF)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        quality = _quality(config, Path(tmp), log)
    views_log = log["views"]
    last = views_log[-1]
    out = {
        "scene": scene,
        "seed": seed,
        "registration": reg,
        "nbv": nbv,
        "views": len(views_log),
        "stop_reason": log["result"]["stop_reason"],
        "coverage_observable": last["coverage_observable"],
        "surface_covered": last["surface_covered"],
        "occupied_voxels": last["occupied_voxels"],
        "seconds": round(seconds, 1),
        "cpu_seconds": round(cpu, 1),  # this process (the run is single-threaded here)
    }
    out.update(quality)
    recs = [v["registration"] for v in views_log if v["registration"] is not None]
    if recs:
        attempted = [r for r in recs if r["attempted"]]
        out["attempted"] = len(attempted)
        out["failed"] = sum(1 for r in attempted if not r["success"])
        out["failure_share"] = out["failed"] / len(attempted) if attempted else None
        out["final_position_error"] = recs[-1]["position_error"]
        out["final_angle_error"] = recs[-1]["angle_error"]
        out["max_position_error"] = max(r["position_error"] for r in recs)
        out["mean_matches"] = statistics.fmean(r["matches"] for r in attempted) if attempted else 0
        out["mean_inliers"] = statistics.fmean(r["inliers"] for r in attempted) if attempted else 0
        out["false_inliers"] = sum(r["false_inliers"] for r in attempted)
        # The feature path's counts (0 with synthetic landmarks) and the registration stage's
        # own wall time per view (timings.views[].registration).
        for key in ("keypoints", "stereo_features", "map_features", "false_matches"):
            out[f"mean_{key}"] = statistics.fmean(r[key] for r in attempted) if attempted else 0
        out["registration_seconds_per_view"] = statistics.fmean(
            t["registration"] for t in log["timings"]["views"]
        )
        out["landmarks_visible_mean"] = statistics.fmean(v["landmarks_visible"] for v in views_log)
    else:
        out.update(attempted=0, failed=0, failure_share=None, final_position_error=0.0)
        out["final_angle_error"] = 0.0
        out["max_position_error"] = 0.0
        out["landmarks_visible_mean"] = statistics.fmean(v["landmarks_visible"] for v in views_log)
    return out


def _quality(config, out: Path, log) -> dict:
    """ModelQuality (registration/model_quality.h) of the run's final grid against the ground
    truth: the last view's grid file read back on the session's lattice."""
    from humanoid_nbv import config as cfg
    from humanoid_nbv import grid, registration

    session = cfg.build_session(config)
    lo = np.asarray(session.grid_origin)
    hi = lo + session.grid_resolution * np.asarray(session.grid_dims)
    g = grid.OccupancyGrid.load(str(out / log["views"][-1]["files"]["grid"]), lo, hi)
    q = registration.model_quality(session.ground_truth, g.snapshot())
    return {
        "surface_occupied": q.surface_occupied,
        "occupied_off_surface": q.occupied_off_surface,
        "occupied_far_from_surface": q.occupied_far_from_surface,
    }


def _task(args: tuple) -> dict:
    name, scene, seed, views, reg, nbv = args
    row = run_one(scene, seed, views, reg, nbv)
    row["config"] = name
    return row


def _mean(rows: list[dict], key: str):
    vals = [r[key] for r in rows if r.get(key) is not None]
    return statistics.fmean(vals) if vals else None


def table(rows: list[dict], group: tuple[str, ...]) -> list[dict]:
    out = []
    keys = []
    for r in rows:
        k = tuple(json.dumps(r[g], sort_keys=True) for g in group)
        if k not in keys:
            keys.append(k)
    for k in keys:
        part = [r for r in rows if tuple(json.dumps(r[g], sort_keys=True) for g in group) == k]
        t = {g: part[0][g] for g in group}
        t["runs"] = len(part)
        for key in (
            "views",
            "coverage_observable",
            "surface_occupied",
            "occupied_off_surface",
            "occupied_far_from_surface",
            "final_position_error",
            "final_angle_error",
            "max_position_error",
            "failure_share",
            "mean_matches",
            "mean_inliers",
            "mean_keypoints",
            "mean_stereo_features",
            "mean_map_features",
            "mean_false_matches",
            "registration_seconds_per_view",
            "cpu_seconds",
            "landmarks_visible_mean",
        ):
            v = _mean(part, key)
            t[key] = None if v is None else round(v, 4)
        t["failed_of_attempted"] = [
            sum(r["failed"] for r in part),
            sum(r["attempted"] for r in part),
        ]
        t["false_inliers"] = sum(r.get("false_inliers", 0) for r in part)
        out.append(t)
    return out


def markdown(rows: list[dict], cols: list[str]) -> str:
    lines = ["| " + " | ".join(cols) + " |", "|" + " --- |" * len(cols)]
    for r in rows:
        cells = []
        for c in cols:
            v = r.get(c)
            cells.append(f"{v:.3f}" if isinstance(v, float) else str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main() -> None:
    from humanoid_nbv._durable import write_text_durably

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", nargs="+", default=["house", "sculpture"])
    ap.add_argument("--seeds", nargs="+", type=int, default=[1, 2, 3])
    ap.add_argument("--views", type=int, default=15)
    ap.add_argument("--configs", nargs="+", default=list(CONFIGS))
    ap.add_argument("--sweep-scene", default="sculpture")
    ap.add_argument("--sweep-seeds", nargs="+", type=int, default=[1])
    ap.add_argument("--sweep-lambda", nargs="*", type=float, default=[0.0, 10.0, 100.0, 1000.0])
    ap.add_argument("--sweep-nlm", nargs="*", type=float, default=[1.0, 3.0, 10.0])
    ap.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="registration fields set in every configuration with drift (e.g. "
        "drift_yaw_per_metre=0.002)",
    )
    ap.add_argument("--processes", type=int, default=1)
    ap.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "registration.json"))
    a = ap.parse_args()
    os.environ.setdefault("LP_NUM_THREADS", "0")

    overrides = {k: json.loads(v) for k, v in (item.split("=", 1) for item in a.set)}
    configs = {n: ({**reg, **overrides} if reg else reg, nbv) for n, (reg, nbv) in CONFIGS.items()}
    tasks = [
        (n, s, seed, a.views, *configs[n]) for s in a.scenes for n in a.configs for seed in a.seeds
    ]
    reg = configs["drift_registration"][0]
    # λl at the default Nlm_min (3), then Nlm_min at the default λl (100).
    points = [(lam, 3.0) for lam in a.sweep_lambda]
    points += [(100.0, nlm) for nlm in a.sweep_nlm if (100.0, nlm) not in points]
    sweep = [
        ("sweep", a.sweep_scene, seed, a.views, reg, {"lambda_l": lam, "nlm_min": nlm})
        for lam, nlm in points
        for seed in a.sweep_seeds
    ]
    t0 = time.perf_counter()
    with cf.ProcessPoolExecutor(max_workers=a.processes) as pool:
        rows = list(pool.map(_task, tasks + sweep))
    main_rows = [r for r in rows if r["config"] != "sweep"]
    sweep_rows = [r for r in rows if r["config"] == "sweep"]
    result = {
        "benchmark": "registration",
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds"),
        "load_average": os.getloadavg(),
        "views": a.views,
        "registration_overrides": overrides,
        "seconds": round(time.perf_counter() - t0, 1),
        "table": table(main_rows, ("scene", "config")),
        "sweep": table(sweep_rows, ("scene", "nbv")),
        "runs": rows,
    }
    write_text_durably(a.out, json.dumps(result, indent=1) + "\n")
    cols = [
        "scene",
        "config",
        "runs",
        "views",
        "coverage_observable",
        "surface_occupied",
        "occupied_off_surface",
        "occupied_far_from_surface",
        "final_position_error",
        "max_position_error",
        "failed_of_attempted",
        "mean_matches",
        "mean_inliers",
        "false_inliers",
        "registration_seconds_per_view",
    ]
    print(markdown(result["table"], cols))
    print()
    print(
        markdown(
            result["sweep"],
            [
                "nbv",
                "runs",
                "views",
                "coverage_observable",
                "occupied_far_from_surface",
                "final_position_error",
                "failed_of_attempted",
                "mean_matches",
                "mean_inliers",
            ],
        )
    )
    print(f"\n{result['seconds']} s, load {result['load_average']}")


if __name__ == "__main__":
    main()
