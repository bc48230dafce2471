#pragma once
// Hand-made snapshots for the render tests (no scene/sensor stages needed).
#include <cmath>
#include <random>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv::test {

/// A voxelised house-like box after a hand "carving": a 6 × 4.4 × 3 m ROI at resolution r whose
/// walls (0.2 m thick, a door in the −x wall, a window in the +y wall) and roof slab are
/// unknown behind a seen (occupied) part of the −x facade, the interior unknown except a
/// carved free corridor behind the door; everything else free. Origin aligned to r.
inline GridSnapshot houseLikeSnapshot(double r = 0.1) {
  const Eigen::Vector3d origin(-3.0, -2.2, 0.0);
  const Eigen::Vector3i dims(int(std::lround(6.0 / r)), int(std::lround(4.4 / r)),
                             int(std::lround(3.2 / r)));
  GridSnapshot s = GridSnapshot::filled(origin, r, dims, VoxelState::Free);
  auto inBox = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (p.array() >= lo.array()).all() && (p.array() < hi.array()).all();
  };
  const Eigen::Vector3d lo(-2.0, -1.5, 0.0), hi(2.0, 1.5, 2.6);  // house outer box
  const double w = 0.2;
  for (int i = 0; i < dims.x(); ++i)
    for (int j = 0; j < dims.y(); ++j)
      for (int k = 0; k < dims.z(); ++k) {
        const Eigen::Vector3d p = s.center(i, j, k);
        if (!inBox(p, lo, hi)) continue;
        const bool inner = inBox(p, lo + Eigen::Vector3d(w, w, -1), hi - Eigen::Vector3d(w, w, w));
        VoxelState st = inner ? VoxelState::Unknown : VoxelState::Unknown;
        const bool door = p.x() < lo.x() + w && std::abs(p.y()) < 0.45 && p.z() < 2.0;
        const bool window =
            p.y() > hi.y() - w && std::abs(p.x() - 0.8) < 0.4 && p.z() > 1.0 && p.z() < 1.8;
        if (door || window) st = VoxelState::Free;
        // Seen part of the −x facade: occupied.
        if (!inner && p.x() < lo.x() + w && p.y() < -0.45 && p.z() < 1.6) st = VoxelState::Occupied;
        // Carved corridor behind the door, and an interior wall seen through it.
        if (inner && std::abs(p.y()) < 0.45 && p.x() < 0.5 && p.z() < 2.0) st = VoxelState::Free;
        if (inner && std::abs(p.y()) < 0.45 && p.x() >= 0.5 && p.x() < 0.7 && p.z() < 1.2)
          st = VoxelState::Occupied;
        s.set(i, j, k, st);
      }
  return s;
}

/// Landmarks on seen occupied voxels of the facade.
inline std::vector<Landmark> houseLandmarks(const GridSnapshot& s) {
  std::vector<Landmark> out;
  const Eigen::Vector3d pts[] = {{-1.95, -1.0, 0.8}, {-1.95, -0.6, 1.3}, {0.55, 0.0, 0.5}};
  for (int n = 0; n < 3; ++n) {
    Landmark l;
    l.id = n;
    l.voxel = s.voxelOf(pts[n]);
    l.position = s.center(l.voxel.x(), l.voxel.y(), l.voxel.z());
    l.normal = Eigen::Vector3d(-1, 0, 0);
    l.minPixels = 4;
    out.push_back(l);
  }
  return out;
}

inline CameraIntrinsics testIntrinsics() {
  return CameraIntrinsics::fromHorizontalFov(50.0, 320, 240);
}

/// Seeded random poses in free space around and inside the house-like box, looking roughly at it,
/// at humanoid head heights z ∈ [zMin, zMax] (m).
inline std::vector<CameraPose> randomPoses(const GridSnapshot& s, int n, unsigned seed,
                                           double zMin = 0.8, double zMax = 1.8) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-2.9, 2.9), uy(-2.1, 2.1), uz(zMin, zMax),
      roll(-0.3, 0.3), pitch(-0.4, 0.8), jitter(-0.6, 0.6);
  std::vector<CameraPose> out;
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d c(ux(rng), uy(rng), uz(rng));
    if (s.stateAt(c) != VoxelState::Free) continue;
    const double yaw = std::atan2(-c.y(), -c.x()) + jitter(rng);
    out.emplace_back(c, Eigen::Vector3d(roll(rng), pitch(rng), yaw));
  }
  return out;
}

/// The built-in house after one carving: the HRP-2 stereo camera 6 m in front of the door
/// (0, −9, 1.3) looking at it, one capture carved into an OccupancyGrid at resolution r, ten
/// landmarks picked from that view.
struct CarvedHouse {
  GridSnapshot snapshot;
  std::vector<Landmark> landmarks;
  CameraIntrinsics intrinsics;  // the sensor's (320×240, 25° horizontal field of view)
};

inline CarvedHouse carvedHouse(double r = 0.1) {
  const Scene scene = builtinScene("house");
  const StereoCamera camera = StereoCamera::hrp2Default();
  const StereoSensor sensor(scene, camera);
  OccupancyGrid grid(OccupancyGrid::regionAround(scene), r);
  const CameraPose view({0.0, -9.0, 1.3}, {0.0, -0.05, 1.5707963267948966});
  const PointCloud cloud = sensor.capture(view, 1);
  grid.carve(cloud);
  CarvedHouse h;
  LandmarkRequest request;
  request.count = 10;
  request.seed = 1;
  h.landmarks = pickLandmarks(grid, cloud, view, camera.intrinsics, request);
  h.snapshot = grid.snapshot();
  h.intrinsics = camera.intrinsics;
  return h;
}

/// Seeded random poses in free space around the snapshot box: 1–7 m outside its footprint at
/// humanoid head heights (0.8–1.8 m), looking at the box centre give or take 0.25 rad of yaw
/// and pitch and 0.2 rad of roll, so that the house fills part of the narrow (25°) view.
inline std::vector<CameraPose> posesAroundBox(const GridSnapshot& s, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const Eigen::Vector3d lo = s.origin(), hi = s.upperCorner(), mid = 0.5 * (lo + hi);
  std::uniform_real_distribution<double> angle(-3.14159265358979, 3.14159265358979), dist(1.0, 7.0),
      height(0.8, 1.8), jitter(-0.25, 0.25), roll(-0.2, 0.2);
  std::vector<CameraPose> out;
  while (static_cast<int>(out.size()) < n) {
    const double a = angle(rng), d = dist(rng);
    // A point on the footprint's boundary in direction a, pushed d metres further out.
    const Eigen::Vector2d half = 0.5 * (hi - lo).head<2>();
    const Eigen::Vector2d dir(std::cos(a), std::sin(a));
    const double t = std::min(half.x() / std::max(1e-9, std::abs(dir.x())),
                              half.y() / std::max(1e-9, std::abs(dir.y())));
    const Eigen::Vector3d c(mid.x() + (t + d) * dir.x(), mid.y() + (t + d) * dir.y(), height(rng));
    const Eigen::Vector3d to = Eigen::Vector3d(mid.x(), mid.y(), 2.0) - c;
    const double yaw = std::atan2(to.y(), to.x()) + jitter(rng);
    const double pitch = -std::atan2(to.z(), to.head<2>().norm()) + jitter(rng);
    out.emplace_back(c, Eigen::Vector3d(roll(rng), pitch, yaw));
  }
  return out;
}

}  // namespace hnbv::test
