"""humanoid_nbv.viz: the one posture picture, equal axes in every static 3-D picture, and no
global matplotlib side effects (no pyplot, no backend switch)."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from humanoid_nbv import grid, robot, viz
from humanoid_nbv.viz import run_plots


def _extents(ax) -> np.ndarray:
    return np.array([np.ptp(ax.get_xlim()), np.ptp(ax.get_ylim()), np.ptp(ax.get_zlim())])


def _assert_equal_axes(ax) -> None:
    """One metre is as long on every axis: the box aspect is proportional to the limits."""
    box = np.asarray(ax.get_box_aspect(), dtype=float)
    ext = _extents(ax)
    np.testing.assert_allclose(box / box.max(), ext / ext.max(), rtol=1e-6)


def test_plot_posture_draws_every_part(tmp_path: Path) -> None:
    model = robot.RobotModel.hrp2_default()
    q = model.half_sitting()
    ax = viz.plot_posture(model, q, title="half-sitting")
    labels = {line.get_label() for line in ax.get_lines()}
    assert {"support polygon", "camera"} <= labels
    assert len(ax.collections) >= len(model.capsules) + 1  # capsule surfaces + soles + CoM
    _assert_equal_axes(ax)
    assert ax.get_zlim()[0] <= 0.0  # the ground is in view
    out = tmp_path / "posture.png"
    viz.save_png(ax.figure, out, dpi=60)
    assert out.stat().st_size > 1000
    assert not list(tmp_path.glob(".*tmp"))  # the durable write left no temporary file


def test_plot_posture_on_given_axis_keeps_its_view() -> None:
    class Intrinsics:  # anything with the pinhole fields works
        width, height, fx, fy, cx, cy = 320, 240, 700.0, 700.0, 160.0, 120.0

    model = robot.RobotModel.hrp2_default()
    fig = viz._mpl.new_figure((4, 4))
    ax = fig.add_subplot(projection="3d")
    ax.set_xlim(-10, 10)
    lines = viz.plot_posture(model, model.half_sitting(), ax, Intrinsics(), style="lines")
    assert lines is ax
    assert ax.get_xlim() == (-10, 10)  # drawn into a scene: no refit (fit=None on a given axis)
    assert len(ax.get_lines()) >= len(model.capsules)  # one line per capsule in "lines" style
    with pytest.raises(ValueError, match="style"):
        viz.plot_posture(model, model.half_sitting(), style="cubes")


def _house_like():
    """A 20 × 20 × 4 m grid box with a 4 m high block of occupied voxels (0.5 m voxels)."""
    states = np.ones((40, 40, 8), dtype=np.uint8)
    states[:, :, 6:] = 0
    states[15:25, 15:25, 0:8] = 2
    snap = grid.GridSnapshot([-10.0, -10.0, 0.0], 0.5, states)
    views = [
        {
            "index": i,
            "achieved": {"position": [12.0 * np.cos(a), 12.0 * np.sin(a), 1.4]},
            "files": {"picture": f"views/view_{i:02d}.png"},
            "coverage_observable": 0.1 * i,
            "coverage_all": 0.08 * i,
        }
        for i, a in enumerate(np.linspace(0, 2 * np.pi, 5, endpoint=False))
    ]
    log = {
        "views": views,
        "config": {"scene": "house", "modeling": {"coverage_target": 0.9}},
        "result": {"views": 5, "coverage_observable": 0.4},
    }
    return snap, log


def test_montage_final_model_has_equal_axes_not_a_stretched_z(tmp_path: Path) -> None:
    snap, log = _house_like()
    fig = run_plots.plot_montage(SimpleNamespace(snapshot=lambda: snap), log, tmp_path / "m.png")
    (ax,) = [a for a in fig.axes if a.name == "3d"]
    _assert_equal_axes(ax)
    assert ax.get_zlim()[1] == pytest.approx(4.0)  # the grid's 4 m top, not the 25 m xy span
    assert (tmp_path / "m.png").stat().st_size > 1000


def test_view_picture_has_equal_axes(tmp_path: Path) -> None:
    snap, _ = _house_like()
    occupied, unknown = run_plots.grid_points(snap)
    camera = np.eye(4)
    camera[:3, 3] = [-8.0, 0.0, 1.4]
    data = {
        "occupied": occupied,
        "unknown": unknown,
        "resolution": 0.5,
        "box": (np.asarray(snap.origin), np.asarray(snap.upper_corner)),
        "capsules": np.array([[[-8.5, 0.0, 0.0], [-8.5, 0.0, 1.2]]]),
        "radii": np.array([0.1]),
        "camera": camera,
        "intrinsics": (320, 240, 700.0, 700.0, 160.0, 120.0),
        "failed": [],
        "title": "view 0",
    }
    fig = viz._mpl.new_figure((4, 4))
    ax = fig.add_subplot(projection="3d")
    run_plots.draw_view(ax, data)
    _assert_equal_axes(ax)
    assert ax.get_zlim() == pytest.approx((0.0, 4.0))
    run_plots.render_view_picture(data, str(tmp_path / "v.png"))
    assert (tmp_path / "v.png").stat().st_size > 1000


def test_view_pictures_on_the_reused_figure_equal_fresh_ones(tmp_path: Path) -> None:
    """render_view_picture draws every view on one figure per process: each picture must be
    the one a fresh figure gives, pixel for pixel, whatever was drawn before."""
    from PIL import Image

    snap, _ = _house_like()
    occupied, unknown = run_plots.grid_points(snap)

    def data(x: float, failed: int) -> dict:
        camera = np.eye(4)
        camera[:3, 3] = [x, 0.0, 1.4]
        return {
            "occupied": occupied[:: 1 + failed],
            "unknown": unknown,
            "resolution": 0.5,
            "box": (np.asarray(snap.origin), np.asarray(snap.upper_corner)),
            "capsules": np.array([[[x - 0.5, 0.0, 0.0], [x - 0.5, 0.0, 1.2]]]),
            "radii": np.array([0.1]),
            "camera": camera,
            "intrinsics": (320, 240, 700.0, 700.0, 160.0, 120.0),
            "failed": [camera] * failed,
            "title": f"view at x = {x}",
        }

    views = [data(-8.0, 0), data(-16.0, 2)]  # the second widens the box, draws failed poses
    fresh = []
    for n, d in enumerate(views):
        run_plots._VIEW_FIGURE.clear()  # a new figure for this one
        run_plots.render_view_picture(d, str(tmp_path / f"fresh{n}.png"))
        fresh.append(np.asarray(Image.open(tmp_path / f"fresh{n}.png")))
    assert not np.array_equal(fresh[0], fresh[1])
    for n, d in enumerate(views + views[::-1]):
        run_plots.render_view_picture(d, str(tmp_path / f"reused{n}.png"))
        reused = np.asarray(Image.open(tmp_path / f"reused{n}.png"))
        expected = fresh[n if n < 2 else 3 - n]
        assert reused.shape == expected.shape
        assert np.array_equal(reused, expected), f"picture {n} differs from a fresh figure's"


def test_grid_3d_and_scene_have_equal_axes() -> None:
    snap, _ = _house_like()
    fig = viz.plot_grid(snap, mode="3d")
    _assert_equal_axes(fig.axes[0])
    from humanoid_nbv import scene

    ax = viz.plot_scene(scene.builtin_scene("small"))
    _assert_equal_axes(ax)


def test_no_global_matplotlib_side_effects(tmp_path: Path) -> None:
    """Importing humanoid_nbv and drawing every kind of static picture leaves the user's backend
    as it was and never imports pyplot (which would register figures and pick a GUI)."""
    script = textwrap.dedent(
        f"""
        import sys
        import matplotlib
        matplotlib.use("svg")
        import humanoid_nbv, humanoid_nbv.viz as viz, humanoid_nbv.modeling
        from humanoid_nbv import robot, scene
        from humanoid_nbv.viz import run_plots
        model = robot.RobotModel.hrp2_default()
        viz.save_png(viz.plot_posture(model, model.half_sitting()).figure, r"{tmp_path}/p.png")
        viz.plot_scene(scene.builtin_scene("small"))
        log = {{"views": [{{"index": 0, "coverage_observable": 0.5, "coverage_all": 0.4}}],
               "config": {{"scene": "small", "modeling": {{"coverage_target": 0.9}}}}}}
        viz.plot_coverage(log, r"{tmp_path}/c.png")
        assert matplotlib.get_backend() == "svg", matplotlib.get_backend()
        assert "matplotlib.pyplot" not in sys.modules, "pyplot was imported"
        print("clean")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "clean" in done.stdout
    assert (tmp_path / "c.png").stat().st_size > 1000


def test_static_pictures_without_the_viz_extra(tmp_path: Path) -> None:
    """Without plotly and scikit-image (the extra "viz") the package imports, the Fig. 4-like
    pictures are drawn, and the report and mesh export say which extra they need."""
    script = textwrap.dedent(
        f"""
        import sys
        sys.modules["plotly"] = None  # import plotly → ImportError, as when not installed
        sys.modules["skimage"] = None
        import numpy as np
        import pytest
        import humanoid_nbv.viz as viz
        from humanoid_nbv import grid
        from humanoid_nbv.viz import export, run_plots
        states = np.ones((8, 8, 4), dtype=np.uint8)
        states[2:5, 2:5, :3] = 2
        states[:, :, 3] = 0
        snap = grid.GridSnapshot([0.0, 0.0, 0.0], 0.5, states)
        occupied, unknown = run_plots.grid_points(snap)
        camera = np.eye(4)
        camera[:3, 3] = [-2.0, 2.0, 1.4]
        data = {{"occupied": occupied, "unknown": unknown, "resolution": 0.5,
                "box": (np.asarray(snap.origin), np.asarray(snap.upper_corner)),
                "capsules": np.array([[[-2.5, 2.0, 0.0], [-2.5, 2.0, 1.2]]]),
                "radii": np.array([0.1]), "camera": camera,
                "intrinsics": (320, 240, 700.0, 700.0, 160.0, 120.0), "failed": [],
                "title": "view 0"}}
        run_plots.render_view_picture(data, r"{tmp_path}/view.png")
        with pytest.raises(ImportError, match=r"humanoid_nbv\\[viz\\]"):
            viz.report_html(r"{tmp_path}")
        with pytest.raises(ImportError, match=r"humanoid_nbv\\[viz\\]"):
            export.occupancy_mesh(snap)
        print("static ok")
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=120
    )
    assert done.returncode == 0, done.stderr
    assert "static ok" in done.stdout
    assert (tmp_path / "view.png").stat().st_size > 1000
