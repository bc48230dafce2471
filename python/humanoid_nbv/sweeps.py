"""Sweeps of modeling runs (re-exported by humanoid_nbv.studies): :func:`sweep` runs
:func:`run_task` (humanoid_nbv.run_tasks, or any module-level task of the same signature) for
every parameter set × scene × seed on any concurrent.futures.Executor, with an on-disk cache of
one JSON file per task; the result is a pandas DataFrame in task order. The planner comparison
built on it: humanoid_nbv.planner_comparison.
"""

from __future__ import annotations

import concurrent.futures as _cf
import functools
import hashlib
import itertools
import json
import multiprocessing as _mp
import os
from collections.abc import Callable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ._durable import write_text_durably
from ._progress import tqdm_class
from .run_tasks import (  # noqa: F401  (re-exported: studies and older callers import them here)
    OPTION_SECTIONS,
    OUTCOME_COLUMNS,
    outcomes_of_log,
    run_task,
    task_config,
)

# --- Sweeps --------------------------------------------------------------------------------

#: A modeling run of the "small" scene that takes about 0.3 s (for smoke tests, benchmarks and
#: trying a sweep): at most 4 views, the exact ray-cast counter at 32×24 (no GL context, so
#: threads of one process may share it), 3 local NBV starts without restarts, a coarse
#: observable lattice (2 heights: z_min and z_max), z_max set to 1.3 m (the shipped robot's
#: reach at every pitch, rounded down) instead of fitted at each run's start, which would cost
#: 0.6 s of the 0.9 (modeling.fit_camera_height_to_robot). The posture time limit is far
#: above what a solve takes, so that Ipopt's iteration limit, not the wall clock, ends a solve
#: (results must not depend on the load). Use as ``sweep(..., options=QUICK_RUN_OPTIONS)`` with
#: parameter sets built on QUICK_RUN_PARAMETERS.
QUICK_RUN_OPTIONS: dict[str, Any] = {
    "modeling": {
        "max_views": 4,
        "coverage_target": 0.55,
        "stop_at_coverage_target": True,
        "min_expected_gain": 1.0,
        "min_gain_fraction": 0.0,
        "max_posture_attempts": 8,
        "landmarks_per_view": 5,
        "backend": "raycast",
        "render_width": 32,
        "render_height": 24,
        "ring_starts": 0,
        "framing_starts": 0,
        "centre_starts": 0,
        "fit_camera_height_to_robot": False,
    },
    "posture": {"time_limit": 60.0},
    "camera": {"width": 160, "height": 120},
    "observable": {"position_spacing": 1.0, "heights": 2, "reach": 3.0, "points_per_voxel": 1},
}
#: The NBV parameters that go with QUICK_RUN_OPTIONS.
QUICK_RUN_PARAMETERS: dict[str, Any] = {
    "d_min": 0.5,
    "z_max": 1.3,
    "max_restarts": 0,
    "max_evaluations_per_run": 25,
    "start_offsets": [[0.0] * 6, [1.5, 0.0, 0.0, 0.0, 0.0, 0.0], [-1.5, 0.0, 0.0, 0.0, 0.0, 0.0]],
}


def parameter_grid(**axes: Iterable[Any]) -> list[dict[str, Any]]:
    """Every combination of the given values, e.g. ``parameter_grid(eta=[0.01, 0.1],
    delta=[1, 5])`` → 4 dicts, the last axis varying fastest."""
    names = list(axes)
    values = [list(v) for v in axes.values()]
    for name, v in zip(names, values):
        if not v:
            raise ValueError(f"parameter axis {name!r} has no values")
    return [dict(zip(names, combo)) for combo in itertools.product(*values)]


def _canonical(value: Any) -> Any:
    """JSON-able, order-independent form of a task input (for hashing and for the table)."""
    if isinstance(value, Mapping):
        return {str(k): _canonical(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, np.ndarray):
        return _canonical(value.tolist())
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if hasattr(value, "name") and type(value).__module__.startswith("humanoid_nbv"):
        return str(value.name).lower()  # pybind11 enums (Method, Criterion)
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise TypeError(f"sweep inputs must be JSON-like, got {type(value).__name__}: {value!r}")


def _task_name(task: Callable[..., Any]) -> str:
    name = f"{getattr(task, '__module__', '?')}.{getattr(task, '__qualname__', repr(task))}"
    if "<locals>" in name or "<lambda>" in name:
        raise ValueError(f"the sweep task must be a module-level function (picklable), got {name}")
    return name


@functools.lru_cache(maxsize=1)
def build_identity() -> str:
    """SHA-256 (hex, 16 digits) of the installed library itself: every file of the package
    folder — the compiled extension (all C++ stages are linked into it), the Python modules,
    the stubs and the shipped data (presets, robot files) — by relative path and content. Part
    of every task's cache key: the version number alone stays the same from commit to commit,
    so a cache written by other code was read back as current. Rebuilding the same sources
    gives the same files and keeps the cache; the shared libraries it links (NLopt, OctoMap,
    Ipopt, Mesa) are not covered. Computed once per process (~5 MB hashed, ~10 ms)."""
    root = Path(__file__).resolve().parent
    h = hashlib.sha256()
    for path in sorted(root.rglob("*")):
        if not path.is_file() or "__pycache__" in path.parts:
            continue
        h.update(path.relative_to(root).as_posix().encode() + b"\0")
        h.update(hashlib.sha256(path.read_bytes()).digest())
    return h.hexdigest()[:16]


def task_key(
    task: Callable[..., Any] | str,
    parameters: Mapping[str, Any],
    scene: str,
    seed: int,
    options: Mapping[str, Any] | None,
) -> str:
    """The cache key of one task: SHA-256 (hex, 24 digits) of the task's name, the library
    version, the library's build identity (:func:`build_identity`: another build's cache is a
    miss, never a stale hit) and the canonical JSON of its inputs."""
    from . import __version__

    name = task if isinstance(task, str) else _task_name(task)
    options = _without_workers(options)
    blob = json.dumps(
        {
            "task": name,
            "version": __version__,
            "build": build_identity(),
            "parameters": _canonical(dict(parameters)),
            "scene": scene,
            "seed": int(seed),
            "options": _canonical(dict(options or {})),
        },
        sort_keys=True,
        allow_nan=True,
    )
    return hashlib.sha256(blob.encode()).hexdigest()[:24]


def _without_workers(options: Mapping[str, Any] | None) -> dict[str, Any]:
    """`options` without modeling.workers: the worker count changes where a run's NBV starts
    run, never its outcome (issue 20), so it is no part of a task's identity."""
    out = dict(options or {})
    if isinstance(out.get("modeling"), Mapping) and "workers" in out["modeling"]:
        out["modeling"] = {k: v for k, v in out["modeling"].items() if k != "workers"}
    return out


def sweep_schedule(
    options: Mapping[str, Any] | None, runs: int, cores: int | None = None
) -> tuple[int, int]:
    """(processes, workers per run) of a sweep of `runs` runs on `cores` cores (default: this
    process's): each run uses modeling.workers processes for its NBV searches, so the sweep runs
    cores // workers runs at once. Without modeling.workers in `options`, whole runs fill the
    cores first (1 worker each, no pool) and the cores left over when fewer runs than cores
    remain go to the runs' pools: 1 run on 2 cores → 1 process with 2 workers."""
    from ._pool_process import available_cores, resolve_workers

    cores = available_cores() if cores is None else max(1, int(cores))
    modeling = dict((options or {}).get("modeling") or {})
    if "workers" in modeling:
        workers = resolve_workers(int(modeling["workers"]))
    else:
        workers = max(1, cores // max(1, min(runs, cores)))
    return max(1, min(max(runs, 1), cores // workers)), workers


def default_executor(max_workers: int | None = None) -> _cf.ProcessPoolExecutor:
    """A local process pool sized to the cores, with the 'forkserver' start method where the
    platform has it and 'spawn' otherwise (a GL context must not be inherited through fork)."""
    methods = _mp.get_all_start_methods()
    context = _mp.get_context("forkserver" if "forkserver" in methods else "spawn")
    return _cf.ProcessPoolExecutor(
        max_workers=max_workers or os.cpu_count() or 1, mp_context=context
    )


def _write_json(path: Path, record: dict[str, Any]) -> None:
    # Durably (core/durable_file): an interrupted write never leaves a half file.
    write_text_durably(path, json.dumps(record, sort_keys=True, allow_nan=True))


def _read_json(path: Path) -> dict[str, Any] | None:
    try:
        record = json.loads(path.read_text())
    except (OSError, ValueError):
        return None  # missing or damaged: run the task again
    return record if isinstance(record, dict) and "outcome" in record else None


def sweep(
    parameter_sets: Sequence[Mapping[str, Any]] | Mapping[str, Iterable[Any]],
    scenes: Sequence[str] | str,
    seeds: Sequence[int] | int = (0,),
    options: Mapping[str, Any] | None = None,
    *,
    executor: _cf.Executor | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    task: Callable[..., dict[str, Any]] = run_task,
    progress: bool = True,
    keep_curves: bool = False,
):
    """Runs ``task(parameters, scene, seed, options)`` for every parameter set × scene × seed
    and returns the outcomes as a pandas DataFrame.

    Args:
        parameter_sets: a list of dicts (NbvParameters fields by name), or a dict of axes whose
            combinations are taken (:func:`parameter_grid`).
        scenes: built-in scene names (or one name).
        seeds: seeds (or a count n: seeds 0 … n-1).
        options: the run configuration's other sections (see :func:`run_task`), the same for
            every task, e.g. ``{"modeling": {"max_views": 10}, "observable": {"heights": 2}}``.
        executor: any concurrent.futures.Executor (e.g. dask.distributed's
            ``Client.get_executor()``); default :func:`default_executor`, shut down at the end.
            Its workers start by 'forkserver' or 'spawn': a script calling sweep() needs the
            usual ``if __name__ == "__main__":`` guard (notebooks do not).
        cache_dir: one JSON file per finished task, ``<task_key>.json``; tasks found there are
            not run again (an interrupted sweep resumes). The key holds the library's build
            identity: after a code change the tasks run again. None: no cache.
        task: a module-level (picklable) function with run_task's signature returning a dict.
        progress: a tqdm progress bar over the tasks.
        keep_curves: keep list-valued outcomes (e.g. coverage_curve) as object columns;
            default drops them from the table (they stay in the cache files).

    Returns:
        DataFrame with one row per task in task order (parameter sets, then scenes, then seeds),
        columns: the parameter names, "scene", "seed", the task's outcomes, "key" (cache key)
        and "cached" (True when read from the cache).
    """
    import pandas as pd

    if isinstance(parameter_sets, Mapping):
        parameter_sets = parameter_grid(**parameter_sets)
    parameter_sets = [dict(p) for p in parameter_sets]
    scenes = [scenes] if isinstance(scenes, str) else list(scenes)
    seeds = list(range(seeds)) if isinstance(seeds, int) else [int(s) for s in seeds]
    if not parameter_sets or not scenes or not seeds:
        raise ValueError("a sweep needs at least one parameter set, one scene and one seed")
    options = _canonical(dict(options or {}))
    name = _task_name(task)
    tasks = [
        (p, s, seed, task_key(name, p, s, seed, options))
        for p, s, seed in itertools.product(parameter_sets, scenes, seeds)
    ]
    cache = Path(cache_dir) if cache_dir is not None else None
    if cache is not None:
        cache.mkdir(parents=True, exist_ok=True)
    outcomes: dict[str, dict[str, Any]] = {}
    cached: set[str] = set()
    for _, _, _, key in tasks:
        if cache is not None and key not in outcomes:
            record = _read_json(cache / f"{key}.json")
            if record is not None:
                outcomes[key] = record["outcome"]
                cached.add(key)
    pending: dict[str, tuple] = {}
    for p, s, seed, key in tasks:
        if key not in outcomes and key not in pending:
            pending[key] = (p, s, seed)

    own_executor = executor is None and bool(pending)
    # Each run_task run holds modeling.workers processes (issue 20): size the pool to the cores.
    processes, workers = sweep_schedule(options, len(pending))
    run_options = options
    if task is run_task:
        run_options = {
            **options,
            "modeling": {**dict(options.get("modeling", {})), "workers": workers},
        }
    if own_executor:
        executor = default_executor(processes)
    bar = None
    if progress:
        bar = tqdm_class()(
            total=len(tasks), initial=len(tasks) - len(pending), desc="sweep", unit="run"
        )
    try:
        futures = {
            executor.submit(task, p, s, seed, run_options): key  # type: ignore[union-attr]
            for key, (p, s, seed) in pending.items()
        }
        for future in _cf.as_completed(futures):
            key = futures[future]
            outcome = future.result()  # a failing task fails the sweep (finished ones are kept)
            if not isinstance(outcome, Mapping):
                raise TypeError(f"the sweep task must return a dict, got {type(outcome).__name__}")
            outcome = _canonical(dict(outcome))
            outcomes[key] = outcome
            if cache is not None:
                p, s, seed = pending[key]
                _write_json(
                    cache / f"{key}.json",
                    {
                        "task": name,
                        "parameters": _canonical(p),
                        "scene": s,
                        "seed": seed,
                        "options": options,
                        "outcome": outcome,
                    },
                )
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        if own_executor:
            executor.shutdown(wait=True, cancel_futures=True)  # type: ignore[union-attr]

    rows = []
    for p, s, seed, key in tasks:
        outcome = outcomes[key]
        if not keep_curves:
            outcome = {k: v for k, v in outcome.items() if not isinstance(v, (list, dict))}
        rows.append({**p, "scene": s, "seed": seed, **outcome, "key": key, "cached": key in cached})
    return pd.DataFrame(rows)
