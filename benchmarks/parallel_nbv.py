"""Benchmark of issue 20: the house main job with 1, 2, ... NBV worker processes, in one run.

Runs ``python -m humanoid_nbv model --scene house --preset house --workers N`` (pictures
included, as scripts/run.sh) for each N given, one after the other in this invocation, with
the same warm observable cache (filled first by a one-view run), and writes
benchmarks/results/parallel_nbv.json: per worker count the wall and CPU time of the whole job,
the CPU of each of its processes (the job, its NBV workers, its picture worker: read from /proc
while it runs; the largest is a lower bound of the wall time on a quiet machine, the critical
path), the NBV search's time per view (median, sum) and the other stages; whether every view
(poses, counts, postures: the run log without its timings) is identical to the first count's;
the load average before and after each run. With ``--with-step`` the same invocation then
times one NBV step against the worker counts (``--step`` alone: only that), in the same JSON
under "step".

    .venv/bin/python benchmarks/parallel_nbv.py --workers 1 2 --with-step   # ~4 min quiet
    .venv/bin/python benchmarks/parallel_nbv.py --workers 1 2 [--repeat 2] [--params FILE]
    .venv/bin/python benchmarks/parallel_nbv.py --step --workers 1 2 3   # NBV step vs workers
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
import threading
import time
from pathlib import Path

from humanoid_nbv._durable import write_text_durably

ROOT = Path(__file__).resolve().parents[1]


def _process_table() -> dict[int, tuple[int, str, float]]:
    """pid → (parent pid, command line, user + system CPU seconds) of every process (Linux)."""
    table = {}
    tick = os.sysconf("SC_CLK_TCK")
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
            cmdline = Path(f"/proc/{entry}/cmdline").read_bytes().replace(b"\0", b" ").decode()
        except OSError:
            continue  # gone meanwhile
        table[int(entry)] = (int(stat[1]), cmdline, (int(stat[11]) + int(stat[12])) / tick)
    return table


class TreeCpu:
    """The CPU seconds of every process below `root` (the job, its NBV workers, its picture
    worker), sampled every `period` s while it runs: the last sample of each process (a process
    that ends between two samples loses at most `period` s of CPU here; the total from
    getrusage is exact)."""

    def __init__(self, root: int, period: float = 0.2) -> None:
        self.root, self.period = root, period
        self.seen: dict[int, tuple[str, float]] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._poll, daemon=True)
        self._thread.start()

    def _poll(self) -> None:
        while not self._stop.is_set():
            table = _process_table()
            tree = {self.root}
            for pid in sorted(table):  # children after their parents (pids increase)
                if table[pid][0] in tree:
                    tree.add(pid)
            for pid in tree:
                if pid in table:
                    self.seen[pid] = (table[pid][1], table[pid][2])
            self._stop.wait(self.period)

    def stop(self) -> dict[str, float]:
        """CPU seconds per role: "job" (the run's own process), "nbv_worker_N", "picture_worker",
        "other_N" (GL probes, ...)."""
        self._stop.set()
        self._thread.join()
        out: dict[str, float] = {}
        counts: dict[str, int] = {}
        for pid, (cmdline, cpu) in sorted(self.seen.items()):
            if pid == self.root:
                role = "job"
            elif "humanoid_nbv._pool_worker" in cmdline:
                role = "nbv_worker"
            elif "multiprocessing.spawn" in cmdline:  # not its resource tracker
                role = "picture_worker"
            else:
                role = "other"
            n = counts.get(role, 0)
            counts[role] = n + 1
            out[role if role in ("job", "picture_worker") and n == 0 else f"{role}_{n}"] = round(
                cpu, 2
            )
        return out


def run_job(workers: int, out: Path, env: dict, extra: list[str]) -> dict:
    if out.exists():
        shutil.rmtree(out)
    cmd = [sys.executable, "-m", "humanoid_nbv", "model", "--scene", "house", "--preset", "house"]
    cmd += ["--workers", str(workers), "--out", str(out), "--quiet", *extra]
    load0 = os.getloadavg()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    job = subprocess.Popen(cmd, env=env)
    tree = TreeCpu(job.pid)
    code = job.wait()
    wall = time.perf_counter() - t0
    per_process = tree.stop()
    if code != 0:
        raise subprocess.CalledProcessError(code, cmd)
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
        "cpu_seconds_per_process": per_process,
        # On a quiet machine the job cannot take less wall time than its busiest process.
        "critical_path_cpu_seconds": max(per_process.values(), default=0.0),
        "run_modeling_seconds": round(log["timings"]["total_seconds"], 2),
        "end_pictures_seconds": round(log["timings"]["pictures_seconds"], 2),
        "views": len(log["views"]),
        "coverage_observable": log["result"]["coverage_observable"],
        "nbv_evaluations": log["result"]["nbv_evaluations"],
        "nbv_seconds_per_view_median": round(statistics.median(nbv), 4),
        "nbv_seconds_sum": round(sum(nbv), 2),
        "stage_seconds_summed": {s: round(sum(v.get(s, 0.0) for v in views), 2) for s in stages},
        "backend": log["result"]["backend"],
        "_views": log["views"],  # no wall-clock time in them (that is the log's "timings")
    }


def _cpu_of(pid: int) -> float:
    """User + system CPU seconds of a process (Linux /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def step_benchmark(workers: list[int], views: int, rounds: int, extra_modeling: dict) -> dict:
    """NBV step time against workers: the house (house preset, seed 1) after `views` views
    of the modeling loop, one NBV search (the loop's starts: local pattern + ring + inner ring)
    planned `rounds` times per worker count, the counts interleaved round by round so that a
    change of the machine's load hits them alike."""
    from humanoid_nbv import config as run_config
    from humanoid_nbv import nbv, render
    from humanoid_nbv.pool import PlanningPool

    # As the CLI and the workers: llvmpipe on the calling thread (else this process renders
    # on Mesa's rasteriser threads too, and takes more starts than its share).
    render.use_single_threaded_llvmpipe()

    params = run_config.load_preset("house")
    params.setdefault("modeling", {}).update({"workers": 1, **extra_modeling})
    cfg = run_config.config_from_parameters(params, scene="house", seed=1, pictures=False)
    session = run_config.build_session(cfg)
    record = None
    for _ in range(views):
        record = session.step()
    state, camera, options = session.state, session.camera, session.options
    current = record.achieved
    planner = nbv.NbvPlanner(
        session.snapshot(),
        intrinsics=camera.intrinsics,
        landmarks=state.landmarks,
        parameters=session.view_parameters(current, record.index),
        backend=options.backend,
        render=render.RenderOptions(
            width=options.render_width, height=options.render_height, far_plane=camera.max_range
        ),
        forbidden=state.forbidden,
    )
    pools = {w: PlanningPool(w) for w in workers if w > 1}
    try:
        reference = planner.plan(current)
        for pool in pools.values():  # warm: worker start-up and the first problem build
            pool.plan(planner, current)
        times: dict[int, list[float]] = {w: [] for w in workers}
        # CPU seconds of this process and of each worker process per search: on a quiet machine
        # the wall time is about the largest of them (the critical path).
        cpu: dict[int, list[list[float]]] = {w: [] for w in workers}
        identical = {w: True for w in workers}
        for _ in range(rounds):
            for w in workers:
                pids = pools[w].pids if w > 1 else []
                c0 = [time.process_time()] + [_cpu_of(p) for p in pids]
                t0 = time.perf_counter()
                r = pools[w].plan(planner, current) if w > 1 else planner.plan(current)
                times[w].append(time.perf_counter() - t0)
                c1 = [time.process_time()] + [_cpu_of(p) for p in pids]
                cpu[w].append([b - a for a, b in zip(c0, c1)])
                identical[w] &= bool((r.best.vector() == reference.best.vector()).all())
    finally:
        for pool in pools.values():
            pool.close()
    base = statistics.median(times[workers[0]])
    return {
        "problem": f"house, house preset, seed 1, after {views} views; {len(reference.starts)} "
        f"starts, {reference.evaluations} evaluations, best N_uv "
        f"{reference.breakdown.unknown_voxels}, backend {planner.backend_used}",
        "rounds": rounds,
        "per_workers": {
            str(w): {
                "median_seconds": round(statistics.median(times[w]), 4),
                "min_seconds": round(min(times[w]), 4),
                "speedup_vs_first": round(base / statistics.median(times[w]), 3),
                "cpu_seconds_median_this_process_then_workers": [
                    round(statistics.median(c[k] for c in cpu[w]), 4) for k in range(len(cpu[w][0]))
                ],
                "same_best_pose_as_one_process": identical[w],
            }
            for w in workers
        },
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=1, help="rounds over the worker counts")
    ap.add_argument("--result", type=Path, default=ROOT / "benchmarks/results/parallel_nbv.json")
    ap.add_argument("--params", default=None, help="a parameter file for every timed run")
    ap.add_argument("--step", action="store_true", help="only the NBV step benchmark")
    ap.add_argument(
        "--with-step", action="store_true", help="the NBV step benchmark after the main jobs"
    )
    ap.add_argument("--keep", action="store_true", help="keep the runs' folders (printed)")
    ap.add_argument("--step-views", type=int, default=5, help="views before the timed step")
    ap.add_argument("--step-rounds", type=int, default=5)
    args = ap.parse_args()

    def step() -> dict:
        load0 = os.getloadavg()[0]
        result = step_benchmark(args.workers, args.step_views, args.step_rounds, {})
        result["load_average_1min_start_end"] = [round(load0, 2), round(os.getloadavg()[0], 2)]
        result["date"] = datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="minutes")
        print(json.dumps(result, indent=1), flush=True)
        return result

    if args.step:
        result = step()
        path = args.result.with_name(args.result.stem + "_step.json")
        write_text_durably(path, json.dumps(result, indent=1) + "\n")
        return 0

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
            extra = ["--params", args.params] if args.params else []
            run = run_job(w, work / f"w{w}_{r}", env, extra)
            runs.append(run)
            print(
                f"workers {w}: {run['views']} views, {run['wall_seconds']:.1f} s wall "
                f"({run['cpu_seconds']:.1f} s CPU), NBV {run['nbv_seconds_per_view_median']:.3f} "
                f"s/view median ({run['nbv_seconds_sum']:.1f} s summed), CPU per process "
                f"{run['cpu_seconds_per_process']}, load {run['load_average_1min_start_end']}",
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
    if args.with_step:
        result["step"] = step()
    write_text_durably(args.result, json.dumps(result, indent=1) + "\n")
    print("identical views:", all(r["identical_views_to_first"] for r in runs), "->", args.result)
    if args.keep:
        print("runs kept in", work)
    else:
        shutil.rmtree(work, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
