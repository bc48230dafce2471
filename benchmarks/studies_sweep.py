"""Time of a 3×3 parameter sweep (λ_l × η) of modeling-stage runs on the small scene, through a
local process pool and through a Dask LocalCluster (one worker process per core), and of the
same sweep read back from its cache.

    PYTHONPATH=build/rel/python .venv/bin/python benchmarks/studies_sweep.py [--workers 2]

Each task is studies.run_task with the package's quick preset (studies.QUICK_RUN_OPTIONS and
QUICK_RUN_PARAMETERS): one humanoid_nbv.modeling.run_modeling run without pictures, at most 4
views, 32×24 ray-cast visibility renders, 3 local NBV starts without restarts, a posture per
view, a coarse observable lattice (computed once, then read from a temporary HNBV_CACHE_DIR) —
the configuration tests/python/test_studies.py sweeps. Writes
benchmarks/results/studies_sweep.json.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from humanoid_nbv._durable import write_text_durably

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    # The observable-mask cache: set before any worker starts, so that they inherit it.
    with tempfile.TemporaryDirectory(prefix="hnbv_bench_cache_") as observable_cache:
        os.environ.setdefault("HNBV_CACHE_DIR", observable_cache)
        run(args)


def run(args: argparse.Namespace) -> None:
    from humanoid_nbv import studies

    OPTIONS, PARAMETERS = studies.QUICK_RUN_OPTIONS, studies.QUICK_RUN_PARAMETERS

    sets = studies.parameter_grid(lambda_l=[10.0, 100.0, 1000.0], eta=[0.0, 0.05, 1.0])
    sets = [{**PARAMETERS, **s} for s in sets]
    record: dict[str, object] = {
        "tasks": len(sets),
        "workers": args.workers,
        "parameters": PARAMETERS,
        "options": OPTIONS,
    }

    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        with studies.default_executor(args.workers) as pool:
            table = studies.sweep(
                sets, "small", [0], OPTIONS, executor=pool, cache_dir=cache, progress=False
            )
        record["process_pool_seconds"] = round(time.perf_counter() - t0, 2)
        record["task_seconds_mean"] = round(float(table["seconds"].mean()), 3)
        t0 = time.perf_counter()
        studies.sweep(sets, "small", [0], OPTIONS, cache_dir=cache, progress=False)
        record["cached_seconds"] = round(time.perf_counter() - t0, 3)
    try:
        import distributed
    except ImportError:
        distributed = None
    if distributed is not None:
        t0 = time.perf_counter()
        with (
            distributed.LocalCluster(
                n_workers=1,
                threads_per_worker=args.workers,
                processes=False,
                dashboard_address=None,
            ) as cluster,
            distributed.Client(cluster) as client,
        ):
            t1 = time.perf_counter()
            remote = studies.sweep(
                sets, "small", [0], OPTIONS, executor=client.get_executor(), progress=False
            )
            record["dask_sweep_seconds"] = round(time.perf_counter() - t1, 2)
        record["dask_total_seconds"] = round(time.perf_counter() - t0, 2)
        compare = [c for c in table.columns if c not in ("seconds", "cached")]
        record["dask_table_equal"] = bool(table[compare].equals(remote[compare]))
    record["views"] = [int(v) for v in table["views"]]
    record["final_coverage"] = [round(float(v), 4) for v in table["final_coverage"]]
    record["stop_reason"] = list(table["stop_reason"])
    out = ROOT / "benchmarks" / "results" / "studies_sweep.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    write_text_durably(out, json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
