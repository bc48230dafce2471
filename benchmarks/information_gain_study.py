"""Objectives × scenes × seeds with the humanoid's constraints on (issue 16): the paper's N_uv
and the eight information-gain metrics as f_e's unknown term, each run a whole modeling loop
(NBV search + the HRP-2-like robot's posture generator + carving) through
``studies.compare_planners`` (planner "nbv", its ``criteria`` dimension, the entropy task
``humanoid_nbv.gain_study.entropy_task``).

    PYTHONPATH=build/test/python .venv/bin/python benchmarks/information_gain_study.py \
        [--scenes house sculpture bust] [--seeds 3] [--objectives ...] [--workers 2] \
        [--cache DIR] [--no-write]

Runs are cached per run in --cache (default runs/information_gain_study_cache, ignored by
git): split a study into invocations of a few scenes or objectives each, then run it
whole once more to write benchmarks/results/information_gain_study.json (every run: coverage
and map entropy after each view) and information_gain_study.png (coverage against views per
objective and scene, mean over seeds).

λn per metric (gain_study.calibrate_lambda_n): mean N_uv / mean metric over 60 poses around
the house after its first view, at the runs' render size, so that −λn·gain is of N_uv's size
against the same penalty weights. Outcomes per run: views to 50 / 90 % of the observable
surface (None when not reached within the view budget), final coverage, and the entropy
reduction per view (ΔH / views sensed, H the map entropy, also as a fraction of the initial
N·ln 2).
"""

from __future__ import annotations

import argparse
import json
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
#: Views at most per scene (the runs stop at 90 % of the observable surface before that).
MAX_VIEWS = {"house": 70, "sculpture": 15, "bust": 20, "figure": 20, "small": 20}

#: Every run: the default modeling loop (the robot's camera height range fitted, the default
#: start pattern with the ring of starts, the posture generator, forbidden poses) except 48×36
#: renders (the gain counters cost ~10× a GL count), 2 restarts of at most 60 evaluations,
#: no gain-based stop (a metric's value is no N_uv: every objective runs to 90 % or the view
#: budget), a coarse observable lattice, no NBV worker pool (runs go side by side).
OPTIONS: dict[str, Any] = {
    "modeling": {
        "stop_at_coverage_target": True,
        "min_expected_gain": 0.0,
        "min_gain_fraction": 0.0,
        "backend": "auto",
        "render_width": 48,
        "render_height": 36,
        "workers": 1,
    },
    "posture": {"time_limit": 60.0},
    "observable": {"position_spacing": 1.0, "heights": 2, "reach": 3.0, "points_per_voxel": 1},
}
PARAMETERS: dict[str, Any] = {"max_restarts": 2, "max_evaluations_per_run": 60}


def scene_sections(name: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """(options, parameters) of a scene: OPTIONS / PARAMETERS, and for the house its preset
    (inner ring of starts, d_min for the door, no frustum test, no framing starts)."""
    from humanoid_nbv import config

    options = json.loads(json.dumps(OPTIONS))
    parameters = dict(PARAMETERS)
    if name in config.preset_names():
        preset = config.load_preset(name)
        options["modeling"].update(preset.get("modeling", {}))
        parameters.update(preset.get("nbv", {}))
    return options, parameters


def cached_seeds(
    name: str, seeds: list[int], objectives: list[str], lambdas: dict[str, float], cache: str
) -> dict[str, list[int]]:
    """Per objective, the seeds whose run on scene `name` is in `cache` (the keys
    compare_planners' sweep computes for them)."""
    from humanoid_nbv import gain_study, studies

    options, parameters = scene_sections(name)
    budget = MAX_VIEWS.get(name, 40)
    options["modeling"].update(planner="nbv", max_views=budget, coverage_target=0.9)
    found: dict[str, list[int]] = {}
    for c in objectives:
        nbv = {**parameters, "criterion": c, "lambda_n": lambdas[c]}
        done = [
            s
            for s in seeds
            if (
                Path(cache)
                / f"{studies.task_key(gain_study.entropy_task, nbv, name, s, options)}.json"
            ).is_file()
        ]
        if done:
            found[c] = done
    return found


def summarise(table: Any) -> list[dict[str, Any]]:
    """One row per (scene, criterion): views to 50 / 90 % per seed, coverage after the last
    view, entropy reduction per view sensed (as a fraction of the initial entropy)."""
    rows = []
    for (scene, criterion), part in table.groupby(["scene", "criterion"], sort=False):
        to50, to90, final, dh, views = [], [], [], [], []
        for _, run in part.groupby("seed"):
            run = run.sort_values("views")
            sensed = run[run["sensed"]]
            cov = sensed["coverage"].to_numpy()
            to50.append(next((i + 1 for i, c in enumerate(cov) if c >= 0.5), None))
            to90.append(next((i + 1 for i, c in enumerate(cov) if c >= 0.9), None))
            final.append(float(cov[-1]) if len(cov) else 0.0)
            h0, h1 = float(run["initial_entropy"].iloc[0]), float(sensed["entropy"].iloc[-1])
            dh.append((h0 - h1) / h0 / max(1, len(cov)))
            views.append(len(cov))
        rows.append(
            {
                "scene": scene,
                "criterion": criterion,
                "lambda_n": float(part["lambda_n"].iloc[0]),
                "views_to_50": to50,
                "views_to_90": to90,
                "views": views,
                "final_coverage_mean": float(np.mean(final)),
                "entropy_reduction_per_view_mean": float(np.mean(dh)),
                "stop_reasons": sorted(set(part["stop_reason"])),
            }
        )
    return rows


def plot(table: Any, path: Path) -> None:
    from humanoid_nbv._durable import write_bytes_durably
    from matplotlib.figure import Figure

    scenes = list(dict.fromkeys(table["scene"]))
    fig = Figure(figsize=(5 * len(scenes), 4))
    for n, name in enumerate(scenes):
        ax = fig.add_subplot(1, len(scenes), n + 1)
        for objective in OBJECTIVES:
            rows = table[(table["scene"] == name) & (table["criterion"] == objective)]
            if rows.empty:
                continue
            mean = rows.groupby("views")["coverage"].mean()
            paper = objective == "unknown_voxels"
            ax.plot(
                mean.index,
                mean.to_numpy(),
                color="k" if paper else f"C{OBJECTIVES.index(objective) - 1}",  # one per objective
                lw=2 if paper else 1,
                label="N_uv (the paper)" if paper else objective,
            )
        ax.axhline(0.9, color="grey", lw=0.5)
        ax.set_title(f"{name} (mean of seeds)")
        ax.set_xlabel("views")
        ax.set_ylabel("observable surface covered")
        ax.set_ylim(0, 1)
        ax.legend(fontsize=6)
    fig.tight_layout()
    import io

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=100)
    write_bytes_durably(path, buffer.getvalue())


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenes", nargs="+", default=["house", "sculpture", "bust"])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--objectives", nargs="+", default=OBJECTIVES)
    parser.add_argument("--workers", type=int, default=2, help="runs side by side")
    parser.add_argument("--cache", default=str(ROOT / "runs/information_gain_study_cache"))
    parser.add_argument("--no-write", action="store_true", help="run (cache) only")
    parser.add_argument(
        "--cached-only",
        action="store_true",
        help="per scene and objective, only the seeds whose runs are in the cache (run nothing)",
    )
    args = parser.parse_args()
    import pandas as pd
    from humanoid_nbv import gain_study, studies
    from humanoid_nbv._durable import write_text_durably

    t0 = time.perf_counter()
    lambdas = gain_study.calibrate_lambda_n(
        args.objectives,
        render_width=OPTIONS["modeling"]["render_width"],
        render_height=OPTIONS["modeling"]["render_height"],
    )
    seeds = list(range(1, args.seeds + 1))
    tables = []
    with studies.default_executor(args.workers) as pool:
        for name in args.scenes:
            options, parameters = scene_sections(name)
            # Runs: every objective on every seed, or (cached-only) each objective on the
            # seeds already in the cache.
            plan = {tuple(seeds): list(args.objectives)}
            if args.cached_only:
                plan = {}
                for c, done in cached_seeds(
                    name, seeds, args.objectives, lambdas, args.cache
                ).items():
                    plan.setdefault(tuple(done), []).append(c)
            for run_seeds, objectives in plan.items():
                tables.append(
                    studies.compare_planners(
                        [name],
                        ["nbv"],
                        list(run_seeds),
                        options,
                        parameters=parameters,
                        max_views=MAX_VIEWS.get(name, 40),
                        executor=pool,
                        cache_dir=args.cache,
                        progress=False,
                        criteria={c: lambdas[c] for c in objectives},
                        coverage_target=0.9,
                        task=gain_study.entropy_task,
                    )
                )
            print(f"{name}: done at {time.perf_counter() - t0:.0f} s", flush=True)
    table = pd.concat(tables, ignore_index=True)
    summary = summarise(table)
    for row in summary:
        print(
            f"{row['scene']:>10} {row['criterion']:>18} to50={row['views_to_50']} "
            f"to90={row['views_to_90']} cov={row['final_coverage_mean']:.3f} "
            f"dH/view={100 * row['entropy_reduction_per_view_mean']:.2f}% {row['stop_reasons']}"
        )
    if args.no_write:
        return
    results = ROOT / "benchmarks" / "results"
    record = {
        "benchmark": "information_gain_study",
        "lambda_n": lambdas,
        "parameters": PARAMETERS,
        "options": OPTIONS,
        "max_views": MAX_VIEWS,
        "seeds": seeds,
        "wall_seconds_this_invocation": round(time.perf_counter() - t0, 1),
        "summary": summary,
        "rows": json.loads(table.to_json(orient="records")),
    }
    write_text_durably(results / "information_gain_study.json", json.dumps(record, indent=1))
    plot(table, results / "information_gain_study.png")
    print(f"wrote {results / 'information_gain_study.json'}")


if __name__ == "__main__":
    from humanoid_nbv import render

    render.use_single_threaded_llvmpipe()  # the per-core figures of BENCHMARKS.md
    main()
