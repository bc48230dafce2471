"""The view planners of the modeling loop (modeling/view_planner.h) through
studies.compare_planners: every planner runs in the same loop; the ground-truth oracle is at
least as good as every planner on a small scene (also against the default NBV); bad names are
rejected; the render's default far plane."""

from __future__ import annotations

import concurrent.futures as cf

import numpy as np
import pytest
from humanoid_nbv import modeling, studies

_OPTIONS = studies.QUICK_RUN_OPTIONS
_PARAMETERS = studies.QUICK_RUN_PARAMETERS


@pytest.fixture(scope="module")
def comparison():
    with cf.ThreadPoolExecutor(1) as pool:
        return studies.compare_planners(
            "small",
            modeling.view_planner_names(),
            seeds=(0,),
            options=_OPTIONS,
            parameters=_PARAMETERS,
            max_views=4,
            executor=pool,
            progress=False,
        )


def test_every_planner_runs_in_the_same_loop(comparison) -> None:
    assert set(comparison["planner"]) == set(modeling.view_planner_names())
    assert (comparison.groupby("planner")["views"].max() == 4).all()
    first = comparison[comparison["views"] == 1]
    # View 0 is the same default first view for every planner: the same coverage.
    assert first["coverage"].nunique() == 1
    # Coverage never drops and every baseline adds to the first view. (The NBV of this quick
    # configuration — 25 evaluations per run, 32×24 renders — stops on low gain after the first
    # view, which barely sees the object: a finding of the planning-quality benchmark.)
    for planner, part in comparison.groupby("planner"):
        cov = part.sort_values("views")["coverage"].to_numpy()
        assert np.all(np.diff(cov) >= -1e-12)
        if planner != "nbv":
            assert cov[-1] > cov[0] + 0.3, planner


def test_the_oracle_is_at_least_as_good_as_every_planner(comparison) -> None:
    table = comparison.pivot_table(index="views", columns="planner", values="coverage")
    oracle = table["oracle"]
    for planner in table.columns:
        # After every view count (greedy on the truth: never behind another planner here).
        assert (oracle >= table[planner] - 1e-9).all(), (planner, table)


def test_the_oracle_beats_the_default_nbv_on_a_small_scene() -> None:
    # The NBV as `humanoid-nbv model` runs it (the quick configuration above stops it after one
    # view), one worker; 3 views of the small scene (~10 s).
    with cf.ThreadPoolExecutor(1) as pool:
        table = studies.compare_planners(
            "small",
            ["nbv", "oracle"],
            seeds=(0,),
            options={"modeling": {"workers": 1}},
            max_views=3,
            executor=pool,
            progress=False,
        ).pivot_table(index="views", columns="planner", values="coverage")
    assert table["nbv"].iloc[-1] > 0.5, table  # a real search, not a stopped run
    assert (table["oracle"] >= table["nbv"] - 1e-9).all(), table


def test_bad_planner_names_are_rejected() -> None:
    with pytest.raises(ValueError, match="unknown planner"):
        studies.compare_planners("small", ["nbv", "spiral"], seeds=1, max_views=2)
    with pytest.raises(ValueError, match="unknown planner 'spiral'"):
        modeling.ModelingOptions(planner="spiral").validate()


def test_ring_poses_frame_the_object_and_aim_at_it() -> None:
    from humanoid_nbv import nbv, scene, sensor

    bust = scene.builtin_scene("bust")
    camera = sensor.StereoCamera.hrp2_default()
    params = nbv.NbvParameters()
    poses = modeling.ring_poses(bust, camera, params, 8, -np.pi / 2, 1.3, 0.9)
    assert len(poses) == 8
    xy = np.array([p.position[:2] for p in poses])
    radius = np.linalg.norm(xy, axis=1)
    assert np.allclose(radius, radius[0]) and radius[0] > 2 * params.d_min
    for p in poses:  # each looks at the object's axis
        d = -np.asarray(p.position[:2])
        assert np.dot(np.asarray(p.view_direction()[:2]), d / np.linalg.norm(d)) > 0.99
        assert params.pitch_min <= p.angles[1] <= params.pitch_max


def test_default_far_plane_stops_at_the_far_side_of_an_object_too_big_to_frame() -> None:
    from humanoid_nbv import nbv, scene, sensor

    camera = sensor.StereoCamera.hrp2_default()
    params = nbv.NbvParameters()

    def far(name: str) -> float:
        return modeling.framing_far_plane(scene.builtin_scene(name), camera, params)

    # Statues fit the view from their framing ring; the house's ring reaches beyond the range.
    for name in ("bust", "figure", "small", "house"):
        assert far(name) == camera.max_range, name
    # The 3.01 m sculpture needs 9.04 m to fit the 18.9° vertical field of view, more than
    # 0.6 × 10 m: ring at 1.23 + 6 m, far plane 1.23 m beyond the centre.
    assert far("sculpture") == pytest.approx(1.23 + 6.0 + 1.23, abs=1e-9)


def test_planner_comparison_plot(comparison, tmp_path) -> None:
    from humanoid_nbv import viz

    fig = viz.plot_planner_comparison(comparison, tmp_path / "planners.png")
    assert (tmp_path / "planners.png").stat().st_size > 1000
    assert len(fig.axes) == 1
    with pytest.raises(ValueError, match="band"):
        viz.plot_planner_comparison(comparison, band="iqr")
