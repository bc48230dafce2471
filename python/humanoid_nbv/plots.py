"""Figures of the modeling state, drawn without a display (matplotlib's Agg canvas, no pyplot).

``plot_grid`` draws an occupancy grid (or a planning snapshot) after a view: known occupied,
unknown and free voxels as axis-aligned slices, or a 3D view of the occupied voxels and the
unknown voxels that border free space.

``plot_landscape``, ``plot_fig2`` and ``plot_fig3`` draw landscapes of the evaluation function
(humanoid_nbv.nbv.Landscape: f_e and its terms over XY at a fixed camera height, the paper's
Fig. 2 and Fig. 3), with one colour map, unit and label per quantity (``LANDSCAPE_STYLES``) so
that every figure reads the same way. ``plot_scene`` draws the object mesh in 3D.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from .core import _pose_vector

__all__ = [
    "LANDSCAPE_STYLES",
    "STATE_COLOURS",
    "plot_fig2",
    "plot_fig3",
    "plot_grid",
    "plot_landscape",
    "plot_posture",
    "plot_scene",
]

#: RGB of the voxel states (index = VoxelState value: 0 free, 1 unknown, 2 occupied).
STATE_COLOURS = np.array([[1.0, 1.0, 1.0], [0.62, 0.62, 0.66], [0.70, 0.10, 0.10]])


def _snapshot(grid_or_snapshot: Any):
    from ._core.grid import GridSnapshot, OccupancyGrid

    if isinstance(grid_or_snapshot, OccupancyGrid):
        return grid_or_snapshot.snapshot()
    if isinstance(grid_or_snapshot, GridSnapshot):
        return grid_or_snapshot
    raise TypeError(
        f"plot_grid needs an OccupancyGrid or a GridSnapshot, got {type(grid_or_snapshot).__name__}"
    )


def _default_slices(states: np.ndarray, axis: int, count: int) -> list[int]:
    occupied = np.nonzero(np.any(states == 2, axis=tuple(a for a in range(3) if a != axis)))[0]
    lo, hi = (occupied[0], occupied[-1]) if occupied.size else (0, states.shape[axis] - 1)
    return sorted({int(round(v)) for v in np.linspace(lo, hi, count + 2)[1:-1]}) or [int(lo)]


def plot_grid(
    grid_or_snapshot: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    mode: str = "slices",
    axis: str = "z",
    slices: Sequence[int] | None = None,
    count: int = 4,
    poses: Sequence[Any] = (),
    title: str | None = None,
    dpi: int = 100,
    max_points: int = 20000,
):
    """Draw the grid's states; returns the matplotlib Figure (and writes a PNG when ``path``).

    Args:
        grid_or_snapshot: a humanoid_nbv.grid.OccupancyGrid or GridSnapshot.
        path: PNG file to write (parent folders must exist); None to only return the figure.
        mode: "slices" (one panel per slice, white free / grey unknown / red occupied) or "3d"
            (the occupied voxels that touch free space, and the unknown voxels next to space
            carved free inside the grid, as points).
        axis: the slicing axis "x", "y" or "z" (mode "slices").
        slices: voxel indices along ``axis``; default ``count`` evenly spread over the
            occupied extent.
        poses: camera poses (humanoid_nbv.CameraPose) to mark: position and view direction.
        title: figure title; default the state counts.
        dpi: resolution of the PNG.
        max_points: at most this many points per state in mode "3d" (evenly subsampled).

    Raises:
        ValueError: an unknown mode or axis, or slice indices outside the grid.
        TypeError: not a grid or snapshot.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Patch

    snap = _snapshot(grid_or_snapshot)
    states = np.asarray(snap.states)
    origin = np.asarray(snap.origin, dtype=float)
    r = float(snap.resolution)
    counts = snap.counts()
    heading = title or (
        f"occupied {counts['occupied']} · unknown {counts['unknown']} · free {counts['free']}"
        f"  ({r:g} m voxels)"
    )
    legend = [
        Patch(facecolor=STATE_COLOURS[2], label="occupied"),
        Patch(facecolor=STATE_COLOURS[1], label="unknown"),
        Patch(facecolor=STATE_COLOURS[0], edgecolor="0.5", label="free"),
    ]
    if mode == "slices":
        if axis not in ("x", "y", "z"):
            raise ValueError(f"axis must be 'x', 'y' or 'z', got {axis!r}")
        a = "xyz".index(axis)
        chosen = list(slices) if slices is not None else _default_slices(states, a, count)
        bad = [s for s in chosen if not 0 <= s < states.shape[a]]
        if bad or not chosen:
            raise ValueError(
                f"slice indices must be in [0, {states.shape[a]}) along {axis}, got {chosen}"
            )
        u, v = [b for b in range(3) if b != a]
        columns = min(len(chosen), 4)
        rows = (len(chosen) + columns - 1) // columns
        fig = Figure(figsize=(4.2 * columns, 3.6 * rows + 0.6), dpi=dpi)
        extent = (
            origin[u],
            origin[u] + r * states.shape[u],
            origin[v],
            origin[v] + r * states.shape[v],
        )
        for n, s in enumerate(chosen):
            ax = fig.add_subplot(rows, columns, n + 1)
            layer = np.take(states, s, axis=a)  # (n_u, n_v)
            ax.imshow(
                STATE_COLOURS[layer.T], origin="lower", extent=extent, interpolation="nearest"
            )
            centre = origin[a] + r * (s + 0.5)
            ax.set_title(f"{axis} = {centre:.2f} m (slice {s})", fontsize=9)
            ax.set_xlabel(f"{'xyz'[u]} (m)")
            ax.set_ylabel(f"{'xyz'[v]} (m)")
            for pose in poses:
                p, d = np.asarray(pose.position), np.asarray(pose.view_direction())
                ax.plot(p[u], p[v], "o", color="tab:blue", ms=4)
                ax.arrow(p[u], p[v], d[u], d[v], color="tab:blue", width=0.01 * extent[1])
        fig.legend(handles=legend, loc="lower center", ncol=3, fontsize=8)
    elif mode == "3d":
        from ._core.grid import VoxelState

        fig = Figure(figsize=(7, 6), dpi=dpi)
        ax = fig.add_subplot(1, 1, 1, projection="3d")
        occupied = np.asarray(snap.border_voxels(VoxelState.OCCUPIED))
        # Unknown voxels next to space carved free inside the grid (not those on the grid's
        # outer faces, which touch the known-free outside and would hide everything).
        free = states == 0
        near = np.zeros_like(free)
        for b in range(3):
            lo = [slice(None)] * 3
            hi = [slice(None)] * 3
            lo[b], hi[b] = slice(0, -1), slice(1, None)
            near[tuple(lo)] |= free[tuple(hi)]
            near[tuple(hi)] |= free[tuple(lo)]
        frontier = np.argwhere(near & (states == 1))
        for idx, colour, size in (
            (occupied, STATE_COLOURS[2], 3.0),
            (frontier, STATE_COLOURS[1], 1.0),
        ):
            if idx.size == 0:
                continue
            if len(idx) > max_points:
                idx = idx[np.linspace(0, len(idx) - 1, max_points).astype(int)]
            xyz = origin + r * (idx + 0.5)
            ax.scatter(xyz[:, 0], xyz[:, 1], xyz[:, 2], s=size, color=colour, depthshade=False)
        for pose in poses:
            p, d = np.asarray(pose.position), np.asarray(pose.view_direction())
            ax.quiver(p[0], p[1], p[2], d[0], d[1], d[2], color="tab:blue", length=1.0)
        upper = origin + r * np.asarray(states.shape)
        for b, set_lim in enumerate((ax.set_xlim, ax.set_ylim, ax.set_zlim)):
            set_lim(origin[b], upper[b])
        ax.set_box_aspect(tuple(upper - origin))
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_zlabel("z (m)")
        legend[1] = Patch(facecolor=STATE_COLOURS[1], label="unknown next to carved free space")
        fig.legend(handles=legend[:2], loc="lower center", ncol=2, fontsize=8)
    else:
        raise ValueError(f"mode must be 'slices' or '3d', got {mode!r}")
    fig.suptitle(heading, fontsize=10)
    FigureCanvasAgg(fig)
    if path is not None:
        fig.savefig(os.fspath(path), format="png")
    return fig


# --- Landscapes (paper Fig. 2 and Fig. 3) ---------------------------------------------------

#: Per landscape quantity: (Landscape attribute, label with unit, colour map). The same map is
#: used for a quantity in every figure; lower f_e is better (dark), more N_uv is better (bright).
LANDSCAPE_STYLES: dict[str, tuple[str, str, str]] = {
    "f_e": ("f_e", "f_e (eq. 13, dimensionless)", "viridis"),
    "N_uv": ("unknown_voxels", "N_uv (unknown voxels visible)", "magma"),
    "K_d": ("k_d", "K_d (eq. 2, dimensionless)", "Blues"),
    "K_l": ("k_l", "K_l (eq. 10-11, dimensionless)", "cividis"),
    "K_f": ("k_f", "K_f (eq. 12, dimensionless)", "Reds"),
    "unknown_pixels": ("unknown_pixels", "pixels showing unknown voxels", "magma"),
    "distance": ("distance", "d to the nearest non-free voxel (m)", "Blues_r"),
    "lv": ("landmark_visibility", "lv (eq. 9, landmarks)", "cividis"),
}


def _landscape_array(landscape: Any, quantity: str) -> np.ndarray:
    if quantity not in LANDSCAPE_STYLES:
        raise ValueError(
            f"unknown landscape quantity {quantity!r}; valid: {', '.join(LANDSCAPE_STYLES)}"
        )
    return np.asarray(getattr(landscape, LANDSCAPE_STYLES[quantity][0]), dtype=float)


def _landscape_extent(landscape: Any) -> tuple[float, float, float, float]:
    """imshow extent (m) with each position at the centre of its cell."""
    xs, ys = np.asarray(landscape.xs, float), np.asarray(landscape.ys, float)
    hx = 0.5 * (xs[1] - xs[0]) if len(xs) > 1 else 0.5
    hy = 0.5 * (ys[1] - ys[0]) if len(ys) > 1 else 0.5
    return (xs[0] - hx, xs[-1] + hx, ys[0] - hy, ys[-1] + hy)


def _mark_xy(ax: Any, xy: Any, marker: str, colour: str, size: float, label: str | None) -> None:
    p = np.asarray(xy, dtype=float).ravel()
    if marker == "s":  # hollow square, as in the paper's Fig. 3
        ax.plot(p[0], p[1], "s", ms=size, mfc="none", mec=colour, mew=2.0, label=label)
    else:
        ax.plot(p[0], p[1], marker, ms=size, color=colour, mew=2.5, label=label)


def plot_landscape(
    landscape: Any,
    quantity: str = "f_e",
    ax: Any = None,
    *,
    norm: Any = None,
    carving_pose: Any = None,
    forbidden: Sequence[Any] = (),
    forbidden_colour: str = "white",
    object_bounds: Any = None,
    title: str | None = None,
    colorbar: bool = True,
):
    """One quantity of a landscape over XY (an image with origin at the lower left).

    Args:
        landscape: a humanoid_nbv.nbv.Landscape (arrays (ny, nx) over xs × ys).
        quantity: a key of ``LANDSCAPE_STYLES`` ("f_e", "N_uv", "K_d", "K_l", ...).
        ax: the matplotlib Axes to draw in; default a new Figure with one Axes.
        norm: a matplotlib Normalize shared between panels (Fig. 3); default the data's range.
        carving_pose: the pose of the view that carved the grid (CameraPose or (6,)): a red cross.
        forbidden: forbidden poses (CameraPose or (6,)): hollow squares in ``forbidden_colour``.
        object_bounds: (min (3,), max (3,)) of the object: its footprint as a dashed rectangle.
        title: panel title; default the quantity's label and the height.

    Returns the Axes. Positions not computed (NaN) are drawn light grey.
    """
    from matplotlib import colormaps
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    if ax is None:
        fig = Figure(figsize=(5.2, 4.2))
        ax = fig.add_subplot(1, 1, 1)
    values = _landscape_array(landscape, quantity)
    _, label, cmap_name = LANDSCAPE_STYLES[quantity]
    cmap = colormaps[cmap_name].with_extremes(bad="0.85")
    image = ax.imshow(
        np.ma.masked_invalid(values),
        origin="lower",
        extent=_landscape_extent(landscape),
        cmap=cmap,
        norm=norm,
        interpolation="nearest",
        aspect="equal",
    )
    if object_bounds is not None:
        lo, hi = (np.asarray(b, dtype=float) for b in object_bounds)
        ax.add_patch(
            Rectangle(
                (lo[0], lo[1]),
                hi[0] - lo[0],
                hi[1] - lo[1],
                fill=False,
                ls="--",
                lw=0.8,
                ec="0.5",
            )
        )
    for pose in forbidden:
        _mark_xy(ax, _pose_vector(pose)[:2], "s", forbidden_colour, 9, None)
    if carving_pose is not None:
        _mark_xy(ax, _pose_vector(carving_pose)[:2], "x", "red", 8, None)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title or f"{quantity} at z = {landscape.height:.2f} m", fontsize=9)
    if colorbar:
        bar = ax.figure.colorbar(image, ax=ax, shrink=0.85)
        bar.set_label(label, fontsize=8)
    return ax


def plot_scene(scene: Any, ax: Any = None, *, carving_pose: Any = None, title: str | None = None):
    """The object mesh of a humanoid_nbv.scene.Scene in 3D (m), with the carving camera (a red
    cross and its view direction, 1 m long). Returns the 3D Axes."""
    from matplotlib.figure import Figure
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    if ax is None:
        fig = Figure(figsize=(5, 4.5))
        ax = fig.add_subplot(1, 1, 1, projection="3d")
    mesh = scene.object
    vertices, faces = np.asarray(mesh.vertices), np.asarray(mesh.faces)
    normals = np.asarray(mesh.face_normals())
    # Lambert shading from a fixed light so the shape reads without a GL renderer.
    light = np.array([-0.4, -0.6, 0.7]) / np.linalg.norm([-0.4, -0.6, 0.7])
    shade = 0.35 + 0.65 * np.clip(normals @ light, 0.0, 1.0)
    colours = np.column_stack([0.55 * shade, 0.62 * shade, 0.80 * shade, np.ones_like(shade)])
    ax.add_collection3d(Poly3DCollection(vertices[faces], facecolors=colours, edgecolor="none"))
    lo, hi = (np.asarray(b, dtype=float) for b in scene.object_bounds())
    points = [lo, hi]
    if carving_pose is not None:
        p = _pose_vector(carving_pose)
        from ._core.core import CameraPose

        d = np.asarray(CameraPose(p[:3], p[3:]).view_direction())
        ax.scatter([p[0]], [p[1]], [p[2]], marker="x", s=60, color="red", depthshade=False)
        ax.quiver(p[0], p[1], p[2], d[0], d[1], d[2], color="red", length=1.0)
        points.append(p[:3])
    points = np.array(points)
    lo, hi = points.min(axis=0), points.max(axis=0)
    lo[2] = 0.0
    centre, half = 0.5 * (lo + hi), 0.5 * float(np.max(hi - lo))
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(0.0, 2.0 * half)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title(title or f"scene '{scene.name}' and the carving camera", fontsize=9)
    return ax


def _plot_grid_slice(ax: Any, snapshot: Any, height: float, carving_pose: Any) -> None:
    states = np.asarray(snapshot.states)
    origin, r = np.asarray(snapshot.origin, float), float(snapshot.resolution)
    k = int(np.clip(np.floor((height - origin[2]) / r), 0, states.shape[2] - 1))
    extent = (
        origin[0],
        origin[0] + r * states.shape[0],
        origin[1],
        origin[1] + r * states.shape[1],
    )
    ax.imshow(
        STATE_COLOURS[states[:, :, k].T], origin="lower", extent=extent, interpolation="nearest"
    )
    if carving_pose is not None:
        p = _pose_vector(carving_pose)
        ax.plot(p[0], p[1], "x", color="red", ms=8, mew=2.5)
        ax.set_xlim(min(extent[0], p[0] - 0.5), max(extent[1], p[0] + 0.5))
        ax.set_ylim(min(extent[2], p[1] - 0.5), max(extent[3], p[1] + 0.5))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    z = origin[2] + r * (k + 0.5)
    ax.set_title(
        f"grid at z = {z:.2f} m ({r:g} m voxels)\nwhite free · grey unknown · red occupied",
        fontsize=9,
    )


def _finish(fig: Any, path: str | os.PathLike[str] | None, dpi: int):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    FigureCanvasAgg(fig)
    if path is not None:
        fig.savefig(os.fspath(path), format="png", dpi=dpi)
    return fig


def plot_fig2(
    landscape: Any,
    scene: Any,
    snapshot: Any,
    carving_pose: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    title: str | None = None,
    dpi: int = 100,
):
    """The paper's Fig. 2: the evaluation function's components over XY at a fixed height
    around an object carved once.

    Panels (as in the paper): left-top the scene with the carving camera (red cross), left-bottom
    the occupancy grid at the landscape's height, centre-top f_e, centre-bottom N_uv, right-top
    K_d, right-bottom K_l. At every position the orientation is the best found by NEWUOA (the
    landscape's). The red cross marks the carving camera on every panel.

    Args:
        landscape: humanoid_nbv.nbv.Landscape over xs × ys at its height.
        scene: the humanoid_nbv.scene.Scene that was carved.
        snapshot: the grid (GridSnapshot or OccupancyGrid) the landscape was computed on.
        carving_pose: CameraPose (or (6,)) of the carving view.
        path: PNG to write; None: only return the Figure.

    Returns the matplotlib Figure (Agg canvas, no display needed).
    """
    from matplotlib.figure import Figure

    snap = _snapshot(snapshot)
    bounds = scene.object_bounds()
    fig = Figure(figsize=(15, 8.6))
    plot_scene(scene, fig.add_subplot(2, 3, 1, projection="3d"), carving_pose=carving_pose)
    _plot_grid_slice(fig.add_subplot(2, 3, 4), snap, float(landscape.height), carving_pose)
    for position, quantity in ((2, "f_e"), (5, "N_uv"), (3, "K_d"), (6, "K_l")):
        plot_landscape(
            landscape,
            quantity,
            fig.add_subplot(2, 3, position),
            carving_pose=carving_pose,
            object_bounds=bounds,
        )
    fig.suptitle(
        title
        or (
            f"Fig. 2: f_e and its terms over XY at z = {landscape.height:.2f} m, "
            f"best orientation per position ({len(landscape.xs)}×{len(landscape.ys)} positions)"
        ),
        fontsize=11,
    )
    # Fixed margins: tight_layout costs seconds with a 3D panel and six colour bars.
    fig.subplots_adjust(left=0.05, right=0.96, bottom=0.06, top=0.91, wspace=0.28, hspace=0.28)
    return _finish(fig, path, dpi)


def plot_fig3(
    before: Any,
    after: Any,
    forbidden_pose: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    carving_pose: Any = None,
    object_bounds: Any = None,
    difference: bool = True,
    title: str | None = None,
    dpi: int = 100,
):
    """The paper's Fig. 3: f_e (top) and N_uv (bottom) before (left) and after (centre) a
    forbidden pose is added (eq. 12); each row shares one colour scale, so the two columns
    compare directly. With ``difference`` (default) a third column shows after − before on a
    diverging scale centred on 0, where the constraint's reach is plain to see (not in the
    paper). The forbidden pose's XY is a white square on f_e and a grey square on N_uv, as in
    the paper.

    Args:
        before, after: humanoid_nbv.nbv.Landscape on the same axes and height.
        forbidden_pose: the added forbidden pose (CameraPose or (6,)).
        carving_pose: optional, a red cross; object_bounds: optional footprint rectangle.
        path: PNG to write; None: only return the Figure.

    Raises ValueError when the two landscapes' axes or heights differ.
    """
    from matplotlib import colormaps
    from matplotlib.colors import Normalize, TwoSlopeNorm
    from matplotlib.figure import Figure

    if (
        list(before.xs) != list(after.xs)
        or list(before.ys) != list(after.ys)
        or before.height != after.height
    ):
        raise ValueError("plot_fig3 needs two landscapes over the same xs, ys and height")
    columns = 3 if difference else 2
    fig = Figure(figsize=(5.4 * columns, 9))
    for row, (quantity, colour) in enumerate((("f_e", "white"), ("N_uv", "0.55"))):
        a, b = _landscape_array(before, quantity), _landscape_array(after, quantity)
        both = np.concatenate([a[np.isfinite(a)], b[np.isfinite(b)]])
        norm = Normalize(float(both.min()), float(both.max())) if both.size else None
        for column, (land, when) in enumerate(
            ((before, "initial"), (after, "with forbidden pose"))
        ):
            plot_landscape(
                land,
                quantity,
                fig.add_subplot(2, columns, columns * row + column + 1),
                norm=norm,
                carving_pose=carving_pose,
                forbidden=[forbidden_pose],
                forbidden_colour=colour,
                object_bounds=object_bounds,
                title=f"{quantity}, {when} (z = {land.height:.2f} m)",
            )
        if difference:
            ax = fig.add_subplot(2, columns, columns * row + 3)
            change = b - a
            bound = float(np.nanmax(np.abs(change))) if np.any(np.isfinite(change)) else 0.0
            bound = bound if bound > 0 else 1.0
            image = ax.imshow(
                np.ma.masked_invalid(change),
                origin="lower",
                extent=_landscape_extent(before),
                cmap=colormaps["RdBu_r"].with_extremes(bad="0.85"),
                norm=TwoSlopeNorm(0.0, -bound, bound),
                interpolation="nearest",
            )
            _mark_xy(ax, _pose_vector(forbidden_pose)[:2], "s", "black", 9, None)
            ax.set_xlabel("x (m)")
            ax.set_ylabel("y (m)")
            ax.set_title(f"{quantity}: with forbidden pose − initial", fontsize=9)
            bar = fig.colorbar(image, ax=ax, shrink=0.85)
            bar.set_label(f"change of {LANDSCAPE_STYLES[quantity][1]}", fontsize=8)
    fig.suptitle(
        title or "Fig. 3: influence of a forbidden pose (eq. 12) on f_e and N_uv", fontsize=11
    )
    fig.subplots_adjust(left=0.05, right=0.96, bottom=0.06, top=0.92, wspace=0.3, hspace=0.22)
    return _finish(fig, path, dpi)


def plot_posture(
    model: Any,
    q: Any,
    ax: Any = None,
    *,
    colour: str = "tab:orange",
    linewidth: float = 3.0,
):
    """A whole-body posture as its collision capsules' axes (humanoid_nbv.robot.RobotModel
    capsule_segments(q): (N, 2, 3) world segments, m) in a 3D Axes (new Figure when None), and
    the head camera's view direction. Returns the Axes."""
    from matplotlib.figure import Figure

    if ax is None:
        fig = Figure(figsize=(5, 5))
        ax = fig.add_subplot(1, 1, 1, projection="3d")
    segments = np.asarray(model.capsule_segments(np.asarray(q, dtype=float)))
    for a, b in segments:
        ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color=colour, lw=linewidth)
    camera = model.camera_pose(np.asarray(q, dtype=float))
    p, d = np.asarray(camera.position), np.asarray(camera.view_direction())
    ax.quiver(p[0], p[1], p[2], d[0], d[1], d[2], color="tab:blue", length=0.8)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    return ax
