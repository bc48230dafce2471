"""How big the object is against the voxel size: ``resolution = "auto"`` and the warnings
for an object too small for its grid or lying on its side (issue 13, a user's own mesh;
used by :mod:`humanoid_nbv.config`)."""

from __future__ import annotations

import math

#: resolution = "auto": the object's largest extent spans about this many voxels ...
AUTO_VOXELS_ACROSS = 32
#: ... with at most this voxel size (m; the built-in scenes' default) and at most this many
#: voxels in the region of interest (the house at 0.1 m holds 437 000).
AUTO_MAX_RESOLUTION = 0.1
AUTO_MAX_ROI_VOXELS = 4_000_000
#: Fewer voxels than this across the object's largest extent: a warning (the model is a few
#: blocks; "resolution = 'auto'" gives AUTO_VOXELS_ACROSS).
MIN_VOXELS_ACROSS = 10


def _nice_down(x: float) -> float:
    """The largest of 1, 2, 5 × 10^k that is ≤ x (x > 0)."""
    k = math.floor(math.log10(x))
    m = next(m for m in (5, 2, 1) if m * 10.0**k <= x * (1 + 1e-9) or m == 1)
    return round(m * 10.0**k, 12)


def _nice_up(x: float) -> float:
    """The smallest of 1, 2, 5 × 10^k that is ≥ x (x > 0)."""
    k = math.floor(math.log10(x))
    m = next(m for m in (1, 2, 5, 10) if m * 10.0**k >= x * (1 - 1e-9) or m == 10)
    return round(m * 10.0**k, 12)


def auto_resolution(lo, hi, margin: float = 0.5) -> float:
    """``resolution = "auto"``: a voxel size that follows the object's size — its largest
    extent over AUTO_VOXELS_ACROSS, rounded down to 1, 2 or 5 × 10^k m, at most
    AUTO_MAX_RESOLUTION (0.1 m: the built-in scenes' default), and coarse enough (rounded up)
    that the region of interest (bounds grown by `margin`, z from 0) holds at most
    AUTO_MAX_ROI_VOXELS voxels. `lo`, `hi`: the object's bounds (3,), m."""
    lo = [float(v) for v in lo]
    hi = [float(v) for v in hi]
    extent = max(h - a for a, h in zip(lo, hi))
    if not (math.isfinite(extent) and extent > 0):
        raise ValueError(f"resolution 'auto' needs an object with a positive extent, got {extent}")
    r = min(AUTO_MAX_RESOLUTION, _nice_down(extent / AUTO_VOXELS_ACROSS))
    roi = [hi[a] - lo[a] + 2 * margin for a in range(2)] + [max(hi[2], 0.0) + margin]
    volume = roi[0] * roi[1] * roi[2]
    floor = (volume / AUTO_MAX_ROI_VOXELS) ** (1 / 3)
    return max(r, _nice_up(floor)) if r < floor else r


def scene_warnings(scene, resolution: float, mesh_file: bool) -> list[str]:
    """What looks wrong about an object at `resolution` (m), in words: fewer than
    MIN_VOXELS_ACROSS voxels across its largest extent; and, for a mesh file, an object lying
    on its side in an obvious way (one horizontal extent at least twice each other extent:
    a tall object exported y-up or x-up) or one so large that the file is likely in
    millimetres (largest extent over 100 m)."""
    lo, hi = scene.object_bounds()
    size = [float(h - a) for a, h in zip(lo, hi)]
    extent = max(size)
    out = []
    across = extent / resolution
    if across < MIN_VOXELS_ACROSS:
        suggestion = auto_resolution(lo, hi)
        out.append(
            f"the object spans only {across:.1f} voxels across its largest extent "
            f"({extent:.3g} m at resolution {resolution:g} m): the model will be a few blocks "
            f'and its coverage meaningless; use resolution = "auto" ({suggestion:g} m here) '
            "in [modeling], or check the mesh's scale"
        )
    if mesh_file:
        for axis, name in ((0, "x"), (1, "y")):
            others = [size[a] for a in range(3) if a != axis]
            if size[axis] >= 2 * max(others):
                out.append(
                    f"the object looks like it lies on its side: its {name} extent "
                    f"({size[axis]:.3g} m) is more than twice its height ({size[2]:.3g} m) and "
                    f"its other width; if the file's up axis is {name}, pass --up-axis {name} "
                    f'(or up_axis = "{name}" in [scene])'
                )
        if extent > 100:
            out.append(
                f"the object is {extent:.4g} m across: if the file is in millimetres, pass "
                "--scale 0.001 (or scale = 0.001 in [scene])"
            )
    return out
