"""Scenes, meshes and mesh files from Python (issue 3: scene stage)."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from humanoid_nbv import scene

BOX_V = np.array(
    [[x, y, z] for z in (0.0, 1.0) for y in (0.0, 2.0) for x in (0.0, 3.0)], dtype=float
)


def _box() -> scene.TriangleMesh:
    return scene.TriangleMesh.box([0, 0, 0], [3, 2, 1])


def _signed_volume(mesh: scene.TriangleMesh) -> float:
    v = mesh.vertices[mesh.faces]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6)


def test_builtin_scenes() -> None:
    assert scene.builtin_scene_names() == [
        "bust",
        "figure",
        "house",
        "house_obstacle",
        "sculpture",
        "small",
    ]
    house = scene.builtin_scene("house")
    lo, hi = house.object_bounds()
    np.testing.assert_allclose(lo, [-4.03, -3.03, 0.0], atol=1e-9)
    np.testing.assert_allclose(hi, [4.03, 3.03, 6.03], atol=1e-9)
    assert _signed_volume(house.object) > 0  # closed parts, outward normals
    obstacle = scene.builtin_scene("house_obstacle").obstacles
    assert len(obstacle) == 1 and not obstacle[0].occludes_view
    assert obstacle[0].min[0] > hi[0]  # east of the house
    with pytest.raises(ValueError, match="bust, figure, house, house_obstacle, sculpture, small"):
        scene.builtin_scene("castle")


def test_mesh_arrays_are_read_only_views_with_outward_normals() -> None:
    m = _box()
    assert m.vertices.shape == (8, 3) and m.faces.shape == (12, 3)
    assert m.faces.dtype == np.int32
    assert not m.vertices.flags.writeable
    assert m.area() == pytest.approx(2 * (6 + 3 + 2))
    assert _signed_volume(m) == pytest.approx(6.0)
    centres = m.vertices[m.faces].mean(axis=1)
    assert (np.einsum("ij,ij->i", m.face_normals(), centres - [1.5, 1, 0.5]) > 0).all()
    moved = m.translated([1, 2, 3])
    np.testing.assert_allclose(moved.bounds()[0], [1, 2, 3])
    turned = m.transformed(np.diag([1.0, -1.0, -1.0, 1.0]))  # rotation by π about x
    assert _signed_volume(turned) == pytest.approx(6.0)
    assert scene.TriangleMesh.merge([m, moved]).num_faces == 24


@pytest.mark.parametrize(
    ("vertices", "faces", "message"),
    [
        (BOX_V[:3], [[0, 1, 4]], "outside"),
        ([[0, 0, 0], [1, 1, 1], [2, 2, 2]], [[0, 1, 2]], "degenerate"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 1]], "degenerate"),
        ([[0, 0, 0], [1, 0, np.nan], [0, 1, 0]], [[0, 1, 2]], "NaN"),
        ([[0, 0, 0], [1, 0, np.inf], [0, 1, 0]], [[0, 1, 2]], "NaN or infinity"),
        ([[0, 0], [1, 0]], [[0, 1, 2]], r"shape \(N, 3\)"),
        ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 1.5]], "integer"),
    ],
)
def test_bad_meshes_raise_value_errors(vertices, faces, message) -> None:
    with pytest.raises(ValueError, match=message):
        scene.TriangleMesh(vertices, faces)


def _write_files(tmp_path):
    m = _box()
    v, f = np.asarray(m.vertices), np.asarray(m.faces)
    obj = tmp_path / "box.obj"
    obj.write_text(
        "# box\n"
        + "".join(f"v {a} {b} {c}\n" for a, b, c in v)
        + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)
    )
    ply = tmp_path / "box.ply"
    ply.write_text(
        "ply\nformat ascii 1.0\n"
        f"element vertex {len(v)}\nproperty float x\nproperty float y\nproperty float z\n"
        f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n"
        + "".join(f"{a} {b} {c}\n" for a, b, c in v)
        + "".join(f"3 {a} {b} {c}\n" for a, b, c in f)
    )
    tris = v[f]
    stl_ascii = tmp_path / "box_ascii.stl"
    stl_ascii.write_text(
        "solid box\n"
        + "".join(
            "facet normal 0 0 0\nouter loop\n"
            + "".join(f"vertex {a} {b} {c}\n" for a, b, c in t)
            + "endloop\nendfacet\n"
            for t in tris
        )
        + "endsolid box\n"
    )
    stl_binary = tmp_path / "box_binary.stl"
    stl_binary.write_bytes(
        b"\0" * 80
        + struct.pack("<I", len(tris))
        + b"".join(struct.pack("<12fH", 0, 0, 0, *t.ravel(), 0) for t in tris)
    )
    return [obj, ply, stl_ascii, stl_binary]


@pytest.mark.parametrize("use_trimesh", [False, True])
def test_load_mesh_reads_obj_ply_stl(tmp_path, use_trimesh) -> None:
    if use_trimesh:
        pytest.importorskip("trimesh")
    for path in _write_files(tmp_path):
        mesh = scene.load_mesh(path, use_trimesh=use_trimesh)
        assert mesh.num_faces == 12, path.name
        assert mesh.area() == pytest.approx(22.0), path.name
        lo, hi = mesh.bounds()
        np.testing.assert_allclose(hi - lo, [3, 2, 1], atol=1e-6)
    placed = scene.load_mesh(tmp_path / "box.obj", place_on_ground=True, scale=2.0)
    lo, hi = placed.bounds()
    np.testing.assert_allclose(lo, [-3, -2, 0], atol=1e-9)
    s = scene.scene_from_mesh(tmp_path / "box.obj")
    assert s.name == "box" and s.object.num_faces == 12


def test_load_mesh_errors(tmp_path) -> None:
    with pytest.raises(FileNotFoundError):
        scene.load_mesh(tmp_path / "missing.obj")
    bad = tmp_path / "mesh.dae"
    bad.write_text("x")
    with pytest.raises(ValueError, match="unsupported mesh format"):
        scene.load_mesh(bad)
    binary_ply = tmp_path / "b.ply"
    binary_ply.write_bytes(b"ply\nformat binary_little_endian 1.0\nend_header\n")
    with pytest.raises(ValueError, match=r"humanoid_nbv\[mesh\]"):
        scene.load_mesh(binary_ply, use_trimesh=False)
    broken = tmp_path / "broken.obj"
    broken.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n")
    with pytest.raises(ValueError, match="outside"):
        scene.load_mesh(broken, use_trimesh=False)
