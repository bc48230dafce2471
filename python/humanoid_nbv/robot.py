"""Humanoid robot model from URDF: floating base, kinematics, centre of mass, capsules."""

from __future__ import annotations

import importlib.resources

from ._core.robot import *  # noqa: F403


def default_urdf_path() -> str:
    """Path of the shipped HRP-2-like URDF (humanoid_nbv/data/hrp2_like.urdf)."""
    return str(importlib.resources.files("humanoid_nbv") / "data" / "hrp2_like.urdf")
