"""A user's mesh right the first time (issue 13 item 5): scale and up_axis (CLI flags and [scene]
keys), resolution "auto", the warnings for a tiny or fallen object, and the voxel-limit error's
advice — on a y-up millimetre mesh written here."""

from __future__ import annotations

import json
import logging

import numpy as np
import pytest
from humanoid_nbv import cli, config, grid, scene, scene_sizing

# A statue-like box 0.4 m wide (x), 1.6 m tall, 0.3 m deep, written as a y-up file in mm.
WIDTH, HEIGHT, DEPTH = 0.4, 1.6, 0.3


def _write_y_up_mm_obj(path) -> None:
    corners = [
        (x, y, z)
        for z in (0.0, DEPTH * 1000)
        for y in (0.0, HEIGHT * 1000)  # y is up in the file
        for x in (0.0, WIDTH * 1000)
    ]
    quads = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)]
    lines = [f"v {x} {y} {z}" for x, y, z in corners]
    lines += ["f " + " ".join(str(i + 1) for i in q) for q in quads]
    path.write_text("\n".join(lines) + "\n")


@pytest.fixture
def statue(tmp_path):
    path = tmp_path / "statue_mm_yup.obj"
    _write_y_up_mm_obj(path)
    return path


def _extent(s) -> np.ndarray:
    lo, hi = s.object_bounds()
    return np.asarray(hi) - np.asarray(lo)


def test_scale_and_up_axis_stand_the_statue_up(statue) -> None:
    raw = config.make_scene(str(statue))
    np.testing.assert_allclose(_extent(raw), [400, 1600, 300], atol=1e-9)  # fallen, in mm
    fixed = config.make_scene(str(statue), scale=0.001, up_axis="y")
    np.testing.assert_allclose(_extent(fixed), [WIDTH, DEPTH, HEIGHT], atol=1e-9)
    lo, _ = fixed.object_bounds()
    assert lo[2] == pytest.approx(0.0)  # on the ground
    # y up → z up is a rotation (no mirror): the closed box keeps its outward normals.
    v = fixed.object.vertices[fixed.object.faces]
    assert np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6 > 0
    with pytest.raises(ValueError, match="up_axis must be one of"):
        config.make_scene(str(statue), up_axis="w")
    with pytest.raises(ValueError, match="apply to mesh files"):
        config.make_scene("bust", scale=0.001)


def test_warnings_name_the_fallen_and_the_millimetre_object(statue) -> None:
    raw = config.make_scene(str(statue))
    words = " ".join(config.scene_warnings(raw, 0.1, mesh_file=True))
    assert "lies on its side" in words and "--up-axis y" in words
    assert "--scale 0.001" in words
    fixed = config.make_scene(str(statue), scale=0.001, up_axis="y")
    assert config.scene_warnings(fixed, 0.1, mesh_file=True) == []
    # The same object at a tenth of its size spans 1.6 voxels at 0.1 m: too few.
    tiny = config.make_scene(str(statue), scale=0.0001, up_axis="y")
    (warning,) = config.scene_warnings(tiny, 0.1, mesh_file=True)
    assert "1.6 voxels" in warning and 'resolution = "auto"' in warning
    # Built-in scenes: no warning at their default resolution.
    for name in scene.builtin_scene_names():
        assert config.scene_warnings(scene.builtin_scene(name), 0.1, mesh_file=False) == []


def test_resolution_auto_follows_the_object() -> None:
    assert config.auto_resolution([0, 0, 0], [0.4, 0.3, 1.6]) == 0.05  # 1.6 / 32 → 0.05
    # 0.18 m: 0.005 m would give 36 voxels across, but the ROI (grown by the 0.5 m margin)
    # would hold 6.6 million voxels: 0.01 m (18 across).
    assert config.auto_resolution([0, 0, 0], [0.1, 0.1, 0.18]) == 0.01
    assert config.auto_resolution([-4, -3, 0], [4, 3, 6]) == 0.1  # capped: the house's default
    # A large region: coarse enough for AUTO_MAX_ROI_VOXELS.
    r = config.auto_resolution([-20, -20, 0], [20, 20, 0.5])
    assert (41 / r) * (41 / r) * (1 / r) <= scene_sizing.AUTO_MAX_ROI_VOXELS
    with pytest.raises(ValueError, match="positive extent"):
        config.auto_resolution([0, 0, 0], [0, 0, 0])


def test_scene_section_and_auto_resolution_reach_the_session(statue, tmp_path, caplog) -> None:
    params = {
        "scene": {"scale": 0.001, "up_axis": "y"},
        "modeling": {"resolution": "auto"},
    }
    cfg = config.config_from_parameters(params, scene=str(statue))
    assert cfg.options("modeling").resolution == 0.05
    with caplog.at_level(logging.INFO, logger="humanoid_nbv.config"):
        session = config.build_session(cfg)
    assert session.grid_resolution == 0.05
    assert "resolution auto: 0.05 m" in caplog.text and "WARNING" not in caplog.text
    full = cfg.to_dict()
    assert full["scale"] == 0.001 and full["up_axis"] == "y" and full["resolution_auto"]
    with pytest.raises(ValueError, match="unknown key.*'scene'.*expected obstacles, scale"):
        config.config_from_parameters({"scene": {"zoom": 2}}, scene=str(statue))


def test_cli_flags_and_bad_resolution(statue, tmp_path, capsys) -> None:
    out = tmp_path / "run"
    argv = ["model", "--scene", str(statue), "--scale", "0.001", "--up-axis", "y"]
    argv += ["--resolution", "auto", "--max-views", "1", "--no-pictures", "--quiet"]
    assert cli.main([*argv, "--out", str(out)]) == 0
    assert "resolution auto: 0.05 m" in capsys.readouterr().out
    log = json.loads((out / "run_log.json").read_text())
    assert log["grid"]["resolution"] == 0.05 and log["config"]["up_axis"] == "y"
    assert cli.main(["model", "--scene", str(statue), "--resolution", "-1"]) == 2
    assert "--resolution must be 'auto' or a voxel size" in capsys.readouterr().err


def test_voxel_limit_error_suggests_a_resolution() -> None:
    region = ([-60.0, -60.0, 0.0], [60.0, 60.0, 10.0])
    with pytest.raises(ValueError, match="use a resolution of at least") as error:
        grid.OccupancyGrid(*region, 0.02)
    suggested = float(str(error.value).split("at least ")[1].split(" m")[0])
    assert "millimetres needs scale 0.001" in str(error.value)
    grid.OccupancyGrid(*region, suggested)  # the advice fits the limit
