"""Occupancy grid over the region of interest, planning snapshots and the distance field."""

from ._core.grid import *  # noqa: F403
