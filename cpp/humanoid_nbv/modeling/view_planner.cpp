#include "humanoid_nbv/modeling/view_planner.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <unordered_set>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

struct RingGeometry {
  Eigen::Vector2d centre;
  double halfSide = 0.0;  ///< half the footprint's larger side, m
  double radius = 0.0;    ///< ring radius, m
  double height = 0.0;    ///< object top, m
  /// True when the standoff that frames the whole object exceeds 0.6 × the camera's maxRange,
  /// so that the ring stands at that cap and the object does not fit the view from it.
  bool capped = false;
};

RingGeometry ringGeometry(const Scene& scene, const StereoCamera& camera,
                          const NbvParameters& nbv) {
  const Eigen::AlignedBox3d b = scene.objectBounds();
  RingGeometry g;
  g.centre = 0.5 * (b.min().head<2>() + b.max().head<2>());
  const Eigen::Vector2d size = b.max().head<2>() - b.min().head<2>();
  g.halfSide = 0.5 * size.maxCoeff();
  g.height = b.max().z();
  const double hfov = camera.intrinsics.horizontalFovDeg() * kPi / 180.0;
  const double vfov = camera.intrinsics.verticalFovDeg() * kPi / 180.0;
  const double fit =
      std::max(0.5 * size.maxCoeff() / std::tan(0.5 * hfov), 0.5 * g.height / std::tan(0.5 * vfov));
  const double standoff = std::max(2.0 * nbv.dMin, std::min(0.6 * camera.maxRange, fit));
  g.radius = g.halfSide + standoff;
  g.capped = fit > 0.6 * camera.maxRange;
  return g;
}

/// The camera at `position` looking at `target` (yaw and pitch, pitch clamped to the range).
CameraPose aimedAt(const Eigen::Vector3d& position, const Eigen::Vector3d& target,
                   const NbvParameters& nbv) {
  const Eigen::Vector3d d = target - position;
  const double yaw = std::atan2(d.y(), d.x());
  const double pitch =
      std::clamp(std::atan2(-d.z(), d.head<2>().norm()), nbv.pitchMin, nbv.pitchMax);
  return CameraPose(position, Eigen::Vector3d(0.0, pitch, yaw));
}

/// The ring2 sequence: index m → azimuth m mod k, low (camera z_min, aim at a quarter of the
/// height) or high (z_max, three quarters), alternating, the other height on the next round.
CameraPose ring2Pose(const Scene& scene, const StereoCamera& camera, const NbvParameters& nbv,
                     int k, int m) {
  const bool high = ((m % k) + (m / k)) % 2 == 1;
  const RingGeometry g = ringGeometry(scene, camera, nbv);
  const double aimZ = (high ? 0.75 : 0.25) * g.height;
  return ringPoses(scene, camera, nbv, 1, -0.5 * kPi + 2 * kPi * (m % k) / k,
                   high ? nbv.zMax : nbv.zMin, aimZ)[0];
}

std::vector<CameraPose> randomPoses(const Scene& scene, const StereoCamera& camera,
                                    const NbvParameters& nbv, int count, std::uint64_t seed) {
  const RingGeometry g = ringGeometry(scene, camera, nbv);
  const Eigen::AlignedBox3d b = scene.objectBounds();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double rMin = g.halfSide + nbv.dMin + 0.3;
  const double rMax = std::max(rMin + 0.5, 1.3 * g.radius);
  std::vector<CameraPose> out;
  for (int i = 0; i < count; ++i) {
    const double azimuth = 2 * kPi * unit(rng);
    const double r = rMin + (rMax - rMin) * unit(rng);
    const double z = nbv.zMin + (nbv.zMax - nbv.zMin) * unit(rng);
    const Eigen::Vector3d p(g.centre.x() + r * std::cos(azimuth),
                            g.centre.y() + r * std::sin(azimuth), z);
    Eigen::Vector3d target;
    for (int a = 0; a < 3; ++a) target[a] = b.min()[a] + (b.max()[a] - b.min()[a]) * unit(rng);
    out.push_back(aimedAt(p, target, nbv));
  }
  return out;
}

}  // namespace

std::vector<std::string> viewPlannerNames() { return {"nbv", "ring", "ring2", "random", "oracle"}; }

double framingFarPlane(const Scene& scene, const StereoCamera& camera, const NbvParameters& nbv) {
  const RingGeometry g = ringGeometry(scene, camera, nbv);
  if (!g.capped) return camera.maxRange;
  return std::min(camera.maxRange, g.radius + g.halfSide);
}

std::vector<CameraPose> ringPoses(const Scene& scene, const StereoCamera& camera,
                                  const NbvParameters& nbv, int count, double azimuth0,
                                  double cameraZ, double aimZ) {
  requireArg(count >= 1, "a ring needs at least one view, got ", count);
  const RingGeometry g = ringGeometry(scene, camera, nbv);
  const double z = std::clamp(cameraZ, nbv.zMin, nbv.zMax);
  std::vector<CameraPose> out;
  for (int i = 0; i < count; ++i) {
    const double azimuth = azimuth0 + 2 * kPi * i / count;
    const Eigen::Vector3d p(g.centre.x() + g.radius * std::cos(azimuth),
                            g.centre.y() + g.radius * std::sin(azimuth), z);
    out.push_back(aimedAt(p, Eigen::Vector3d(g.centre.x(), g.centre.y(), aimZ), nbv));
  }
  return out;
}

std::vector<CameraPose> ring2Poses(const Scene& scene, const StereoCamera& camera,
                                   const NbvParameters& nbv, int ringViews, int count) {
  requireArg(ringViews >= 1, "ring_views must be >= 1, got ", ringViews);
  std::vector<CameraPose> out;
  for (int m = 0; m < count; ++m) out.push_back(ring2Pose(scene, camera, nbv, ringViews, m));
  return out;
}

std::int64_t newlyCoveredVoxels(const StereoSensor& sensor, const CameraPose& pose,
                                const GridSnapshot& snapshot,
                                const std::vector<std::uint8_t>& observable) {
  const PointCloud cloud = sensor.capture(pose, 0);
  std::unordered_set<std::int64_t> fresh;
  for (int n = 0; n < cloud.size(); ++n) {
    if (cloud.triangleIds[std::size_t(n)] < 0) continue;  // the ground and obstacles
    const Eigen::Vector3d p = cloud.points.row(n).transpose();
    const Eigen::Vector3d q = p + 1e-6 * (p - cloud.origin).normalized();
    const Eigen::Vector3i v = snapshot.voxelOf(q);
    if (!snapshot.contains(v.x(), v.y(), v.z())) continue;
    const std::int64_t idx = snapshot.index(v.x(), v.y(), v.z());
    if (!observable.empty() && !observable[std::size_t(idx)]) continue;
    if (snapshot.states()[std::size_t(idx)] == VoxelState::Occupied) continue;
    fresh.insert(idx);
  }
  return static_cast<std::int64_t>(fresh.size());
}

std::vector<BaselineProposal> baselineProposals(const std::string& planner,
                                                const BaselineContext& c) {
  requireArg(c.ringViews >= 1, "ring_views must be >= 1, got ", c.ringViews);
  requireArg(c.count >= 1, "a baseline needs at least one proposal, got ", c.count);
  const StereoCamera& camera = c.sensor.camera();
  const int next = c.view + 1;  // the ring index of the view being planned (view 0: −y side)
  std::vector<BaselineProposal> out;
  if (planner == "ring") {
    const RingGeometry g = ringGeometry(c.scene, camera, c.nbv);
    const std::vector<CameraPose> ring = ringPoses(c.scene, camera, c.nbv, c.ringViews, -0.5 * kPi,
                                                   0.5 * (c.nbv.zMin + c.nbv.zMax), 0.5 * g.height);
    for (int i = 0; i < c.count; ++i)
      out.push_back({ring[std::size_t((next + i) % c.ringViews)], -1});
  } else if (planner == "ring2") {
    for (int i = 0; i < c.count; ++i)
      out.push_back({ring2Pose(c.scene, camera, c.nbv, c.ringViews, next + i), -1});
  } else if (planner == "random") {
    for (const CameraPose& p : randomPoses(c.scene, camera, c.nbv, c.count, c.seed))
      out.push_back({p, -1});
  } else if (planner == "oracle") {
    requireArg(c.oracleCandidates >= 1, "oracle_candidates must be >= 1, got ", c.oracleCandidates);
    std::vector<CameraPose> candidates = ring2Poses(c.scene, camera, c.nbv, c.ringViews,
                                                    std::min(2 * c.ringViews, c.oracleCandidates));
    const int extra = c.oracleCandidates - static_cast<int>(candidates.size());
    for (const CameraPose& p : randomPoses(c.scene, camera, c.nbv, extra, c.seed))
      candidates.push_back(p);
    for (const CameraPose& p : candidates)
      out.push_back({p, newlyCoveredVoxels(c.sensor, p, c.snapshot, c.observable)});
    std::stable_sort(
        out.begin(), out.end(),
        [](const BaselineProposal& a, const BaselineProposal& b) { return a.score > b.score; });
    out.resize(std::min<std::size_t>(out.size(), std::size_t(c.count)));
  } else {
    std::string names;
    for (const std::string& n : viewPlannerNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        concat("unknown view planner '", planner, "' (choose one of ", names, ")"));
  }
  return out;
}

}  // namespace hnbv
