"""Reachable camera targets for the posture generator, and a posture checker in pure numpy.

The targets are the head-camera poses of random standing postures: both soles flat on z = 0
(placed at random within the generator's foot bounds), the base at a random height and tilt,
random upper-body joints; the legs are solved in closed form (Kajita et al., "Introduction to
Humanoid Robotics", §2.5: hip yaw-roll-pitch intersecting, knee, ankle pitch-roll
intersecting, the structure of HRP-2 and of the shipped URDF). A posture is kept only if
:func:`check_posture` accepts it (joint limits, support polygon with margin, self-collision with
margin, ground), so every target is reachable. The checker uses only the model's forward
kinematics and capsules and numpy geometry: it is independent of the Ipopt problem.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np


def _rx(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _euler(r: np.ndarray) -> np.ndarray:
    """(roll, pitch, yaw) of R = Rz·Ry·Rx."""
    return np.array(
        [
            math.atan2(r[2, 1], r[2, 2]),
            math.asin(max(-1.0, min(1.0, -r[2, 0]))),
            math.atan2(r[1, 0], r[0, 0]),
        ]
    )


def leg_ik(
    hip: np.ndarray,
    base_rotation: np.ndarray,
    ankle: np.ndarray,
    foot_rotation: np.ndarray,
    thigh: float,
    shank: float,
) -> np.ndarray | None:
    """Joint angles (hip yaw, roll, pitch, knee, ankle pitch, roll) putting the ankle (world,
    m) with the foot orientation (3, 3) below a hip (world) on a base of rotation (3, 3); None
    when out of reach. Kajita et al. §2.5 (IK_leg)."""
    r = foot_rotation.T @ (hip - ankle)
    c = float(np.linalg.norm(r))
    c5 = (c * c - thigh * thigh - shank * shank) / (2 * thigh * shank)
    if c5 > 1.0 or c5 < -1.0:
        return None
    knee = math.acos(c5)
    q6a = math.asin(thigh / c * math.sin(math.pi - knee))
    ankle_roll = math.atan2(r[1], r[2])
    if ankle_roll > math.pi / 2:
        ankle_roll -= math.pi
    elif ankle_roll < -math.pi / 2:
        ankle_roll += math.pi
    ankle_pitch = -math.atan2(r[0], math.copysign(1.0, r[2]) * math.hypot(r[1], r[2])) - q6a
    rr = base_rotation.T @ foot_rotation @ _rx(-ankle_roll) @ _ry(-ankle_pitch - knee)
    hip_yaw = math.atan2(-rr[0, 1], rr[1, 1])
    cz, sz = math.cos(hip_yaw), math.sin(hip_yaw)
    hip_roll = math.atan2(rr[2, 1], -rr[0, 1] * sz + rr[1, 1] * cz)
    hip_pitch = math.atan2(-rr[2, 0], rr[2, 2])
    return np.array([hip_yaw, hip_roll, hip_pitch, knee, ankle_pitch, ankle_roll])


def _segment_distance(p0, p1, q0, q1) -> float:
    """Distance between segments [p0, p1] and [q0, q1] (Ericson §5.1.9), numpy."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a, e, f = d1 @ d1, d2 @ d2, d2 @ r
    eps = 1e-14
    if a <= eps and e <= eps:
        s = t = 0.0
    elif a <= eps:
        s, t = 0.0, min(max(f / e, 0.0), 1.0)
    else:
        c = d1 @ r
        if e <= eps:
            s, t = min(max(-c / a, 0.0), 1.0), 0.0
        else:
            b = d1 @ d2
            denom = a * e - b * b
            s = min(max((b * f - c * e) / denom, 0.0), 1.0) if denom > eps * a * e else 0.0
            t = (b * s + f) / e
            if t < 0.0:
                t, s = 0.0, min(max(-c / a, 0.0), 1.0)
            elif t > 1.0:
                t, s = 1.0, min(max((b - c) / a, 0.0), 1.0)
    return float(np.linalg.norm((p0 + s * d1) - (q0 + t * d2)))


def _hull_inside_distance(points: np.ndarray, p: np.ndarray) -> float:
    """Signed distance (positive inside) of p (2,) to the convex hull of points (N, 2)."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for q in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: list = []
    for q in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    hull = np.array(lower[:-1] + upper[:-1])
    best = math.inf
    for i in range(len(hull)):
        a, b = hull[i], hull[(i + 1) % len(hull)]
        e = (b - a) / np.linalg.norm(b - a)
        best = min(best, e[0] * (p[1] - a[1]) - e[1] * (p[0] - a[0]))
    return best


@dataclass
class PostureCheck:
    """Worst violations (m or rad, ≤ 0 means satisfied) of an independently checked posture."""

    camera_position: float = 0.0
    camera_angle: float = 0.0
    sole_height: float = 0.0
    sole_tilt: float = 0.0
    support: float = 0.0  # margin − distance of the CoM inside the soles' hull
    self_collision: float = 0.0  # radii + margin − distance, worst pair
    joint_limits: float = 0.0
    ground: float = 0.0
    failures: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.failures


def check_posture(
    model,
    q: np.ndarray,
    *,
    target=None,
    position_tolerance: float = 1e-3,
    angle_tolerance: float = math.radians(0.1),
    support_margin: float = 0.02,
    self_collision_margin: float = 0.01,
    tolerance: float = 1e-6,
) -> PostureCheck:
    """Check q (nq,) from the model's forward kinematics and capsules alone."""
    q = np.asarray(q, dtype=float)
    c = PostureCheck()
    if target is not None:
        cam = model.frame_pose(q, model.camera_frame)
        goal = target.matrix()
        c.camera_position = float(np.linalg.norm(cam[:3, 3] - goal[:3, 3]))
        rel = goal[:3, :3].T @ cam[:3, :3]
        c.camera_angle = math.acos(max(-1.0, min(1.0, (np.trace(rel) - 1) / 2)))
        if c.camera_position > position_tolerance:
            c.failures.append(f"camera position off by {c.camera_position:.3g} m")
        if c.camera_angle > angle_tolerance:
            c.failures.append(f"camera orientation off by {math.degrees(c.camera_angle):.3g} deg")
    soles = [model.frame_pose(q, f) for f in (model.left_sole_frame, model.right_sole_frame)]
    c.sole_height = max(abs(s[2, 3]) for s in soles)
    c.sole_tilt = max(math.acos(max(-1.0, min(1.0, s[2, 2]))) for s in soles)
    if c.sole_height > 1e-4 or c.sole_tilt > 1e-3:
        c.failures.append(
            f"soles not flat on the ground ({c.sole_height:.3g} m, {c.sole_tilt:.3g} rad)"
        )
    frames = model.frames
    hx, hy = frames.sole_length / 2, frames.sole_width / 2
    corners = []
    for s in soles:
        for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
            corners.append((s[:3, :3] @ np.array([sx * hx, sy * hy, 0.0]) + s[:3, 3])[:2])
    com = model.center_of_mass(q)
    c.support = support_margin - _hull_inside_distance(np.array(corners), com[:2])
    if c.support > tolerance:
        c.failures.append(f"CoM {c.support:.3g} m short of the support margin")
    segments = model.capsule_segments(q)
    caps = model.capsules
    worst = -math.inf
    for i, j in model.self_collision_pairs:
        d = _segment_distance(segments[i, 0], segments[i, 1], segments[j, 0], segments[j, 1])
        worst = max(worst, caps[i].radius + caps[j].radius + self_collision_margin - d)
    c.self_collision = worst
    if worst > tolerance:
        c.failures.append(f"self-collision by {worst:.3g} m")
    lo, hi = model.lower_limits, model.upper_limits
    c.joint_limits = float(np.max(np.maximum(lo - q, q - hi)))
    if c.joint_limits > tolerance:
        c.failures.append(f"joint limit exceeded by {c.joint_limits:.3g}")
    sole_support = {
        tuple(sorted(_support(model, model.left_sole_frame))),
        tuple(sorted(_support(model, model.right_sole_frame))),
    }
    ground = -math.inf
    for k, cap in enumerate(caps):
        if tuple(sorted(_support(model, cap.link_index))) in sole_support:
            continue
        ground = max(ground, cap.radius - min(segments[k, 0, 2], segments[k, 1, 2]))
    c.ground = ground
    if ground > tolerance:
        c.failures.append(f"below the ground by {ground:.3g} m")
    return c


def _support(model, frame: int) -> list[int]:
    """Frames on the chain of a frame whose parent joint moves (its rigid body identity)."""
    chain = []
    f = frame
    while f >= 0:
        chain.append(f)
        f = model.parent_frame(f)
    # Links rigidly attached share the movable-joint chain; identify a body by the set of
    # joints above it, read from the Jacobian's structure at the reference posture.
    jac = model.frame_jacobian(model.half_sitting(), frame)
    return [int(i) for i in np.nonzero(np.any(jac != 0.0, axis=0))[0]]


def sample_standing_postures(
    model, count: int, seed: int, *, options=None, max_tries: int = 200_000
) -> list[np.ndarray]:
    """`count` random standing postures (nq,) of an HRP-2-like model, each accepted by
    check_posture with the generator's margins (PostureOptions `options`, default ones).
    Raises ValueError if the model's legs do not have the HRP-2 structure."""
    from .posture import PostureOptions

    opts = options or PostureOptions()
    rng = np.random.default_rng(seed)
    ref = model.half_sitting()
    lo, hi = model.lower_limits, model.upper_limits
    legs = {}
    for side in ("l_", "r_"):
        legs[side] = [
            model.joint_index(side + j)
            for j in ("hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll")
        ]
    leg_set = {i for v in legs.values() for i in v}
    # Leg geometry from the zero posture: hip joint point, thigh, shank, ankle-to-sole offset.
    zero = np.zeros(model.nq)
    zero[2] = 1.0
    pos = {}
    for side in ("l_", "r_"):
        pos[side] = {
            name: model.frame_pose(zero, model.frame_index(side + name))[:3, 3]
            for name in ("thigh", "shank", "foot", "sole")
        }
    thigh = float(np.linalg.norm(pos["l_"]["thigh"] - pos["l_"]["shank"]))
    shank = float(np.linalg.norm(pos["l_"]["shank"] - pos["l_"]["foot"]))
    ankle_height = float(np.linalg.norm(pos["l_"]["foot"] - pos["l_"]["sole"]))
    hip_offset = {s: pos[s]["thigh"] - zero[:3] for s in ("l_", "r_")}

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
        q[2] = rng.uniform(0.45, 0.69)
        rb = _rz(q[5]) @ _ry(q[4]) @ _rx(q[3])
        # Feet: centred under the base (in its yaw frame) with random separation, stride, yaw.
        sep = rng.uniform(opts.min_foot_separation + 0.01, min(opts.max_foot_separation, 0.3))
        stride = rng.uniform(-0.6, 0.6) * opts.max_foot_stride
        centre = q[:2] + _rz(yaw)[:2, :2] @ rng.uniform([-0.08, -0.05], [0.08, 0.05])
        yaw_l = yaw + rng.uniform(-0.4, 0.4) * opts.max_foot_yaw
        yaw_r = yaw + rng.uniform(-0.4, 0.4) * opts.max_foot_yaw
        rl = _rz(yaw_l)
        sole_l = np.array([*centre, 0.0]) + _rz(yaw) @ np.array([stride / 2, sep / 2, 0.0])
        sole_r = np.array([*centre, 0.0]) + _rz(yaw) @ np.array([-stride / 2, -sep / 2, 0.0])
        ok = True
        for side, sole, rf in (("l_", sole_l, rl), ("r_", sole_r, _rz(yaw_r))):
            hip = q[:3] + rb @ hip_offset[side]
            ankle = sole + rf @ np.array([0.0, 0.0, ankle_height])
            angles = leg_ik(hip, rb, ankle, rf, thigh, shank)
            if angles is None:
                ok = False
                break
            q[legs[side]] = angles
        if not ok:
            continue
        got = model.frame_pose(q, model.left_sole_frame)
        if np.linalg.norm(got[:3, 3] - sole_l) > 1e-6 or np.linalg.norm(got[:3, :3] - rl) > 1e-6:
            raise ValueError(
                "leg inverse kinematics does not fit this model's legs (it needs "
                "HRP-2-like legs: hip yaw-roll-pitch, knee, ankle pitch-roll)"
            )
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
