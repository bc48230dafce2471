"""Virtual stereo sensor: exact CPU ray casting, disparity maps and world point clouds."""

from ._core.sensor import *  # noqa: F403
