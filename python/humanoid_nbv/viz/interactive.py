"""The interactive 3-D view of a run (plotly.js, offline): every view's grid as voxel faces, the
camera path and frusta, the robot's capsules in its posture and the true object, with a slider
over the views.

The page stays small and quick by sending each voxel's history rather than one mesh per view:
``known_at`` (the first view after which it is no longer unknown) and ``occupied_at`` (the
first view after which it is occupied), from which the page rebuilds the grid of any view
exactly (views that the two numbers do not explain, e.g. a run with plain log-odds where an
occupied voxel turns free, carry their differing voxels explicitly). For the chosen view the
page draws every face between a non-free voxel and a free neighbour inside the grid (what a
camera in free space can see; GridSnapshot.isBorder's rule), occupied blue and unknown green:
all the voxels, none sampled. ``face_counts`` is the same rule in numpy (the tests compare).

plotly is the optional extra ``viz``; nothing here imports it until a page is written."""

from __future__ import annotations

import base64
import os
from typing import Any

import numpy as np

from .._core.modeling import PostureStatus
from ._mpl import frustum_corners, intrinsics_tuple
from .run_files import Run, load_run

__all__ = ["face_counts", "run_payload", "show_run"]

#: Depth (m) of the camera frusta drawn in the 3-D view.
FRUSTUM_DEPTH = 1.0


def _b64(array: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(array).tobytes()).decode("ascii")


def _round(values: Any, digits: int = 4) -> Any:
    return np.round(np.asarray(values, dtype=float), digits).tolist()


def face_counts(states: Any) -> dict[str, int]:
    """Faces the 3-D view draws for a state grid (nx, ny, nz) uint8: for each non-free voxel,
    one face per free face neighbour inside the grid. Returns {"occupied": n, "unknown": n}."""
    s = np.asarray(states)
    counts = {"occupied": 0, "unknown": 0}
    for axis in range(3):
        a = np.moveaxis(s, axis, 0)
        for lo, hi in ((a[:-1], a[1:]), (a[1:], a[:-1])):  # voxel, its neighbour
            facing = hi == 0
            counts["occupied"] += int(np.count_nonzero(facing & (lo == 2)))
            counts["unknown"] += int(np.count_nonzero(facing & (lo == 1)))
    return counts


def voxel_history(run: Run) -> dict[str, Any]:
    """Every voxel's ``known_at`` / ``occupied_at`` (flat C order (i, j, k); the sentinel
    ``never`` when it never happened) and the explicit ``exceptions`` {view: (flat indices,
    states)} that they do not explain; reads every view's .bt file once."""
    n_views = len(run.views)
    dtype = np.uint8 if n_views < 255 else np.uint16
    never = np.iinfo(dtype).max
    size = int(np.prod(run.dims))
    known_at = np.full(size, never, dtype=dtype)
    occupied_at = np.full(size, never, dtype=dtype)
    grids = []
    for v in range(n_views):
        states = run.states(v).ravel()
        known_at[(states != 1) & (known_at == never)] = v
        occupied_at[(states == 2) & (occupied_at == never)] = v
        grids.append(states)
    exceptions: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for v, states in enumerate(grids):
        rebuilt = np.where(known_at > v, 1, np.where(occupied_at <= v, 2, 0)).astype(np.uint8)
        differ = np.flatnonzero(rebuilt != states)
        if differ.size:
            exceptions[v] = (differ.astype(np.uint32), states[differ].astype(np.uint8))
    return {
        "known_at": known_at,
        "occupied_at": occupied_at,
        "never": int(never),
        "exceptions": exceptions,
        "final_states": grids[-1].reshape(tuple(run.dims)),
    }


def run_payload(run_dir: str | os.PathLike[str] | Run, *, true_object: bool = True) -> dict:
    """Everything the page draws, as JSON-ready values (arrays base64 little-endian)."""
    run = load_run(run_dir)
    history = voxel_history(run)
    robot = run.robot()
    k = intrinsics_tuple(run.camera().intrinsics)
    radii = [float(c.radius) for c in robot.capsules]
    from ..core import CameraPose

    views = []
    for view in run.views:
        achieved = CameraPose(view["achieved"]["position"], view["achieved"]["angles"])
        m = np.asarray(achieved.matrix())
        failed = [
            a["desired"]
            for a in view["posture_attempts"]
            if a["posture_status"] == str(PostureStatus.FAILED)
        ]
        views.append(
            {
                "index": int(view["index"]),
                "camera": _round(m[:3, 3]),
                "frustum": _round(frustum_corners(m, k, FRUSTUM_DEPTH)),
                "failed": [
                    {
                        "camera": _round(p["position"]),
                        "frustum": _round(
                            frustum_corners(
                                np.asarray(CameraPose(p["position"], p["angles"]).matrix()),
                                k,
                                FRUSTUM_DEPTH,
                            )
                        ),
                    }
                    for p in failed
                ],
                "capsules": _round(np.asarray(robot.capsule_segments(np.asarray(view["q"])))),
            }
        )
    payload: dict[str, Any] = {
        "dims": [int(x) for x in run.dims],
        "origin": [float(x) for x in run.origin],
        "resolution": run.resolution,
        "history": {
            "dtype": "uint8" if history["known_at"].dtype == np.uint8 else "uint16",
            "never": history["never"],
            "known_at": _b64(history["known_at"].astype("<u2"))
            if history["known_at"].dtype != np.uint8
            else _b64(history["known_at"]),
            "occupied_at": _b64(history["occupied_at"].astype("<u2"))
            if history["occupied_at"].dtype != np.uint8
            else _b64(history["occupied_at"]),
            "exceptions": {
                str(v): {"index": _b64(idx.astype("<u4")), "state": _b64(st)}
                for v, (idx, st) in history["exceptions"].items()
            },
        },
        "final_faces": face_counts(history["final_states"]),
        "radii": radii,
        "views": views,
        "object": None,
    }
    if true_object:
        mesh = run.scene().object
        payload["object"] = {
            "vertices": _b64(np.asarray(mesh.vertices, dtype="<f4")),
            "faces": _b64(np.asarray(mesh.faces, dtype="<u4")),
        }
    return payload


class _ReportDisplay:
    """What show_run returns: Jupyter shows the report in an iframe (srcdoc: nothing fetched)."""

    def __init__(self, html: str, height: int) -> None:
        self.html = html
        self.height = height

    def _repr_html_(self) -> str:
        import html as _html

        return (
            f'<iframe srcdoc="{_html.escape(self.html, quote=True)}" '
            f'style="width:100%;height:{self.height}px;border:0" '
            'sandbox="allow-scripts"></iframe>'
        )


def show_run(
    run_dir: str | os.PathLike[str], *, true_object: bool = True, height: int = 900
) -> _ReportDisplay:
    """The run's report (3-D view with its slider, coverage, views table, parameters) for a
    Jupyter cell: the same page as ``humanoid-nbv view``, embedded, working offline."""
    from .report import report_html

    return _ReportDisplay(report_html(run_dir, true_object=true_object), height)
