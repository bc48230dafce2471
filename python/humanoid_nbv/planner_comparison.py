"""The view planners compared in one modeling loop (re-exported by humanoid_nbv.studies):
:func:`compare_planners`, a :func:`humanoid_nbv.sweeps.sweep` of :func:`run_task` over planners."""

from __future__ import annotations

import concurrent.futures as _cf
import os
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from .sweeps import run_task, sweep


def compare_planners(
    scenes: Sequence[str] | str,
    planners: Sequence[str] = ("nbv", "ring", "ring2", "random", "oracle"),
    seeds: Sequence[int] | int = (0, 1, 2),
    options: Mapping[str, Any] | None = None,
    *,
    parameters: Mapping[str, Any] | None = None,
    max_views: int = 20,
    executor: _cf.Executor | None = None,
    cache_dir: str | os.PathLike[str] | None = None,
    progress: bool = True,
    criteria: Mapping[str, float] | Sequence[str] | None = None,
    coverage_target: float = 1.0,
    task: Callable[..., dict[str, Any]] = run_task,
):
    """Coverage after each view of every planner (ModelingOptions.planner:
    ``modeling.view_planner_names()``) on every scene and seed, in the same modeling loop (same
    sensor, carving, posture generator and observable-coverage measure).

    Each run is :func:`run_task` with ``options`` (merged: "modeling" gets ``planner``,
    ``max_views`` and coverage_target 1.0, so that every run senses ``max_views`` views unless
    a planner stops on low gain or posture failure) and ``parameters`` (the "nbv" section).
    Runs through :func:`sweep` (``executor``, ``cache_dir``, ``progress`` as there).

    The objectives (issue 16): ``criteria`` names NbvParameters.criterion values (a mapping
    gives each its λn, NbvParameters.lambda_n; a sequence keeps ``parameters``' λn), and every
    planner runs once per criterion (column "criterion", and "lambda_n"). ``coverage_target``:
    the runs' modeling.coverage_target (with modeling.stop_at_coverage_target in ``options`` a
    run stops there). ``task``: the sweep task (run_task's signature and outcomes; one whose
    outcome has an "entropy_curve" — humanoid_nbv.gain_study.entropy_task — adds the column
    "entropy": the map entropy after that view, nats, and "initial_entropy").

    Returns:
        DataFrame, one row per (scene, planner, seed, view): columns "scene", "planner",
        "seed", "views" (views sensed so far, 1 …), "coverage" (observable coverage after that
        view; a run that stopped early keeps its last coverage for the remaining view counts),
        "stop_reason" and "sensed" (False for those carried-over rows); with ``criteria`` also
        "criterion" and "lambda_n", with an entropy task "entropy" and "initial_entropy".
    """
    import pandas as pd

    from .modeling import view_planner_names

    scenes = [scenes] if isinstance(scenes, str) else list(scenes)
    seeds = list(range(seeds)) if isinstance(seeds, int) else list(seeds)
    planners = list(planners)
    unknown = [p for p in planners if p not in view_planner_names()]
    if unknown or not planners:
        raise ValueError(f"unknown planner(s) {unknown}; valid: {view_planner_names()}")
    if max_views < 1:
        raise ValueError(f"max_views must be >= 1, got {max_views}")
    if criteria is None:
        objectives: list[tuple[str | None, float | None]] = [(None, None)]
    elif isinstance(criteria, Mapping):
        objectives = [(str(c), float(v)) for c, v in criteria.items()]
    else:
        objectives = [(str(c), None) for c in criteria]
    if not objectives:
        raise ValueError("criteria must name at least one NbvParameters.criterion")
    sets = []  # one NBV parameter set per objective: one sweep per planner runs them all
    for criterion, lambda_n in objectives:
        nbv = dict(parameters or {})
        if criterion is not None:
            nbv["criterion"] = criterion
        if lambda_n is not None:
            nbv["lambda_n"] = lambda_n
        sets.append(nbv)
    rows = []
    for planner in planners:
        sections = {k: dict(v) if isinstance(v, Mapping) else v for k, v in (options or {}).items()}
        modeling = dict(sections.get("modeling", {}))
        modeling.update(
            planner=planner, max_views=int(max_views), coverage_target=float(coverage_target)
        )
        sections["modeling"] = modeling
        table = sweep(
            sets,
            scenes,
            seeds,
            sections,
            executor=executor,
            cache_dir=cache_dir,
            progress=progress,
            keep_curves=True,
            task=task,
        )
        for record in table.to_dict("records"):
            curve = list(record["coverage_curve"])
            entropy = record.get("entropy_curve")
            entropy = list(entropy) if isinstance(entropy, (list, tuple)) else None
            for v in range(1, max_views + 1):
                row = {
                    "scene": record["scene"],
                    "planner": planner,
                    "seed": int(record["seed"]),
                    "views": v,
                    "coverage": float(curve[min(v, len(curve)) - 1]) if curve else 0.0,
                    "stop_reason": record["stop_reason"],
                    "sensed": v <= len(curve),
                }
                if criteria is not None:
                    row["criterion"] = str(record["criterion"])
                    row["lambda_n"] = float(record.get("lambda_n", float("nan")))
                if entropy:
                    row["entropy"] = float(entropy[min(v, len(entropy) - 1)])
                    row["initial_entropy"] = float(entropy[0])
                rows.append(row)
    return pd.DataFrame(rows)
