"""Visibility counter (paper §II-A): N_uv, unknown pixels and landmark pixels per camera pose.

The compiled backends come from ``humanoid_nbv._core.render``; this module adds
:class:`ParallelCounter` (one worker process per core, each owning a GL context: llvmpipe renders
on the calling thread and does not scale across contexts of one process) and
:func:`gl_available` (for tests that need GL).
"""

from __future__ import annotations

import multiprocessing as _mp
from collections.abc import Sequence
from typing import Any

import numpy as _np

from ._core.render import *  # noqa: F403
from ._core.render import (
    GLBackend,
    RenderOptions,
    _counter_from_packed,
    _pack_counter_inputs,
    gl_renderer,
)


def gl_available(backend: GLBackend | str | None = None) -> bool:
    """Whether an off-screen GL context of `backend` (default: any) starts in this process."""
    if isinstance(backend, str):
        backend = {"osmesa": GLBackend.OSMESA, "egl": GLBackend.EGL}[backend.lower()]
    for b in [backend] if backend is not None else [GLBackend.OSMESA, GLBackend.EGL]:
        try:
            gl_renderer(b)
            return True
        except RuntimeError:
            pass
    return False


# --- worker side --------------------------------------------------------------------------
_worker_counter: Any = None


def _worker_init(packed: bytes, backend: str) -> None:
    global _worker_counter
    _worker_counter = _counter_from_packed(packed, backend)


def _worker_count(poses: _np.ndarray) -> dict[str, _np.ndarray]:
    return _worker_counter.count_batch(poses)


def _worker_backend(_: int) -> str:
    return _worker_counter.backend_name


class ParallelCounter:
    """A visibility counter spread over worker processes, one context each.

    Each worker builds its own counter of `backend` from the same snapshot, landmarks,
    intrinsics and options (sent once, serialised, when the pool starts). ``count_batch`` splits
    the poses into one contiguous chunk per worker and returns the results in order, exactly as
    a single counter's ``count_batch`` would. Start-up costs a process spawn and a mesh build per
    worker (about a second); batches of a few hundred poses amortise the inter-process transfer.
    Use it as a context manager or call :meth:`close`.
    """

    def __init__(
        self,
        snapshot: Any,
        landmarks: Sequence[Any],
        intrinsics: Any,
        options: RenderOptions | None = None,
        backend: str = "gl",
        workers: int | None = None,
        start_method: str = "spawn",
    ) -> None:
        options = options if options is not None else RenderOptions()
        packed = _pack_counter_inputs(snapshot, list(landmarks), intrinsics, options)
        # Fail in the caller's process, with the real error, if the backend cannot start.
        probe = _counter_from_packed(packed, backend)
        self.backend_name: str = probe.backend_name
        self.landmark_count = len(landmarks)
        del probe
        self.workers = int(workers) if workers else max(1, min(2, _mp.cpu_count()))
        if self.workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        context = _mp.get_context(start_method)
        self._pool = context.Pool(
            self.workers, initializer=_worker_init, initargs=(packed, self.backend_name)
        )

    def count_batch(self, poses: Any) -> dict[str, _np.ndarray]:
        """Counts of K poses (K, 6): {'unknown_voxels': (K,), 'unknown_pixels': (K,),
        'landmark_pixels': (K, L)}."""
        array = _np.ascontiguousarray(_np.asarray(poses, dtype=_np.float64))
        if array.ndim != 2 or array.shape[1] != 6:
            raise ValueError(f"poses must have shape (K, 6), got {array.shape}")
        if array.shape[0] == 0:
            return {
                "unknown_voxels": _np.zeros(0, _np.int64),
                "unknown_pixels": _np.zeros(0, _np.int64),
                "landmark_pixels": _np.zeros((0, self.landmark_count), _np.int32),
            }
        chunks = [c for c in _np.array_split(array, self.workers) if len(c)]
        parts = self._pool.map(_worker_count, chunks)
        return {key: _np.concatenate([p[key] for p in parts]) for key in parts[0]}

    def count(self, pose: Any) -> dict[str, _np.ndarray]:
        """Counts of one pose (6,) (one round trip to a worker: prefer count_batch)."""
        return self.count_batch(_np.asarray(pose, dtype=_np.float64).reshape(1, 6))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool.join()
            self._pool = None

    def __enter__(self) -> ParallelCounter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:
        pool = getattr(self, "_pool", None)
        if pool is not None:
            pool.terminate()
