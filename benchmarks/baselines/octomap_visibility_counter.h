#pragma once
// The OctoMap castRay visibility counters: the comparison baseline of the render benchmark
// (BENCHMARKS.md, "Visibility counter": the GL counter against OcTree::castRay) and a test
// oracle. Not a user backend (makeVisibilityCounter does not offer it): built only with the
// tests or the benchmarks (library hnbv::octomap_baseline).
#include <memory>
#include <string>
#include <vector>

#include "humanoid_nbv/render/raycast_visibility_counter.h"

namespace octomap {
class OcTree;
}

namespace hnbv {

/// Where OctomapVisibilityCounter starts its rays, and so what its tree must hold.
enum class OctomapRays {
  /// From the ROI box entry (or the near plane); the tree holds the snapshot only. Backend
  /// "octomap".
  ClippedToBox,
  /// From the camera centre, as an OctoMap user would call castRay, through a tree that also
  /// holds the surroundings of the ROI as free space. Backend "octomap_camera".
  FromCamera,
};

/// octomap::OcTree::castRay at every pixel centre. The tree is built once from the snapshot, in
/// the snapshot's lattice frame (origin at the box corner, so that OcTree cells coincide with
/// voxels whatever the snapshot's origin): free voxels are free leaves, occupied voxels
/// occupied leaves, unknown voxels absent — OctoMap's own notion of unknown.
///
/// castRay(ignoreUnknown = false) stops at the first occupied cell (returns true) or at the
/// first absent, i.e. unknown, cell (returns false with `end` at that cell's centre); it also
/// returns false at the maximum range. The hit is the voxel holding `end` when it is inside the
/// box and not free.
///
/// OctomapRays::ClippedToBox ("octomap"): rays start at the box entry or the near plane,
/// whichever is farther, and end at the box exit or the far plane (the tree holds nothing
/// outside the box, which castRay would take as unknown). Differences from the exact counter:
/// castRay reports the voxel holding its start point when that voxel is not free (the exact
/// counter only counts voxels entered from free space beyond the near plane), it checks its
/// maximum range after stepping into the next cell (so it may report the cell just beyond the
/// far plane), and its own float DDA decides ties. For cameras in free space with the default
/// far plane (none) it agrees with the exact counter (tests: 25 of 25 house poses identical).
///
/// OctomapRays::FromCamera ("octomap_camera"): castRay(eye, direction, end, false, maxRange =
/// the far plane's distance along the ray) from the camera centre, the way an OctoMap user
/// calls it and the way docs/design.md §9 measured it. The tree then also holds the space around
/// the ROI as free (see surroundingsMargin()), inserted as coarse nodes (the largest cubes
/// that fit), so it costs 0.26 MB at 0.1 m and 2.1 MB at 0.05 m on the house, not one leaf
/// per cell (5 M and 42 M cells), and builds in milliseconds. Rays walk every cell from
/// the camera to the house at the finest resolution (castRay's DDA does not skip large free
/// nodes), which is what makes this baseline several times slower than ClippedToBox. Beyond
/// the differences above: the near plane is not applied (a voxel within `nearPlane` of the
/// camera counts), and a camera outside the surroundings (or in a non-free cell) sees nothing.
/// Slow by design: the comparison baselines.
class OctomapVisibilityCounter : public detail::CpuRayCounter<OctomapVisibilityCounter> {
 public:
  OctomapVisibilityCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                           const CameraIntrinsics& intrinsics, RenderOptions options = {},
                           OctomapRays rays = OctomapRays::ClippedToBox);
  ~OctomapVisibilityCounter() override;

  const char* backendName() const override {
    return rays_ == OctomapRays::FromCamera ? "octomap_camera" : "octomap";
  }
  OctomapRays rays() const { return rays_; }
  /// Bytes held by the OcTree.
  std::size_t treeBytes() const;
  /// Nodes of the OcTree (inner and leaves).
  std::size_t treeNodes() const;
  /// Seconds the constructor took to build (and prune) the tree.
  double buildSeconds() const { return buildSeconds_; }

  /// Free space around the ROI in OctomapRays::FromCamera, m: the ROI box grown by at least
  /// `horizontal` in x and y, and in z from the ROI's bottom (not below the ground, z = 0)
  /// to at least its top + `above` (the outer faces are rounded outward to multiples of 32
  /// cells, so that coarse nodes tile them).
  struct Margin {
    double horizontal;
    double above;
  };
  static constexpr Margin surroundingsMargin() { return {8.0, 2.0}; }

 private:
  friend class detail::CpuRayCounter<OctomapVisibilityCounter>;
  template <typename Visit>
  void castAll(const CameraPose& pose, Visit visit) const;

  VoxelState stateOf(std::int64_t index) const { return states_[index]; }
  Eigen::Vector3d origin_;
  double resolution_;
  Eigen::Vector3i dims_;
  std::vector<VoxelState> states_;
  OctomapRays rays_;
  double buildSeconds_ = 0.0;
  std::unique_ptr<octomap::OcTree> tree_;
};

/// The names of the two baselines ("octomap", "octomap_camera").
std::vector<std::string> octomapBaselineNames();

/// makeVisibilityCounter (render/visibility_counter.h) plus the two baselines: "octomap"
/// (OctomapRays::ClippedToBox) and "octomap_camera" (OctomapRays::FromCamera).
std::unique_ptr<VisibilityCounter> makeCounterOrBaseline(const std::string& backend,
                                                         const GridSnapshot& snapshot,
                                                         const std::vector<Landmark>& landmarks,
                                                         const CameraIntrinsics& intrinsics,
                                                         const RenderOptions& options = {});

}  // namespace hnbv
