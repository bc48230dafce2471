"""The planning worker process of :class:`humanoid_nbv.pool.PlanningPool`:
``python -m humanoid_nbv._pool_worker SOCKET_FD PARENT_PID``.

Messages (pickled over the socket): ``("problem", generation, shm_name, shape, offset, state)`` —
the step's planner: the snapshot's states (uint8, `shape`) in the shared-memory block
`shm_name`, and its occupancy probabilities (float32, `shape`) at byte `offset` of the block
(None: not sent; only a gain criterion reads them), the rest of NbvPlanner's pickled state in
`state` (its snapshot entry without states and probabilities);
``("start", i, parameters, pose)`` → ``("start", i, StartOutcome)``;
``("landscape", i, xs, ys, height, parameters, options, begin, end)`` → ``("landscape", i,
Landscape)``; ``("close",)``. Any exception → ``("error", i, type, message, traceback)``.
"""

from __future__ import annotations

import mmap
import os
import pickle
import sys
from multiprocessing.connection import Connection
from typing import Any

from humanoid_nbv._process import die_with_parent


def _read_block(name: str, shape: tuple[int, ...], offset: int | None) -> tuple[bytes, Any]:
    """The snapshot's states from the shared block, and its float32 probabilities at `offset`
    (None: the block has none) — copies: the planner keeps its own."""
    size = 1
    for n in shape:
        size *= int(n)
    end = size if offset is None else offset + 4 * size

    def split(buffer: Any) -> tuple[bytes, Any]:
        states = bytes(buffer[:size])
        return states, (None if offset is None else bytes(buffer[offset:end]))

    path = f"/dev/shm/{name.lstrip('/')}"
    if os.path.exists(path):  # Linux: map it directly (no resource tracker in the worker)
        with open(path, "rb") as f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ) as m:
            return split(m)
    from multiprocessing import resource_tracker, shared_memory

    shm = shared_memory.SharedMemory(name=name)
    try:
        resource_tracker.unregister(shm._name, "shared_memory")  # the parent owns it
        return split(shm.buf)
    finally:
        shm.close()


def main(argv: list[str]) -> int:
    fd, parent = int(argv[1]), int(argv[2])
    die_with_parent(parent)  # SIGKILL when the parent exits (PR_SET_PDEATHSIG)
    conn = Connection(fd)
    import numpy as np

    from humanoid_nbv._pool_process import format_exception
    from humanoid_nbv.core import CameraPose
    from humanoid_nbv.nbv import NbvPlanner, compute_landscape, run_start

    conn.send(("ready",))
    planner = None
    generation = None
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return 0  # the parent is gone
        kind = message[0]
        if kind == "close":
            return 0
        index = message[1]
        try:
            if kind == "problem":
                _, gen, shm_name, shape, offset, rest = message
                state = list(pickle.loads(rest))
                origin, resolution, dims = state[0][:3]
                state[0] = (origin, resolution, dims, *_read_block(shm_name, shape, offset))
                # Free the previous planner first: its counter leaves its GL context (and
                # compiled program) to the new one (GLVisibilityCounter's context cache).
                planner = None
                planner = NbvPlanner.__new__(NbvPlanner)
                planner.__setstate__(tuple(state))
                generation = gen
                continue
            if planner is None or generation is None:
                raise RuntimeError("a task before any problem")
            if kind == "start":
                _, i, parameters, pose = message
                outcome = run_start(planner, parameters, CameraPose.from_vector(np.asarray(pose)))
                conn.send(("start", i, outcome))
            elif kind == "landscape":
                _, i, xs, ys, height, parameters, options, begin, end = message
                part = compute_landscape(
                    planner.evaluation_function, xs, ys, height, parameters, options, begin, end
                )
                conn.send(("landscape", i, part))
            else:
                raise RuntimeError(f"unknown message {kind!r}")
        except Exception as error:  # sent to the parent, which raises it
            try:
                conn.send(("error", index, *format_exception(error)))
            except OSError:
                return 1
            if kind == "problem":
                planner = None
                generation = None


if __name__ == "__main__":
    sys.exit(main(sys.argv))
