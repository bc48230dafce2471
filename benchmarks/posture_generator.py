"""Posture generator benchmark: solve time and success over 200 reachable targets, and the time
to fail on out-of-reach targets.

    PYTHONPATH=build/dev/python .venv/bin/python benchmarks/posture_generator.py

Targets: the head-camera poses of 200 random standing postures (humanoid_nbv.posture_targets,
seed 2009, the same as tests/python/test_posture.py). A success counts only if the independent
numpy checker accepts the posture. Writes benchmarks/results/posture_generator.json.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import humanoid_nbv as hn
import numpy as np
from humanoid_nbv import posture, robot
from humanoid_nbv import posture_targets as pt

OUT = Path(__file__).resolve().parent / "results" / "posture_generator.json"


def run(gen: posture.PostureGenerator, model, postures) -> dict:
    wall, cpu, iters, ok, reasons = [], [], [], 0, {}
    opts = gen.options
    for q in postures:
        target = model.camera_pose(q)
        c0 = time.process_time()
        r = gen.solve(target)
        cpu.append(time.process_time() - c0)
        wall.append(r.seconds)
        iters.append(r.iterations)
        check = pt.check_posture(
            model,
            r.q,
            target=target,
            support_margin=opts.support_margin,
            self_collision_margin=opts.self_collision_margin,
        )
        ok += bool(r.success and check.ok)
        reasons[r.reason] = reasons.get(r.reason, 0) + 1

    def stats(v):
        v = np.asarray(v) * 1e3
        return {
            "median_ms": float(np.median(v)),
            "p95_ms": float(np.percentile(v, 95)),
            "max_ms": float(v.max()),
        }

    return {
        "targets": len(postures),
        "verified_successes": ok,
        "success_rate": ok / len(postures),
        "wall": stats(wall),
        "cpu": stats(cpu),
        "iterations_median": float(np.median(iters)),
        "iterations_p95": float(np.percentile(iters, 95)),
        "reasons": reasons,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--seed", type=int, default=2009)
    args = parser.parse_args()
    model = robot.RobotModel.hrp2_default()
    postures = pt.sample_standing_postures(model, args.count, seed=args.seed)
    results = {
        "machine": f"{platform.machine()} {os.cpu_count()} cores",
        "load_average_at_start": os.getloadavg()[0],
    }
    for name, hessian in (
        ("limited_memory", posture.PostureOptions.Hessian.LIMITED_MEMORY),
        ("objective_hessian", posture.PostureOptions.Hessian.OBJECTIVE),
    ):
        opts = posture.PostureOptions()
        opts.hessian = hessian
        gen = posture.PostureGenerator(model, opts)
        gen.solve(model.camera_pose(model.half_sitting()))  # warm-up
        results[name] = run(gen, model, postures)
    gen = posture.PostureGenerator(model)
    failures = {}
    cases = {
        "camera 3 m high": hn.CameraPose([0, 0, 3.0], [0, 0, 0]),
        "camera 1.56 m high (past the pre-check)": hn.CameraPose(
            [0, 0, gen.max_camera_height - 0.02], [0, 0, 0]
        ),
    }
    for label, target in cases.items():
        r = gen.solve(target)
        failures[label] = {"success": r.success, "reason": r.reason, "seconds": r.seconds}
    boxed = posture.PostureGenerator(model)
    boxed.set_obstacles([[[0.5, -0.5, 0.0], [1.5, 0.5, 2.0]]])
    r = boxed.solve(hn.CameraPose([1.0, 0.0, 1.2], [0, 0, 0]))
    failures["camera inside an obstacle box"] = {
        "success": r.success,
        "reason": r.reason,
        "seconds": r.seconds,
    }
    results["failures"] = failures
    results["load_average_at_end"] = os.getloadavg()[0]
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
