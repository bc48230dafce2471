"""Posture generator benchmark: solve time and success over 200 reachable targets, and the time
to fail on out-of-reach targets.

    PYTHONPATH=build/dev/python .venv/bin/python benchmarks/posture_generator.py
    .venv/bin/python benchmarks/posture_generator.py --robot python/humanoid_nbv/data/talos.toml \
        --count 100      # any robot file: verified also against its meshes (MeshChecker)
    .venv/bin/python benchmarks/posture_generator.py --robot python/humanoid_nbv/data/talos.toml \
        --check-run runs/talos_house   # every view's posture of a modeling run, checked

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
from humanoid_nbv._durable import write_text_durably

OUT = Path(__file__).resolve().parent / "results" / "posture_generator.json"


def run(gen: posture.PostureGenerator, model, postures, meshes=None) -> dict:
    """Solve every target; a success is verified by check_posture (and by `meshes`, a
    posture_targets.MeshChecker, when given: the robot's own meshes and contact hull)."""
    wall, cpu, iters, ok, reasons, mesh_rejected, mesh_failures = [], [], [], 0, {}, 0, {}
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
        verified = bool(r.success and check.ok)
        if verified and meshes is not None:
            found = meshes.check(r.q)
            if found:
                verified = False
                mesh_rejected += 1
                for failure in found:
                    kind = failure.split(" ")[0] + " " + failure.split(" ")[1]
                    mesh_failures[kind] = mesh_failures.get(kind, 0) + 1
        if r.success and not check.ok:
            reasons["success rejected by check_posture"] = (
                reasons.get("success rejected by check_posture", 0) + 1
            )
        ok += verified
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
        "successes_rejected_by_the_mesh_check": mesh_rejected,
        "mesh_check_failures": mesh_failures,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--count", type=int, default=200)
    parser.add_argument("--seed", type=int, default=2009)
    parser.add_argument("--robot", default=None, help="robot file (.toml); default HRP-2-like")
    parser.add_argument(
        "--check-run", default=None, help="a modeling run's folder: check every view's posture"
    )
    args = parser.parse_args()
    if args.check_run:
        check_run(Path(args.robot) if args.robot else None, Path(args.check_run))
        return
    if args.robot:
        run_robot_file(Path(args.robot), args.count, args.seed)
        return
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
    write_text_durably(OUT, json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


def mesh_checker(path: Path, model):
    """The MeshChecker of a robot file (its URDF and SRDF resolved as load_robot does)."""
    import tomllib

    table = robot.robot_table(tomllib.loads(path.read_text()))
    shares = [str(d) for d in robot.installed_share_dirs()]

    def resolve(key):
        return robot.resolve_mesh_filename(table[key], str(path.parent), shares) or None

    return pt.MeshChecker(
        model,
        resolve("urdf"),
        resolve("srdf") if "srdf" in table else None,
        sole_size=table.get("sole_size"),  # the description's own sole, when it states one
    )


def check_run(path: Path | None, folder: Path) -> None:
    """Every view's posture q of a modeling run (run_log.json) checked by check_posture (the
    capsules, every non-structural pair, the run's margins) and, for a robot file, by
    MeshChecker (the real meshes and feet). Writes <folder>/posture_check.json."""
    log = json.loads((folder / "run_log.json").read_text())
    model = robot.load_robot(path) if path else robot.RobotModel.hrp2_default()
    meshes = mesh_checker(path, model) if path and path.suffix == ".toml" else None
    opts = log["config"]["posture"]
    views = []
    for v in log["views"]:
        q = np.asarray(v["q"], dtype=float)
        check = pt.check_posture(
            model,
            q,
            target=hn.CameraPose(v["achieved"]["position"], v["achieved"]["angles"]),
            support_margin=opts["support_margin"],
            self_collision_margin=opts["self_collision_margin"],
        )
        views.append(
            {
                "index": v["index"],
                "check_posture": check.failures,
                "mesh_check": meshes.check(q) if meshes else None,
            }
        )
    rejected = [v for v in views if v["check_posture"] or v["mesh_check"]]
    result = {
        "run": str(folder),
        "robot_file": str(path) if path else None,
        "views": len(views),
        "rejected": len(rejected),
        "stop_reason": log["result"]["stop_reason"],
        "coverage_observable": log["result"].get("coverage_observable"),
        "posture_failures": log["result"].get("posture_failures"),
        "per_view": views,
    }
    write_text_durably(folder / "posture_check.json", json.dumps(result, indent=2) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "per_view"}, indent=2))
    for v in rejected:
        print("rejected:", v)


def run_robot_file(path: Path, count: int, seed: int) -> None:
    """The same protocol on any robot file; verified against its meshes too. Writes
    benchmarks/results/posture_generator_<name>.json."""
    t0 = time.perf_counter()
    model = robot.load_robot(path)
    load_seconds = time.perf_counter() - t0
    results = {
        "robot_file": str(path),
        "machine": f"{platform.machine()} {os.cpu_count()} cores",
        "load_average_at_start": os.getloadavg()[0],
        "load_seconds": load_seconds,
        "model": repr(model),
        "pair_reasons": {
            r: sum(p.reason == r for p in model.self_collision_report)
            for r in sorted({p.reason for p in model.self_collision_report})
        },
        "default_pairs": [
            [p.link_a, p.link_b] for p in model.self_collision_report if p.reason == "default"
        ],
        "capsule_pairs_checked_by_check_posture": len(pt.checked_capsule_pairs(model)),
    }
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        postures = pt.sample_standing_postures(model, count, seed=seed, max_tries=20_000)
    except RuntimeError as error:  # no standing posture passes the capsule check
        results["sampling"] = str(error)
        postures = []
    results["sampling_seconds"] = time.perf_counter() - t0
    results["sampling_cpu_seconds"] = time.process_time() - c0
    if postures:
        meshes = mesh_checker(path, model)
        results["half_sitting_mesh_check"] = meshes.check(model.half_sitting())
        results["mesh_pairs_overlapping_at_half_sitting"] = meshes.default_pairs
        gen = posture.PostureGenerator(model)
        gen.solve(model.camera_pose(model.half_sitting()))  # warm-up
        results["limited_memory"] = run(gen, model, postures, meshes)
    results["load_average_at_end"] = os.getloadavg()[0]
    out = OUT.with_name(f"posture_generator_{path.stem}.json")
    write_text_durably(out, json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
