"""Planning quality (issue 13): every view planner of the modeling loop (nbv, ring, ring2,
random, oracle) on built-in scenes, a few seeds, observable coverage after each view — the
default CLI configuration otherwise (the same sensor, carving, posture generator and coverage
for every planner; studies.compare_planners). Writes benchmarks/results/planning_quality.json
(the table: coverage after 3/5/10/20 views, mean and min–max over the seeds, and views to
90 %) and a plot of coverage against views with seed bands.

    .venv/bin/python benchmarks/planning_quality.py [--scenes small bust ...] [--seeds 3]
        [--views 20] [--processes 2] [--out benchmarks/results/planning_quality.json]

Keep --processes ≤ 2 on a shared machine. The house scenes take minutes per run.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import datetime
import json
import multiprocessing as mp
import os
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECKPOINTS = (3, 5, 10, 20)


def table_of(frame, views: int) -> list[dict]:
    rows = []
    for (scene, planner), part in frame.groupby(["scene", "planner"], sort=False):
        row: dict = {"scene": scene, "planner": planner, "seeds": int(part["seed"].nunique())}
        for k in CHECKPOINTS:
            if k > views:
                continue
            cov = part[part["views"] == k]["coverage"]
            row[f"coverage_{k}"] = {
                "mean": round(float(cov.mean()), 4),
                "min": round(float(cov.min()), 4),
                "max": round(float(cov.max()), 4),
            }
        reached = []
        for _, run in part.groupby("seed"):
            hit = run[(run["coverage"] >= 0.9) & run["sensed"]]["views"]
            reached.append(int(hit.min()) if len(hit) else None)
        row["views_to_90"] = reached
        row["stop_reasons"] = sorted(set(part["stop_reason"].astype(str)))
        rows.append(row)
    return rows


def main() -> None:
    from humanoid_nbv import modeling, scene, studies, viz

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenes", nargs="+", default=scene.builtin_scene_names())
    ap.add_argument("--planners", nargs="+", default=modeling.view_planner_names())
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--views", type=int, default=20)
    ap.add_argument("--processes", type=int, default=2)
    ap.add_argument("--out", default=str(ROOT / "benchmarks/results/planning_quality.json"))
    ap.add_argument("--cache-dir", default=None, help="task cache (resume an interrupted run)")
    ap.add_argument(
        "--options", default=None, help='JSON run options, e.g. \'{"modeling": {"workers": 1}}\''
    )
    ap.add_argument(
        "--parameters", default=None, help='JSON NBV parameters, e.g. \'{"method": "bobyqa"}\''
    )
    args = ap.parse_args()
    t0 = time.time()
    load = os.getloadavg()
    with cf.ProcessPoolExecutor(args.processes, mp_context=mp.get_context("spawn")) as pool:
        frame = studies.compare_planners(
            args.scenes,
            args.planners,
            seeds=args.seeds,
            max_views=args.views,
            options=json.loads(args.options) if args.options else None,
            parameters=json.loads(args.parameters) if args.parameters else None,
            executor=pool,
            cache_dir=args.cache_dir,
        )
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    record = {
        "benchmark": "planning_quality",
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M"),
        "loadavg_at_start": [round(x, 2) for x in load],
        "seconds": round(time.time() - t0, 1),
        "scenes": args.scenes,
        "planners": args.planners,
        "seeds": args.seeds,
        "views": args.views,
        "options": json.loads(args.options) if args.options else {},
        "parameters": json.loads(args.parameters) if args.parameters else {},
        "table": table_of(frame, args.views),
        "curves": {
            f"{s}/{p}/{seed}": part.sort_values("views")["coverage"].round(4).tolist()
            for (s, p, seed), part in frame.groupby(["scene", "planner", "seed"], sort=False)
        },
    }
    from humanoid_nbv._durable import write_text_durably

    write_text_durably(out, json.dumps(record, indent=1))
    viz.plot_planner_comparison(frame, out.with_suffix(".png"))
    for row in record["table"]:
        cells = " ".join(
            f"{k}:{row[f'coverage_{k}']['mean']:.3f}" for k in CHECKPOINTS if f"coverage_{k}" in row
        )
        print(f"{row['scene']:>15} {row['planner']:>7} {cells} to90={row['views_to_90']}")
    print(f"wrote {out} ({record['seconds']} s)")


if __name__ == "__main__":
    main()
