"""ParallelCounter (2 worker processes) against one counter's count_batch, on the house after
one carving at 0.1 m, 160×120, 4000 poses 6–10 m around it (issue 4).

    PYTHONPATH=build/dev/python python benchmarks/render_parallel.py
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

import numpy as np
from humanoid_nbv import core, grid, render, scene, sensor
from humanoid_nbv._durable import write_text_durably


def main() -> None:
    house = scene.builtin_scene("house")
    camera = sensor.StereoCamera.hrp2_default()
    stereo = sensor.StereoSensor(house, camera)
    lo, hi = grid.OccupancyGrid.region_around(house)
    occupancy = grid.OccupancyGrid(lo, hi, 0.1)
    view = core.CameraPose([0, -9, 1.3], [0, -0.05, math.pi / 2])
    cloud = stereo.capture(view, 1)
    occupancy.carve(cloud)
    landmarks = grid.pick_landmarks(occupancy, cloud, view, camera.intrinsics, count=10, seed=1)
    snapshot = occupancy.snapshot()
    rng = np.random.default_rng(0)
    k = 4000
    a = rng.uniform(-np.pi, np.pi, k)
    d = rng.uniform(6, 10, k)
    poses = np.stack(
        [d * np.cos(a), d * np.sin(a), rng.uniform(0.8, 1.8, k), 0 * a, 0 * a - 0.1, a + np.pi], 1
    )
    counter = render.make_visibility_counter("gl", snapshot, landmarks, camera.intrinsics)
    t = time.perf_counter()
    one = counter.count_batch(poses)
    single = k / (time.perf_counter() - t)
    with render.ParallelCounter(snapshot, landmarks, camera.intrinsics, workers=2) as pool:
        pool.count_batch(poses[:10])
        t = time.perf_counter()
        two = pool.count_batch(poses)
        parallel = k / (time.perf_counter() - t)
    assert (one["unknown_voxels"] == two["unknown_voxels"]).all()
    result = {
        "backend": counter.backend_name,
        "poses": k,
        "count_batch_per_s": single,
        "parallel_counter_2_workers_per_s": parallel,
        "load_average": os.getloadavg()[0],
    }
    print(json.dumps(result, indent=2))
    out = Path(__file__).parent / "results" / "render_parallel.json"
    write_text_durably(out, json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    render.use_single_threaded_llvmpipe()  # the per-core figures of BENCHMARKS.md
    main()
