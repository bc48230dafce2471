"""A run's pictures: the worker process that draws them beside the run, and the pictures a
resumed run must redraw (issue 18, W2 and W3; humanoid_nbv.runner uses these)."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ._core.modeling import ModelingSession, PostureStatus


def picture_pool():
    """The picture worker: one process on the other core, which dies with this one (W2)."""
    import concurrent.futures
    import multiprocessing

    from ._process import die_with_parent

    return concurrent.futures.ProcessPoolExecutor(
        max_workers=1,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=die_with_parent,
        initargs=(os.getpid(),),
    )


def picture_worker_died(error: BaseException) -> RuntimeError:
    return RuntimeError(
        f"the picture worker died ({type(error).__name__}: {error}); the views so far are "
        "checkpointed: humanoid-nbv model --resume continues and redraws the missing pictures"
    )


def missing_pictures(session: ModelingSession, log: Mapping[str, Any], out: Path) -> list:
    """(picture data, path) of every logged view whose picture is missing (a run killed, or
    whose picture worker died, before drawing it: W3), rebuilt from the view's grid file and
    its log entry."""
    from types import SimpleNamespace

    from .core import CameraPose
    from .grid import OccupancyGrid
    from .viz.run_plots import view_picture_data

    lo = np.asarray(session.grid_origin, dtype=float)
    hi = lo + np.asarray(session.grid_dims, dtype=float) * float(session.grid_resolution)
    todo = []
    for v in log["views"]:
        path = out / v["files"]["picture"]
        if path.is_file():
            continue
        g = OccupancyGrid.load(str(out / v["files"]["grid"]), lo, hi)
        attempts = [
            SimpleNamespace(
                desired=CameraPose(a["desired"]["position"], a["desired"]["angles"]),
                status=PostureStatus.parse(a["posture_status"]),
                success=a["posture_success"],
                reason=a["posture_reason"],
            )
            for a in v["posture_attempts"]
        ]
        record = SimpleNamespace(
            index=v["index"],
            q=np.asarray(v["q"], dtype=float),
            attempts=attempts,
            revealed=v["revealed"],
            coverage_observable=v["coverage_observable"],
            coverage_all=v["coverage_all"],
        )
        view_session = SimpleNamespace(
            snapshot=g.snapshot, robot=session.robot, camera=session.camera
        )
        todo.append((view_picture_data(view_session, record), str(path)))
    return todo
