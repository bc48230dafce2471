"""Next-best-view step: the evaluation function f_e (eq. 1-13), the NEWUOA search (§II-E),
comparison methods and landscapes (Fig. 2-3)."""

from __future__ import annotations

import multiprocessing as _mp
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor as _ProcessPoolExecutor
from typing import Any

from ._core.nbv import *  # noqa: F403
from ._core.nbv import (
    EvaluationFunction,
    Landscape,
    LandscapeOptions,
    NbvParameters,
    NbvPlanner,
    compute_landscape,
)

_WORKER_FUNCTION: EvaluationFunction | None = None
_WORKER_PLANNER: NbvPlanner | None = None


def _init_pool_worker(make_function: NbvPlanner | Callable[[], Any]) -> None:
    from .render import use_single_threaded_llvmpipe

    use_single_threaded_llvmpipe()  # a worker process of this package: one core each
    _init_worker(make_function)


def _init_worker(make_function: NbvPlanner | Callable[[], Any]) -> None:
    global _WORKER_FUNCTION, _WORKER_PLANNER
    made = make_function if isinstance(make_function, NbvPlanner) else make_function()
    if isinstance(made, NbvPlanner):
        _WORKER_PLANNER = made  # keeps the counter and the distance field alive
        made = made.evaluation_function
    _WORKER_FUNCTION = made


def _landscape_part(args: tuple) -> Landscape:
    xs, ys, height, parameters, look_at, yaw_starts, begin, end = args
    assert _WORKER_FUNCTION is not None
    options = LandscapeOptions(look_at=look_at, yaw_starts=yaw_starts)
    return compute_landscape(_WORKER_FUNCTION, xs, ys, height, parameters, options, begin, end)


def compute_landscape_parallel(
    make_function: NbvPlanner | Callable[[], Any],
    xs: Sequence[float],
    ys: Sequence[float],
    height: float,
    parameters: NbvParameters | None = None,
    options: LandscapeOptions | None = None,
    processes: int = 2,
    chunks_per_process: int = 4,
    *,
    pool: Any = None,
) -> Landscape:
    """A landscape (see :func:`compute_landscape`) split over worker processes.

    The GL visibility counters hold one context per process and llvmpipe does not scale with
    threads inside a process, so each worker process builds its own evaluation function: from
    an :class:`NbvPlanner` (pickled; the worker rebuilds its counter) or by calling
    ``make_function()`` once (picklable: a module-level function or a ``functools.partial`` of
    one, returning an EvaluationFunction or an NbvPlanner) and computes ranges of positions;
    the parts are merged.
    ``processes=0`` computes everything in this process (no pickling needed). ``pool``: a
    :class:`humanoid_nbv.pool.PlanningPool` to compute on instead of a new process pool
    (``processes`` is then ignored; `make_function` must give an NbvPlanner). Workers are
    started with the 'spawn' method (a GL context must not be inherited through fork).
    """
    if pool is not None:  # a humanoid_nbv.pool.PlanningPool kept by the caller (issue 20)
        planner = make_function if isinstance(make_function, NbvPlanner) else make_function()
        if not isinstance(planner, NbvPlanner):
            raise TypeError(
                "compute_landscape_parallel(pool=...) needs an NbvPlanner (or a function "
                f"returning one), got {type(planner).__name__}"
            )
        return pool.compute_landscape(
            planner, xs, ys, height, parameters, options, chunks_per_worker=chunks_per_process
        )
    if processes < 0 or chunks_per_process < 1:
        raise ValueError(
            f"processes must be ≥ 0 and chunks_per_process ≥ 1, got {processes} and "
            f"{chunks_per_process}"
        )
    xs, ys = [float(x) for x in xs], [float(y) for y in ys]
    options = options if options is not None else LandscapeOptions()
    look_at, yaw_starts = [float(v) for v in options.look_at], int(options.yaw_starts)
    if processes == 0:
        _init_worker(make_function)
        assert _WORKER_FUNCTION is not None
        return compute_landscape(_WORKER_FUNCTION, xs, ys, height, parameters, options)
    n = len(xs) * len(ys)
    if n == 0:
        raise ValueError("landscape axes must not be empty")
    chunks = max(1, min(n, processes * chunks_per_process))
    bounds = [round(i * n / chunks) for i in range(chunks + 1)]
    tasks = [
        (xs, ys, float(height), parameters, look_at, yaw_starts, b, e)
        for b, e in zip(bounds[:-1], bounds[1:])
        if e > b
    ]
    with _ProcessPoolExecutor(
        max_workers=processes,
        mp_context=_mp.get_context("spawn"),
        initializer=_init_pool_worker,
        initargs=(make_function,),
    ) as pool:
        parts = list(pool.map(_landscape_part, tasks))
    result = parts[0]
    for part in parts[1:]:
        result.merge(part)
    return result
