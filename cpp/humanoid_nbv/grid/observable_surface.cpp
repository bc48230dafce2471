#include "humanoid_nbv/grid/observable_surface.h"

#include <cmath>
#include <thread>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/sensor/ray_caster.h"

namespace hnbv {

void CameraConstraints::validate() const {
  requireArg(std::isfinite(zMin) && std::isfinite(zMax) && zMin <= zMax,
             "camera constraints: need finite z_min <= z_max, got ", zMin, ", ", zMax, " m");
  requireArg(std::isfinite(pitchMin) && std::isfinite(pitchMax) && pitchMin <= pitchMax,
             "camera constraints: need finite pitch_min <= pitch_max, got ", pitchMin, ", ",
             pitchMax, " rad");
  requireArg(std::isfinite(dMin) && dMin >= 0.0, "camera constraints: d_min must be >= 0, got ",
             dMin, " m");
}

const OptionTable<ObservableOptions>& ObservableOptions::table() {
  using O = ObservableOptions;
  using R = OptionRange;
  static const OptionTable<O> t = [] {
    OptionTable<O> t("ObservableOptions", "observable",
                     "Sampling of the camera space that defines the observable surface voxels "
                     "(computeObservableSurface): the denominator of coverage_observable.");
    t.real("position_spacing", &O::positionSpacing, "m", R::above(0),
           "xy lattice spacing of the camera positions.")
        .integer("heights", &O::heights, "", R::atLeast(1),
                 "Camera heights, evenly over the NBV's [z_min, z_max].")
        .real("reach", &O::reach, "m", R::atLeast(0),
              "Camera positions within the ROI grown by this in x and y.")
        .integer("points_per_voxel", &O::pointsPerVoxel, "", R::closed(1, 9),
                 "Target points per voxel: 1 (its centre) or 9 (and its 8 octant centres).")
        .check([](const O& o) {
          requireArg(o.pointsPerVoxel == 1 || o.pointsPerVoxel == 9,
                     "observable.points_per_voxel must be 1 or 9, got ", o.pointsPerVoxel);
        });
    return t;
  }();
  return t;
}

void ObservableOptions::validate() const { table().validate(*this); }

std::vector<std::uint8_t> computeObservableSurface(const Scene& scene,
                                                   const SurfaceGroundTruth& truth,
                                                   const StereoCamera& camera,
                                                   const CameraConstraints& limits,
                                                   const ObservableOptions& options) {
  options.validate();
  camera.validate();
  limits.validate();
  const RayCaster caster(scene, true);
  const Eigen::Vector3i dims = truth.dims();
  const double r = truth.resolution();
  const Eigen::Vector3d origin = truth.origin();
  const Eigen::Vector3d upper = origin + r * dims.cast<double>();

  // Free-space test of camera positions: distance to the object's intersected voxels.
  std::vector<VoxelState> states(truth.intersectedMask().size(), VoxelState::Free);
  for (std::size_t i = 0; i < states.size(); ++i)
    if (truth.intersectedMask()[i]) states[i] = VoxelState::Occupied;
  const GridSnapshot solid(origin, r, dims, std::move(states));
  const DistanceField field(solid, DistanceField::Obstacles::Occupied, false);

  std::vector<Eigen::Vector3d> positions;
  const Eigen::Vector2d centre = 0.5 * (origin.head<2>() + upper.head<2>());
  const int hx = static_cast<int>(
      std::ceil((0.5 * (upper.x() - origin.x()) + options.reach) / options.positionSpacing));
  const int hy = static_cast<int>(
      std::ceil((0.5 * (upper.y() - origin.y()) + options.reach) / options.positionSpacing));
  for (int h = 0; h < options.heights; ++h) {
    const double z = options.heights == 1
                         ? 0.5 * (limits.zMin + limits.zMax)
                         : limits.zMin + (limits.zMax - limits.zMin) * h / (options.heights - 1);
    for (int ix = -hx; ix <= hx; ++ix)
      for (int iy = -hy; iy <= hy; ++iy) {
        const Eigen::Vector3d c(centre.x() + ix * options.positionSpacing,
                                centre.y() + iy * options.positionSpacing, z);
        if (field.distance(c) < limits.dMin) continue;
        bool nearObstacle = false;
        for (const ObstacleBox& o : scene.obstacles)
          if (o.box.exteriorDistance(c) < limits.dMin) nearObstacle = true;
        if (nearObstacle) continue;
        const Eigen::Vector3i v = solid.voxelOf(c);
        if (solid.contains(v.x(), v.y(), v.z()) &&
            !truth.exteriorMask()[solid.index(v.x(), v.y(), v.z())])
          continue;  // enclosed by the object
        positions.push_back(c);
      }
  }

  const double vfov = camera.intrinsics.verticalFovDeg() * kPi / 180.0;
  const double elevMin = limits.pitchMin - 0.5 * vfov, elevMax = limits.pitchMax + 0.5 * vfov;
  const auto& surface = truth.voxels();
  std::vector<std::uint8_t> resolved(surface.size(), 0);
  std::vector<Eigen::Vector3d> offsets = {Eigen::Vector3d::Zero()};
  if (options.pointsPerVoxel == 9)
    for (int a : {-1, 1})
      for (int b : {-1, 1})
        for (int c : {-1, 1}) offsets.push_back(0.25 * r * Eigen::Vector3d(a, b, c));

  auto work = [&](std::size_t begin, std::size_t end) {
    for (const Eigen::Vector3d& c : positions) {
      for (std::size_t s = begin; s < end; ++s) {
        if (resolved[s]) continue;
        const Eigen::Vector3i& v = surface[s];
        const Eigen::Vector3d centreS = solid.center(v.x(), v.y(), v.z());
        const double dist0 = (centreS - c).norm();
        if (dist0 > camera.maxRange + r || dist0 < camera.minRange - r) continue;
        for (const Eigen::Vector3d& off : offsets) {
          const Eigen::Vector3d t = centreS + off;
          Eigen::Vector3d d = t - c;
          const double dist = d.norm();
          if (dist < camera.minRange || dist > camera.maxRange) continue;
          d /= dist;
          const double elevation = std::atan2(-d.z(), d.head<2>().norm());
          if (elevation < elevMin || elevation > elevMax) continue;
          const RayHit hit = caster.cast(c, d, 0.0, dist + r);
          if (hit.triangleId < 0) continue;
          const Eigen::Vector3d p = c + (hit.distance + 1e-6) * d;
          if (solid.voxelOf(p) == v) {
            resolved[s] = 1;
            break;
          }
        }
      }
    }
  };
  const std::size_t n = surface.size();
  std::thread other(work, n / 2, n);
  work(0, n / 2);
  other.join();

  std::vector<std::uint8_t> mask(truth.surfaceMask().size(), 0);
  for (std::size_t s = 0; s < n; ++s)
    if (resolved[s]) mask[solid.index(surface[s].x(), surface[s].y(), surface[s].z())] = 1;
  return mask;
}

std::int64_t coveredCount(const std::vector<std::uint8_t>& mask, const GridSnapshot& snapshot) {
  const auto& st = snapshot.states();
  requireArg(mask.size() == st.size(), "mask has ", mask.size(), " entries, the snapshot ",
             st.size(), " voxels");
  std::int64_t n = 0;
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i] && st[i] == VoxelState::Occupied) ++n;
  return n;
}

}  // namespace hnbv
