"""Benchmark of issue 20: the house main job with 1, 2, ... NBV worker processes, in one run.

Runs ``python -m humanoid_nbv model --scene house --preset house --workers N`` (pictures
included, as scripts/run.sh) for each N given, one after the other in this invocation, with
the same warm observable cache (filled first by a one-view run), and writes
benchmarks/results/parallel_nbv.json: per worker count the wall and CPU time of the whole job,
the NBV search's time per view (median, sum) and the other stages; whether every view (poses,
counts, postures: the run log without its timings) is identical to the first count's; the
load average before and after each run.

    .venv/bin/python benchmarks/parallel_nbv.py --workers 1 2 [--repeat 2] [--extra ARG ...]
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def untimed(value):
    """The run log's views without wall-clock entries (keys ending in "seconds")."""
    if isinstance(value, dict):
        return {k: untimed(v) for k, v in value.items() if not k.endswith("seconds")}
    if isinstance(value, list):
        return [untimed(v) for v in value]
    return value


def run_job(workers: int, out: Path, env: dict, extra: list[str]) -> dict:
    if out.exists():
        shutil.rmtree(out)
    cmd = [sys.executable, "-m", "humanoid_nbv", "model", "--scene", "house", "--preset", "house"]
    cmd += ["--workers", str(workers), "--out", str(out), "--quiet", *extra]
    load0 = os.getloadavg()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    load1 = os.getloadavg()
    log = json.loads((out / "run_log.json").read_text())
    views = log["timings"]["views"]
    nbv = [v["nbv"] for v in views]
    stages = ("sense", "carve", "landmarks", "snapshot", "nbv", "posture", "pictures")
    return {
        "workers": workers,
        "command": " ".join(["humanoid-nbv", *cmd[3:]]).replace(str(out), "OUT"),
        "load_average_1min_start_end": [round(load0[0], 2), round(load1[0], 2)],
        "wall_seconds": round(wall, 2),
        # Children's CPU: the job, its picture worker and its NBV workers (all waited for).
        "cpu_seconds": round(
            (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), 2
        ),
        "run_modeling_seconds": round(log["timings"]["total_seconds"], 2),
        "views": len(log["views"]),
        "coverage_observable": log["result"]["coverage_observable"],
        "nbv_evaluations": log["result"]["nbv_evaluations"],
        "nbv_seconds_per_view_median": round(statistics.median(nbv), 4),
        "nbv_seconds_sum": round(sum(nbv), 2),
        "stage_seconds_summed": {s: round(sum(v.get(s, 0.0) for v in views), 2) for s in stages},
        "backend": log["result"]["backend"],
        "_views": untimed(log["views"]),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=1, help="rounds over the worker counts")
    ap.add_argument("--result", type=Path, default=ROOT / "benchmarks/results/parallel_nbv.json")
    ap.add_argument("--extra", nargs="*", default=[], help="more `model` arguments")
    args = ap.parse_args()

    work = Path(tempfile.mkdtemp(prefix="parallel_nbv_"))
    env = dict(os.environ)
    env["HNBV_CACHE_DIR"] = str(work / "cache")
    # The observable cache, once, so that every timed run finds it warm.
    subprocess.run(
        [sys.executable, "-m", "humanoid_nbv", "model", "--scene", "house", "--preset", "house"]
        + ["--max-views", "1", "--no-pictures", "--quiet", "--out", str(work / "warm")],
        check=True,
        env=env,
    )
    runs = []
    for r in range(args.repeat):
        for w in args.workers:
            run = run_job(w, work / f"w{w}_{r}", env, list(args.extra))
            runs.append(run)
            print(
                f"workers {w}: {run['views']} views, {run['wall_seconds']:.1f} s wall "
                f"({run['cpu_seconds']:.1f} s CPU), NBV {run['nbv_seconds_per_view_median']:.3f} "
                f"s/view median ({run['nbv_seconds_sum']:.1f} s summed), load "
                f"{run['load_average_1min_start_end']}",
                flush=True,
            )
    reference = runs[0]["_views"]
    for run in runs:
        run["identical_views_to_first"] = run.pop("_views") == reference
    result = {
        "benchmark": "parallel_nbv",
        "date": datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="minutes"),
        "machine": f"{os.cpu_count()} cores",
        "observable_cache": "warm (filled by a one-view run first)",
        "runs": runs,
    }
    args.result.write_text(json.dumps(result, indent=1) + "\n")
    print("identical views:", all(r["identical_views_to_first"] for r in runs), "->", args.result)
    shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
