"""Posture generator: derivatives, reachable targets, failures, bad input."""

from __future__ import annotations

import math

import humanoid_nbv as hn
import numpy as np
import pytest
from humanoid_nbv import grid, posture, robot
from humanoid_nbv import posture_targets as pt
from humanoid_nbv.core import ObstacleBox


@pytest.fixture(scope="module")
def model() -> robot.RobotModel:
    return robot.RobotModel.hrp2_default()


@pytest.fixture(scope="module")
def generator(model: robot.RobotModel) -> posture.PostureGenerator:
    return posture.PostureGenerator(model)


def _field_near(position: np.ndarray) -> grid.DistanceField:
    """A 1 m³ snapshot, 5 cm voxels, with an occupied slab 0.35 m in front of `position`."""
    origin = position + np.array([0.1, -0.5, -0.8])
    states = np.zeros((20, 20, 20), dtype=np.uint8)
    states[8:12, :, :] = 2
    states[:, :, :2] = 1
    return grid.DistanceField(grid.GridSnapshot(origin, 0.05, states))


def test_every_gradient_block_equals_central_differences(model: robot.RobotModel) -> None:
    q = pt.sample_standing_postures(model, 1, seed=5)[0]
    target = model.camera_pose(q)
    gen = posture.PostureGenerator(model)
    cam = target.position
    # Obstacles and a grid close enough that every sample gets a row with a useful gradient.
    gen.set_obstacles(np.array([[cam + [0.3, -0.4, -1.2], cam + [0.6, 0.4, 0.1]]]))
    gen.set_distance_field(_field_near(cam))
    problem = gen.problem(target)
    blocks = {name: (start, size) for name, start, size in problem.blocks}
    assert set(blocks) == {
        "camera_position",
        "camera_orientation",
        "left_sole",
        "right_sole",
        "feet",
        "support",
        "self_collision",
        "ground",
        "obstacles",
        "distance_field",
    }
    assert all(size > 0 for _, size in blocks.values())
    rng = np.random.default_rng(3)
    x = problem.point_from_configuration(q)
    x[:36] += rng.normal(0, 0.02, 36)
    x[36:] = rng.dirichlet(np.ones(8))
    jac = problem.constraint_jacobian(x)
    h = 1e-6
    fd = np.empty_like(jac)
    grad_fd = np.empty(len(x))
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        fd[:, k] = (problem.constraints(x + e) - problem.constraints(x - e)) / (2 * h)
        grad_fd[k] = (problem.objective(x + e) - problem.objective(x - e)) / (2 * h)
    np.testing.assert_allclose(problem.objective_gradient(x), grad_fd, atol=1e-7)
    for name, (start, size) in blocks.items():
        rows = slice(start, start + size)
        err = np.abs(jac[rows] - fd[rows]).max()
        assert err < 1e-6 * max(1.0, np.abs(fd[rows]).max()), f"{name}: {err}"
    # The declared sparsity covers every nonzero.
    for r, support in enumerate(problem.row_support):
        outside = np.delete(jac[r], support)
        assert not np.any(outside), f"row {r} has entries outside its declared support"


@pytest.mark.slow
def test_200_targets_from_random_standing_postures(model, generator) -> None:
    postures = pt.sample_standing_postures(model, 200, seed=2009)
    opts = generator.options
    successes = 0
    for q in postures:
        target = model.camera_pose(q)
        result = generator.solve(target)
        if not result.success:
            continue
        successes += 1
        check = pt.check_posture(
            model,
            result.q,
            target=target,
            support_margin=opts.support_margin,
            self_collision_margin=opts.self_collision_margin,
        )
        assert check.ok, (result, check.failures)
        achieved = result.achieved_camera
        assert np.linalg.norm(achieved.position - target.position) <= 1e-3
        assert hn.pose_l1_distance(achieved, target) < 1e-2
    assert successes >= 0.95 * len(postures), f"{successes}/200"


def test_out_of_reach_targets_fail_with_a_reason(model, generator) -> None:
    high = generator.solve(hn.CameraPose([0, 0, 3.0], [0, 0, 0]))
    assert not high.success and high.reason == "out of reach"
    # q is the start (half-sitting moved up to the camera): the soles are off the ground.
    assert high.q.shape == (model.nq,) and high.residuals["sole_height"] > 1.0
    # Below the pre-check's bound but above what the legs can reach: Ipopt itself fails.
    bound = generator.max_camera_height
    assert 1.45 < bound < 1.7
    unreachable = generator.solve(hn.CameraPose([0, 0, bound - 0.02], [0, 0, 0]))
    assert not unreachable.success
    assert unreachable.reason in {
        "infeasible",
        "iteration limit",
        "time limit",
        "restoration failed",
        "converged outside tolerance",
        "search direction too small",
        "diverging iterates",
    }, unreachable.reason


def test_camera_inside_an_obstacle(model) -> None:
    gen = posture.PostureGenerator(model)
    gen.set_obstacles([ObstacleBox([0.5, -0.5, 0.0], [1.5, 0.5, 2.0], occludes_view=False)])
    inside = gen.solve(hn.CameraPose([1.0, 0.0, 1.2], [0, 0, 0]))
    assert not inside.success and inside.reason == "camera inside an obstacle"
    # Next to the box the robot must keep its capsules out of it.
    near = gen.solve(hn.CameraPose([0.2, 0.0, 1.3], [0, 0.2, 0]))
    if near.success:
        assert near.residuals["obstacles"] == 0.0
    cell = np.zeros((10, 10, 10), dtype=np.uint8)
    cell[:] = 2
    gen.set_obstacles([])
    gen.set_distance_field(grid.DistanceField(grid.GridSnapshot([2.0, 2.0, 1.0], 0.1, cell)))
    voxel = gen.solve(hn.CameraPose([2.5, 2.5, 1.4], [0, 0, 0]))
    assert not voxel.success and voxel.reason == "camera inside an obstacle"


def test_solution_keeps_out_of_the_grid(model) -> None:
    gen = posture.PostureGenerator(model)
    start = model.half_sitting()
    target = model.camera_pose(start)
    field = _field_near(target.position)
    gen.set_distance_field(field)
    result = gen.solve(target)
    assert result.success, result
    segments = model.capsule_segments(result.q)
    for seg, cap in zip(segments, model.capsules):
        if cap.link.endswith(("foot", "sole")):
            continue
        pts = seg[0] + np.linspace(0, 1, 30)[:, None] * (seg[1] - seg[0])
        assert np.all(field.distance(pts) >= cap.radius - 1e-6), cap.link


def test_result_and_bad_input(model, generator) -> None:
    result = generator.solve(model.camera_pose(model.half_sitting()))
    assert result and result.reason == "converged"
    text = repr(result)
    assert "success=True" in text and "reason='converged'" in text
    assert set(result.residuals) >= {"camera_position", "support", "self_collision"}
    with pytest.raises(ValueError):
        hn.CameraPose([0.0, math.nan, 1.0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"start must have shape \(36,\)"):
        generator.solve(hn.CameraPose([0, 0, 1.3], [0, 0, 0]), np.zeros(5))
    bad_start = model.half_sitting()
    bad_start[10] = np.inf
    with pytest.raises(ValueError, match="finite"):
        generator.solve(hn.CameraPose([0, 0, 1.3], [0, 0, 0]), bad_start)
    opts = posture.PostureOptions()
    with pytest.raises(ValueError, match="posture.support_margin must be ≥ 0, got -0.1"):
        opts.support_margin = -0.1  # checked on assignment (the C++ generator checks too)
    with pytest.raises(ValueError, match=r"\(N, 2, 3\)"):
        generator.set_obstacles(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="empty or not finite"):
        posture.PostureGenerator(model).set_obstacles([[[1, 1, 1], [0, 0, 0]]])


def test_start_from_a_given_posture(model, generator) -> None:
    q = pt.sample_standing_postures(model, 1, seed=9)[0]
    result = generator.solve(model.camera_pose(q), q)
    assert result.success, result


def test_solves_from_several_threads_match_sequential_solves(model) -> None:
    """Ipopt's sequential MUMPS is not thread-safe: the generator serialises its solves, so
    threads (solve releases the GIL) give the sequential results instead of a crash."""
    from concurrent.futures import ThreadPoolExecutor

    targets = [model.camera_pose(q) for q in pt.sample_standing_postures(model, 8, seed=7)]
    opts = posture.PostureOptions()
    opts.time_limit = 30.0  # waiting for the lock must not turn into a time-limit failure
    generators = [posture.PostureGenerator(model, opts) for _ in range(2)]
    sequential = [generators[0].solve(t) for t in targets]
    with ThreadPoolExecutor(max_workers=2) as pool:
        threaded = list(pool.map(lambda it: generators[it[0] % 2].solve(it[1]), enumerate(targets)))
    for a, b in zip(sequential, threaded):
        assert a.success == b.success and a.reason == b.reason
        np.testing.assert_allclose(a.q, b.q, atol=1e-12)


def test_reachable_camera_height_brackets_the_reach(model, generator) -> None:
    from humanoid_nbv.core import CameraPose

    pitches = [-0.4, 0.2, 0.8]
    z = generator.reachable_camera_height(pitches, 1.0, 1.7, tolerance=0.02)
    assert 1.0 < z < 1.7
    assert all(generator.solve(CameraPose([0, 0, z], [0, p, 0])).success for p in pitches)
    assert not all(
        generator.solve(CameraPose([0, 0, z + 0.02], [0, p, 0])).success for p in pitches
    )
    with pytest.raises(ValueError, match="reaches no camera pose at z = 1.8"):
        generator.reachable_camera_height([0.0], 1.8, 1.9)


def test_reachable_camera_range_fits_both_ends_and_says_which_way(model) -> None:
    from humanoid_nbv.core import CameraPose

    # A generous time limit: which heights solve must not depend on the machine's load.
    opts = posture.PostureOptions()
    opts.time_limit = 5.0
    generator = posture.PostureGenerator(model, opts)
    # A range reaching below the robot's crouch: z_min is raised to the lowest height reached.
    lo, hi = generator.reachable_camera_range([0.0], 0.3, 1.2, tolerance=0.02)
    assert 0.3 < lo < 1.0 and hi == 1.2
    assert generator.solve(CameraPose([0, 0, lo], [0, 0, 0])).success
    assert not generator.solve(CameraPose([0, 0, 0.3], [0, 0, 0])).success
    # Entirely above or below the reach: the error says which way to move the range.
    with pytest.raises(ValueError, match="above the robot's reach.*lower nbv.z_min"):
        generator.reachable_camera_range([0.0], 1.8, 1.9)
    with pytest.raises(ValueError, match="below the robot's reach.*raise nbv.z_min"):
        generator.reachable_camera_range([0.0], 0.05, 0.1)


def test_sampler_small_solve_equals_lapack() -> None:
    """The standing-posture sampler's plain-Python Cholesky (kept off the threaded BLAS) solves
    its damped 6 × 6 normal equations as LAPACK does."""
    rng = np.random.default_rng(11)
    for _ in range(20):
        jac = rng.normal(size=(6, 12))
        a = jac @ jac.T + 1e-8 * np.eye(6)
        b = rng.normal(size=6)
        np.testing.assert_allclose(
            pt._solve_spd(a, b), np.linalg.solve(a, b), rtol=1e-9, atol=1e-12
        )
