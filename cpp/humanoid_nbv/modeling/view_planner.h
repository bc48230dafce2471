#pragma once
// Planners of the modeling loop's next view (ModelingSession::step; ModelingOptions::planner),
// interchangeable so that one loop — same sensor, carving, posture generator and coverage —
// compares them:
//   "nbv"     the paper's multi-start NEWUOA search of f_e (eq. 13; nbv/planner.h), default;
//   "ring"    `ringViews` views evenly on a ring around the object, aimed at half its height;
//   "ring2"   the same ring at two aim heights (a quarter and three quarters of the height, the
//             camera at z_min and z_max), alternating;
//   "random"  random views around the object aimed at random points of its bounds (seeded);
//   "oracle"  ground-truth greedy: among `oracleCandidates` candidate views (random ones and
//             the ring2 poses) the one whose simulated capture newly covers the most
//             observable surface voxels — it knows the mesh, so it bounds what any planner
//             without it could do one view ahead.
// A baseline returns its proposals in order; the session tries them with the posture
// generator until one is reached (an unreachable proposal is skipped: the next candidate).
// Geometry of the ring (all baselines): centre c = the object bounds' xy centre; radius =
// half the footprint's larger side + standoff, standoff = max(2·d_min, min(0.6·maxRange, fit)),
// fit = the distance at which the larger of the footprint's larger side and the object's height
// fills the field of view (horizontal resp. vertical); camera heights within [z_min, z_max],
// pitch aimed at the aim point and clamped to [pitch_min, pitch_max], roll 0.
#include <cstdint>
#include <string>
#include <vector>

#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/nbv/parameters.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// Names accepted by ModelingOptions::planner, "nbv" first.
std::vector<std::string> viewPlannerNames();

/// What a baseline may read when proposing the next view.
struct BaselineContext {
  const Scene& scene;
  const StereoSensor& sensor;    ///< the session's sensor (the oracle's simulated captures)
  const NbvParameters& nbv;      ///< heights, pitches, d_min of the search (eq. 1-4)
  const GridSnapshot& snapshot;  ///< the map after the current view
  /// Observable surface voxels (C-order over the snapshot's lattice; empty: every voxel the
  /// oracle's capture hits counts).
  const std::vector<std::uint8_t>& observable;
  int view = 0;            ///< index of the view just sensed
  std::uint64_t seed = 0;  ///< this view's seed for random draws
  int ringViews = 8;
  int oracleCandidates = 32;
  int count = 4;  ///< proposals wanted (the posture attempts of the view)
};

/// One proposal: the desired camera pose and, for the oracle, its score (newly covered
/// observable voxels; −1 for the other baselines).
struct BaselineProposal {
  CameraPose pose;
  std::int64_t score = -1;
};

/// The ring's poses (`count` azimuths from `azimuth0`, rad) at camera height `cameraZ` (m,
/// clamped to the height range) aimed at height `aimZ` (m) on the object's vertical axis.
std::vector<CameraPose> ringPoses(const Scene& scene, const StereoCamera& camera,
                                  const NbvParameters& nbv, int count, double azimuth0,
                                  double cameraZ, double aimZ);

/// The visibility render's default far plane (ModelingOptions::renderFarPlane unset), m: the
/// camera's maxRange, except for an object too big to frame from the ring's largest standoff
/// (0.6 × maxRange: the whole object in the field of view would need the camera farther), where
/// it is the distance from that ring to the object's far side (ring radius + half the
/// footprint's larger side) when nearer than maxRange. Without it the search backs away from
/// such an object to the end of the sensor's range, where N_uv counts unknown space around the
/// object while the object's far part lies beyond the range (BENCHMARKS.md "Planning quality":
/// the sculpture, 8.46 m). Objects that fit (the statues) and the house (14 m > 10 m) keep
/// maxRange.
double framingFarPlane(const Scene& scene, const StereoCamera& camera, const NbvParameters& nbv);

/// The first `count` poses of the ring2 sequence (`ringViews` azimuths from the object's −y
/// side, alternating the low and high aim heights; the other height on the next round): the
/// baselines' candidate views, which the NBV search also starts from
/// (ModelingOptions::framingStarts).
std::vector<CameraPose> ring2Poses(const Scene& scene, const StereoCamera& camera,
                                   const NbvParameters& nbv, int ringViews, int count);

/// The proposals of baseline `planner` ("ring", "ring2", "random", "oracle"), best first.
/// Throws std::invalid_argument on another name.
std::vector<BaselineProposal> baselineProposals(const std::string& planner,
                                                const BaselineContext& context);

/// Observable surface voxels that a capture from `pose` would newly make OCCUPIED: the distinct
/// voxels holding an object point of the capture that are observable (all when `observable` is
/// empty) and not OCCUPIED in `snapshot`.
std::int64_t newlyCoveredVoxels(const StereoSensor& sensor, const CameraPose& pose,
                                const GridSnapshot& snapshot,
                                const std::vector<std::uint8_t>& observable);

}  // namespace hnbv
