"""A standing posture checked in pure numpy against the model's capsules (:func:`check_posture`),
and against the robot's own collision meshes through Pinocchio and hpp-fcl
(:class:`MeshChecker`): the independent checks of the posture generator's solutions (issue 12).

:func:`check_posture` uses only the model's forward kinematics and capsules and numpy geometry:
it is independent of the Ipopt problem, and of the self-collision pair selection it verifies
(it checks every pair of bodies but those joined by a joint, always in contact or disabled by
the robot's SRDF / file: the pairs the selection found never in contact included).
:mod:`humanoid_nbv.posture_targets` re-exports both.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass, field

import numpy as np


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


def _segment_distances(p0, p1, q0, q1) -> np.ndarray:
    """Distances (K,) between segments [p0, p1] and [q0, q1] (each (K, 3)), the closed form
    of :func:`_segment_distance` vectorised (the same clamping order)."""
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("ij,ij->i", d1, d1)
    e = np.einsum("ij,ij->i", d2, d2)
    f = np.einsum("ij,ij->i", d2, r)
    c = np.einsum("ij,ij->i", d1, r)
    b = np.einsum("ij,ij->i", d1, d2)
    eps = 1e-14
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = a * e - b * b
        s = np.where(denom > eps * a * e, np.clip((b * f - c * e) / denom, 0.0, 1.0), 0.0)
        t = (b * s + f) / e
        low, high = t < 0.0, t > 1.0
        s = np.where(low, np.clip(-c / a, 0.0, 1.0), s)
        s = np.where(high, np.clip((b - c) / a, 0.0, 1.0), s)
        t = np.clip(t, 0.0, 1.0)
        # Degenerate segments (points).
        pa, pe = a <= eps, e <= eps
        s = np.where(pa, 0.0, np.where(pe, np.clip(-c / a, 0.0, 1.0), s))
        t = np.where(pe, 0.0, np.where(pa, np.clip(f / e, 0.0, 1.0), t))
        s = np.where(pa & pe, 0.0, s)
        t = np.where(pa & pe, 0.0, t)
    return np.linalg.norm((p0 + s[:, None] * d1) - (q0 + t[:, None] * d2), axis=1)


def checked_capsule_pairs(model) -> np.ndarray:
    """Capsule index pairs (K, 2) that check_posture tests: every pair of capsules on two
    bodies that the model's report does not call adjacent, always in contact or disabled —
    the pairs its selection checks *and* those it drops as never in contact over its random
    samples, so that the check does not depend on that selection."""
    caps = model.capsules
    body = np.array([model.body_frame(c.link_index) for c in caps], dtype=int)
    allowed = np.zeros((len(model.link_names),) * 2, dtype=bool)
    for r in model.self_collision_report:
        if r.reason in ("checked", "never"):
            a, b = model.frame_index(r.link_a), model.frame_index(r.link_b)
            allowed[a, b] = allowed[b, a] = True
    mask = np.triu(allowed[body][:, body], 1)
    return np.argwhere(mask).astype(int).reshape(-1, 2)


@dataclass(frozen=True)
class _ModelData:
    """What check_posture derives from a model's structure alone, computed once per model
    (RobotModel is immutable): the checked capsule pairs (K, 2), the capsule radii (N,) and
    which capsules the ground check covers (N,) bool (those not on a sole's rigid body)."""

    pairs: np.ndarray
    radii: np.ndarray
    above_ground: np.ndarray


_MODEL_DATA: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _model_data(model) -> _ModelData:
    data = _MODEL_DATA.get(model)
    if data is None:
        caps = model.capsules
        sole_support = {
            tuple(sorted(_support(model, model.left_sole_frame))),
            tuple(sorted(_support(model, model.right_sole_frame))),
        }
        supports: dict[int, bool] = {}
        for cap in caps:
            if cap.link_index not in supports:
                key = tuple(sorted(_support(model, cap.link_index)))
                supports[cap.link_index] = key not in sole_support
        data = _ModelData(
            pairs=checked_capsule_pairs(model),
            radii=np.array([cap.radius for cap in caps]),
            above_ground=np.array([supports[cap.link_index] for cap in caps], dtype=bool),
        )
        _MODEL_DATA[model] = data
    return data


def _worst_pair_excess(segments, radii, pairs, margin: float, exact_count: int = 256) -> float:
    """max over `pairs` (K, 2) of radii_i + radii_j + margin − distance(segment_i, segment_j),
    exactly, computing the segment distances only where they can matter: each pair's bounding
    spheres give distance ≥ |c_i − c_j| − h_i − h_j (c the segment midpoints, h the half
    lengths), so the `exact_count` pairs of smallest bound are computed and the rest only if
    one of them could still exceed the worst found (TALOS: 24 050 pairs, a few near)."""
    if not len(pairs):
        return -math.inf
    mid = 0.5 * (segments[:, 0] + segments[:, 1])
    half = 0.5 * np.linalg.norm(segments[:, 1] - segments[:, 0], axis=1)
    i, j = pairs[:, 0], pairs[:, 1]
    upper = (
        radii[i] + radii[j] + margin - (np.linalg.norm(mid[i] - mid[j], axis=1) - half[i] - half[j])
    )
    if len(pairs) > exact_count:
        near = np.argpartition(-upper, exact_count - 1)[:exact_count]
    else:
        near = np.arange(len(pairs))
    rest = np.ones(len(pairs), dtype=bool)
    rest[near] = False

    def excess(k):
        d = _segment_distances(
            segments[i[k], 0], segments[i[k], 1], segments[j[k], 0], segments[j[k], 1]
        )
        return radii[i[k]] + radii[j[k]] + margin - d

    worst = float(np.max(excess(near)))
    if rest.any() and float(np.max(upper[rest])) >= worst:
        worst = max(worst, float(np.max(excess(np.nonzero(rest)[0]))))
    return worst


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
    pairs=None,
) -> PostureCheck:
    """Check q (nq,) from the model's forward kinematics and capsules alone. Self-collision
    over `pairs` (K, 2) capsule indices, by default :func:`checked_capsule_pairs` (not the
    model's own selection)."""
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
    data = _model_data(model)
    radii = data.radii
    pairs = data.pairs if pairs is None else np.asarray(pairs, dtype=int).reshape(-1, 2)
    worst = _worst_pair_excess(segments, radii, pairs, self_collision_margin)
    c.self_collision = worst
    if worst > tolerance:
        c.failures.append(f"self-collision by {worst:.3g} m")
    lo, hi = model.lower_limits, model.upper_limits
    c.joint_limits = float(np.max(np.maximum(lo - q, q - hi)))
    if c.joint_limits > tolerance:
        c.failures.append(f"joint limit exceeded by {c.joint_limits:.3g}")
    ground = -math.inf
    if data.above_ground.any():
        low = np.minimum(segments[:, 0, 2], segments[:, 1, 2])
        ground = float(np.max((radii - low)[data.above_ground]))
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


def _geometry_points(geometry) -> np.ndarray:
    """Points (N, 3) in the geometry's frame spanning an hpp-fcl collision geometry: a mesh's
    vertices; a box's corners; a cylinder's (z axis) rim circles every 5°; a sphere's axis
    extremes and its equator every 5°."""
    if hasattr(geometry, "vertices"):
        return np.asarray(geometry.vertices())
    if hasattr(geometry, "halfSide"):
        h = np.asarray(geometry.halfSide)
        return np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
    a = np.radians(np.arange(0, 360, 5.0))
    r = float(geometry.radius)
    if hasattr(geometry, "halfLength"):
        h = float(geometry.halfLength)
        ring = np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(a)], axis=1)
        return np.vstack([ring + [0, 0, -h], ring + [0, 0, h]])
    ring = np.stack([r * np.cos(a), r * np.sin(a), np.zeros_like(a)], axis=1)
    return np.vstack([ring, [[0, 0, -r], [0, 0, r]]])


class MeshChecker:
    """Independent check of a posture against the robot's own collision meshes and true sole
    polygon, through Pinocchio and hpp-fcl (PyPI `pin`, the test extra) — not the capsules.

    Self-collision: hpp-fcl's exact mesh–mesh test on every pair of collision meshes except
    those of adjacent bodies (joined by one joint, bodies without collision geometry between
    them skipped — MoveIt's rule, as RobotModel's pair selection; e.g. the HRP-2-like waist
    and thigh, joined through the geometry-less hip-yaw and hip-roll links), the SRDF's pairs
    marked Adjacent, Always or Default (MoveIt's structural pairs; its Never pairs are
    checked), and pairs whose meshes overlap in the robot's reference posture (MoveIt's
    Default rule on the real meshes). Support: the CoM (Pinocchio's) inside the convex hull of
    the feet's collision-geometry points within `contact_height` (m) of the ground — or, when
    the robot's description states its sole (`sole_size` (length, width) m, the robot file's
    field, e.g. HRP-2's published 0.2172 × 0.138 m, whose collision geometry is only a
    cylinder inside the foot), inside the hull of those rectangles centred on the sole frames
    as Pinocchio places them. q is ours (RobotModel, mimic joints folded in)."""

    def __init__(
        self,
        model,
        urdf: str,
        srdf: str | None = None,
        package_dirs: list[str] | None = None,
        contact_height: float = 0.002,
        sole_size: tuple[float, float] | None = None,
    ) -> None:
        try:
            import pinocchio as pin
        except ImportError as error:  # pragma: no cover - pin is in the test extra
            raise ImportError("MeshChecker needs Pinocchio (pip install pin)") from error
        import warnings
        import xml.etree.ElementTree as ET

        self._pin = pin
        self.model = model
        self._mimic = {n: (m.master, m.multiplier, m.offset) for n, m in model.mimic_joints.items()}
        self.ref = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        self.data = self.ref.createData()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            from .robot import installed_share_dirs

            dirs = [*(package_dirs or []), *map(str, installed_share_dirs())]
            self.geom = pin.buildGeomFromUrdf(
                self.ref, urdf, pin.GeometryType.COLLISION, package_dirs=dirs
            )
        skip: set[frozenset[str]] = set()
        if srdf:
            for d in ET.parse(srdf).getroot().iter("disable_collisions"):
                if d.get("reason") in ("Adjacent", "Always", "Default"):
                    skip.add(frozenset((d.get("link1"), d.get("link2"))))
        objs = self.geom.geometryObjects
        parents = self.ref.parents
        link_of = [self.ref.frames[o.parentFrame].name for o in objs]
        with_geometry = {o.parentJoint for o in objs}

        def geometric_parent(joint: int) -> int:
            """The nearest joint above `joint` whose body carries collision geometry (-1)."""
            p = parents[joint]
            while p > 0 and p not in with_geometry:
                p = parents[p]
            return p if p in with_geometry else -1

        above = {j: geometric_parent(j) for j in with_geometry}
        for i in range(len(objs)):
            for j in range(i + 1, len(objs)):
                a, b = objs[i].parentJoint, objs[j].parentJoint
                if a == b or above[a] == b or above[b] == a:
                    continue
                if frozenset((link_of[i], link_of[j])) in skip:
                    continue
                self.geom.addCollisionPair(pin.CollisionPair(i, j))
        self.gdata = pin.GeometryData(self.geom)
        # Mesh pairs that already overlap in the robot's own reference posture are structural
        # (MoveIt's "Default": covers over a short link, e.g. TALOS's shank and foot; Romeo's
        # finger meshes inside its wrist's), listed in self.default_pairs.
        qp = self.configuration(model.half_sitting())
        pin.computeCollisions(self.ref, self.data, self.geom, self.gdata, qp, False)
        keep = []
        self.default_pairs: list[tuple[str, str]] = []
        for k, pair in enumerate(self.geom.collisionPairs):
            if self.gdata.collisionResults[k].isCollision():
                self.default_pairs.append((objs[pair.first].name, objs[pair.second].name))
            else:
                keep.append(pair)
        self.geom.removeAllCollisionPairs()
        for pair in keep:
            self.geom.addCollisionPair(pair)
        self.gdata = pin.GeometryData(self.geom)

        def joint_of(frame) -> int:  # Pinocchio 2: Frame.parent; 3: Frame.parentJoint
            return getattr(frame, "parentJoint", None) or frame.parent

        soles = {
            joint_of(self.ref.frames[self.ref.getFrameId(model.link_names[f])])
            for f in (model.left_sole_frame, model.right_sole_frame)
        }
        self.foot_geoms = [k for k, o in enumerate(objs) if o.parentJoint in soles]
        self.contact_height = contact_height
        if sole_size is not None and not (
            len(sole_size) == 2 and all(math.isfinite(v) and v > 0 for v in sole_size)
        ):
            raise ValueError(f"MeshChecker: sole_size must be two lengths > 0 m, got {sole_size}")
        self.sole_size = None if sole_size is None else (float(sole_size[0]), float(sole_size[1]))
        self._sole_frames = [
            self.ref.getFrameId(model.link_names[f])
            for f in (model.left_sole_frame, model.right_sole_frame)
        ]

    def configuration(self, q: np.ndarray) -> np.ndarray:
        """Pinocchio's q (quaternion free-flyer, mimic joints set) for our q (nq,)."""
        pin = self._pin
        from .core import rotation_from_euler

        qp = pin.neutral(self.ref)
        qp[:3] = q[:3]
        quat = pin.Quaternion(rotation_from_euler(q[3:6]))
        qp[3:7] = [quat.x, quat.y, quat.z, quat.w]
        values = {n: q[6 + k] for k, n in enumerate(self.model.joint_names)}
        for n, (master, mult, off) in self._mimic.items():
            values[n] = mult * values[master] + off
        for n, v in values.items():
            jm = self.ref.joints[self.ref.getJointId(n)]
            if jm.nq == 2:
                qp[jm.idx_q : jm.idx_q + 2] = [math.cos(v), math.sin(v)]
            else:
                qp[jm.idx_q] = v
        return qp

    def check(self, q: np.ndarray) -> list[str]:
        """The failures of q: colliding mesh pairs, the CoM outside the true soles; [] if ok."""
        pin = self._pin
        qp = self.configuration(np.asarray(q, dtype=float))
        failures = []
        pin.computeCollisions(self.ref, self.data, self.geom, self.gdata, qp, False)
        objs = self.geom.geometryObjects
        for k, pair in enumerate(self.geom.collisionPairs):
            if self.gdata.collisionResults[k].isCollision():
                failures.append(
                    f"mesh self-collision {objs[pair.first].name} / {objs[pair.second].name}"
                )
        pin.updateGeometryPlacements(self.ref, self.data, self.geom, self.gdata)
        pts = []
        for k in self.foot_geoms:
            v = _geometry_points(objs[k].geometry)
            m = self.gdata.oMg[k]
            pts.append(v @ m.rotation.T + m.translation)
        pts = np.vstack(pts)
        if self.sole_size is None:
            low = pts[pts[:, 2] < pts[:, 2].min() + self.contact_height]
        else:  # the stated sole rectangles at Pinocchio's sole frames
            pin.updateFramePlacements(self.ref, self.data)
            hx, hy = 0.5 * self.sole_size[0], 0.5 * self.sole_size[1]
            rect = np.array([[sx * hx, sy * hy, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
            low = np.vstack(
                [
                    rect @ self.data.oMf[f].rotation.T + self.data.oMf[f].translation
                    for f in self._sole_frames
                ]
            )
        com = pin.centerOfMass(self.ref, self.data, qp)
        inside = _hull_inside_distance(low[:, :2], com[:2])
        if inside < 0.0:
            failures.append(f"CoM {-inside:.3g} m outside the feet's contact hull")
        if abs(pts[:, 2].min()) > 0.005:
            failures.append(f"feet meshes {pts[:, 2].min():.3g} m from the ground")
        return failures
