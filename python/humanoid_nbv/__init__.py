"""humanoid_nbv: autonomous visual modeling of an unknown object by a humanoid robot.

The engine implements Foissotte, Stasse, Wieber and Kheddar, "Using NEWUOA to drive the
autonomous visual modeling of an object by a Humanoid Robot" (ICIA 2009). Each pipeline stage
of the compiled core is a submodule: ``humanoid_nbv.core``, ``humanoid_nbv.scene``, ...
Conventions (frames, units, Euler angles) are documented on :class:`CameraPose`.
"""

from __future__ import annotations

import importlib as _importlib

import numpy as _np

from . import _core

__version__: str = _core.__version__

# pybind11 older than 2.12 (Debian 12 ships 2.10) reads numpy 1.x dtype structs only: with numpy
# 2 it would silently read wrong item sizes. Refuse clearly instead.
if _core.__pybind11_version__ < (2, 12, 0) and int(_np.__version__.split(".")[0]) >= 2:
    raise ImportError(
        f"humanoid_nbv was built with pybind11 {'.'.join(map(str, _core.__pybind11_version__))}, "
        f"which does not support numpy {_np.__version__}: install 'numpy<2' "
        "(scripts/setup.sh does this on Debian 12)"
    )

# One Python module per pipeline stage (humanoid_nbv/<stage>.py re-exports _core.<stage>), in
# pipeline order; a stage not built into this extension is simply absent.
_STAGES = (
    "core",
    "scene",
    "sensor",
    "grid",
    "render",
    "nbv",
    "robot",
    "posture",
    "registration",
    "modeling",
)
for _stage in _STAGES:
    if hasattr(_core, _stage):
        _importlib.import_module(f"{__name__}.{_stage}")

from .core import (  # noqa: E402  (after the numpy check)
    CameraPose,
    euler_from_rotation,
    pose_l1_distance,
    rotation_from_euler,
    wrap_angle,
)

__all__ = [
    "CameraPose",
    "__version__",
    "euler_from_rotation",
    "pose_l1_distance",
    "rotation_from_euler",
    "wrap_angle",
]
