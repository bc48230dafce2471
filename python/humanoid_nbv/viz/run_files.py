"""A modeling run read back from its folder (runs/<name>/: run_log.json, grids/view_NN.bt):
the log, the grid after any view, the robot, the camera and the scene it was made with.

Thread model: a Run is immutable after load_run and may be read from several threads; each
call that loads a grid or builds a model makes its own objects."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

__all__ = ["Run", "load_run"]


@dataclass(frozen=True)
class Run:
    """A run folder and its parsed run_log.json (``log``: the dict of docs/run_log.md)."""

    path: Path
    log: dict[str, Any]

    @property
    def views(self) -> list[dict[str, Any]]:
        return list(self.log["views"])

    @property
    def origin(self) -> np.ndarray:
        """Grid ROI min corner (3,), m."""
        return np.asarray(self.log["grid"]["origin"], dtype=float)

    @property
    def resolution(self) -> float:
        """Voxel edge, m."""
        return float(self.log["grid"]["resolution"])

    @property
    def dims(self) -> np.ndarray:
        """(nx, ny, nz) voxels."""
        return np.asarray(self.log["grid"]["dims"], dtype=int)

    def grid_path(self, view: int = -1) -> Path:
        """grids/view_NN.bt of a view (list position; -1: the last view)."""
        return self.path / self.views[view]["files"]["grid"]

    def states(self, view: int = -1) -> np.ndarray:
        """Voxel states (nx, ny, nz) uint8 (0 free, 1 unknown, 2 occupied) after a view (its
        position in ``views``; -1 the last), read from its .bt file over the run's lattice."""
        return np.asarray(self.snapshot(view).states)

    def snapshot(self, view: int = -1) -> Any:
        """The GridSnapshot after a view (see ``states``)."""
        from ..grid import OccupancyGrid

        path = self.grid_path(view)
        if not path.is_file():
            raise FileNotFoundError(f"grid file of view {view} not found: {path}")
        r = self.resolution
        # The lattice's boundaries are multiples of r: a max corner a hair inside the last
        # voxel gives exactly the run's dims.
        upper = self.origin + r * (self.dims - 1e-3)
        snap = OccupancyGrid.load(str(path), self.origin + 1e-3 * r, upper).snapshot()
        if tuple(np.asarray(snap.dims)) != tuple(self.dims):
            raise ValueError(
                f"{path} holds a grid of {tuple(np.asarray(snap.dims))} voxels, the run log "
                f"says {tuple(self.dims)}"
            )
        return snap

    def _config(self) -> dict[str, Any]:
        return self.log["config"]

    def robot(self) -> Any:
        """The RobotModel of the run (the shipped HRP-2-like robot or the run's URDF)."""
        from .. import config

        c = self._config()
        keys = ("robot_urdf", "robot", "robot_source", "camera_frame", "left_sole", "right_sole")
        return config.make_robot(SimpleNamespace(**{k: c.get(k) for k in keys}))

    def camera(self) -> Any:
        """The run's StereoCamera (its intrinsics: CameraIntrinsics, pixels)."""
        from .. import config

        return config.make_camera(self._config().get("camera", {}))

    def scene(self) -> Any:
        """The run's Scene (built-in by name, or the mesh file the run named)."""
        from .. import config

        c = self._config()
        return config.make_scene(
            c["scene"],
            c.get("obstacles", []),
            scale=c.get("scale", 1.0),
            up_axis=c.get("up_axis", "z"),
        )


def load_run(run_dir: str | os.PathLike[str] | Run) -> Run:
    """Read run_dir/run_log.json.

    Raises FileNotFoundError (no such folder or no run_log.json in it), ValueError (not a
    humanoid_nbv run log, or a run without any view)."""
    from ..modeling import SCHEMA

    if isinstance(run_dir, Run):
        return run_dir
    path = Path(run_dir)
    log_path = path / "run_log.json"
    if not path.is_dir():
        raise FileNotFoundError(f"run folder not found: {path}")
    if not log_path.is_file():
        raise FileNotFoundError(f"no run_log.json in {path}: is it a humanoid-nbv model --out?")
    try:
        log = json.loads(log_path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as error:
        raise ValueError(f"{log_path} is not valid JSON: {error}") from None
    if not isinstance(log, dict) or log.get("schema") != SCHEMA:
        raise ValueError(f"{log_path} is not a humanoid_nbv run log (schema {SCHEMA!r})")
    if not log.get("views"):
        raise ValueError(f"{log_path} has no view yet")
    return Run(path, log)
