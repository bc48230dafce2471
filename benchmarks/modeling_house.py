"""Benchmark of the main job (issue 7): the default house run, timed from outside.

Runs ``python -m humanoid_nbv model --scene house --out OUT`` in a child process (cold
observable cache unless --warm-cache), measures its wall and CPU time, and writes the figures
from its run log to benchmarks/results/modeling_house.json. With --images it also copies the
README's pictures (first, middle and last view, coverage plot, montage) to docs/images/.

    PYTHONPATH=build/rel/python .venv/bin/python benchmarks/modeling_house.py [--images]
"""

from __future__ import annotations

import argparse
import datetime
import io
import json
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from humanoid_nbv._durable import write_bytes_durably, write_text_durably

ROOT = Path(__file__).resolve().parents[1]


def _load_average() -> float:
    return os.getloadavg()[0]


def summarise(log: dict, wall: float, cpu: float, command: str, load: tuple) -> dict:
    views = log["views"]
    timings = log["timings"]
    stages = ("sense", "carve", "landmarks", "snapshot", "nbv", "posture", "pictures")
    summed = {s: round(sum(v.get(s, 0.0) for v in timings["views"]), 2) for s in stages}
    curve = [round(v["coverage_observable"], 4) for v in views]

    # The object's footprint: the ROI less its margin (x, y).
    g, margin = log["grid"], log["config"]["modeling"]["roi_margin"]
    lo = [g["origin"][a] + margin for a in (0, 1)]
    hi = [g["origin"][a] + g["dims"][a] * g["resolution"] - margin for a in (0, 1)]

    def inside(view: dict) -> bool:
        p = view["achieved"]["position"]
        return all(lo[a] < p[a] < hi[a] for a in (0, 1))

    def views_to(fraction: float) -> int | None:
        return next((i + 1 for i, c in enumerate(curve) if c >= fraction), None)

    return {
        "benchmark": "modeling_house",
        "date": datetime.date.today().isoformat(),
        "machine": f"{os.cpu_count()} cores, backend {log['result']['backend']}",
        "command": command,
        "load_average_start_end": [round(load[0], 2), round(load[1], 2)],
        "wall_seconds": round(wall, 1),
        "cpu_seconds": round(cpu, 1),
        "run_modeling_seconds": round(timings["total_seconds"], 2),
        "observable_seconds": round(timings["observable_seconds"], 2),
        "observable_cached": timings["observable_cached"],
        "camera_height_range": log["robot"].get("camera_height_range"),
        "result": log["result"],
        "ground_truth": {
            "surface_voxels": log["ground_truth"]["surface_voxels"],
            "observable_voxels": log["ground_truth"]["observable_voxels"],
        },
        "views_to_coverage": {f"{p}%": views_to(p / 100) for p in (50, 70, 80, 90)},
        "views_inside_object_footprint": sum(1 for v in views if inside(v)),
        "stage_seconds_summed": summed,
        "coverage_observable_per_view": curve,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=None, help="run folder (default: a temp folder)")
    ap.add_argument("--result", type=Path, default=ROOT / "benchmarks/results/modeling_house.json")
    ap.add_argument("--images", action="store_true", help="copy the README pictures")
    ap.add_argument("--warm-cache", action="store_true", help="keep the observable cache")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()

    out = args.out or Path(tempfile.mkdtemp(prefix="house_run_"))
    if out.exists():
        shutil.rmtree(out)
    env = dict(os.environ)
    if not args.warm_cache:
        env["HNBV_CACHE_DIR"] = tempfile.mkdtemp(prefix="hnbv_cache_")
    cmd = [sys.executable, "-m", "humanoid_nbv", "model", "--scene", "house", "--preset", "house"]
    cmd += ["--seed", str(args.seed), "--out", str(out), "--quiet"]
    load0 = _load_average()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, env=env)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    log = json.loads((out / "run_log.json").read_text())
    cache = "warm" if args.warm_cache else "cold"
    command = (
        f"humanoid-nbv model --scene house --preset house --seed {args.seed} --out OUT "
        f"({cache} cache)"
    )
    summary = summarise(log, wall, cpu, command, (load0, _load_average()))
    write_text_durably(args.result, json.dumps(summary, indent=1) + "\n")
    r = summary["result"]
    print(
        f"{r['views']} views, {wall:.1f} s wall ({cpu:.1f} s CPU), "
        f"{100 * r['coverage_observable']:.1f} % observable "
        f"({100 * r['coverage_all']:.1f} % all), {r['posture_failures']} posture failures, "
        f"stop {r['stop_reason']} -> {args.result}"
    )
    if args.images:
        images = ROOT / "docs/images"
        for old in images.glob("house_view_*.png"):
            old.unlink()
        n = len(log["views"])
        for i in sorted({0, n // 3, n - 1}):
            name = f"house_view_{i:02d}.png"
            write_bytes_durably(images / name, (out / f"views/view_{i:02d}.png").read_bytes())
        write_bytes_durably(images / "house_coverage.png", (out / "coverage.png").read_bytes())
        from PIL import Image  # matplotlib's dependency

        # The montage as JPEG: a fifth of the PNG's bytes in the repository.
        jpeg = io.BytesIO()
        Image.open(out / "montage.png").convert("RGB").save(jpeg, format="JPEG", quality=85)
        write_bytes_durably(images / "house_montage.jpg", jpeg.getvalue())
        print("pictures copied to", images)
    return 0


if __name__ == "__main__":
    sys.exit(main())
