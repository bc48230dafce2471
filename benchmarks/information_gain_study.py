"""Objectives × scenes × seeds with the humanoid's constraints on (issue 16): the paper's N_uv
and the eight information-gain metrics as f_e's unknown term, each run a whole modeling loop
(NBV search + posture generator + carving) through ``studies.sweep`` with the task below.

    PYTHONPATH=build/test/python .venv/bin/python benchmarks/information_gain_study.py \
        [--scenes house sculpture small] [--seeds 3] [--max-views 8] [--workers 2]

Writes benchmarks/results/information_gain_study.json (every run: coverage and map entropy
after each view) and benchmarks/results/information_gain_study.png (coverage against views per
objective and scene, mean over seeds).

λn per metric: the metrics' scales differ by orders of magnitude, so each gets
λn = mean N_uv / mean metric over the same 60 poses around the house after its first view
(the carved house, the runs' render size): the term −λn·gain is then of N_uv's size against the same
penalty weights. Outcomes per run: views to 50 / 70 / 90 % of the observable surface (None when
not reached within the view budget), final coverage, and the entropy reduction per view
(ΔH / views, H = Σ over the ROI of each voxel's binary entropy from its log-odds, in nats;
also as a fraction of the initial N·ln 2).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
OBJECTIVES = [
    "unknown_voxels",
    "occlusion_aware",
    "unobserved_voxel",
    "rear_side_voxel",
    "rear_side_entropy",
    "proximity_count",
    "average_entropy",
    "vasquez_gomez",
    "kriegel",
]

#: The runs' configuration besides the objective: small view budgets, 48×36 renders, the 5 NBV
#: starts of the default pattern (no ring or centre starts) of 40 evaluations without
#: restarts, the camera height range fixed to the robot's reach at every pitch (1.0–1.3 m), a
#: coarse observable lattice.
OPTIONS: dict[str, Any] = {
    "modeling": {
        "coverage_target": 0.9,
        "stop_at_coverage_target": True,
        "min_expected_gain": 0.0,
        "min_gain_fraction": 0.0,
        "backend": "auto",
        "render_width": 48,
        "render_height": 36,
        "ring_starts": 0,
        "framing_starts": 0,
        "centre_starts": 0,
        "fit_camera_height_to_robot": False,
    },
    "posture": {"time_limit": 60.0},
    "observable": {"position_spacing": 1.0, "heights": 2, "reach": 3.0, "points_per_voxel": 1},
}
PARAMETERS: dict[str, Any] = {"z_max": 1.3, "max_restarts": 0, "max_evaluations_per_run": 40}


def _entropy(grid: Any) -> float:
    p = grid.snapshot().probabilities.astype(np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = -(p * np.log(p) + (1 - p) * np.log1p(-p))
    return float(np.nansum(h))


def gain_task(
    parameters: dict[str, Any], scene: str, seed: int, options: dict[str, Any] | None = None
) -> dict[str, Any]:
    """One modeling run stepped view by view (studies.sweep's task signature): coverage of the
    observable surface and map entropy after each view."""
    from humanoid_nbv import modeling, studies

    config = studies.task_config(parameters, scene, seed, options)  # as studies.run_task
    session = modeling.build_session(config)
    mask, _ = modeling.observable_mask(session, config.to_dict()["observable"])
    session.set_observable_mask(mask)
    h0 = _entropy(session.grid)
    coverage, entropy, failures = [], [], 0
    t0 = time.perf_counter()
    while not session.finished:
        record = session.step()
        coverage.append(float(record.coverage_observable))
        entropy.append(_entropy(session.grid))
        failures += int(getattr(record, "posture_failures", 0) or 0)
    seconds = time.perf_counter() - t0

    def views_to(level: float) -> int | None:
        return next((i + 1 for i, c in enumerate(coverage) if c >= level), None)

    views = len(coverage)
    return {
        "views": views,
        "views_to_50": views_to(0.5),
        "views_to_70": views_to(0.7),
        "views_to_90": views_to(0.9),
        "final_coverage": coverage[-1] if coverage else 0.0,
        "entropy_reduction_per_view": (h0 - entropy[-1]) / views if views else 0.0,
        "entropy_reduction_fraction": (h0 - entropy[-1]) / h0 if h0 > 0 else 0.0,
        "stop_reason": str(session.stop_reason),
        "seconds": seconds,
        "coverage_curve": coverage,
        "entropy_curve": [h0, *entropy],
    }


def calibrate(objectives: list[str]) -> dict[str, float]:
    """λn per objective: mean N_uv / mean metric over 60 poses around the carved house, at the
    runs' render size."""
    from humanoid_nbv import core, grid, render, scene, sensor

    house = scene.builtin_scene("house")
    camera = sensor.StereoCamera.hrp2_default()
    g = grid.OccupancyGrid.for_scene(house, resolution=0.1, margin=0.5)
    view = core.CameraPose([0.0, -9.0, 1.3], [0.0, -0.05, math.pi / 2])
    g.carve(sensor.StereoSensor(house, camera).capture(view))
    snap = g.snapshot()
    m = OPTIONS["modeling"]
    options = render.RenderOptions(
        width=m["render_width"], height=m["render_height"], far_plane=camera.max_range
    )
    counter = render.make_gain_counter(
        "oa", "raycast", snap, [], camera.intrinsics, options, implementation="fast"
    )
    rng = np.random.default_rng(11)
    lo, hi = np.asarray(snap.origin), np.asarray(snap.upper_corner)
    mid = 0.5 * (lo + hi)
    sums = {name: 0.0 for name in objectives}
    for _ in range(60):
        a, d = rng.uniform(-math.pi, math.pi), rng.uniform(1.0, 7.0)
        half = 0.5 * (hi - lo)[:2]
        direction = np.array([math.cos(a), math.sin(a)])
        t = min(half[0] / max(1e-9, abs(direction[0])), half[1] / max(1e-9, abs(direction[1])))
        c = np.array([*(mid[:2] + (t + d) * direction), rng.uniform(1.0, 1.3)])
        yaw = math.atan2(mid[1] - c[1], mid[0] - c[0]) + rng.uniform(-0.25, 0.25)
        pose = core.CameraPose(c, [0.0, rng.uniform(-0.1, 0.3), yaw])
        gains = counter.gains(pose)
        sums["unknown_voxels"] += counter.count(pose).unknown_voxels
        for name in objectives[1:]:
            sums[name] += gains[name]
    return {
        name: (1.0 if name == "unknown_voxels" else sums["unknown_voxels"] / max(sums[name], 1e-12))
        for name in objectives
    }


def plot(table: Any, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    from humanoid_nbv.viz._mpl import save_png
    from matplotlib.figure import Figure

    scenes = list(dict.fromkeys(table["scene"]))
    fig = Figure(figsize=(5 * len(scenes), 4))
    for n, name in enumerate(scenes):
        ax = fig.add_subplot(1, len(scenes), n + 1)
        for objective in OBJECTIVES:
            rows = table[(table["scene"] == name) & (table["criterion"] == objective)]
            curves = [list(c) for c in rows["coverage_curve"] if c]
            if not curves:
                continue
            length = max(len(c) for c in curves)
            padded = np.array([c + [c[-1]] * (length - len(c)) for c in curves])
            style = "k-" if objective == "unknown_voxels" else "-"
            ax.plot(np.arange(1, length + 1), padded.mean(axis=0), style, label=objective)
        ax.axhline(0.9, color="grey", lw=0.5)
        ax.set_title(f"{name} (mean of seeds)")
        ax.set_xlabel("views")
        ax.set_ylabel("observable surface covered")
        ax.set_ylim(0, 1)
        if n == 0:
            ax.legend(fontsize=7)
    fig.tight_layout()
    save_png(fig, path, dpi=100)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenes", nargs="+", default=["house", "sculpture", "small"])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--max-views", type=int, default=8)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--cache", default=None, help="sweep cache folder (resumable)")
    args = parser.parse_args()
    from humanoid_nbv import studies

    t0 = time.perf_counter()
    lambdas = calibrate(OBJECTIVES)
    options = json.loads(json.dumps(OPTIONS))
    options["modeling"]["max_views"] = args.max_views
    sets = [{**PARAMETERS, "criterion": c, "lambda_n": lambdas[c]} for c in OBJECTIVES]
    with tempfile.TemporaryDirectory(prefix="hnbv_ig_") as scratch:
        os.environ.setdefault("HNBV_CACHE_DIR", scratch)
        with studies.default_executor(args.workers) as pool:
            table = studies.sweep(
                sets,
                args.scenes,
                list(range(1, args.seeds + 1)),
                options,
                executor=pool,
                cache_dir=args.cache,
                task=gain_task,
                progress=False,
                keep_curves=True,
            )
    results = ROOT / "benchmarks" / "results"
    rows = json.loads(table.drop(columns=["key"]).to_json(orient="records"))
    record = {
        "benchmark": "information_gain_study",
        "lambda_n": lambdas,
        "parameters": PARAMETERS,
        "options": options,
        "seeds": list(range(1, args.seeds + 1)),
        "wall_seconds": round(time.perf_counter() - t0, 1),
        "runs": rows,
    }
    out = results / "information_gain_study.json"
    from humanoid_nbv._durable import write_text_durably

    write_text_durably(out, json.dumps(record, indent=1))
    plot(table, results / "information_gain_study.png")
    summary = (
        table.groupby(["scene", "criterion"])[
            ["views_to_50", "views_to_70", "views_to_90", "final_coverage"]
        ]
        .mean()
        .join(table.groupby(["scene", "criterion"])["entropy_reduction_fraction"].mean())
    )
    print(summary.to_string())
    print(f"wrote {out}")


if __name__ == "__main__":
    from humanoid_nbv import render

    render.use_single_threaded_llvmpipe()  # the per-core figures of BENCHMARKS.md
    main()
