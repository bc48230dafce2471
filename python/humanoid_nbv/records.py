"""Run records ↔ JSON: the run log's per-view records, posture attempts, timings, the
checkpoint state, and the plain-text summary (schema: docs/run_log.md).

The C++ records (ModelingSession.step() → ViewRecord, SessionState) are converted here and only
here; humanoid_nbv.runner writes them.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from ._core.modeling import PostureStatus, SessionState, StopReason, ViewRecord

SCHEMA = "humanoid_nbv.run_log"
#: 2: posture attempts carry posture_status (issue 14); version-1 logs lack it.
#: 3: the config's "registration" section and each view's "registration" record (issue 17:
#: odometry drift and landmark registration; null when both are off); version-2 logs lack them.
#: 4: the registration record's feature counts (keypoints, stereo_features, map_features),
#: inlier_landmarks and
#: the registration stage's own timing (timings.views[].registration; issue 17, session 6).
SCHEMA_VERSION = 4

#: How "observable" is defined (copied into every run log).
OBSERVABLE_DEFINITION = (
    "A surface voxel of the ground truth is observable when, for at least one camera position "
    "of a lattice (xy spacing position_spacing over the ROI grown by reach, `heights` heights "
    "evenly over [z_min, z_max]; positions at least d_min from the object's voxels and the "
    "obstacle boxes, not enclosed by the object), the sensor ray from that position to the "
    "voxel's centre or one of its 8 octant centres has its first scene hit inside the voxel, "
    "at a distance within [min_range, max_range] and an elevation within "
    "[pitch_min - vfov/2, pitch_max + vfov/2] (yaw free, roll 0). "
    "See cpp/humanoid_nbv/modeling/session.h."
)


def pose_dict(pose) -> dict[str, list[float]]:
    return {
        "position": [float(x) for x in pose.position],
        "angles": [float(x) for x in pose.angles],
    }


def pose_from_dict(d: Mapping[str, Any]):
    from .core import CameraPose

    return CameraPose(d["position"], d["angles"])


def attempt_dict(a) -> dict[str, Any]:
    return {
        "desired": pose_dict(a.desired),
        "expected_unknown_voxels": int(a.expected_unknown_voxels),
        "expected_unknown": float(a.expected_unknown),
        "f_e": float(a.f_e),
        "nbv_evaluations": int(a.nbv_evaluations),
        "nbv_stop_reason": a.nbv_stop_reason,
        "posture_status": str(a.status),
        "posture_success": bool(a.success),
        "posture_reason": a.reason,
        "posture_iterations": int(a.posture_iterations),
        "achieved": pose_dict(a.achieved) if a.success else None,
        "position_error": float(a.position_error) if a.success else None,
    }


def registration_dict(g) -> dict[str, Any] | None:
    """A view's RegistrationRecord (issue 17); None when drift and registration are off."""
    if not g.active:
        return None
    return {
        "true_pose": pose_dict(g.true_pose),
        "believed_pose": pose_dict(g.believed_pose),
        "corrected_pose": pose_dict(g.corrected_pose),
        "walked": float(g.walked),
        "turned": float(g.turned),
        "attempted": bool(g.attempted),
        "success": bool(g.success),
        "reason": g.reason,
        "candidates": int(g.candidates),
        "keypoints": int(g.keypoints),
        "stereo_features": int(g.stereo_features),
        "map_features": int(g.map_features),
        "matches": int(g.matches),
        "false_matches": int(g.false_matches),
        "inliers": int(g.inliers),
        "inlier_landmarks": int(g.inlier_landmarks),
        "false_inliers": int(g.false_inliers),
        "residual": float(g.residual),
        "believed_position_error": float(g.believed_position_error),
        "believed_angle_error": float(g.believed_angle_error),
        "position_error": float(g.position_error),
        "angle_error": float(g.angle_error),
        "surface_occupied": int(g.surface_occupied),
        "occupied_off_surface": int(g.occupied_off_surface),
        "occupied_far_from_surface": int(g.occupied_far_from_surface),
    }


def view_dict(r: ViewRecord) -> dict[str, Any]:
    return {
        "index": int(r.index),
        "desired": pose_dict(r.desired),
        "achieved": pose_dict(r.achieved),
        "q": [float(x) for x in r.q],
        "predicted_unknown": int(r.predicted_unknown),
        "predicted_unknown_at_achieved": int(r.predicted_unknown_at_achieved),
        "revealed": int(r.revealed),
        "newly_occupied": int(r.newly_occupied),
        "points": int(r.points),
        "unknown_left": int(r.unknown_left),
        "free_voxels": int(r.free_voxels),
        "occupied_voxels": int(r.occupied_voxels),
        "surface_covered": int(r.surface_covered),
        "observable_covered": int(r.observable_covered),
        "coverage_all": float(r.coverage_all),
        "coverage_observable": float(r.coverage_observable),
        "landmarks_visible": int(r.landmarks_visible),
        "landmarks_picked": int(r.landmarks_picked),
        "landmarks_total": int(r.landmarks_total),
        "nbv_evaluations": int(r.nbv_evaluations),
        "posture_attempts": [attempt_dict(a) for a in r.attempts],
        "posture_failures": sum(1 for a in r.attempts if a.status == PostureStatus.FAILED),
        "stop_reason": str(r.stop_reason) or None,
        "registration": registration_dict(r.registration),
        "files": {
            "grid": f"grids/view_{r.index:02d}.bt",
            "picture": f"views/view_{r.index:02d}.png",
        },
    }


def timing_dict(r: ViewRecord) -> dict[str, Any]:
    s = r.seconds
    return {
        "index": int(r.index),
        "sense": s.sense,
        "carve": s.carve,
        "landmarks": s.landmarks,
        "snapshot": s.snapshot,
        "nbv": s.nbv,
        "posture": s.posture,
        "registration": s.registration,
        "loop_total": s.total,
        "attempts": [{"nbv": a.nbv_seconds, "posture": a.posture_seconds} for a in r.attempts],
    }


def landmark_dict(lm) -> dict[str, Any]:
    return {
        "id": int(lm.id),
        "voxel": [int(x) for x in lm.voxel],
        "position": [float(x) for x in lm.position],
        "normal": [float(x) for x in lm.normal],
        "min_pixels": float(lm.min_pixels),
        "view_index": int(lm.view_index),
    }


def state_dict(s: SessionState) -> dict[str, Any]:
    return {
        "next_view": int(s.next_view),
        "next_desired": pose_dict(s.next_desired),
        "next_pose": pose_dict(s.next_pose),
        "next_q": [float(x) for x in s.next_q],
        "next_predicted": int(s.next_predicted),
        "next_predicted_at_achieved": int(s.next_predicted_at_achieved),
        "landmarks": [landmark_dict(lm) for lm in s.landmarks],
        "forbidden": [pose_dict(p) for p in s.forbidden],
        "finished": bool(s.finished),
        "stop_reason": str(s.stop_reason),
        "registration": registration_state_dict(s.registration),
    }


def registration_state_dict(g) -> dict[str, Any]:
    """The registration stage's RegistrationState (odometry error, last believed pose, landmark
    tracks): exact floats, so that a resumed run continues bit for bit."""
    return {
        "odometry_error": [[float(x) for x in row] for row in np.asarray(g.odometry_error)],
        "last_believed": pose_dict(g.last_believed) if g.last_believed is not None else None,
        "tracks": [
            {
                "id": int(t.id),
                "map_point": [float(x) for x in t.map_point],
                "true_point": [float(x) for x in t.true_point],
                "true_normal": [float(x) for x in t.true_normal],
                "min_pixels": float(t.min_pixels),
            }
            for t in g.tracks
        ],
        "features": [
            {
                "track": int(f.track),
                "map_point": [float(x) for x in f.map_point],
                "true_point": [float(x) for x in f.true_point],
                "descriptor": f.descriptor.hex(),
            }
            for f in g.features
        ],
    }


def registration_state_from_dict(d: Mapping[str, Any] | None):
    from ._core.registration import FeatureLandmark, LandmarkTrack, RegistrationState

    g = RegistrationState()
    if d is None:  # a state written before issue 17, or without its stage
        return g
    g.odometry_error = np.asarray(d["odometry_error"], dtype=np.float64)
    g.last_believed = pose_from_dict(d["last_believed"]) if d["last_believed"] else None
    g.tracks = [
        LandmarkTrack(t["id"], t["map_point"], t["true_point"], t["true_normal"], t["min_pixels"])
        for t in d["tracks"]
    ]
    g.features = [
        FeatureLandmark(f["track"], f["map_point"], f["true_point"], bytes.fromhex(f["descriptor"]))
        for f in d.get("features", [])
    ]
    return g


def state_from_dict(d: Mapping[str, Any]) -> SessionState:
    from .grid import Landmark

    s = SessionState()
    s.next_view = int(d["next_view"])
    s.next_desired = pose_from_dict(d["next_desired"])
    s.next_pose = pose_from_dict(d["next_pose"])
    s.next_q = np.asarray(d["next_q"], dtype=np.float64)
    s.next_predicted = int(d["next_predicted"])
    s.next_predicted_at_achieved = int(d["next_predicted_at_achieved"])
    s.landmarks = [
        Landmark(
            lm["id"], lm["voxel"], lm["position"], lm["normal"], lm["min_pixels"], lm["view_index"]
        )
        for lm in d["landmarks"]
    ]
    s.forbidden = [pose_from_dict(p) for p in d["forbidden"]]
    s.finished = bool(d["finished"])
    s.stop_reason = StopReason.parse(d["stop_reason"])
    s.registration = registration_state_from_dict(d.get("registration"))
    return s


def strip_timings(log: Mapping[str, Any]) -> dict[str, Any]:
    """The log without its non-deterministic part (the "timings" section)."""
    return {k: v for k, v in log.items() if k != "timings"}


def summary_table(log: Mapping[str, Any]) -> str:
    """A plain-text table of the views and the result."""
    head = (
        f"{'view':>4} {'pred N_uv':>9} {'revealed':>8} {'cov obs':>7} {'cov all':>7} "
        f"{'unknown':>8} {'lm vis':>6} {'attempts':>8}  posture"
    )
    lines = [head, "-" * len(head)]
    for v in log["views"]:
        attempts = v["posture_attempts"]
        reasons = ", ".join(a["posture_reason"] for a in attempts) if attempts else "-"
        lines.append(
            f"{v['index']:>4} {v['predicted_unknown']:>9} {v['revealed']:>8} "
            f"{v['coverage_observable']:>7.3f} {v['coverage_all']:>7.3f} "
            f"{v['unknown_left']:>8} {v['landmarks_visible']:>6} {len(attempts):>8}  {reasons}"
        )
    r = log["result"] or {}
    t = log.get("timings", {})
    lines.append("-" * len(head))
    gt = log["ground_truth"]
    lines.append(
        f"{r.get('views', 0)} views, stop: {r.get('stop_reason')}; coverage "
        f"{100 * r.get('coverage_observable', 0):.1f}% of the {gt['observable_voxels']}"
        f" observable surface voxels, {100 * r.get('coverage_all', 0):.1f}% of all "
        f"{gt['surface_voxels']}; posture failures {r.get('posture_failures', 0)};"
        f" backend {r.get('backend')}; {t.get('total_seconds', 0):.1f} s"
    )
    return "\n".join(lines)


def _finite(x: float) -> bool:
    return math.isfinite(x)
