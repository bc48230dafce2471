#pragma once
// The exact CPU reference for the GL counter: one ray per pixel centre through the dense snapshot
// (Amanatides–Woo). The CPU counters' shared part (detail::CpuRayCounter; its member definitions
// in render/cpu_ray_counter_impl.h) is also the base of the OctoMap castRay baseline, which is
// not a user backend: benchmarks/baselines/octomap_visibility_counter.h (tests, benchmarks).
#include <memory>
#include <mutex>
#include <vector>

#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv {

namespace detail {

/// What the CPU ray casters share: the id numbering, the tally and the three queries, around
/// the caster `Derived`, which provides (friend access suffices)
///   template <typename Visit> void castAll(const CameraPose&, Visit visit) const;
///     — calls visit(u, v, index) once per pixel, index = linear voxel index of the hit or −1;
///   VoxelState stateOf(std::int64_t index) const;
/// A class template (not virtual calls) so that the per-pixel visit inlines into the cast loop.
/// Thread-safe: the queries share one tally, so they are serialised by a mutex (as the GL
/// counter's); for parallel counting give each thread its own counter.
template <typename Derived>
class CpuRayCounter : public VisibilityCounter {
 public:
  VisibilityCounts count(const CameraPose& pose) override;
  IdImage renderIds(const CameraPose& pose) override;
  std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose) override;
  const VoxelIds& voxelIds() const override { return ids_; }
  /// Render intrinsics (the sensor's, rescaled to the options' resolution).
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

 protected:
  CpuRayCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                const CameraIntrinsics& intrinsics, const RenderOptions& options);

  CameraIntrinsics intrinsics_;
  RenderOptions options_;
  VoxelIds ids_;
  IdTally tally_;

 private:
  VisibilityCounts countLocked(const CameraPose& pose);
  std::mutex mutex_;  // serialises count / renderIds / visibleUnknownIds (tally_ is shared)
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace detail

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
class RaycastVisibilityCounter : public detail::CpuRayCounter<RaycastVisibilityCounter> {
 public:
  RaycastVisibilityCounter(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks,
                           const CameraIntrinsics& intrinsics, RenderOptions options = {});

  const char* backendName() const override { return "raycast"; }

  /// Linear index of the voxel seen through image point (u, v) (pixel centres: u + 0.5), or −1.
  std::int64_t castPixel(const CameraPose& pose, double u, double v) const;

 private:
  friend class detail::CpuRayCounter<RaycastVisibilityCounter>;
  template <typename Visit>
  void castAll(const CameraPose& pose, Visit visit) const;
  std::int64_t cast(const Eigen::Vector3d& eye, const Eigen::Vector3d& direction, double tNear,
                    double tFar) const;

  VoxelState stateOf(std::int64_t index) const { return snapshot_.states()[index]; }
  GridSnapshot snapshot_;
};

}  // namespace hnbv
