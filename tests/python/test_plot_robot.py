"""The posture picture draws capsules, soles, the support polygon, the CoM and the frustum."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
from humanoid_nbv import plot_robot, robot  # noqa: E402


def test_plot_posture_draws_every_part(tmp_path: Path) -> None:
    model = robot.RobotModel.hrp2_default()
    q = model.half_sitting()
    ax = plot_robot.plot_posture(model, q, title="half-sitting")
    labels = {line.get_label() for line in ax.get_lines()}
    assert {"support polygon", "camera"} <= labels
    assert len(ax.collections) >= len(model.capsules) + 1  # capsule surfaces + soles + CoM
    out = tmp_path / "posture.png"
    ax.figure.savefig(out, dpi=60)
    assert out.stat().st_size > 1000
    plt.close(ax.figure)


def test_plot_posture_with_intrinsics_on_given_axis() -> None:
    class Intrinsics:  # anything with the pinhole fields works
        width, height, fx, fy, cx, cy = 320, 240, 700.0, 700.0, 160.0, 120.0

    model = robot.RobotModel.hrp2_default()
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    assert plot_robot.plot_posture(model, model.half_sitting(), ax, Intrinsics()) is ax
    plt.close(fig)
