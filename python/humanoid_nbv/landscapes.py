"""Landscapes like the paper's Fig. 2-3 (re-exported by humanoid_nbv.studies):
:func:`compute_landscape` computes f_e and its terms over an XY grid of camera positions at a
fixed height on a :class:`~humanoid_nbv.carving.CarvingSetup`, split over worker processes;
:func:`fig3_landscapes` and :func:`fig3_study` the pair of Fig. 3 (before / after a forbidden
pose).
"""

from __future__ import annotations

import concurrent.futures as _cf
import dataclasses
import functools
import multiprocessing as _mp
import os
from collections.abc import Sequence
from typing import Any

import numpy as np

# --- Landscapes ----------------------------------------------------------------------------
from .carving import (
    CarvingSetup,
    _object_centre,
    make_evaluation_function,
)
from .core import _pose_vector


def compute_landscape(
    setup: CarvingSetup,
    xs: Sequence[float],
    ys: Sequence[float],
    height: float = 1.3,
    *,
    look_at: Sequence[float] | None = None,
    yaw_starts: int = 1,
    processes: int | None = None,
    chunks_per_process: int = 4,
    pool=None,
):
    """f_e and its terms over xs × ys at `height` (m), best orientation per position (NEWUOA over
    the orientation, humanoid_nbv.nbv.compute_landscape) on the carved scene of `setup`.

    Each start faces ``look_at`` (default: the object's centre). ``processes``: worker processes
    (default: the cores; 0: this process); each carves the scene once and builds its own counter.
    ``pool``: a humanoid_nbv.pool.PlanningPool to use instead (the scene is carved once, here;
    the workers get its snapshot through shared memory). Returns a humanoid_nbv.nbv.Landscape
    (arrays (ny, nx)).
    """
    from .nbv import LandscapeOptions, compute_landscape_parallel

    if look_at is None:
        from .scene import builtin_scene

        look_at = _object_centre(builtin_scene(setup.scene))
    processes = (os.cpu_count() or 1) if processes is None else int(processes)
    options = LandscapeOptions(look_at=[float(v) for v in look_at], yaw_starts=int(yaw_starts))
    if pool is not None:
        from .carving import make_planner

        return compute_landscape_parallel(
            make_planner(setup),
            [float(x) for x in xs],
            [float(y) for y in ys],
            float(height),
            setup.nbv_parameters(),
            options,
            chunks_per_process=chunks_per_process,
            pool=pool,
        )
    return compute_landscape_parallel(
        functools.partial(make_evaluation_function, setup),
        [float(x) for x in xs],
        [float(y) for y in ys],
        float(height),
        setup.nbv_parameters(),
        options,
        processes=processes,
        chunks_per_process=chunks_per_process,
    )


def fig3_landscapes(
    setup: CarvingSetup,
    xs: Sequence[float],
    ys: Sequence[float],
    height: float = 1.3,
    *,
    forbidden_xy: Sequence[float] | None = None,
    delta: float = 5.0,
    before: Any = None,
    converge: bool = True,
    max_rounds: int = 4,
    **landscape_options: Any,
):
    """The pair of landscapes of the paper's Fig. 3: before and after adding a forbidden pose.

    As in the paper, the forbidden pose is the pose found initially at a chosen XY position
    (``forbidden_xy``, default: the landscape position with the lowest f_e), i.e. (x, y, height)
    with that position's best orientation. ``delta`` is δ of eq. 12. ``before``: a landscape
    already computed with `setup` over xs × ys at `height` (δ changes nothing without forbidden
    poses), e.g. Fig. 2's, to save computing it again.

    ``converge`` (default): the per-position orientation searches of the two landscapes are
    made to share their starts (:func:`fig3_study`): afterwards f_e after ≥ f_e before at every
    position, exactly (tolerance 0). Without it the two searches are independent, and on the
    step-like f_e the "after" search can find a better orientation than the "before" one did
    (f_e lower after adding a non-negative penalty: the search, not the function).
    Returns (before, after, forbidden_pose (6,)).
    """
    study = fig3_study(
        setup,
        xs,
        ys,
        height,
        forbidden_xy=forbidden_xy,
        delta=delta,
        before=before,
        max_rounds=max_rounds if converge else 0,
        **landscape_options,
    )
    return study.before, study.after, study.forbidden


@dataclasses.dataclass
class Fig3Study:
    """What :func:`fig3_study` measures.

    Attributes:
        before, after: the converged pair (humanoid_nbv.nbv.Landscape, same axes).
        forbidden: the forbidden pose (6,) added for ``after``.
        delta: δ of eq. 12, 1/(m + rad).
        independent_violations: positions where the independent searches (before any refinement)
            had f_e after < f_e before; ``independent_worst``: the most negative after − before
            there (0 when none).
        rounds: refinement rounds run (each: after from before, then before from after).
        violations: positions with f_e after < f_e before at the end (0 when converged: the
            last step of every round is "before from after", which makes it 0 exactly).
        changed_last_round: positions the last round still changed (0: a fixed point).
        tolerance: the tolerance of the monotonicity check, f_e units (0: exact).
        evaluations: f_e evaluations of the whole study (both landscapes and the refinement).
    """

    before: Any
    after: Any
    forbidden: np.ndarray
    delta: float
    independent_violations: int
    independent_worst: float
    rounds: int
    violations: int
    changed_last_round: int
    tolerance: float = 0.0
    evaluations: int = 0


def fig3_study(
    setup: CarvingSetup,
    xs: Sequence[float],
    ys: Sequence[float],
    height: float = 1.3,
    *,
    forbidden_xy: Sequence[float] | None = None,
    forbidden: Any = None,
    delta: float = 5.0,
    before: Any = None,
    max_rounds: int = 4,
    processes: int | None = None,
    **landscape_options: Any,
) -> Fig3Study:
    """Fig. 3's pair with a converged per-position orientation search (issue 15).

    Both landscapes are first computed independently (:func:`compute_landscape`), then refined
    by sharing starts (humanoid_nbv.nbv.refine_landscape): each round, every position of
    "after" also searches from the orientation "before" found there, then every position of
    "before" from the one "after" found; a position keeps the lower f_e. Because K_f ≥ 0,
    f_before(o) ≤ f_after(o) for every pose o, so after "before from after",
    f_e before ≤ f_before(o_after) ≤ f_after(o_after) = f_e after at every position, exactly —
    the minimum over the union of both searches' starts, which adding a non-negative term can
    only raise. Rounds stop when one changes nothing (both landscapes are then the best over
    the same set of starts) or after ``max_rounds`` (0: no refinement, the independent pair).

    ``forbidden``: the forbidden pose (6,) itself; default: the pose "before" found at
    ``forbidden_xy`` (default: its lowest f_e). Other arguments as :func:`compute_landscape`.
    """
    if max_rounds < 0:
        raise ValueError(f"max_rounds must be ≥ 0, got {max_rounds}")
    if before is None:
        before = compute_landscape(setup, xs, ys, height, processes=processes, **landscape_options)
    elif list(before.xs) != [float(x) for x in xs] or list(before.ys) != [float(y) for y in ys]:
        raise ValueError("the given `before` landscape is not over xs × ys")
    if forbidden is None:
        forbidden = _pose_at(before, forbidden_xy)
    forbidden = np.asarray(_pose_vector(forbidden), dtype=float)
    before_setup = setup.with_parameters(delta=delta)
    after_setup = before_setup.with_forbidden(forbidden)
    after = compute_landscape(after_setup, xs, ys, height, processes=processes, **landscape_options)
    evaluations = int(before.total_evaluations) + int(after.total_evaluations)
    rise = np.asarray(after.f_e) - np.asarray(before.f_e)
    independent = int(np.sum(rise < 0))
    worst = float(min(0.0, np.nanmin(rise)))
    rounds = changed = 0
    with _RefinePool(processes) as pool:
        for _ in range(max_rounds):
            rounds += 1
            after2 = pool.refine(after_setup, after, before)
            before2 = pool.refine(before_setup, before, after2)
            changed = int(
                np.sum(np.asarray(after2.f_e) != np.asarray(after.f_e))
                + np.sum(np.asarray(before2.f_e) != np.asarray(before.f_e))
            )
            evaluations += int(after2.total_evaluations) + int(before2.total_evaluations)
            before, after = before2, after2
            if changed == 0:
                break
    violations = int(np.sum(np.asarray(after.f_e) < np.asarray(before.f_e)))
    return Fig3Study(
        before,
        after,
        forbidden,
        float(delta),
        independent,
        worst,
        rounds,
        violations,
        changed,
        0.0,
        evaluations,
    )


def _pose_at(landscape: Any, xy: Sequence[float] | None) -> np.ndarray:
    """The pose (6,) a landscape found at the position nearest `xy` (None: its lowest f_e)."""
    f_e = np.asarray(landscape.f_e)
    if xy is None:
        iy, ix = np.unravel_index(int(np.nanargmin(f_e)), f_e.shape)
    else:
        ix = int(np.argmin(np.abs(np.asarray(landscape.xs) - float(xy[0]))))
        iy = int(np.argmin(np.abs(np.asarray(landscape.ys) - float(xy[1]))))
    return np.array(
        [
            landscape.xs[ix],
            landscape.ys[iy],
            landscape.height,
            float(np.asarray(landscape.roll)[iy, ix]),
            float(np.asarray(landscape.pitch)[iy, ix]),
            float(np.asarray(landscape.yaw)[iy, ix]),
        ]
    )


#: Per worker process of _RefinePool: evaluation functions by CarvingSetup (built once each).
_REFINE_FUNCTIONS: dict[CarvingSetup, Any] = {}


def _refine_part(args: tuple) -> Any:
    from .nbv import refine_landscape

    setup, landscape, seeds, begin, end = args
    f = _REFINE_FUNCTIONS.get(setup)
    if f is None:
        f = _REFINE_FUNCTIONS[setup] = make_evaluation_function(setup)
    return refine_landscape(f, landscape, seeds, None, begin, end)


class _RefinePool:
    """Refines landscapes (humanoid_nbv.nbv.refine_landscape) over worker processes ('spawn':
    a GL context must not be inherited), each building one evaluation function per setup."""

    def __init__(self, processes: int | None) -> None:
        self.processes = (os.cpu_count() or 1) if processes is None else int(processes)
        self._pool: _cf.ProcessPoolExecutor | None = None

    def __enter__(self) -> _RefinePool:
        if self.processes > 0:
            from .render import use_single_threaded_llvmpipe

            self._pool = _cf.ProcessPoolExecutor(
                max_workers=self.processes,
                mp_context=_mp.get_context("spawn"),
                initializer=use_single_threaded_llvmpipe,  # one core per worker process
            )
        return self

    def __exit__(self, *exc: Any) -> None:
        if self._pool is not None:
            self._pool.shutdown()
        _REFINE_FUNCTIONS.clear()

    def refine(self, setup: CarvingSetup, landscape: Any, seeds: Any) -> Any:
        n = len(landscape.xs) * len(landscape.ys)
        if self._pool is None:
            return _refine_part((setup, landscape, seeds, 0, n))
        chunks = max(1, min(n, 4 * self.processes))
        bounds = [round(i * n / chunks) for i in range(chunks + 1)]
        tasks = [(setup, landscape, seeds, b, e) for b, e in zip(bounds[:-1], bounds[1:]) if e > b]
        parts = list(self._pool.map(_refine_part, tasks))
        result = parts[0]
        for part in parts[1:]:
            result.merge(part)
        return result
