"""Core types: the camera pose and its Euler convention R = Rz(θz)·Ry(θy)·Rx(θx)."""

from ._core.core import *  # noqa: F403
