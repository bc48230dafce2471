"""A pool of planning worker processes for the starts of one NBV search, and for landscapes
(issue 20; docs/thread_model.md).

llvmpipe renders on the calling thread and two GL contexts in one process do not scale, two
processes do (BENCHMARKS.md "Visibility counter": ×2.0 on two). :class:`PlanningPool` with
``workers`` = N computes on N processes: this one (the calling thread runs tasks on the
caller's own planner, while a feeder thread hands tasks to the workers) and N − 1 worker
processes kept for a whole run. Each
worker builds the step's :class:`~humanoid_nbv.nbv.NbvPlanner` (its own GL context, distance
field and face mesh) from the planning snapshot, which the parent writes once per step into one
shared-memory block (``multiprocessing.shared_memory``: its states and, for a gain criterion,
its occupancy probabilities; the rest of the problem — landmarks, forbidden poses, parameters,
a few kB — is pickled), and runs the starts it is handed
(:func:`~humanoid_nbv.nbv.run_start`). The parent combines the outcomes in start order
(:func:`~humanoid_nbv.nbv.combine_starts`, the one-process search's tie rule), so the best
pose is the same, bit for bit, for every worker count (tests/python/test_pool.py).

The pool is a :class:`~humanoid_nbv.nbv.StartExecutor`: ``session.set_start_executor(pool)`` makes a
:class:`~humanoid_nbv.modeling.ModelingSession` use it (run_modeling does this for
``modeling.workers`` > 1), and ``nbv.plan_with_executor(planner, pool, current)`` is
``planner.plan(current)`` on the pool.

Workers are fresh interpreters (``python -m humanoid_nbv._pool_worker``, like
multiprocessing's 'spawn': a GL context must not be inherited through fork) talking over a
socket pair. They die with their parent: PR_SET_PDEATHSIG (SIGKILL) on Linux, and a closed socket
ends an idle worker anywhere. An exception in a worker is raised in the parent with the
worker's traceback; a worker that dies (a crashing driver, a kill) is a RuntimeError naming it —
never a hang — and the pool then restarts its workers on the next call.

Thread model: one caller at a time (checked: a second concurrent call raises RuntimeError).
PR_SET_PDEATHSIG fires when the *thread* that started a worker exits: create the pool on a
thread that outlives it (the main thread, or the thread that runs the session).
"""

from __future__ import annotations

import collections
import logging
import pickle
import queue
import socket
import subprocess
import threading
import time
from collections.abc import Callable, Sequence
from multiprocessing import shared_memory
from multiprocessing.connection import wait
from typing import Any

import numpy as np

from ._core.core import CameraPose
from ._core.nbv import (
    Landscape,
    LandscapeOptions,
    NbvParameters,
    NbvPlanner,
    StartExecutor,
    StartOutcome,
    plan_with_executor,
)
from ._pool_process import (
    WorkerError,
    _REraisable,
    _run_here,
    _Worker,
    resolve_workers,
)

_log = logging.getLogger(__name__)

#: The criteria whose counters read only the snapshot's states; the workers of any other (a
#: gain criterion, render/information_gain.h) get the snapshot's probabilities too.
_STATE_CRITERIA = ("unknown_voxels", "unknown_pixels")


def longest_first(costs: Sequence[int], count: int) -> list[int] | None:
    """The order to hand out `count` tasks in: by `costs` (one per task, e.g. the evaluations
    each start of the last search took) from the largest down, equal costs in task order; None
    (task order) when there is no cost per task."""
    if len(costs) != count:
        return None
    return sorted(range(count), key=lambda i: -costs[i])


class PlanningPool(StartExecutor):
    """NBV starts and landscapes on ``workers`` processes (0 or None: one per core): this one
    and ``workers`` − 1 worker processes (PlanningPool(1) starts none).

    ``local=False``: ``workers`` worker processes, this one only dispatches.
    ``timeout`` (s): the longest wait for any one reply of a worker (a start or a landscape
    chunk) before the pool gives up on it (WorkerError); None waits as long as the worker
    lives. Use as a context manager or call :meth:`close`."""

    def __init__(
        self, workers: int | None = None, *, timeout: float | None = 600.0, local: bool = True
    ) -> None:
        super().__init__()
        self.workers = resolve_workers(workers)
        #: Whether this process computes too (False: ``workers`` worker processes, this one
        #: only dispatches).
        self.local = bool(local)
        self.timeout = timeout
        self._procs: list[_Worker] = []
        self._shm: shared_memory.SharedMemory | None = None
        self._states: np.ndarray | None = None  # the shared block's view
        self._probabilities: np.ndarray | None = None  # ... and of its probabilities, if any
        self._problem_key: bytes | None = None
        self._generation = 0
        self._message: tuple | None = None  # the current problem's message to the workers
        self._busy = threading.Lock()
        self._closed = False
        #: Evaluations of each start of the last search (index = start): the next search of as
        #: many starts hands them out longest first (see run_starts).
        self._start_costs: list[int] = []
        self._start_workers()

    # --- lifetime -------------------------------------------------------------------------
    def _start_workers(self) -> None:
        # This process is one of the `workers`: the calling thread runs tasks too.
        self._procs = [_Worker(i) for i in range(self._processes)]

    def _kill_workers(self) -> None:
        for w in self._procs:
            w.kill()
        self._procs = []

    def close(self) -> None:
        """Stops the workers and frees the shared memory (idempotent)."""
        if self._closed:
            return
        self._closed = True
        for w in self._procs:
            try:
                w.conn.send(("close",))
            except OSError:
                pass
        deadline = time.monotonic() + 5.0
        for w in self._procs:
            try:
                w.process.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        self._kill_workers()
        if self._shm is not None:
            self._states = None
            self._probabilities = None
            self._shm.close()
            self._shm.unlink()
            self._shm = None

    def __enter__(self) -> PlanningPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __del__(self) -> None:  # pragma: no cover - best effort at interpreter exit
        try:
            self.close()
        except Exception:
            pass

    @property
    def _processes(self) -> int:
        return self.workers - 1 if self.local else self.workers

    @property
    def pids(self) -> list[int]:
        """The workers' process ids (empty after close())."""
        return [w.process.pid for w in self._procs]

    # --- the problem: snapshot in shared memory, the rest pickled -------------------------
    def _publish(self, planner: NbvPlanner) -> int:
        """Makes `planner`'s problem the workers' current one; returns its generation."""
        # The block holds the states (uint8) and, for a gain criterion (which reads them), the
        # occupancy probabilities (float32, at an 8-byte aligned offset after the states); the
        # voxel and pixel criteria's counters read the states only.
        snapshot = planner.snapshot
        states = snapshot.states  # (nx, ny, nz) uint8, read-only view
        probabilities = None
        if str(planner.parameters.criterion) not in _STATE_CRITERIA and snapshot.has_probabilities:
            probabilities = snapshot.probabilities  # (nx, ny, nz) float32, a copy
        offset = -(-states.nbytes // 8) * 8 if probabilities is not None else None
        size = states.nbytes if offset is None else offset + probabilities.nbytes
        state = list(planner.__getstate__())
        origin, resolution, dims = state[0][:3]
        state[0] = (origin, resolution, dims, None, None)
        # The backend that runs in the parent: workers count with the same one (auto could
        # otherwise pick GL in a worker and the ray cast here).
        if planner.backend == "auto" and planner.backend_used in ("osmesa", "egl", "raycast"):
            state[3] = planner.backend_used
        rest = pickle.dumps(tuple(state), protocol=pickle.HIGHEST_PROTOCOL)
        if self._shm is None or self._shm.size < size or self._states is None:
            if self._shm is not None:
                self._states = None
                self._probabilities = None
                self._shm.close()
                self._shm.unlink()
            self._shm = shared_memory.SharedMemory(create=True, size=max(1, size))
            self._states = None
            self._probabilities = None
            self._problem_key = None
        view = np.ndarray(states.shape, dtype=np.uint8, buffer=self._shm.buf)
        pview = (
            None
            if offset is None
            else np.ndarray(states.shape, dtype=np.float32, buffer=self._shm.buf, offset=offset)
        )
        same_states = (
            self._states is not None
            and self._states.shape == states.shape
            and np.array_equal(self._states, states)
        )
        same_probabilities = (probabilities is None and self._probabilities is None) or (
            probabilities is not None
            and self._probabilities is not None
            and self._probabilities.shape == probabilities.shape
            and np.array_equal(self._probabilities, probabilities)
        )
        if same_states and same_probabilities and self._problem_key == rest:
            return self._generation
        # Workers are idle between calls (one caller at a time), so the block may be rewritten.
        if not same_states:
            view[...] = states
        if pview is not None and not same_probabilities:
            pview[...] = probabilities
        self._states = view
        self._probabilities = pview
        self._problem_key = rest
        self._generation += 1
        self._message = (
            "problem",
            self._generation,
            self._shm.name,
            tuple(states.shape),
            offset,
            rest,
        )
        return self._generation

    # --- dispatch -------------------------------------------------------------------------
    def _run(
        self,
        planner: NbvPlanner,
        tasks: Sequence[tuple],
        on_result: Callable[[int, Any], None] | None = None,
        order: Sequence[int] | None = None,
    ) -> list[Any]:
        """Runs every task (a message without its index) on the workers, one in flight per
        worker, handed out in `order` (default: task order); the replies in task order."""
        if self._closed:
            raise RuntimeError("PlanningPool is closed")
        if not self._busy.acquire(blocking=False):
            raise RuntimeError(
                "PlanningPool is in use by another thread: it takes one caller at a time "
                "(docs/thread_model.md)"
            )
        try:
            if len(self._procs) != self._processes:
                self._kill_workers()
                self._start_workers()
            generation = self._publish(planner)
            try:
                return self._dispatch(generation, planner, tasks, on_result, order)
            except BaseException:
                # Replies of tasks still in flight would confuse the next call: start afresh.
                self._kill_workers()
                self._problem_key = None
                raise
        finally:
            self._busy.release()

    def _dispatch(
        self,
        generation: int,
        planner: NbvPlanner,
        tasks: Sequence[tuple],
        on_result: Callable[[int, Any], None] | None,
        order: Sequence[int] | None = None,
    ) -> list[Any]:
        """Hands out the tasks one at a time to each worker process as each becomes free, in
        `order`, from a feeder thread, while the calling thread runs this process's share on
        `planner` itself (GIL released). The share runs on the calling thread because that is
        the thread that built the planner: EGL refuses to make a context current on a second
        thread (EGL_BAD_ACCESS), which failed every pooled search on an EGL-only machine when
        the share ran on a helper thread. `on_result` is called on the calling thread."""
        results: list[Any] = [None] * len(tasks)
        todo = collections.deque(range(len(tasks)) if order is None else order)
        lock = threading.Lock()  # todo is shared with the feeder
        inflight: dict[int, int] = {}  # worker index → task index (the feeder's)
        replies: queue.SimpleQueue = queue.SimpleQueue()  # (task, result), wherever it ran
        failure: list[BaseException] = []  # the feeder's error, raised on the calling thread
        stop = threading.Event()
        wake_read, wake_write = socket.socketpair()  # wakes the feeder when the caller stops

        def next_task() -> int | None:
            with lock:
                return todo.popleft() if todo else None

        def hand_out(w: _Worker) -> None:
            i = next_task()
            if i is None:
                return
            try:
                if w.problem != generation:
                    w.conn.send(self._message)
                    w.problem = generation
                w.conn.send((tasks[i][0], i, *tasks[i][1:]))
            except OSError:
                raise w.died() from None
            inflight[w.index] = i

        def feed() -> None:
            """Until no task is left and every worker has answered, or stop."""
            by_fd = {w.conn.fileno(): w for w in self._procs}
            try:
                for w in self._procs:
                    hand_out(w)
                while inflight and not stop.is_set():
                    waiting = [self._procs[k].conn for k in inflight] + [wake_read]
                    ready = wait(waiting, timeout=self.timeout)
                    if not ready:
                        w = self._procs[next(iter(inflight))]
                        raise WorkerError(
                            f"{w.name}: no reply within {self.timeout} s (PlanningPool.timeout)"
                        )
                    for conn in ready:
                        if conn is wake_read:
                            return  # the caller stopped
                        w = by_fd[conn.fileno()]  # type: ignore[union-attr]
                        try:
                            reply = w.conn.recv()
                        except (EOFError, OSError):
                            raise w.died() from None
                        kind = reply[0]
                        if kind == "ready":
                            w.ready = True
                            continue
                        i = inflight.pop(w.index)
                        if kind == "error":
                            _, index, type_name, message, trace = reply
                            error = _REraisable.get(type_name, RuntimeError)
                            raise error(
                                f"{w.name} failed on task {index}: {type_name}: {message}\n"
                                f"--- worker traceback ---\n{trace}"
                            )
                        if reply[1] != i:
                            raise WorkerError(f"{w.name} answered task {reply[1]}, expected {i}")
                        replies.put((i, reply[2]))
                        hand_out(w)
            except BaseException as error:  # raised by the calling thread
                failure.append(error)
                stop.set()

        def collect() -> None:  # on the calling thread
            while not replies.empty():
                i, result = replies.get()
                results[i] = result
                if on_result is not None:
                    on_result(i, result)

        feeder = threading.Thread(target=feed, name="PlanningPool-feeder", daemon=True)
        try:
            if self.local:
                feeder.start()
                while not stop.is_set():
                    i = next_task()
                    if i is None:
                        break
                    replies.put((i, _run_here(planner, tasks[i])))
                    collect()
                feeder.join()
            else:
                feed()
            if failure:
                raise failure[0]
            collect()
        finally:
            stop.set()
            if feeder.is_alive():
                wake_write.send(b"x")
                feeder.join()
            wake_read.close()
            wake_write.close()
        return results

    # --- StartExecutor ----------------------------------------------------------------------
    def run_starts(
        self,
        planner: NbvPlanner,
        parameters: NbvParameters,
        starts: Sequence[CameraPose],
        done: Callable[[int, StartOutcome], None] | None,
    ) -> list[StartOutcome]:
        """Every start on the workers (see :class:`~humanoid_nbv.nbv.StartExecutor`).

        The starts are handed out longest first, by the evaluations each start of the last
        search took (a modeling run's starts keep their index from view to view: the local
        pattern, the rings), so that the last start to finish is a short one and the
        processes wait less for each other at the end of the search; the outcomes are in start
        order whatever the order of work, so the result does not change."""
        tasks = [("start", parameters, np.asarray(s.vector(), dtype=np.float64)) for s in starts]
        outcomes = self._run(planner, tasks, done, longest_first(self._start_costs, len(tasks)))
        self._start_costs = [int(o.result.evaluations) for o in outcomes]
        return outcomes

    def plan(self, planner: NbvPlanner, current: CameraPose, **kwargs: Any) -> Any:
        """``planner.plan(current)`` with the starts on the workers (same result)."""
        return plan_with_executor(planner, self, current, **kwargs)

    def compute_landscape(
        self,
        planner: NbvPlanner,
        xs: Sequence[float],
        ys: Sequence[float],
        height: float,
        parameters: NbvParameters | None = None,
        options: LandscapeOptions | None = None,
        chunks_per_worker: int = 4,
    ) -> Landscape:
        """:func:`~humanoid_nbv.nbv.compute_landscape` of the planner's evaluation function,
        position ranges spread over the workers and merged (the same landscape as in one
        process: each position's search depends only on the position)."""
        xs, ys = [float(x) for x in xs], [float(y) for y in ys]
        n = len(xs) * len(ys)
        if n == 0:
            raise ValueError("landscape axes must not be empty")
        if chunks_per_worker < 1:
            raise ValueError(f"chunks_per_worker must be ≥ 1, got {chunks_per_worker}")
        options = options if options is not None else LandscapeOptions()
        parameters = parameters if parameters is not None else planner.parameters
        chunks = max(1, min(n, self.workers * chunks_per_worker))
        bounds = [round(i * n / chunks) for i in range(chunks + 1)]
        tasks = [
            ("landscape", xs, ys, float(height), parameters, options, b, e)
            for b, e in zip(bounds[:-1], bounds[1:])
            if e > b
        ]
        parts = self._run(planner, tasks)
        result = parts[0]
        for part in parts[1:]:
            result.merge(part)
        return result
