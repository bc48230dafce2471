"""One modeling run as a sweep task (re-exported by humanoid_nbv.sweeps and studies): the run
configuration of a task (:func:`task_config`), the run (:func:`run_task`) and its outcome row
(:func:`outcomes_of_log`)."""

from __future__ import annotations

import threading
from collections.abc import Mapping
from typing import Any

#: The outcome columns of :func:`run_task` (every task function returns a dict; these are the
#: ones run_task fills). ``seconds`` is wall time and differs between runs; every other column
#: is a deterministic function of (parameters, scene, seed, options). run_task also returns
#: ``coverage_curve`` (a list: in the table with ``sweep(..., keep_curves=True)``).
OUTCOME_COLUMNS = (
    "views",
    "views_to_coverage",
    "final_coverage",
    "posture_failures",
    "nbv_evaluations",
    "stop_reason",
    "seconds",
)


#: The sections of a RunConfig that a sweep's `options` may set (the "nbv" section comes from
#: the parameter set, the scene and the seed from the sweep's axes).
OPTION_SECTIONS = ("modeling", "posture", "observable", "camera", "registration", "obstacles")


#: Serializes run_task within a process (see its docstring).
_RUN_LOCK = threading.Lock()


def task_config(
    parameters: Mapping[str, Any], scene: str, seed: int, options: Mapping[str, Any] | None = None
):
    """The RunConfig (no pictures) of one sweep task: `parameters` as its "nbv" section and
    `options`' sections (OPTION_SECTIONS) over the defaults — what :func:`run_task` runs, and
    what other task functions with run_task's signature build their run from. An unknown
    section raises ValueError."""
    from . import modeling

    sections = dict(options or {})
    unknown = sorted(set(sections) - set(OPTION_SECTIONS))
    if unknown:
        raise ValueError(
            f"unknown run_task option section(s) {unknown}; valid: {list(OPTION_SECTIONS)}"
        )
    return modeling.RunConfig(
        scene=scene,
        seed=int(seed),
        modeling=dict(sections.get("modeling", {})),
        nbv=dict(parameters),
        posture=dict(sections.get("posture", {})),
        observable=dict(sections.get("observable", {})),
        camera=dict(sections.get("camera", {})),
        registration=dict(sections.get("registration", {})),
        obstacles=[dict(o) for o in sections.get("obstacles", [])],
        pictures=False,
    )


def run_task(
    parameters: Mapping[str, Any],
    scene: str,
    seed: int,
    options: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The unit of work of :func:`sweep`: one run of the modeling stage
    (``humanoid_nbv.modeling.run_modeling`` on a ``RunConfig``) in a temporary output folder,
    without pictures, reduced to a dict of outcomes.

    Args:
        parameters: NbvParameters fields by name (the config's "nbv" section, over the C++
            defaults).
        scene: a built-in scene name or a mesh path (RunConfig.scene).
        seed: RunConfig.seed (sensor noise, landmark choice).
        options: the config's other sections by name, each merged over the modeling stage's
            defaults: "modeling" (ModelingOptions: max_views, coverage_target, render_width, ...),
            "posture", "observable", "camera", "registration" (dicts) and "obstacles" (a list
            of boxes).

    Returns:
        OUTCOME_COLUMNS from the run log: ``views`` (views sensed), ``views_to_coverage`` (the
        first view count whose coverage_observable reaches the config's coverage_target, None
        when never), ``final_coverage`` (coverage_observable after the last view),
        ``posture_failures``, ``nbv_evaluations``, ``stop_reason`` (the log's: coverage_target,
        low_gain, max_views, posture_failed), ``seconds`` (the log's total_seconds, wall time),
        plus ``coverage_curve`` (coverage_observable after each view).

    The observable-surface mask is cached under ``$HNBV_CACHE_DIR`` (the modeling stage's
    cache; set it before the executor's workers start to keep it elsewhere). Module-level, so
    it pickles to worker processes. Bad parameters or options raise ValueError.

    Runs in threads of one process are serialized here: the posture stage serialises its Ipopt
    solves itself (sequential MUMPS is not thread-safe), but a whole run's GL context, caches
    and grids have not been shown safe to share a process with another run's threads.
    Parallel sweeps need process-based executors (the default pool, a Dask LocalCluster with
    ``processes=True``).
    """
    import tempfile

    from . import modeling

    config = task_config(parameters, scene, seed, options)
    with _RUN_LOCK, tempfile.TemporaryDirectory(prefix="hnbv_task_") as out:
        log = modeling.run_modeling(config, out, progress=False).log
    return outcomes_of_log(log)


def outcomes_of_log(log: Mapping[str, Any]) -> dict[str, Any]:
    """The outcome row of a run log (see :func:`run_task`)."""
    views = log["views"]
    result = log["result"] or {}
    target = float(log["config"]["modeling"]["coverage_target"])
    curve = [float(v["coverage_observable"]) for v in views]
    reached = [i + 1 for i, c in enumerate(curve) if c >= target]
    timings = log.get("timings", {})
    return {
        "views": len(views),
        "views_to_coverage": reached[0] if reached else None,
        "final_coverage": float(result.get("coverage_observable", curve[-1] if curve else 0.0)),
        "posture_failures": int(result.get("posture_failures", 0)),
        "nbv_evaluations": int(result.get("nbv_evaluations", 0)),
        "stop_reason": result.get("stop_reason"),
        "seconds": float(timings.get("total_seconds", float("nan"))),
        "coverage_curve": curve,
    }
