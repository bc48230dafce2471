"""Matplotlib 3-D picture of a humanoid posture: capsules, soles, centre of mass, support
polygon and the head camera's viewing frustum."""

from __future__ import annotations

import math
from typing import Any

import numpy as np


def _support_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull (K, 2), counter-clockwise, of 2-D points (N, 2) (monotone chain)."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _capsule_surface(a: np.ndarray, b: np.ndarray, radius: float, n: int = 12):
    """(X, Y, Z) grids of a capsule's surface: a cylinder with two hemispherical caps."""
    axis = b - a
    length = float(np.linalg.norm(axis))
    w = axis / length if length > 1e-12 else np.array([0.0, 0.0, 1.0])
    u = np.cross(w, [1.0, 0.0, 0.0])
    if np.linalg.norm(u) < 1e-6:
        u = np.cross(w, [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    theta = np.linspace(0, 2 * math.pi, n)
    # Profile along the axis: bottom cap, cylinder, top cap.
    phi = np.linspace(-math.pi / 2, 0, n // 2)
    rings = [(radius * math.sin(p), radius * math.cos(p)) for p in phi]
    rings += [(length + radius * math.sin(-p), radius * math.cos(p)) for p in phi[::-1]]
    s = np.array([r[0] for r in rings])[:, None]
    rad = np.array([r[1] for r in rings])[:, None]
    pts = (
        a[None, None, :]
        + s[..., None] * w
        + rad[..., None] * (np.cos(theta)[None, :, None] * u + np.sin(theta)[None, :, None] * v)
    )
    return pts[..., 0], pts[..., 1], pts[..., 2]


def plot_posture(
    model,
    q,
    ax=None,
    camera_intrinsics: Any = None,
    *,
    frustum_depth: float = 0.6,
    support_margin: float | None = 0.02,
    capsule_color: str = "tab:blue",
    capsule_alpha: float = 0.35,
    show_frames: bool = False,
    title: str | None = None,
):
    """Draw the posture q (nq,) of a RobotModel on a 3-D matplotlib axis and return the axis.

    Capsules are translucent surfaces; the soles are filled rectangles on z = 0, the support
    polygon (convex hull of the soles) is outlined on the ground, dashed when inset by
    `support_margin` (m; None to skip); the centre of mass is a point with its ground
    projection; the head camera's frustum reaches `frustum_depth` m. `camera_intrinsics` is any
    object with width, height, fx, fy, cx, cy (pixels, image u right / v down), e.g.
    humanoid_nbv's CameraIntrinsics; by default a 25° horizontal field of view at 4:3.
    """
    import matplotlib.pyplot as plt
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    q = np.asarray(q, dtype=float)
    if ax is None:
        fig = plt.figure(figsize=(6, 6))
        ax = fig.add_subplot(projection="3d")
    segments = model.capsule_segments(q)
    for seg, cap in zip(segments, model.capsules):
        x, y, z = _capsule_surface(seg[0], seg[1], cap.radius)
        ax.plot_surface(x, y, z, color=capsule_color, alpha=capsule_alpha, linewidth=0, shade=True)
    corners = model.sole_corners(q)
    ax.add_collection3d(
        Poly3DCollection([corners[:4], corners[4:]], facecolor="tab:gray", alpha=0.6, edgecolor="k")
    )
    hull = _support_hull(corners[:, :2])
    loop = np.vstack([hull, hull[:1]])
    ax.plot(loop[:, 0], loop[:, 1], 0.0, color="tab:green", lw=1.5, label="support polygon")
    if support_margin:
        inset = _support_hull(model.sole_corners(q, support_margin)[:, :2])
        loop = np.vstack([inset, inset[:1]])
        ax.plot(
            loop[:, 0],
            loop[:, 1],
            0.0,
            color="tab:green",
            lw=1.0,
            ls="--",
            label=f"inset by {support_margin * 100:.0f} cm",
        )
    com = model.center_of_mass(q)
    ax.scatter(*com, color="tab:red", s=30, label="centre of mass")
    ax.plot([com[0], com[0]], [com[1], com[1]], [com[2], 0.0], color="tab:red", lw=0.8, ls=":")
    ax.scatter(com[0], com[1], 0.0, color="tab:red", s=12, marker="x")

    cam = model.frame_pose(q, model.camera_frame)
    if camera_intrinsics is not None:
        k = camera_intrinsics
        w, h, fx, fy, cx, cy = k.width, k.height, k.fx, k.fy, k.cx, k.cy
    else:
        w, h = 4.0, 3.0
        fx = fy = (w / 2) / math.tan(math.radians(25.0) / 2)
        cx, cy = w / 2, h / 2
    # Head frame: x optical axis, y left, z up; pixel (u, v) ↦ ray (1, −(u−cx)/fx, −(v−cy)/fy).
    rays = np.array(
        [[1.0, -(u - cx) / fx, -(v - cy) / fy] for u, v in ((0, 0), (w, 0), (w, h), (0, h))]
    )
    far = (cam[:3, :3] @ (rays * frustum_depth).T).T + cam[:3, 3]
    for p in far:
        ax.plot(*np.column_stack([cam[:3, 3], p]), color="tab:orange", lw=0.8)
    ring = np.vstack([far, far[:1]])
    ax.plot(ring[:, 0], ring[:, 1], ring[:, 2], color="tab:orange", lw=1.0, label="camera")
    if show_frames:
        for frame in (model.camera_frame, model.left_sole_frame, model.right_sole_frame):
            t = model.frame_pose(q, frame)
            for axis, color in zip(range(3), ("r", "g", "b")):
                end = t[:3, 3] + 0.1 * t[:3, axis]
                ax.plot(*np.column_stack([t[:3, 3], end]), color=color, lw=1.0)

    pts = np.vstack([segments.reshape(-1, 3), corners, far, [com]])
    centre = 0.5 * (pts.min(axis=0) + pts.max(axis=0))
    half = 0.5 * float(np.max(pts.max(axis=0) - pts.min(axis=0))) + 0.05
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    bottom = max(0.0, centre[2] - half)  # keep the ground in view
    ax.set_zlim(bottom, bottom + 2 * half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    if title:
        ax.set_title(title)
    ax.legend(loc="upper left", fontsize="small")
    return ax
