#pragma once
// Landmark picking (paper §II-C-1, docs/design.md §2): after a view is carved, some of the known
// occupied voxels its object points fall in become landmarks — stand-ins for the SIFT features
// that later views must keep in sight (K_l, eq. 7-11). The grid remembers its landmarks
// (OccupancyGrid::landmarks()) so that a voxel is picked once.
#include <cstdint>
#include <optional>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// What to pick from one view (every field named at the call: no positional magic).
struct LandmarkRequest {
  int count = 10;          ///< landmarks wanted (≥ 0; fewer when fewer candidates)
  std::uint64_t seed = 0;  ///< std::mt19937_64 seed of the random choice
  int viewIndex = 0;       ///< stored in Landmark::viewIndex
  /// Id of the first landmark (then +1, +2, ...); unset: the grid's landmark count, so that the
  /// ids of a grid's landmarks are 0, 1, 2, ... in picking order.
  std::optional<int> firstId;
  double pminFraction = 0.5;  ///< pmin_i as a fraction of the pixels the voxel's face covered
};

/// Landmarks picked among the ROI voxels that the object points of `view` (triangle id ≥ 0) fall
/// in (OccupancyGrid::hitVoxel) and that are OCCUPIED now (call after carve()), excluding voxels
/// that already hold a landmark of the grid: `request.count` of them at random (partial
/// Fisher–Yates with std::mt19937_64 seeded with `request.seed`). Each gets the mean of its
/// points' normals (outward: the source triangle's normal turned to the camera) and
/// pmin = max(1, pminFraction · (fx·r/Z)·(fy·r/Z) · max(0.1, |N·u|)): the fraction of the pixels
/// its face covered in this view — the face's area at depth Z (the centre's distance along the
/// optical axis of `viewPose`), foreshortened by the angle between the normal N and the ray u
/// from the camera (a face seen at a grazing angle covered few pixels; asking for its frontal
/// area would make it count as visible from head-on views only). `intrinsics` must be those of
/// the image the visibility counter counts pv_i in (its render intrinsics, not the sensor's:
/// pmin_i and pv_i of eq. 7 share a unit). The landmarks are appended to grid.landmarks() and
/// returned. Throws std::invalid_argument on a negative count, a non-positive fraction, a
/// non-finite pose, invalid intrinsics or a cloud whose arrays disagree. Thread model: a writer
/// of the grid (its UseGuard held exclusively while picking).
std::vector<Landmark> pickLandmarks(OccupancyGrid& grid, const PointCloud& view,
                                    const CameraPose& viewPose, const CameraIntrinsics& intrinsics,
                                    const LandmarkRequest& request);

/// `fraction` × the pixels (in `intrinsics`) that a voxel face of side `voxelSize` (m) at
/// `position` (world, m) with outward normal `normal` covers from `pose`:
/// fraction·(fx·r/Z)·(fy·r/Z)·max(0.1, |N·u|), Z the depth along the optical axis, u the unit
/// ray from the camera (0 when Z ≤ 1e-9: behind the camera). pickLandmarks' pmin_i is this with
/// its pmin fraction (before the max with 1); the synthetic re-detection of the registration
/// stage compares it (fraction 1) with pmin_i (eq. 7).
double landmarkFacePixels(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                          const CameraPose& pose, const CameraIntrinsics& intrinsics,
                          double voxelSize, double fraction = 1.0);

/// How many of `landmarks` lie in a voxel that an object point of `view` falls in (the landmarks
/// a view sees again; the run log's landmarks_visible). Voxels on the grid's lattice.
int landmarksHit(const OccupancyGrid& grid, const PointCloud& view,
                 const std::vector<Landmark>& landmarks);

}  // namespace hnbv
