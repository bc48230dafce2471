"""One planning worker process as its parent sees it, and what both ends of the pool share
(issue 20; the pool itself is :mod:`humanoid_nbv.pool`, the worker's side
:mod:`humanoid_nbv._pool_worker`)."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import traceback
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from ._core.core import CameraPose
from ._core.nbv import NbvPlanner, compute_landscape, run_start

#: Exceptions a worker's error is raised as in the parent (others become RuntimeError).
_REraisable = {e.__name__: e for e in (ValueError, TypeError, RuntimeError, OSError, MemoryError)}


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity; os.cpu_count() elsewhere)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):
        return max(1, os.cpu_count() or 1)


def resolve_workers(workers: int | None) -> int:
    """``modeling.workers`` as a process count: 0 or None → :func:`available_cores`."""
    if workers is None or int(workers) == 0:
        return available_cores()
    if int(workers) < 0:
        raise ValueError(f"workers must be ≥ 0 (0: one per core), got {workers}")
    return int(workers)


class WorkerError(RuntimeError):
    """A planning worker died, timed out or sent something unexpected."""


class _Worker:
    """One worker process and the parent's end of its socket."""

    def __init__(self, index: int) -> None:
        self.index = index
        parent_sock, child_sock = socket.socketpair()
        # Links not followed (a dev build's modules link into python/, which has no _core).
        package_root = str(Path(os.path.abspath(__file__)).parent.parent)
        env = dict(os.environ)
        env.setdefault("LP_NUM_THREADS", "0")  # the package's worker: llvmpipe on its own thread
        env["PYTHONPATH"] = os.pathsep.join(
            [package_root] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p]
        )
        try:
            self.process = subprocess.Popen(
                [
                    sys.executable,
                    "-m",
                    "humanoid_nbv._pool_worker",
                    str(child_sock.fileno()),
                    str(os.getpid()),
                ],
                pass_fds=[child_sock.fileno()],
                env=env,
                stdin=subprocess.DEVNULL,
            )
        finally:
            child_sock.close()
        self.conn = Connection(parent_sock.detach())
        self.problem: int | None = None  # the problem generation it holds
        self.ready = False

    @property
    def name(self) -> str:
        return f"planning worker {self.index} (pid {self.process.pid})"

    def died(self) -> WorkerError:
        try:
            code = self.process.wait(timeout=2.0)
        except subprocess.TimeoutExpired:
            code = None
        how = (
            "is not answering"
            if code is None
            else f"was killed by signal {-code}"
            if code < 0
            else f"exited with code {code}"
        )
        return WorkerError(f"{self.name} {how} (its stderr is the run's)")

    def kill(self) -> None:
        try:
            self.conn.close()
        except OSError:
            pass
        if self.process.poll() is None:
            self.process.kill()
        try:
            self.process.wait(timeout=5.0)
        except subprocess.TimeoutExpired:  # pragma: no cover - a process SIGKILL does not stop
            pass


def _run_here(planner: NbvPlanner, task: tuple) -> Any:
    """One task (a worker message without its index) on `planner`, in this process."""
    if task[0] == "start":
        _, parameters, pose = task
        return run_start(planner, parameters, CameraPose.from_vector(pose))
    if task[0] == "landscape":
        _, xs, ys, height, parameters, options, begin, end = task
        return compute_landscape(
            planner.evaluation_function, xs, ys, height, parameters, options, begin, end
        )
    raise RuntimeError(f"unknown task {task[0]!r}")


def format_exception(error: BaseException) -> tuple[str, str, str]:
    """(type name, message, traceback) of an exception, for a worker's error reply."""
    return (
        type(error).__name__,
        str(error),
        "".join(traceback.format_exception(type(error), error, error.__traceback__)),
    )
