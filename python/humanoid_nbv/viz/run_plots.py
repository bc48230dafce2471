"""Static pictures of a modeling run (paper Fig. 4): the grid with known voxels blue and unknown
voxels green, the robot's posture and its camera frustum; coverage against views; a montage.

matplotlib only (Agg canvas, no pyplot): these work without the optional interactive
dependency (plotly). Equal axes: one metre is the same length along x, y and z."""

from __future__ import annotations

import os
import threading
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from .._core.modeling import PostureStatus
from ._mpl import draw_frustum, label_axes_3d, new_figure, save_png, set_axes_equal
from .posture_plot import draw_capsules

__all__ = [
    "MAX_POINTS",
    "MONTAGE_VIEWS",
    "draw_view",
    "grid_points",
    "plot_coverage",
    "plot_montage",
    "plot_view",
    "render_view_picture",
    "view_picture_data",
]

#: At most this many voxels of each kind are drawn in a static picture (an even, deterministic
#: subsample; the interactive view, humanoid_nbv.viz.show_run, draws all of them).
MAX_POINTS = 9000
#: At most this many view pictures in the montage.
MONTAGE_VIEWS = 11


def _subsample(points: np.ndarray, limit: int) -> np.ndarray:
    if len(points) <= limit:
        return points
    step = int(np.ceil(len(points) / limit))
    return points[::step]


def grid_points(snapshot: Any) -> tuple[np.ndarray, np.ndarray]:
    """World centres (N, 3) of the border voxels that are occupied, and of those unknown."""
    from ..grid import VoxelState

    origin = np.asarray(snapshot.origin)
    r = float(snapshot.resolution)
    out = []
    for state in (VoxelState.OCCUPIED, VoxelState.UNKNOWN):
        ijk = np.asarray(snapshot.border_voxels(state), dtype=float).reshape(-1, 3)
        out.append(origin + r * (ijk + 0.5))
    return out[0], out[1]


def view_picture_data(session: Any, record: Any) -> dict[str, Any]:
    """Everything a view picture needs, as plain arrays (picklable: drawn in another process)."""
    snap = session.snapshot()
    occ, unk = grid_points(snap)
    robot = session.robot
    k = session.camera.intrinsics
    failed = [a.desired for a in record.attempts if a.status == PostureStatus.FAILED]
    return {
        "occupied": _subsample(occ, MAX_POINTS),
        "unknown": _subsample(unk, MAX_POINTS),
        "resolution": float(snap.resolution),
        "box": (np.asarray(snap.origin), np.asarray(snap.upper_corner)),
        "capsules": np.asarray(robot.capsule_segments(record.q)),
        "radii": np.array([c.radius for c in robot.capsules]),
        "camera": np.asarray(robot.camera_pose(record.q).matrix()),
        "intrinsics": (k.width, k.height, k.fx, k.fy, k.cx, k.cy),
        "failed": [np.asarray(p.matrix()) for p in failed],
        "title": (
            f"view {record.index}: revealed {record.revealed}, coverage "
            f"{100 * record.coverage_observable:.1f}% observable / "
            f"{100 * record.coverage_all:.1f}% all"
        ),
    }


def draw_view(ax: Any, data: dict[str, Any]) -> None:
    """Fig. 4 style on a 3-D axis: occupied border voxels blue, unknown green, the robot's
    capsules (grey), its camera frustum (black) and the poses it could not reach (red)."""
    size = max(1.0, 30 * data["resolution"])
    if len(data["unknown"]):
        ax.scatter(*data["unknown"].T, s=size, c="tab:green", marker="s", alpha=0.25, linewidths=0)
    if len(data["occupied"]):
        ax.scatter(*data["occupied"].T, s=size, c="tab:blue", marker="s", alpha=0.8, linewidths=0)
    draw_capsules(ax, data["capsules"], data["radii"], style="lines", colour="dimgray", alpha=0.9)
    draw_frustum(ax, data["camera"], data["intrinsics"], 1.5, "k")
    for m in data["failed"]:
        draw_frustum(ax, m, data["intrinsics"], 1.0, "tab:red")
    cam = data["camera"][:3, 3]
    lo = np.minimum(data["box"][0], cam - 1.0)
    hi = np.maximum(data["box"][1], cam + 1.0)
    lo[2], hi[2] = 0.0, max(hi[2], 2.0)
    set_axes_equal(ax, lo, hi)
    label_axes_3d(ax)
    ax.set_title(data["title"], fontsize=9)


#: The figure that render_view_picture draws every view on in this process (the run's picture
#: worker draws one per view): a new 3-D figure builds its axes, ticks and panes afresh, which
#: is about 40 % of a picture's CPU; only the view's artists are replaced. Its lock: one
#: picture at a time per process.
_VIEW_FIGURE: list[Any] = []
_VIEW_FIGURE_LOCK = threading.Lock()


def _view_axes() -> tuple[Any, Any]:
    """The reusable (figure, 3-D axes) of render_view_picture, emptied of the last view's
    artists (call with _VIEW_FIGURE_LOCK held)."""
    if not _VIEW_FIGURE:
        fig = new_figure((6, 5.5), dpi=90)
        ax = fig.add_subplot(projection="3d")
        ax.view_init(elev=28, azim=-115)
        fig.subplots_adjust(left=0.0, right=1.0, bottom=0.02, top=0.95)
        _VIEW_FIGURE.append((fig, ax))
        return fig, ax
    fig, ax = _VIEW_FIGURE[0]
    for artist in [*ax.collections, *ax.lines, *ax.patches, *ax.texts]:
        artist.remove()
    return fig, ax


def render_view_picture(data: dict[str, Any], path: str) -> str:
    """Write one view's PNG from view_picture_data() (durably); returns the path."""
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    with _VIEW_FIGURE_LOCK:
        fig, ax = _view_axes()
        draw_view(ax, data)
        save_png(fig, path)
    return str(path)


def plot_view(session: Any, record: Any, path: str | os.PathLike[str]) -> None:
    """PNG of one view (after its carving): Fig. 4 style."""
    render_view_picture(view_picture_data(session, record), str(path))


def plot_coverage(log: Mapping[str, Any], path: str | os.PathLike[str] | None = None):
    """Coverage (observable and all surface voxels) against the number of views; returns the
    Figure and writes a PNG when ``path``."""
    from matplotlib.ticker import MaxNLocator

    views = log["views"]
    x = [v["index"] + 1 for v in views]
    fig = new_figure((5, 3.5), dpi=100)
    ax = fig.add_subplot(1, 1, 1)
    marker = len(views) <= 30  # markers only while they stay apart
    ax.plot(
        x,
        [100 * v["coverage_observable"] for v in views],
        "o-" if marker else "-",
        label="observable surface",
    )
    ax.plot(
        x,
        [100 * v["coverage_all"] for v in views],
        "s--" if marker else "--",
        label="all surface voxels",
    )
    target = 100 * float(log["config"]["modeling"]["coverage_target"])
    ax.axhline(target, color="gray", linewidth=0.8, linestyle=":", label="target")
    ax.set_xlabel("views")
    ax.set_ylabel("coverage (%)")
    ax.set_ylim(0, 100)
    ax.xaxis.set_major_locator(MaxNLocator(nbins=10, integer=True))  # readable at 100+ views
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{log['config']['scene']}: coverage against views", fontsize=10)
    fig.tight_layout()
    if path is not None:
        save_png(fig, path)
    return fig


def plot_montage(session: Any, log: Mapping[str, Any], path: str | os.PathLike[str]):
    """Up to MONTAGE_VIEWS view PNGs (read back from views/) and the final model with every
    camera position, on equal axes; returns the Figure and writes the PNG."""
    from matplotlib.image import imread

    out = Path(path).parent
    views = log["views"]
    if len(views) > MONTAGE_VIEWS:  # evenly chosen, first and last included
        keep = np.unique(np.linspace(0, len(views) - 1, MONTAGE_VIEWS).round().astype(int))
        views = [views[i] for i in keep]
    files = [out / v["files"]["picture"] for v in views]
    files = [f for f in files if f.is_file()]
    n = len(files) + 1
    cols = min(4, n)
    rows = int(np.ceil(n / cols))
    fig = new_figure((3.2 * cols, 3.0 * rows), dpi=100)
    for i, f in enumerate(files):
        ax = fig.add_subplot(rows, cols, i + 1)
        ax.imshow(imread(f))
        ax.set_axis_off()
    ax = fig.add_subplot(rows, cols, n, projection="3d")
    snap = session.snapshot()
    occ, _ = grid_points(snap)
    occ = _subsample(occ, 3 * MAX_POINTS)
    if len(occ):
        ax.scatter(*occ.T, s=2, c=occ[:, 2], cmap="viridis", marker="s", linewidths=0)
    for v in log["views"]:
        p = np.asarray(v["achieved"]["position"])
        ax.scatter(*p, c="red", s=12)
        ax.text(*p, str(v["index"]), fontsize=7)
    lo = np.asarray(snap.origin, dtype=float)
    hi = np.asarray(snap.upper_corner, dtype=float)
    cams = np.array([v["achieved"]["position"] for v in log["views"]]).reshape(-1, 3)
    if len(cams):
        lo = np.minimum(lo, cams.min(axis=0) - 0.5)
        hi = np.maximum(hi, cams.max(axis=0) + 0.5)
    lo[2] = 0.0
    set_axes_equal(ax, lo, hi)
    label_axes_3d(ax)
    r = log["result"] or {}
    ax.set_title(
        f"final model: {r.get('views', 0)} views, "
        f"{100 * r.get('coverage_observable', 0):.1f}% observable",
        fontsize=8,
    )
    fig.tight_layout()
    save_png(fig, path)
    return fig
