"""The information-gain objectives compared in the modeling loop (issue 16; re-exported by
humanoid_nbv.studies): a sweep task that also records the map's entropy after each view
(:func:`entropy_task`, for :func:`~humanoid_nbv.planner_comparison.compare_planners`' ``task``),
the map entropy itself (:func:`map_entropy`) and the λn that puts each metric on N_uv's scale
(:func:`calibrate_lambda_n`). docs/information_gain.md defines the metrics."""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np


def map_entropy(grid: Any) -> float:
    """Σ over the grid's region of interest of each voxel's binary entropy H(P) (nats), P from
    its log-odds (``grid.snapshot().probabilities``)."""
    p = np.asarray(grid.snapshot().probabilities, dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore"):
        h = -(p * np.log(p) + (1.0 - p) * np.log1p(-p))
    return float(np.nansum(h))  # P = 0 or 1 carries no entropy (0·log 0 = 0)


def entropy_task(
    parameters: Mapping[str, Any], scene: str, seed: int, options: Mapping[str, Any] | None = None
) -> dict[str, Any]:
    """:func:`~humanoid_nbv.run_tasks.run_task`'s run and outcome columns, stepped view by view
    in this process (no run folder, no NBV worker pool: a sweep runs whole runs side by side),
    plus ``entropy_curve``: the map entropy (:func:`map_entropy`, nats) before the first view
    and after each view (views + 1 values). Module-level, so it pickles to a sweep's workers."""
    from . import modeling
    from .records import view_dict
    from .run_tasks import outcomes_of_log, task_config

    config = task_config(parameters, scene, seed, options)
    session = modeling.build_session(config)
    full = config.to_dict()
    mask, _ = modeling.observable_mask(session, full["observable"])
    session.set_observable_mask(mask)
    entropy = [map_entropy(session.grid)]
    views: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    while not session.finished:
        views.append(view_dict(session.step()))
        entropy.append(map_entropy(session.grid))
    log = {  # the run log's fields that run_task's outcomes read
        "config": full,
        "views": views,
        "result": {
            "coverage_observable": views[-1]["coverage_observable"] if views else 0.0,
            "posture_failures": sum(v["posture_failures"] for v in views),
            "nbv_evaluations": sum(v["nbv_evaluations"] for v in views),
            "stop_reason": str(session.stop_reason),
        },
        "timings": {"total_seconds": time.perf_counter() - t0},
    }
    return {**outcomes_of_log(log), "entropy_curve": entropy}


def calibrate_lambda_n(
    objectives: Sequence[str],
    *,
    render_width: int = 48,
    render_height: int = 36,
    poses: int = 60,
    seed: int = 11,
) -> dict[str, float]:
    """λn per objective (NbvParameters.criterion names): mean N_uv / mean metric over `poses`
    seeded poses 1–7 m around the built-in house after one view from its door side, at the
    given render size (1 for the voxel and pixel criteria), so that −λn·gain is of N_uv's size
    against the same penalty weights (docs/information_gain.md)."""
    from . import core, grid, render, scene, sensor

    house = scene.builtin_scene("house")
    camera = sensor.StereoCamera.hrp2_default()
    g = grid.OccupancyGrid.for_scene(house, resolution=0.1, margin=0.5)
    view = core.CameraPose([0.0, -9.0, 1.3], [0.0, -0.05, math.pi / 2])
    g.carve(sensor.StereoSensor(house, camera).capture(view))
    snap = g.snapshot()
    options = render.RenderOptions(
        width=int(render_width), height=int(render_height), far_plane=camera.max_range
    )
    counter = render.make_gain_counter(
        "oa", "raycast", snap, [], camera.intrinsics, options, implementation="fast"
    )
    rng = np.random.default_rng(seed)
    lo, hi = np.asarray(snap.origin), np.asarray(snap.upper_corner)
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)[:2]
    sums = {name: 0.0 for name in objectives}
    unknown = 0.0
    for _ in range(int(poses)):
        a, d = rng.uniform(-math.pi, math.pi), rng.uniform(1.0, 7.0)
        direction = np.array([math.cos(a), math.sin(a)])
        t = min(half[0] / max(1e-9, abs(direction[0])), half[1] / max(1e-9, abs(direction[1])))
        c = np.array([*(mid[:2] + (t + d) * direction), rng.uniform(1.0, 1.3)])
        yaw = math.atan2(mid[1] - c[1], mid[0] - c[0]) + rng.uniform(-0.25, 0.25)
        pose = core.CameraPose(c, [0.0, rng.uniform(-0.1, 0.3), yaw])
        gains = counter.gains(pose)
        unknown += counter.count(pose).unknown_voxels
        for name in objectives:
            if name in gains:
                sums[name] += gains[name]
    return {
        name: unknown / max(sums[name], 1e-12) if name in render.gain_metric_names() else 1.0
        for name in objectives
    }
