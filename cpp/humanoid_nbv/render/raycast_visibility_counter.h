#pragma once
// Exact CPU references for the GL counter: one ray per pixel centre through the dense snapshot
// (Amanatides–Woo), and OctoMap's castRay through an OcTree built from the snapshot (the method
// users would otherwise pick; the comparison baseline).
#include <memory>
#include <vector>

#include "humanoid_nbv/render/visibility_counter.h"

namespace octomap {
class OcTree;
}

namespace hnbv {

/// Amanatides–Woo voxel traversal at every pixel centre, same intrinsics, resolution and near /
/// far planes as the GL backend (the snapshot is copied). A ray hits the first voxel that it
/// enters from a free voxel with depth t ∈ [near, far] (see visibility_counter.h): a voxel
/// containing the near-plane point is not hit (its front face lies before the near plane), the
/// box's outside is free above the ground and occupied below.
///
/// Tie rule: where the ray leaves a voxel through an edge or a corner (two or three crossing
/// parameters equal in double precision) it steps along x first, then y, then z, so it passes
/// through the x-neighbour (then the y-neighbour) of the voxel it leaves. GL decides pixel
/// centres on a shared edge by its top-left rule instead; both happen only on a measure-zero
/// set of poses. What does differ in practice is the last bit: llvmpipe snaps vertices to
/// 1/256 pixel and interpolates depth in float, so a pixel whose centre lies within ~1/500
/// pixel of a silhouette edge, or at a concave edge where two faces' depths differ by less
/// than the 24-bit depth resolution, can show the other face.
class RaycastVisibilityCounter : public VisibilityCounter {
 public:
  RaycastVisibilityCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                           const CameraIntrinsics& intrinsics, RenderOptions options = {});

  VisibilityCounts count(const CameraPose& pose) override;
  const char* backendName() const override { return "raycast"; }
  IdImage renderIds(const CameraPose& pose) override;
  std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose) override;
  const VoxelIds& voxelIds() const override { return ids_; }

  /// Linear index of the voxel seen through image point (u, v) (pixel centres: u + 0.5), or −1.
  std::int64_t castPixel(const CameraPose& pose, double u, double v) const;
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 private:
  template <typename Visit>
  void castAll(const CameraPose& pose, Visit visit) const;
  std::int64_t cast(const Eigen::Vector3d& eye, const Eigen::Vector3d& direction, double tNear,
                    double tFar) const;

  VoxelState stateOf(std::int64_t index) const { return snapshot_.states()[index]; }
  GridSnapshot snapshot_;
  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  VoxelIds ids_;
  IdTally tally_;
};

/// octomap::OcTree::castRay at every pixel centre. The tree is built once from the snapshot, in
/// the snapshot's lattice frame (origin at the box corner, so that OcTree cells coincide with
/// voxels whatever the snapshot's origin): free voxels are free leaves, occupied voxels
/// occupied leaves, unknown voxels absent — OctoMap's own notion of unknown.
///
/// castRay(ignoreUnknown = false) stops at the first occupied cell (returns true) or at the
/// first absent, i.e. unknown, cell (returns false with `end` at that cell's centre); it also
/// returns false at the maximum range. The hit is the voxel holding `end` when it is inside the
/// box and not free. Rays start at the box entry or the near plane, whichever is farther (the
/// tree holds nothing outside the box, which castRay would take as unknown). Differences from
/// the exact counter: castRay reports the voxel holding its start point when that voxel is not
/// free (the exact counter only counts voxels entered from free space beyond the near plane),
/// it checks its maximum range after stepping into the next cell (so it may report the cell
/// just beyond the far plane), and its own float DDA decides ties. For cameras in free space
/// with the default far plane (none) it agrees with the exact counter (tests: 25 of 25 house
/// poses identical). Slow by design: the comparison baseline.
class OctomapVisibilityCounter : public VisibilityCounter {
 public:
  OctomapVisibilityCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                           const CameraIntrinsics& intrinsics, RenderOptions options = {});
  ~OctomapVisibilityCounter() override;

  VisibilityCounts count(const CameraPose& pose) override;
  const char* backendName() const override { return "octomap"; }
  IdImage renderIds(const CameraPose& pose) override;
  std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose) override;
  const VoxelIds& voxelIds() const override { return ids_; }
  /// Bytes held by the OcTree.
  std::size_t treeBytes() const;

 private:
  template <typename Visit>
  void castAll(const CameraPose& pose, Visit visit) const;

  VoxelState stateOf(std::int64_t index) const { return states_[index]; }
  Eigen::Vector3d origin_;
  double resolution_;
  Eigen::Vector3i dims_;
  std::vector<VoxelState> states_;
  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  VoxelIds ids_;
  IdTally tally_;
  std::unique_ptr<octomap::OcTree> tree_;
};

}  // namespace hnbv
