"""Process hygiene for worker processes (issue 18 W2): a worker dies with its parent.

A killed ``humanoid-nbv model`` used to leave its picture worker (and, through the worker's
inherited pipe, multiprocessing's resource tracker) alive for half an hour, ~140 MB each,
holding the CLI's stdout and stderr open, so that a caller never saw EOF. Workers now call
:func:`die_with_parent` first: Linux delivers SIGKILL to them when the parent dies
(prctl PR_SET_PDEATHSIG), and the tracker then sees its pipe close and exits too.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys

_PR_SET_PDEATHSIG = 1


def die_with_parent(parent_pid: int) -> None:
    """Make this process receive SIGKILL when its parent (pid `parent_pid`) dies; exit at once
    if it died already (before the request took effect). A no-op off Linux."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
        except (OSError, AttributeError):
            pass
    if os.getppid() != parent_pid:
        os._exit(1)
