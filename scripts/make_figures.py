"""Draws the README's pictures of the paper's Fig. 2 and Fig. 3 with the project's own code.

    .venv/bin/python scripts/make_figures.py [--step 1.0] [--half 15] [--processes 2]

Fig. 2: the sculpture (3 m high) carved once by the HRP-2 stereo camera from (-6, 0, 1.3) m, and
f_e with its terms over XY at a camera height of 1.3 m over the paper's extent (±15 m; spacing
1 m by default, the paper's is 0.1 m), the stereo camera's range (10 m) applied as the render
far plane as in the modeling loop, the best orientation per position found by NEWUOA
(humanoid_nbv.paper.fig2_pair: exact ray-cast counter); the star marks the lowest f_e, the
circle the lowest f_e without the landmark term (λl = 0).
Fig. 3: the same landscape before and after a forbidden pose (eq. 12) is added: the pose found
initially at (4, 4) m, δ = 1, with the converged per-position search of
humanoid_nbv.studies.fig3_study (f_e after ≥ before at every position). Writes
docs/images/fig2_landscape.png and docs/images/fig3_forbidden_pose.png and the timings to
benchmarks/results/figures.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

from humanoid_nbv import paper
from humanoid_nbv._durable import write_text_durably

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--half", type=float, default=15.0, help="XY range ±half, m")
    parser.add_argument("--step", type=float, default=1.0, help="XY spacing, m")
    parser.add_argument("--height", type=float, default=1.3, help="camera height, m")
    parser.add_argument("--width", type=int, default=80, help="render width, px")
    parser.add_argument("--processes", type=int, default=2)
    parser.add_argument("--delta", type=float, default=1.0, help="δ of eq. 12 (Fig. 3), 1/(m+rad)")
    parser.add_argument(
        "--cache",
        type=Path,
        default=None,
        help="folder of pickled landscapes to reuse (written when missing)",
    )
    parser.add_argument("--out", type=Path, default=ROOT / "docs" / "images")
    parser.add_argument("--results", type=Path, default=ROOT / "benchmarks" / "results")
    args = parser.parse_args()

    config = paper.ReproduceConfig(
        half=args.half,
        step=args.step,
        height=args.height,
        render_width=args.width,
        delta=args.delta,
    )
    setup = config.setup()
    xs = ys = config.axis()
    args.out.mkdir(parents=True, exist_ok=True)
    args.results.mkdir(parents=True, exist_ok=True)
    # The same code draws the report's figures (humanoid_nbv.paper.draw_figures).
    figures = paper.draw_figures(config, args.out, cache=args.cache, processes=args.processes)
    fig2, study = figures.fig2, figures.fig3
    t_fig2, t_fig3 = figures.fig2_seconds, figures.fig3_seconds

    record = {
        "positions": len(xs) * len(ys),
        "grid": f"{len(xs)}x{len(ys)} at {args.step} m over ±{args.half} m, z = {args.height} m",
        "render": f"{setup.render_width}x{setup.render_height} px, raycast, far plane 10 m",
        "processes": args.processes,
        "fig2_two_landscapes_seconds": round(t_fig2, 2),
        "fig2_evaluations": fig2["evaluations"],
        "fig2_lowest_f_e": fig2["with"],
        "fig2_lowest_f_e_without_landmark_term": fig2["without"],
        "delta": args.delta,
        "fig3_study_seconds": round(t_fig3, 2),
        "fig3_evaluations": int(study.evaluations),
        "fig3_rounds": study.rounds,
        "fig3_violations": study.violations,
        "fig3_independent_violations": study.independent_violations,
        "fig3_independent_worst": study.independent_worst,
        "forbidden_pose": [round(float(v), 4) for v in study.forbidden],
        "machine": f"{platform.machine()}, {os.cpu_count()} cores (shared)",
        "load_average_1_5_15_min_at_end": [round(v, 1) for v in os.getloadavg()],
        "date_utc": time.strftime("%Y-%m-%d %H:%M", time.gmtime()),
    }
    if figures.read_from_cache:
        record["read_from_cache"] = sorted(figures.read_from_cache)
        print(f"not writing timings: {sorted(figures.read_from_cache)} came from {args.cache}")
    else:
        write_text_durably(args.results / "figures.json", json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
