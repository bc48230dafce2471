"""Time of a 3×3 parameter sweep (λ_l × η) of modeling runs on the small scene, through a local
process pool and through a Dask LocalCluster, and of the same sweep read back from its cache.

    PYTHONPATH=build/dev/python .venv/bin/python benchmarks/studies_sweep.py [--workers 2]

Each run: at most 3 views, 32×24 ray-cast visibility renders, NEWUOA without restarts (60
evaluations per run), no posture. Writes benchmarks/results/studies_sweep.json.
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path

from humanoid_nbv import studies

ROOT = Path(__file__).resolve().parents[1]
OPTIONS = {"max_views": 3, "render_width": 32, "render_height": 24, "landmarks_per_view": 5}
PARAMETERS = {"max_restarts": 0, "max_evaluations_per_run": 60}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args()
    sets = studies.parameter_grid(lambda_l=[10.0, 100.0, 1000.0], eta=[0.0, 0.05, 1.0])
    sets = [{**PARAMETERS, **s} for s in sets]
    record: dict[str, object] = {"tasks": len(sets), "workers": args.workers, "options": OPTIONS}

    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        with studies.default_executor(args.workers) as pool:
            table = studies.sweep(sets, "small", [0], OPTIONS, executor=pool, cache_dir=cache,
                                  progress=False)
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
        with distributed.LocalCluster(
            n_workers=1, threads_per_worker=args.workers, processes=False, dashboard_address=None
        ) as cluster, distributed.Client(cluster) as client:
            t1 = time.perf_counter()
            studies.sweep(sets, "small", [0], OPTIONS, executor=client.get_executor(),
                          progress=False)
            record["dask_sweep_seconds"] = round(time.perf_counter() - t1, 2)
        record["dask_total_seconds"] = round(time.perf_counter() - t0, 2)
    record["final_coverage"] = [round(float(v), 4) for v in table["final_coverage"]]
    out = ROOT / "benchmarks" / "results" / "studies_sweep.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(record, indent=2) + "\n")
    print(json.dumps(record, indent=2))


if __name__ == "__main__":
    main()
