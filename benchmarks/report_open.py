"""Benchmark of the run report (issue 19): size of report.html and the time it takes to open.

Writes RUN/report.html (humanoid_nbv.viz.write_report; timed), then opens it REPEATS times in
headless Chromium (software WebGL, SwiftShader, as on a machine without a GPU; a fresh profile
each time, every network request sent to a dead proxy) and reads what the page itself records
on <body>: data-ready-ms, the milliseconds from navigation start until the 3-D view, the slider
and the coverage curve are drawn (performance.now() when plotly's promises resolve), and the
stages before it (data-timing: script start = plotly.js parsed, voxel data decoded, meshes
built, 3-D scene plotted, coverage plotted). With --baseline OTHER_RUN the same is measured for
another run, interleaved, so that the two compare under the same load (e.g. the small scene:
what plotly and SwiftShader cost without the house's voxels).

    .venv/bin/python benchmarks/report_open.py runs/house [--baseline runs/small] [--repeats 5]

Results: benchmarks/results/report_open.json.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from humanoid_nbv._durable import write_text_durably

ROOT = Path(__file__).resolve().parents[1]


def _chromium() -> str:
    for name in ("chromium-headless-shell", "chromium"):
        if shutil.which(name):
            return shutil.which(name)
    sys.exit("no chromium-headless-shell or chromium on PATH (scripts/setup.sh installs it)")


def open_once(page: Path) -> dict:
    with tempfile.TemporaryDirectory() as profile:
        t0 = time.perf_counter()
        done = subprocess.run(
            [
                _chromium(),
                "--headless",
                "--no-sandbox",
                f"--user-data-dir={profile}",
                "--use-angle=swiftshader",
                "--enable-unsafe-swiftshader",
                "--proxy-server=127.0.0.1:9",
                "--window-size=1200,1400",
                "--dump-dom",
                page.resolve().as_uri(),
            ],
            capture_output=True,
            text=True,
            timeout=300,
        )
        wall = time.perf_counter() - t0
    body = re.search(r"<body[^>]*>", done.stdout)
    attrs = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', body.group(0) if body else ""))
    if attrs.get("rendered") != "1":
        raise RuntimeError(f"{page} did not render: {done.stderr[-1000:]}")
    marks = dict(pair.split("=") for pair in attrs.get("timing", "").split())
    return {
        "ready_ms": int(attrs["ready-ms"]),
        "marks_ms": {k: int(v) for k, v in marks.items()},
        "chromium_wall_s": round(wall, 2),
    }


def measure(run: Path) -> dict:
    from humanoid_nbv.viz import interactive, run_files, write_report

    t0 = time.perf_counter()
    page = write_report(run)
    write_s = time.perf_counter() - t0
    loaded = run_files.load_run(run)
    return {
        "run": str(run),
        "views": len(loaded.views),
        "dims": [int(x) for x in loaded.dims],
        "final_faces": interactive.face_counts(loaded.states(-1)),
        "report_bytes": page.stat().st_size,
        "report_mb": round(page.stat().st_size / 1e6, 2),
        "write_seconds": round(write_s, 2),
        "page": page,
        "opens": [],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run", nargs="?", default=str(ROOT / "runs" / "house"))
    parser.add_argument("--baseline", default=None, help="another run folder, measured alike")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--out", default=str(ROOT / "benchmarks" / "results" / "report_open.json"))
    args = parser.parse_args()
    runs = [measure(Path(args.run))]
    if args.baseline:
        runs.append(measure(Path(args.baseline)))
    load = [os.getloadavg()[0]]
    for _ in range(args.repeats):
        for r in runs:
            r["opens"].append(open_once(r["page"]))
            load.append(os.getloadavg()[0])
    for r in runs:
        ready = [o["ready_ms"] for o in r["opens"]]
        r["ready_ms_median"] = statistics.median(ready)
        r["ready_ms_min"], r["ready_ms_max"] = min(ready), max(ready)
        r["page"] = str(r["page"])
    result = {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M"),
        "machine": f"{os.uname().machine}, {os.cpu_count()} cores (shared)",
        "browser": subprocess.run(
            [_chromium(), "--version"], capture_output=True, text=True
        ).stdout.strip(),
        "load_average_1min": {"min": min(load), "max": max(load)},
        "runs": runs,
    }
    write_text_durably(args.out, json.dumps(result, indent=1) + "\n")
    for r in runs:
        print(
            f"{r['run']}: {r['report_mb']} MB, written in {r['write_seconds']} s, open "
            f"{r['ready_ms_median']} ms median ({r['ready_ms_min']}-{r['ready_ms_max']}) "
            f"over {len(r['opens'])}"
        )
    print(f"load average {min(load):.1f}-{max(load):.1f}; wrote {args.out}")


if __name__ == "__main__":
    main()
