#pragma once
// Distance from a point to the nearest obstacle voxel of a snapshot: K_d of eq. 2 (camera to the
// nearest non-free voxel) and the posture generator's collisions with the grid.
#include <Eigen/Core>
#include <vector>

#include "humanoid_nbv/grid/snapshot.h"

namespace hnbv {

class DistanceField {
 public:
  /// Which voxels are obstacles: every non-free voxel (unknown or occupied; K_d, eq. 2) or only
  /// the occupied ones.
  enum class Obstacles { NonFree, Occupied };

  DistanceField() = default;
  /// Exact Euclidean distance transform of the snapshot (Felzenszwalb–Huttenlocher, separable,
  /// O(voxels)). `includeGround` adds the ground plane z = 0 as an obstacle.
  explicit DistanceField(const GridSnapshot& snapshot, Obstacles obstacles = Obstacles::NonFree,
                         bool includeGround = true);

  /// Distance (m) from the world point p to the nearest obstacle: the Euclidean distance between
  /// voxel centres, trilinearly interpolated between the centres around p, minus half a voxel
  /// (so it approximates the distance to the voxel's surface to within about r/2), never
  /// negative. Outside the box: the distance to the box plus the value at the nearest point of
  /// the box (an upper bound). If `gradient` is given it receives ∂distance/∂p (3,) of this
  /// piecewise-trilinear function (zero where the clamp at 0 is active).
  double distance(const Eigen::Vector3d& p, Eigen::Vector3d* gradient = nullptr) const;

  /// Distance (m) at the centre of voxel (i, j, k) to the nearest obstacle voxel's centre
  /// (0 on obstacles); the grid of values that distance() interpolates.
  double centreDistance(int i, int j, int k) const { return values_[snapshot_.index(i, j, k)]; }
  const GridSnapshot& snapshot() const { return snapshot_; }
  bool empty() const { return values_.empty(); }

 private:
  double interpolate(const Eigen::Vector3d& p, Eigen::Vector3d* gradient) const;

  GridSnapshot snapshot_;
  bool includeGround_ = true;
  std::vector<double> values_;  // metres, C-order like the snapshot
};

}  // namespace hnbv
