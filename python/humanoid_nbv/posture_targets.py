"""Reachable camera targets for the posture generator.

The targets are the head-camera poses of random standing postures: both soles flat on z = 0
(placed at random within the generator's foot bounds), the base at a random height and tilt,
random upper-body joints; the legs (the joints between the base and each sole frame, any biped)
are solved by damped Newton. A posture is kept only if :func:`check_posture` accepts it (joint
limits, support polygon with margin, self-collision with margin, ground), so every target is
reachable. The checks themselves (:func:`check_posture` on the capsules, :class:`MeshChecker`
on the real meshes) live in :mod:`humanoid_nbv.posture_check` and are re-exported here.
"""

from __future__ import annotations

import math

import numpy as np

from .posture_check import (
    MeshChecker,
    PostureCheck,
    check_posture,
    checked_capsule_pairs,
)

__all__ = [
    "MeshChecker",
    "PostureCheck",
    "check_posture",
    "checked_capsule_pairs",
    "leg_chains",
    "sample_standing_postures",
]


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def leg_chains(model) -> tuple[list[int], list[int]]:
    """q indices of the joints between the base and the left / right sole (the legs), found
    from the sole frames' chains. Raises ValueError unless each leg has at least 6 joints of
    its own (a biped whose soles can take any pose)."""
    left = [i for i in model.frame_support(model.left_sole_frame) if i >= 6]
    right = [i for i in model.frame_support(model.right_sole_frame) if i >= 6]
    shared = set(left) & set(right)
    left = [i for i in left if i not in shared]
    right = [i for i in right if i not in shared]
    if len(left) < 6 or len(right) < 6:
        raise ValueError(
            f"robot '{model.name}' is not a biped with 6-joint legs: {len(left)} joints reach "
            f"the left sole and {len(right)} the right one (besides {len(shared)} shared)"
        )
    return left, right


def _solve_spd(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """x with a x = b for a small symmetric positive definite a (n, n), by Cholesky in plain
    Python. np.linalg.solve goes through the threaded BLAS, whose thread hand-offs cost more
    than the 6 × 6 solve itself on a loaded machine: TALOS's sampler took 9.5 s of wall time
    (1.7 s CPU) for 3 targets with it, 3.7 s (1.1 s CPU) with this (load ≈ 14; the same targets
    to 1e-15)."""
    m, v, n = a.tolist(), b.tolist(), len(b)
    low = [[0.0] * n for _ in range(n)]
    for i in range(n):
        for j in range(i + 1):
            s = m[i][j] - sum(low[i][k] * low[j][k] for k in range(j))
            low[i][j] = math.sqrt(s) if i == j else s / low[j][j]
    y = [0.0] * n
    for i in range(n):
        y[i] = (v[i] - sum(low[i][k] * y[k] for k in range(i))) / low[i][i]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (y[i] - sum(low[k][i] * x[k] for k in range(i + 1, n))) / low[i][i]
    return np.array(x)


def _sole_ik(model, q: np.ndarray, frame: int, joints: list[int], goal: np.ndarray) -> bool:
    """Damped Newton on the leg joints so that `frame` reaches the pose goal (4, 4), within the
    joint limits; q is updated in place. True when within 1e-9 m / rad."""
    lo, hi = model.lower_limits[joints], model.upper_limits[joints]
    for _ in range(40):
        t = model.frame_pose(q, frame)
        e = np.empty(6)
        e[:3] = goal[:3, 3] - t[:3, 3]
        r = goal[:3, :3] @ t[:3, :3].T  # world rotation still to apply
        e[3:] = 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])
        if np.abs(e).max() < 1e-10 and np.trace(r) > 2.9:
            return True
        jac = model.frame_jacobian(q, frame)[:, joints]
        step = jac.T @ _solve_spd(jac @ jac.T + 1e-8 * np.eye(6), e)
        q[joints] = np.clip(q[joints] + step, lo, hi)
    return False


def sample_standing_postures(
    model, count: int, seed: int, *, options=None, max_tries: int = 200_000
) -> list[np.ndarray]:
    """`count` random standing postures (nq,) of any biped (legs found from its sole frames by
    :func:`leg_chains`), each accepted by check_posture with the generator's margins
    (PostureOptions `options`, default ones). Sizes scale with the robot: the leg length L is
    the base-to-sole height with the legs straight (joints 0); the base height is drawn
    between the half-sitting height − 0.2 L and 80 % of the way up to straight legs; the feet
    are placed around the base within ±0.11 L / ±0.07 L, their separation up to 0.43 L (within
    the generator's bounds). The legs are solved by damped Newton from the reference posture."""
    from .posture import PostureOptions

    opts = options or PostureOptions()
    rng = np.random.default_rng(seed)
    ref = model.half_sitting()
    lo, hi = model.lower_limits, model.upper_limits
    legs = dict(zip(("l", "r"), leg_chains(model)))
    leg_set = {i for v in legs.values() for i in v}
    straight = ref.copy()
    straight[sorted(leg_set)] = np.clip(0.0, lo[sorted(leg_set)], hi[sorted(leg_set)])
    straight[2] = 0.0
    sole_z = min(
        model.frame_pose(straight, f)[2, 3] for f in (model.left_sole_frame, model.right_sole_frame)
    )
    leg_length = -sole_z
    z_ref = ref[2]
    z_lo, z_hi = z_ref - 0.2 * leg_length, z_ref + 0.8 * (leg_length - z_ref)
    frame_of = {"l": model.left_sole_frame, "r": model.right_sole_frame}

    out: list[np.ndarray] = []
    tries = 0
    while len(out) < count:
        tries += 1
        if tries > max_tries:
            raise RuntimeError(f"only {len(out)} standing postures found in {max_tries} tries")
        q = ref.copy()
        yaw = rng.uniform(-math.pi, math.pi)
        q[0:2] = rng.uniform(-2.0, 2.0, 2)
        q[3:5] = rng.uniform(-0.15, 0.15, 2)
        q[5] = yaw
        q[2] = rng.uniform(z_lo, z_hi)
        # Feet: centred under the base (in its yaw frame) with random separation, stride, yaw.
        sep = rng.uniform(
            opts.min_foot_separation + 0.01,
            max(opts.min_foot_separation + 0.02, min(opts.max_foot_separation, 0.43 * leg_length)),
        )
        stride = rng.uniform(-0.6, 0.6) * opts.max_foot_stride
        half = np.array([0.11, 0.07]) * leg_length
        centre = q[:2] + _rz(yaw)[:2, :2] @ rng.uniform(-half, half)
        soles = {
            "l": (
                np.array([*centre, 0.0]) + _rz(yaw) @ np.array([stride / 2, sep / 2, 0.0]),
                _rz(yaw + rng.uniform(-0.4, 0.4) * opts.max_foot_yaw),
            ),
            "r": (
                np.array([*centre, 0.0]) + _rz(yaw) @ np.array([-stride / 2, -sep / 2, 0.0]),
                _rz(yaw + rng.uniform(-0.4, 0.4) * opts.max_foot_yaw),
            ),
        }
        ok = True
        for side, (position, rotation) in soles.items():
            goal = np.eye(4)
            goal[:3, :3], goal[:3, 3] = rotation, position
            if not _sole_ik(model, q, frame_of[side], legs[side], goal):
                ok = False
                break
        if not ok:
            continue
        # Upper body: uniform within the limits, around the reference, half the range.
        for i in range(6, model.nq):
            if i in leg_set:
                continue
            span = 0.5 * (hi[i] - lo[i])
            q[i] = np.clip(ref[i] + rng.uniform(-0.5, 0.5) * span, lo[i], hi[i])
        check = check_posture(
            model,
            q,
            support_margin=opts.support_margin + 1e-3,
            self_collision_margin=opts.self_collision_margin + 1e-3,
        )
        if check.ok:
            # The feet constraints of the generator, measured in the left sole frame.
            tl = model.frame_pose(q, model.left_sole_frame)
            tr = model.frame_pose(q, model.right_sole_frame)
            d = tr[:3, 3] - tl[:3, 3]
            s_ = -tl[:3, 1] @ d
            f_ = tl[:3, 0] @ d
            cy = tl[:3, 0] @ tr[:3, 0]
            if (
                opts.min_foot_separation < s_ < opts.max_foot_separation
                and abs(f_) < opts.max_foot_stride
                and cy > math.cos(opts.max_foot_yaw)
            ):
                out.append(q)
    return out
