"""A run looked at from outside: exports (PLY point cloud and mesh, TUM trajectory) checked
against the true object, and report.html rendered offline in headless Chromium (issue 19)."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from humanoid_nbv import cli, modeling
from humanoid_nbv.core import CameraPose
from humanoid_nbv.viz import export, interactive, report, run_files


@pytest.fixture(scope="module")
def small_run(tmp_path_factory) -> run_files.Run:
    """Three views of the small scene (seed 3), without pictures: the run every test reads."""
    out = tmp_path_factory.mktemp("viz") / "small"
    config = modeling.RunConfig(scene="small", seed=3, pictures=False)
    config.modeling["max_views"] = 3
    modeling.run_modeling(config, out, progress=False)
    return run_files.load_run(out)


def test_load_run_names_what_is_wrong(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError, match="run folder not found"):
        run_files.load_run(tmp_path / "nothing")
    with pytest.raises(FileNotFoundError, match="no run_log.json"):
        run_files.load_run(tmp_path)
    (tmp_path / "run_log.json").write_text('{"schema": "other"}')
    with pytest.raises(ValueError, match="not a humanoid_nbv run log"):
        run_files.load_run(tmp_path)
    (tmp_path / "run_log.json").write_text("{")
    with pytest.raises(ValueError, match="not valid JSON"):
        run_files.load_run(tmp_path)


def test_quaternions_rebuild_the_rotation() -> None:
    rng = np.random.default_rng(0)
    for angles in [*rng.uniform(-np.pi, np.pi, (50, 3)), (0, 0, np.pi), (np.pi, 0, 0)]:
        m = np.asarray(CameraPose([0, 0, 0], angles).matrix())[:3, :3]
        x, y, z, w = export.quaternion_from_rotation(m)
        assert np.isclose(x * x + y * y + z * z + w * w, 1.0) and w >= 0
        rebuilt = np.array(  # the textbook quaternion-to-matrix formula, written out
            [
                [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
            ]
        )
        np.testing.assert_allclose(rebuilt, m, atol=1e-12)


def _tum(path: Path) -> np.ndarray:
    rows = [line.split() for line in path.read_text().splitlines() if not line.startswith("#")]
    return np.array(rows, dtype=float)


def test_export_writes_ply_mesh_and_trajectory_that_match_the_run(small_run, tmp_path) -> None:
    trimesh = pytest.importorskip("trimesh")
    pytest.importorskip("skimage")
    pytest.importorskip("rtree")  # trimesh's closest-point queries
    written = export.export_run(small_run, tmp_path)
    assert {p.name for p in tmp_path.iterdir()} == {"model.ply", "model_mesh.ply", "trajectory.txt"}
    assert written["grid"] == small_run.grid_path(-1)
    states = small_run.states(-1)
    r = small_run.resolution

    cloud = trimesh.load(tmp_path / "model.ply")
    assert len(cloud.vertices) == int(np.count_nonzero(states == 2))
    np.testing.assert_allclose(
        np.sort(cloud.vertices, axis=0),
        np.sort(export.occupied_centres(small_run.snapshot()), axis=0),
        atol=1e-5,
    )

    mesh = trimesh.load(tmp_path / "model_mesh.ply")
    assert mesh.is_watertight and mesh.volume > 0  # closed, normals out of the model
    truth_mesh = small_run.scene().object
    truth = trimesh.Trimesh(np.asarray(truth_mesh.vertices), np.asarray(truth_mesh.faces))
    # The exported surface lies within one voxel of the true object ...
    on_model, _ = trimesh.sample.sample_surface(mesh, 4000, seed=1)
    _, model_to_truth, _ = trimesh.proximity.closest_point(truth, on_model)
    assert model_to_truth.max() <= r
    # ... and every part of the true surface the run has seen (its voxel occupied) lies within
    # one voxel of the exported mesh.
    on_truth, _ = trimesh.sample.sample_surface(truth, 4000, seed=2)
    ijk = np.floor((on_truth - small_run.origin) / r).astype(int)
    inside = np.all((ijk >= 0) & (ijk < small_run.dims), axis=1)
    seen = np.zeros(len(on_truth), dtype=bool)
    seen[inside] = states[tuple(ijk[inside].T)] == 2
    assert seen.mean() > 0.3  # the check below covers a good part of the object
    _, truth_to_model, _ = trimesh.proximity.closest_point(mesh, on_truth[seen])
    assert truth_to_model.max() <= r

    tum = _tum(tmp_path / "trajectory.txt")
    assert tum.shape == (len(small_run.views), 8)
    for row, view in zip(tum, small_run.views):
        pose = CameraPose(view["achieved"]["position"], view["achieved"]["angles"])
        assert row[0] == view["index"]
        np.testing.assert_allclose(row[1:4], pose.position, atol=1e-8)
        x, y, z, w = row[4:]
        optical_z = [2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)]
        np.testing.assert_allclose(optical_z, pose.view_direction(), atol=1e-8)


def test_export_command_writes_beside_the_run(small_run, tmp_path, capsys) -> None:
    pytest.importorskip("skimage")
    run_copy = tmp_path / "run"
    shutil.copytree(small_run.path, run_copy)
    assert cli.main(["export", str(run_copy), "--frame", "head"]) == 0
    for name in ("model.ply", "model_mesh.ply", "trajectory.txt"):
        assert (run_copy / name).stat().st_size > 100
    assert not list(run_copy.glob(".*.tmp"))  # durable writes leave no temporary file
    tum = _tum(run_copy / "trajectory.txt")
    view = small_run.views[0]
    # Head frame: the quaternion's x axis is the view direction.
    x, y, z, w = tum[0, 4:]
    head_x = [1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)]
    pose = CameraPose(view["achieved"]["position"], view["achieved"]["angles"])
    np.testing.assert_allclose(head_x, pose.view_direction(), atol=1e-8)
    assert cli.main(["export", str(tmp_path / "missing")]) == 2
    assert "run folder not found" in capsys.readouterr().err


def test_history_rebuilds_every_view(small_run) -> None:
    history = interactive.voxel_history(small_run)
    never = history["never"]
    for v in range(len(small_run.views)):
        known, occ = history["known_at"], history["occupied_at"]
        rebuilt = np.where(known > v, 1, np.where(occ <= v, 2, 0)).astype(np.uint8)
        if v in history["exceptions"]:
            index, state = history["exceptions"][v]
            rebuilt[index] = state
        np.testing.assert_array_equal(rebuilt, small_run.states(v).ravel())
    assert np.any(history["known_at"] == never)  # some voxels are still unknown


def _chromium() -> str | None:
    for name in ("chromium-headless-shell", "chromium", "chromium-browser"):
        if shutil.which(name):
            return shutil.which(name)
    return None


def _open_in_chromium(url: str, profile: Path, *extra: str) -> subprocess.CompletedProcess:
    """Headless Chromium, software WebGL (SwiftShader), every network request sent to a dead
    proxy: the page must work offline."""
    binary = _chromium()
    if binary is None:
        pytest.skip("no chromium-headless-shell or chromium (scripts/setup.sh installs it)")
    command = [
        binary,
        "--headless",
        "--no-sandbox",  # the tests may run as root
        f"--user-data-dir={profile}",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--proxy-server=127.0.0.1:9",
        "--proxy-bypass-list=<-loopback>",
        "--enable-logging=stderr",
        "--v=0",
        "--window-size=1200,1400",
        "--virtual-time-budget=20000",
        *extra,
        url,
    ]
    done = subprocess.run(command, capture_output=True, text=True, timeout=240)
    assert done.returncode == 0, done.stderr[-2000:]
    uncaught = [
        line for line in done.stderr.splitlines() if "CONSOLE" in line and "Uncaught" in line
    ]
    assert not uncaught, uncaught
    return done


@pytest.mark.slow
def test_report_renders_voxels_and_slider_offline(small_run, tmp_path) -> None:
    pytest.importorskip("plotly")
    from PIL import Image

    page = report.write_report(small_run, tmp_path / "report.html")
    text = page.read_text(encoding="utf-8")
    assert page.stat().st_size < 20e6
    assert not re.search(r"<script[^>]*\bsrc=|<link[^>]*\bhref=", text)  # nothing to fetch
    assert f"<b id='stop-reason'>{small_run.log['result']['stop_reason']}</b>" in text
    views_table = re.search(r"<table id='views'>.*?</table>", text, re.S).group(0)
    assert views_table.count("<tr><td>") == len(small_run.views)  # one table row per view

    # The page rebuilds view 1's grid from the voxel histories: its face counts are numpy's.
    dom = _open_in_chromium(f"{page.as_uri()}#view=1", tmp_path / "p1", "--dump-dom").stdout
    body = dict(re.findall(r'data-([a-z-]+)="([^"]*)"', re.search(r"<body[^>]*>", dom).group(0)))
    assert body.get("rendered") == "1", body
    assert re.search(r'<html[^>]*data-errors="0"', dom), re.search(r"<html[^>]*>", dom).group(0)
    assert body.get("webgl") == "1"  # the 3-D view had WebGL (else the page reports an error)
    expected = interactive.face_counts(small_run.states(1))
    assert body["view"] == "1"
    assert int(body["occupied-faces"]) == expected["occupied"] > 0
    assert int(body["unknown-faces"]) == expected["unknown"] > 0
    # plotly drew the slider: one tick per view
    assert dom.count('class="slider-tick-rect"') == len(small_run.views)
    assert dom.count('class="trace scatter') >= 2  # the coverage curve's two lines

    # A screenshot of the last view shows the voxels: pixels of the occupied (blue) and the
    # unknown (green) faces inside the 3-D scene.
    shot = tmp_path / "shot.png"
    _open_in_chromium(page.as_uri(), tmp_path / "p2", f"--screenshot={shot}")
    pixels = np.asarray(Image.open(shot).convert("RGB")).astype(int)[230:1150]
    red, green, blue = pixels[..., 0], pixels[..., 1], pixels[..., 2]
    blueish = (blue > red + 30) & (blue >= green)
    greenish = (green > red + 30) & (green > blue + 10)
    assert blueish.sum() > 1000, blueish.sum()
    # Few: since issue 13 the NBV leaves little of the small scene unknown after 3 views (the
    # last view of this run shows 120 green pixels; none when unknown faces do not render).
    assert greenish.sum() > 50, greenish.sum()


def test_view_command_writes_report(small_run, tmp_path, capsys) -> None:
    pytest.importorskip("plotly")
    out = tmp_path / "r.html"
    assert cli.main(["view", str(small_run.path), "--out", str(out), "--no-object"]) == 0
    data = re.search(r'id="hnbv-data">(.*?)</script>', out.read_text(), re.S).group(1)
    payload = json.loads(data)
    assert payload["object"] is None and len(payload["views"]) == len(small_run.views)
    assert payload["final_faces"] == interactive.face_counts(small_run.states(-1))
    assert "wrote" in capsys.readouterr().out
    html = interactive.show_run(small_run.path)._repr_html_()
    assert html.startswith("<iframe srcdoc=") and "hnbv-data" in html
