"""Pictures of a modeling run (paper Fig. 4): the grid with known voxels blue and unknown voxels
green, the robot's posture and its camera frustum; coverage against views; a montage."""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

#: At most this many voxels of each kind are drawn (an even, deterministic subsample).
MAX_POINTS = 9000
#: At most this many view pictures in the montage.
MONTAGE_VIEWS = 11


def _matplotlib():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _subsample(points: np.ndarray, limit: int) -> np.ndarray:
    if len(points) <= limit:
        return points
    step = int(np.ceil(len(points) / limit))
    return points[::step]


def grid_points(snapshot) -> tuple[np.ndarray, np.ndarray]:
    """World centres (N, 3) of the border voxels that are occupied, and of those unknown."""
    from .grid import VoxelState

    origin = np.asarray(snapshot.origin)
    r = float(snapshot.resolution)
    out = []
    for state in (VoxelState.OCCUPIED, VoxelState.UNKNOWN):
        ijk = np.asarray(snapshot.border_voxels(state), dtype=float).reshape(-1, 3)
        out.append(origin + r * (ijk + 0.5))
    return out[0], out[1]


def _draw_frustum(ax, matrix: np.ndarray, k: tuple, depth: float, color: str) -> None:
    width, height, fx, fy, cx, cy = k
    R, c = matrix[:3, :3], matrix[:3, 3]
    corners = [(0, 0), (width, 0), (width, height), (0, height)]
    pts = [c + depth * R @ np.array([1.0, -(u - cx) / fx, -(v - cy) / fy]) for u, v in corners]
    for p in pts:
        ax.plot(*np.stack([c, p]).T, color=color, linewidth=0.8)
    ax.plot(*np.stack([*pts, pts[0]]).T, color=color, linewidth=0.8)


def _set_equal(ax, lo: np.ndarray, hi: np.ndarray) -> None:
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(np.max(hi - lo))
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(0, 2 * half)
    ax.set_box_aspect((1, 1, 1))


def view_picture_data(session, record) -> dict[str, Any]:
    """Everything a view picture needs, as plain arrays (picklable: drawn in another process)."""
    snap = session.snapshot()
    occ, unk = grid_points(snap)
    robot = session.robot
    k = session.camera.intrinsics
    failed = [
        a.desired for a in record.attempts if not a.success and not a.reason.startswith("not")
    ]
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


def draw_view(ax, data: dict[str, Any]) -> None:
    """Fig. 4 style on a 3-D axis: occupied border voxels blue, unknown green, the robot's
    capsules (grey), its camera frustum (black) and the poses it could not reach (red)."""
    size = max(1.0, 30 * data["resolution"])
    if len(data["unknown"]):
        ax.scatter(*data["unknown"].T, s=size, c="tab:green", marker="s", alpha=0.25, linewidths=0)
    if len(data["occupied"]):
        ax.scatter(*data["occupied"].T, s=size, c="tab:blue", marker="s", alpha=0.8, linewidths=0)
    for seg, radius in zip(data["capsules"], data["radii"]):
        ax.plot(
            *seg.T,
            color="dimgray",
            linewidth=max(1.5, 60 * radius),
            alpha=0.9,
            solid_capstyle="round",
        )
    _draw_frustum(ax, data["camera"], data["intrinsics"], 1.5, "k")
    for m in data["failed"]:
        _draw_frustum(ax, m, data["intrinsics"], 1.0, "tab:red")
    cam = data["camera"][:3, 3]
    lo = np.minimum(data["box"][0], cam - 1.0)
    hi = np.maximum(data["box"][1], cam + 1.0)
    lo[2], hi[2] = 0.0, max(hi[2], 2.0)
    _set_equal(ax, lo, hi)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(data["title"], fontsize=9)


def render_view_picture(data: dict[str, Any], path: str) -> str:
    """Write one view's PNG from view_picture_data(); returns the path."""
    plt = _matplotlib()
    fig = plt.figure(figsize=(6, 5.5), dpi=90)
    ax = fig.add_subplot(projection="3d")
    ax.view_init(elev=28, azim=-115)
    draw_view(ax, data)
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return str(path)


def plot_view(session, record, path: str | os.PathLike[str]) -> None:
    """PNG of one view (after its carving): Fig. 4 style."""
    render_view_picture(view_picture_data(session, record), str(path))


def plot_coverage(log: Mapping[str, Any], path: str | os.PathLike[str]) -> None:
    """Coverage (observable and all surface voxels) against the number of views."""
    plt = _matplotlib()
    views = log["views"]
    x = [v["index"] + 1 for v in views]
    fig, ax = plt.subplots(figsize=(5, 3.5), dpi=100)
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
    from matplotlib.ticker import MaxNLocator

    ax.xaxis.set_major_locator(MaxNLocator(nbins=10, integer=True))  # readable at 100+ views
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title(f"{log['config']['scene']}: coverage against views", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def plot_montage(session, log: Mapping[str, Any], path: str | os.PathLike[str]) -> None:
    """Up to MONTAGE_VIEWS view PNGs (read back from views/) and the final model with every
    camera position."""
    plt = _matplotlib()
    import matplotlib.image as mpimg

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
    fig = plt.figure(figsize=(3.2 * cols, 3.0 * rows), dpi=100)
    for i, f in enumerate(files):
        ax = fig.add_subplot(rows, cols, i + 1)
        ax.imshow(mpimg.imread(f))
        ax.set_axis_off()
    ax = fig.add_subplot(rows, cols, n, projection="3d")
    occ, _ = grid_points(session.snapshot())
    occ = _subsample(occ, 3 * MAX_POINTS)
    if len(occ):
        ax.scatter(*occ.T, s=2, c=occ[:, 2], cmap="viridis", marker="s", linewidths=0)
    for v in log["views"]:
        p = np.asarray(v["achieved"]["position"])
        ax.scatter(*p, c="red", s=12)
        ax.text(*p, str(v["index"]), fontsize=7)
    snap = session.snapshot()
    lo = np.asarray(snap.origin)
    hi = np.asarray(snap.upper_corner)
    cams = np.array([v["achieved"]["position"] for v in log["views"]]).reshape(-1, 3)
    if len(cams):
        lo = np.minimum(lo, cams.min(axis=0) - 0.5)
        hi = np.maximum(hi, cams.max(axis=0) + 0.5)
    lo[2] = 0
    _set_equal(ax, lo, hi)
    r = log["result"] or {}
    ax.set_title(
        f"final model: {r.get('views', 0)} views, "
        f"{100 * r.get('coverage_observable', 0):.1f}% observable",
        fontsize=8,
    )
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
