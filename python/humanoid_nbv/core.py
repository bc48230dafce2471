"""Core types: the camera pose and its Euler convention R = Rz(θz)·Ry(θy)·Rx(θx)."""

from typing import Any as _Any

import numpy as _np

from ._core.core import *  # noqa: F403


def _pose_vector(pose: _Any) -> _np.ndarray:
    """(x, y, z, θx, θy, θz) (6,) float of a CameraPose or of anything shaped (6,)."""
    if hasattr(pose, "position") and hasattr(pose, "angles"):
        return _np.concatenate([_np.asarray(pose.position, float), _np.asarray(pose.angles, float)])
    v = _np.asarray(pose, dtype=float).ravel()
    if v.shape != (6,):
        raise ValueError(f"a pose must be a CameraPose or a (6,) vector, got shape {v.shape}")
    return v
