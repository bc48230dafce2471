"""Odometry drift and landmark registration (issue 17, docs/design.md §10).

The engine is C++ (``cpp/humanoid_nbv/registration``): :class:`RegistrationOptions` (the
``[registration]`` section of a parameter file, off by default), RANSAC around Eigen's umeyama
(:func:`ransac_rigid`), the drift model (:func:`drift_increment`, :func:`head_noise`), the
per-view :class:`RegistrationRecord` and :func:`model_quality`. This module adds reading a run
log's paths for plots (:func:`paths_from_log`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from ._core.registration import *  # noqa: F403

#: The three camera paths of a run with drift, in the log's ``registration`` records.
PATH_KEYS = ("true_pose", "believed_pose", "corrected_pose")


def paths_from_log(log: Mapping[str, Any]) -> dict[str, np.ndarray]:
    """The true, believed and corrected camera positions along a run (each (V, 3), world / map
    frame, m) and the per-view registration outcome, from a run log (run_log.json as a dict).

    Returns ``{"true": ..., "believed": ..., "corrected": ..., "index": (V,) view indices,
    "success": (V,) bool, "attempted": (V,) bool, "position_error": (V,) m,
    "believed_position_error": (V,) m}``. Raises ValueError when the run had neither drift nor
    registration (its views' ``registration`` records are null).
    """
    views = [v for v in log["views"] if v.get("registration") is not None]
    if not views:
        raise ValueError(
            "the run log has no registration records: run with [registration] drift = true"
        )
    out: dict[str, np.ndarray] = {}
    for key in PATH_KEYS:
        out[key.removesuffix("_pose")] = np.array(
            [v["registration"][key]["position"] for v in views], dtype=np.float64
        ).reshape(-1, 3)
    out["index"] = np.array([v["index"] for v in views], dtype=np.int64)
    for key in ("success", "attempted"):
        out[key] = np.array([v["registration"][key] for v in views], dtype=bool)
    for key in ("position_error", "believed_position_error"):
        out[key] = np.array([v["registration"][key] for v in views], dtype=np.float64)
    return out
