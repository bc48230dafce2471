"""The modeling run on disk (paper §III-B): run_modeling, checkpoints, the observable cache.

The C++ :class:`ModelingSession` does the work (sense → carve → landmarks → NBV → posture);
:func:`run_modeling` drives it view by view and writes, under the output folder::

    run_log.json            the run log (schema: docs/run_log.md), rewritten after each view
    grids/view_NN.bt        the occupancy grid after view NN (OctoMap binary, octovis)
    views/view_NN.png       picture of view NN (known voxels blue, unknown green, robot, frustum)
    coverage.png            coverage against views
    montage.png             every view's picture side by side, and the final grid
    checkpoint/state.json   the state after the last completed view, the log header, a manifest
    checkpoint/grid_NN.ot   its exact grid (OctoMap full log-odds)
    checkpoint/log/view_NN.json   each completed view's log entry (humanoid_nbv.checkpoint)

Every file is written durably (humanoid_nbv._durable: temporary name, fsync, rename, fsync of
the folder): a failed write is an OSError naming the file that stops the run, and the previous
checkpoint stays intact.

``resume=True`` continues from ``checkpoint/state.json`` (its manifest checked first: sizes and
SHA-256 of the grid and of the log's view files, the configuration's and the scene's hash) and
ends with the same final grid and the same log (timings aside) as an uninterrupted run with the
same configuration; pictures missing from the interrupted run are drawn again.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ._core.modeling import ModelingSession, SessionState
from ._durable import write_text_durably
from ._run_pictures import missing_pictures, picture_pool, picture_worker_died
from .checkpoint import CheckpointError, CheckpointWriter, read_checkpoint, scene_digest
from .config import RunConfig, build_session
from .observable_cache import observable_mask
from .records import (
    OBSERVABLE_DEFINITION,
    SCHEMA,
    SCHEMA_VERSION,
    state_dict,
    state_from_dict,
    timing_dict,
    view_dict,
)

_log = logging.getLogger(__name__)


def config_digest(full: Mapping[str, Any]) -> str:
    """SHA-256 of a run's configuration (RunConfig.to_dict()): the checkpoints' key.
    modeling.workers changes where the NBV starts run, not the result: not in the key, so a
    run resumes with any worker count."""
    modeling = {k: v for k, v in full["modeling"].items() if k != "workers"}
    keyed = {**full, "modeling": modeling}
    return hashlib.sha256(json.dumps(keyed, sort_keys=True).encode()).hexdigest()


def _write_json(path: Path, data: Any) -> None:
    """JSON written durably (humanoid_nbv._durable, core/durable_file): OSError naming the
    file on failure, the previous file intact."""
    write_text_durably(path, json.dumps(data, indent=1) + "\n")


@dataclass
class RunResult:
    out: Path
    log: dict[str, Any]

    @property
    def views(self) -> list[dict[str, Any]]:
        return self.log["views"]


def _summary(log: dict[str, Any], state: SessionState, session: ModelingSession) -> dict:
    views = log["views"]
    last = views[-1] if views else None
    failures = sum(v["posture_failures"] for v in views)
    return {
        "finished": bool(state.finished),
        "stop_reason": str(state.stop_reason) or None,
        "views": len(views),
        "coverage_all": last["coverage_all"] if last else 0.0,
        "coverage_observable": last["coverage_observable"] if last else 0.0,
        "surface_covered": last["surface_covered"] if last else 0,
        "observable_covered": last["observable_covered"] if last else 0,
        "unknown_left": last["unknown_left"] if last else None,
        "posture_failures": failures,
        "forbidden_poses": len(state.forbidden),
        "landmarks": len(state.landmarks),
        "nbv_evaluations": sum(v["nbv_evaluations"] for v in views),
        "backend": log.get("backend"),
    }


_GL_WARNING_PRINTED: list[str] = []


def _isolate_gl(backend: str) -> bool:
    """GL drivers are probed in a child process before this one loads them (render.isolate_gl):
    a crashing driver becomes a one-line warning and the CPU fallback, never exit 139. Called
    before the first ModelingSession of the process is built (the CLI's up-front check, then
    run_modeling), so that the session's own probe (python/bindings/gl_probe.h) finds nothing
    new to warn about; the line is printed once per process. Whether a GL backend is off."""
    from . import _core

    if hasattr(_core, "render"):
        from .render import isolate_gl

        warning = isolate_gl(backend)
        if warning:
            if not _GL_WARNING_PRINTED:
                print(f"humanoid-nbv: warning: {warning}", file=sys.stderr)
                _GL_WARNING_PRINTED.append(warning)
            return True
    return False


def _planning_pool(session: ModelingSession, modeling: Mapping[str, Any]) -> Any:
    """The worker pool of modeling.workers (issue 20: the starts of each NBV search on that many
    processes, same result), attached to the session; None for 1 worker or a baseline planner."""
    from .pool import PlanningPool, resolve_workers

    workers = resolve_workers(int(modeling["workers"]))
    if workers <= 1 or str(modeling["planner"]) != "nbv":
        return None
    pool = PlanningPool(workers)
    session.set_start_executor(pool)
    return pool


def run_modeling(
    config: RunConfig,
    out: str | os.PathLike[str],
    *,
    resume: bool = False,
    progress: bool = True,
    after_view: Callable[[dict[str, Any]], None] | None = None,
) -> RunResult:
    """Run (or resume) the modeling loop of `config`, writing everything under `out`."""
    from . import __version__
    from ._progress import tqdm_class

    tqdm = tqdm_class()

    t_start = time.perf_counter()
    out = Path(out)
    ckpt_dir = out / "checkpoint"
    state_path = ckpt_dir / "state.json"
    full = config.to_dict()
    gl_warned = _isolate_gl(str(full["modeling"]["backend"]))  # before the session's own probe
    session = build_session(config)
    config_key = config_digest(full)
    # Started now (after the GL probe, whose HNBV_GL_DISABLE they inherit), so that their
    # start-up overlaps the observable surface.
    planning_pool = _planning_pool(session, full["modeling"])

    t0 = time.perf_counter()
    mask, cached = observable_mask(session, full["observable"])
    session.set_observable_mask(mask)
    observable_seconds = time.perf_counter() - t0

    log: dict[str, Any] = {
        "schema": SCHEMA,
        "schema_version": SCHEMA_VERSION,
        "software": {"humanoid_nbv": __version__},
        "config": full,
        "robot": {
            "name": session.robot.name,
            "nq": int(session.robot.nq),
            # The NBV's camera height range after modeling.fit_camera_height_to_robot.
            "camera_height_range": [
                float(session.nbv_parameters.z_min),
                float(session.nbv_parameters.z_max),
            ],
        },
        "grid": {
            "origin": [float(x) for x in session.grid_origin],
            "resolution": float(session.grid_resolution),
            "dims": [int(x) for x in session.grid_dims],
        },
        "ground_truth": {
            "surface_voxels": int(session.ground_truth.size),
            "observable_voxels": int(session.observable_count),
            "observable_definition": OBSERVABLE_DEFINITION,
        },
        "backend": None,
        "backend_fallback": None,
        "views": [],
        "result": None,
        "timings": {
            "views": [],
            "observable_seconds": observable_seconds,
            "observable_cached": cached,
            "pictures_seconds": 0.0,
            "total_seconds": 0.0,
            "runs": [],
        },
    }

    max_views = int(full["modeling"]["max_views"])
    scene_key = scene_digest(
        session.scene, session.grid_origin, session.grid_resolution, session.grid_dims
    )
    if resume and state_path.is_file():
        # Manifest, configuration, scene, indices and the log's view files checked before the
        # session is touched.
        grid_file, saved_state, previous, checkpoints = read_checkpoint(
            ckpt_dir, config_key, scene_key, max_views, int(session.robot.nq)
        )
        try:
            restored = state_from_dict(saved_state)
        except (KeyError, TypeError, ValueError) as e:
            raise CheckpointError(f"{state_path}: its state cannot be restored ({e})") from None
        session.restore_from_file(str(grid_file), restored)
        next_view = int(saved_state["next_view"])
        previous["timings"]["runs"].append({"resumed_at_view": next_view})
        previous["timings"]["observable_seconds"] += observable_seconds
        log = previous
        _log.info("resuming %s at view %d", out, next_view)
    else:
        # Nothing to resume (or resume not asked for): start afresh.
        checkpoints = CheckpointWriter(ckpt_dir, config_key, scene_key)
    base_seconds = float(log["timings"].get("total_seconds", 0.0))
    for sub in ("grids", "views", "checkpoint"):
        (out / sub).mkdir(parents=True, exist_ok=True)
    log_path = out / "run_log.json"

    bar = tqdm(
        total=max_views,
        initial=len(log["views"]),
        desc="views",
        unit="view",
        disable=not progress,
        leave=True,
    )
    nbv_bar = None

    def callback(event) -> None:
        nonlocal nbv_bar
        if not progress:
            return
        if event.search is not None:
            s = event.search
            if nbv_bar is None:
                nbv_bar = tqdm(total=s.starts, desc="  NBV", unit="start", leave=False)
            nbv_bar.n = s.start + (1 if s.run > 0 else 0)
            nbv_bar.set_postfix(
                attempt=event.attempt, evals=s.evaluations, best=f"{s.best_value:.0f}"
            )
            nbv_bar.refresh()
        elif event.stage != "nbv" and nbv_bar is not None:
            nbv_bar.close()
            nbv_bar = None
        bar.set_postfix(view=event.view, stage=event.stage)

    pictures = None
    pending = []
    if config.pictures:
        from concurrent.futures.process import BrokenProcessPool

        from .viz.run_plots import render_view_picture

        # Pictures are drawn in one worker process, on the other core, while the loop goes on;
        # those missing from an interrupted run are drawn again first.
        pictures = picture_pool()
        try:
            for data, path in missing_pictures(session, log, out):
                pending.append(pictures.submit(render_view_picture, data, path))
        except BrokenProcessPool as e:
            pictures.shutdown(cancel_futures=True)
            raise picture_worker_died(e) from None
    try:
        while not session.finished:
            record = session.step(callback)
            if nbv_bar is not None:
                nbv_bar.close()
                nbv_bar = None
            view = view_dict(record)
            timing = timing_dict(record)
            session.save_grid(str(out / view["files"]["grid"]))
            t_pic = time.perf_counter()
            if pictures is not None:
                from .viz.run_plots import render_view_picture, view_picture_data

                data = view_picture_data(session, record)
                path = str(out / view["files"]["picture"])
                try:
                    pending.append(pictures.submit(render_view_picture, data, path))
                except BrokenProcessPool as e:
                    raise picture_worker_died(e) from None
            timing["pictures"] = time.perf_counter() - t_pic
            log["views"].append(view)
            log["timings"]["views"].append(timing)
            log["backend"] = session.backend_used or log["backend"]
            if session.backend_fallback and not log.get("backend_fallback"):
                log["backend_fallback"] = session.backend_fallback
                if not gl_warned:  # the probe's warning said it already: one line, not two
                    _log.warning("%s", session.backend_fallback)
            state = session.state
            log["result"] = _summary(log, state, session)
            log["timings"]["total_seconds"] = base_seconds + time.perf_counter() - t_start
            # Checkpoint: the view's log file and the grid first (new names), then the state
            # naming them, each durably (humanoid_nbv.checkpoint).
            grid_name = f"grid_{record.index:02d}.ot"
            session.save_grid(str(ckpt_dir / grid_name))
            checkpoints.write(grid_name, state_dict(state), log)
            _write_json(log_path, log)
            _log.debug(
                "view %d: revealed %d, coverage_observable %.3f",
                view["index"],
                view["revealed"],
                view["coverage_observable"],
            )
            bar.update(1)
            bar.set_postfix(cov=f"{view['coverage_observable']:.3f}", revealed=view["revealed"])
            if after_view is not None:
                after_view(view)
    finally:
        if planning_pool is not None:
            session.set_start_executor(None)
            planning_pool.close()
        if nbv_bar is not None:
            nbv_bar.close()
        bar.close()
        if pictures is not None:
            try:
                for f in pending:
                    f.result()
            except BrokenProcessPool as e:
                raise picture_worker_died(e) from None
            finally:
                pictures.shutdown(cancel_futures=True)

    state = session.state
    log["result"] = _summary(log, state, session)
    t_pic = time.perf_counter()
    if config.pictures:
        from .viz.run_plots import plot_coverage, plot_montage

        plot_coverage(log, out / "coverage.png")
        plot_montage(session, log, out / "montage.png")
    log["timings"]["pictures_seconds"] = time.perf_counter() - t_pic
    log["timings"]["total_seconds"] = base_seconds + time.perf_counter() - t_start
    _write_json(log_path, log)
    return RunResult(out, log)
