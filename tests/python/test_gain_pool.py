"""Information-gain criteria (issue 16) off this process: a pickled planner, the NBV worker
pool (issue 20) and the landscape process pool must plan on the snapshot's occupancy
probabilities, exactly as in this process (they once got the states only and planned, silently,
on each state's default probability)."""

from __future__ import annotations

import pickle

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, nbv, render, scene, sensor
from humanoid_nbv.pool import PlanningPool

render.use_single_threaded_llvmpipe()

STARTS = [
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1.5, 0.0, 0.0, 0.0, 0.0, 0.5],
    [0.0, 1.5, 0.0, 0.0, 0.0, 0.8],
]
QUERY = hn.CameraPose([1.5, -2.0, 1.1], [0.0, 0.2, 2.0])


@pytest.fixture(scope="module")
def problem():
    small, camera = scene.builtin_scene("small"), sensor.StereoCamera.hrp2_default()
    g = grid.OccupancyGrid.for_scene(small, resolution=0.1, margin=0.5)
    pose = hn.CameraPose([0.0, -3.0, 1.0], [0.0, 0.2, np.pi / 2])
    sense = sensor.StereoSensor(small, camera)
    g.carve(sense.capture(pose, seed=0))
    cloud = sense.capture(hn.CameraPose([-2.5, -2.0, 1.1], [0.0, 0.25, 0.7]), seed=1)
    g.carve(cloud)  # two views: free voxels seen once and twice have different P
    planner = nbv.NbvPlanner.from_view(
        g,
        cloud,
        pose,
        intrinsics=camera.intrinsics,
        landmarks=6,
        parameters=nbv.NbvParameters(
            criterion="occlusion_aware",
            lambda_n=0.1,
            start_offsets=STARTS,
            max_restarts=1,
            max_evaluations_per_run=40,
        ),
        render=render.RenderOptions(width=48, height=36, far_plane=camera.max_range),
    )
    assert planner.snapshot.has_probabilities
    # The probabilities are not each state's default: the fix is observable.
    defaults = nbv.NbvPlanner(
        grid.GridSnapshot(planner.snapshot.origin, 0.1, planner.snapshot.states),
        intrinsics=camera.intrinsics,
        landmarks=planner.landmarks,
        parameters=planner.parameters,
        render=planner.render,
    )
    assert defaults.evaluation_function(QUERY) != planner.evaluation_function(QUERY)
    return planner, pose


def test_pickled_planner_keeps_the_probabilities(problem):
    planner, _ = problem
    copy = pickle.loads(pickle.dumps(planner))
    assert copy.snapshot.has_probabilities
    np.testing.assert_array_equal(copy.snapshot.probabilities, planner.snapshot.probabilities)
    assert copy.evaluation_function(QUERY) == planner.evaluation_function(QUERY)
    # A snapshot without probabilities stays without.
    bare = nbv.NbvPlanner(
        grid.GridSnapshot(planner.snapshot.origin, 0.1, planner.snapshot.states),
        intrinsics=planner.intrinsics,
        landmarks=[],
        render=planner.render,
    )
    assert not pickle.loads(pickle.dumps(bare)).snapshot.has_probabilities


@pytest.mark.parametrize("workers, local", [(1, False), (2, True)])
def test_gain_search_on_workers_equals_one_process(problem, workers, local):
    planner, pose = problem
    here = planner.plan(pose)
    with PlanningPool(workers, local=local) as pool:
        there = pool.plan(planner, pose)
    assert np.array_equal(here.best.vector(), there.best.vector())
    assert here.breakdown.f_e == there.breakdown.f_e
    assert here.evaluations == there.evaluations
    assert np.array_equal(here.history, there.history)


def test_gain_landscape_on_workers_equals_one_process(problem):
    planner, _ = problem
    xs, ys = [-2.0, 0.0, 2.0], [-2.5, 2.0]
    here = nbv.compute_landscape(planner.evaluation_function, xs, ys, 1.1)
    with PlanningPool(1, local=False) as pool:  # every position on the worker
        there = pool.compute_landscape(planner, xs, ys, 1.1)
    np.testing.assert_array_equal(here.f_e, there.f_e)
    spawned = nbv.compute_landscape_parallel(planner, xs, ys, 1.1, processes=1)
    np.testing.assert_array_equal(here.f_e, spawned.f_e)
