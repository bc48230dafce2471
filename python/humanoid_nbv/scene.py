"""Scenes: the object's triangle mesh, obstacle boxes, built-in scenes and user mesh files.

``load_mesh(path)`` reads OBJ, PLY and STL files. It uses trimesh (the optional extra
``humanoid_nbv[mesh]``) when installed, since trimesh reads every flavour of these formats
(binary PLY, OBJ groups and materials, ...); without it a small reader here handles OBJ (v/f
lines, polygons fanned into triangles, negative indices), ASCII and binary STL (vertices merged)
and ASCII PLY, and anything else raises a ValueError that names the missing extra.
"""

from __future__ import annotations

import os
import struct
from pathlib import Path

import numpy as np

from ._core.scene import *  # noqa: F403
from ._core.scene import Scene, TriangleMesh

__all__ = ["UP_AXES", "Scene", "TriangleMesh", "builtin_scene", "builtin_scene_names",
           "load_mesh", "scene_from_mesh"]  # fmt: skip

from ._core.scene import builtin_scene, builtin_scene_names  # noqa: E402

_FORMATS = (".obj", ".ply", ".stl")

#: The file's up axis → the rotation (3, 3) that turns it into the world's +z (right-handed:
#: a proper rotation, no mirror). "y" is the usual up axis of OBJ/glTF exports.
_UP_ROTATIONS = {
    "z": ((1, 0, 0), (0, 1, 0), (0, 0, 1)),
    "-z": ((1, 0, 0), (0, -1, 0), (0, 0, -1)),  # 180° about x
    "y": ((1, 0, 0), (0, 0, -1), (0, 1, 0)),  # +90° about x: y → z, z → −y
    "-y": ((1, 0, 0), (0, 0, 1), (0, -1, 0)),  # −90° about x
    "x": ((0, 0, -1), (0, 1, 0), (1, 0, 0)),  # −90° about y: x → z, z → −x
    "-x": ((0, 0, 1), (0, 1, 0), (-1, 0, 0)),  # +90° about y
}
#: Accepted values of load_mesh's ``up_axis`` (and the [scene] key / --up-axis flag).
UP_AXES = tuple(_UP_ROTATIONS)


def load_mesh(
    path: str | os.PathLike[str],
    *,
    scale: float = 1.0,
    up_axis: str = "z",
    place_on_ground: bool = False,
    use_trimesh: bool | None = None,
) -> TriangleMesh:
    """Read an OBJ, PLY or STL file as a validated TriangleMesh (world frame, metres).

    Args:
        path: the mesh file.
        scale: factor applied to the coordinates (e.g. 0.001 for a file in millimetres).
        up_axis: the file's up axis (one of :data:`UP_AXES`: "z", "y", "x", "-z", "-y",
            "-x"), turned into the world's +z by a rotation (e.g. "y" for the y-up convention
            of many OBJ exports).
        place_on_ground: translate the mesh so that it is centred on the origin in x, y and
            its lowest point is at z = 0 (the convention of the built-in scenes).
        use_trimesh: True to require trimesh, False to use the built-in reader, None (default)
            to use trimesh when it is installed.

    Raises:
        FileNotFoundError: no such file.
        ValueError: an unsupported format, a file the reader cannot parse (naming the extra
            ``humanoid_nbv[mesh]`` when trimesh would help), or an invalid mesh (NaN
            coordinates, bad indices, degenerate faces).
    """
    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"mesh file not found: {p}")
    ext = p.suffix.lower()
    if ext not in _FORMATS:
        raise ValueError(f"unsupported mesh format '{ext}' ({p}); expected one of {_FORMATS}")
    if not (np.isfinite(scale) and scale > 0):
        raise ValueError(f"scale must be positive and finite, got {scale}")
    if up_axis not in _UP_ROTATIONS:
        raise ValueError(f"up_axis must be one of {', '.join(UP_AXES)}, got {up_axis!r}")
    trimesh = None
    if use_trimesh is not False:
        try:
            import trimesh  # type: ignore[import-not-found,no-redef]
        except ImportError:
            if use_trimesh:
                raise ValueError(
                    "use_trimesh=True needs trimesh: pip install 'humanoid_nbv[mesh]'"
                ) from None
    if trimesh is not None:
        try:
            loaded = trimesh.load(str(p), force="mesh", process=True)
        except Exception as error:  # trimesh raises many types on bad files
            raise ValueError(f"trimesh could not read {p}: {error}") from error
        vertices = np.asarray(loaded.vertices, dtype=np.float64)
        faces = np.asarray(loaded.faces, dtype=np.int64)
    else:
        vertices, faces = _read_builtin(p, ext)
    if faces.size == 0:
        raise ValueError(f"{p} holds no triangles")
    if up_axis != "z":
        vertices = vertices @ np.array(_UP_ROTATIONS[up_axis], dtype=np.float64).T
    vertices = vertices * float(scale)
    if place_on_ground and np.isfinite(vertices).all():
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        vertices = vertices - np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    return TriangleMesh(vertices, faces)


def scene_from_mesh(
    path: str | os.PathLike[str], name: str | None = None, obstacles=(), **load_options
) -> Scene:
    """A Scene whose object is the mesh file at ``path`` (see load_mesh for the options)."""
    mesh = load_mesh(path, **load_options)
    return Scene(name or Path(path).stem, mesh, list(obstacles))


def _missing_extra(p: Path, what: str) -> ValueError:
    return ValueError(
        f"cannot read {p}: {what} is not supported by the built-in reader; "
        "install the optional extra humanoid_nbv[mesh] (trimesh)"
    )


def _read_builtin(p: Path, ext: str) -> tuple[np.ndarray, np.ndarray]:
    if ext == ".obj":
        return _read_obj(p)
    if ext == ".stl":
        return _read_stl(p)
    return _read_ply(p)


def _fan(polygon: list[int]) -> list[list[int]]:
    return [[polygon[0], polygon[i], polygon[i + 1]] for i in range(1, len(polygon) - 1)]


def _read_obj(p: Path) -> tuple[np.ndarray, np.ndarray]:
    vertices: list[list[float]] = []
    faces: list[list[int]] = []
    with p.open("r", errors="replace") as f:
        for number, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            try:
                if parts[0] == "v":
                    vertices.append([float(x) for x in parts[1:4]])
                    if len(vertices[-1]) != 3:
                        raise ValueError("a vertex needs 3 coordinates")
                elif parts[0] == "f":
                    polygon = []
                    for token in parts[1:]:
                        index = int(token.split("/")[0])
                        polygon.append(index - 1 if index > 0 else len(vertices) + index)
                    if len(polygon) < 3:
                        raise ValueError("a face needs at least 3 vertices")
                    faces.extend(_fan(polygon))
            except ValueError as error:
                raise ValueError(f"{p}:{number}: bad OBJ line {line.strip()!r}: {error}") from None
    return np.array(vertices, dtype=np.float64).reshape(-1, 3), np.array(
        faces, dtype=np.int64
    ).reshape(-1, 3)


def _merge_vertices(triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    corners = triangles.reshape(-1, 3)
    unique, inverse = np.unique(corners, axis=0, return_inverse=True)
    return unique, inverse.reshape(-1, 3)


def _read_stl(p: Path) -> tuple[np.ndarray, np.ndarray]:
    data = p.read_bytes()
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            record = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
            tris = np.frombuffer(data, dtype=record, count=count, offset=84)["v"]
            return _merge_vertices(tris.astype(np.float64))
    text = data.decode("ascii", errors="replace")
    if not text.lstrip().startswith("solid"):
        raise ValueError(f"{p} is neither a binary STL (size mismatch) nor an ASCII STL")
    coords = []
    for number, line in enumerate(text.splitlines(), 1):
        parts = line.split()
        if parts and parts[0] == "vertex":
            try:
                coords.append([float(x) for x in parts[1:4]])
            except ValueError:
                raise ValueError(f"{p}:{number}: bad STL vertex line {line.strip()!r}") from None
    if len(coords) % 3:
        raise ValueError(f"{p}: ASCII STL has {len(coords)} vertices, not a multiple of 3")
    return _merge_vertices(np.array(coords, dtype=np.float64).reshape(-1, 3, 3))


def _read_ply(p: Path) -> tuple[np.ndarray, np.ndarray]:
    with p.open("rb") as f:
        if f.readline().strip() != b"ply":
            raise ValueError(f"{p} is not a PLY file (no 'ply' magic)")
        fmt = None
        elements: list[tuple[str, int, list[list[str]]]] = []
        while True:
            line = f.readline()
            if not line:
                raise ValueError(f"{p}: PLY header has no end_header")
            parts = line.decode("ascii", errors="replace").split()
            if not parts or parts[0] in ("comment", "obj_info"):
                continue
            if parts[0] == "format":
                fmt = parts[1]
            elif parts[0] == "element":
                elements.append((parts[1], int(parts[2]), []))
            elif parts[0] == "property" and elements:
                elements[-1][2].append(parts[1:])
            elif parts[0] == "end_header":
                break
        if fmt != "ascii":
            raise _missing_extra(p, f"PLY format '{fmt}'")
        tokens = f.read().decode("ascii", errors="replace").split()
    position = 0
    vertices = np.zeros((0, 3))
    faces: list[list[int]] = []
    try:
        for name, count, properties in elements:
            if name == "vertex":
                names = [prop[-1] for prop in properties]
                if any(prop[0] == "list" for prop in properties):
                    raise _missing_extra(p, "PLY vertex list properties")
                n = len(names)
                values = np.array(tokens[position : position + n * count], dtype=np.float64)
                position += n * count
                values = values.reshape(count, n)
                vertices = values[:, [names.index(a) for a in ("x", "y", "z")]]
            elif name == "face":
                for _ in range(count):
                    for prop in properties:
                        if prop[0] == "list":
                            k = int(tokens[position])
                            polygon = [int(t) for t in tokens[position + 1 : position + 1 + k]]
                            position += 1 + k
                            if prop[-1] in ("vertex_indices", "vertex_index"):
                                faces.extend(_fan(polygon))
                        else:
                            position += 1
            else:
                for _ in range(count):
                    for prop in properties:
                        position += 1 + (int(tokens[position]) if prop[0] == "list" else 0)
    except (ValueError, IndexError) as error:
        if isinstance(error, ValueError) and "humanoid_nbv[mesh]" in str(error):
            raise
        raise ValueError(f"{p}: malformed ASCII PLY body ({error})") from None
    return vertices, np.array(faces, dtype=np.int64).reshape(-1, 3)
