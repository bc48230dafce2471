#pragma once
// Test-only exact visibility counter: one ray per pixel centre, marched voxel by voxel
// (Amanatides–Woo) through a GridSnapshot; the first non-free voxel a ray enters is what that
// pixel shows (the camera's own voxel first). Independent of the render stage's backends.
#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv::testing {

class RayMarchCounter : public VisibilityCounter {
 public:
  RayMarchCounter(const GridSnapshot& snapshot, std::vector<Landmark> landmarks,
                  CameraIntrinsics intrinsics)
      : s_(snapshot),
        landmarks_(std::move(landmarks)),
        k_(intrinsics),
        stamp_(static_cast<std::size_t>(snapshot.size()), 0) {
    for (std::size_t i = 0; i < landmarks_.size(); ++i) {
      const Eigen::Vector3i v = landmarks_[i].voxel;
      landmarkAt_[s_.index(v.x(), v.y(), v.z())].push_back(static_cast<int>(i));
    }
  }

  VisibilityCounts count(const CameraPose& pose) override {
    ++generation_;
    ++calls_;
    VisibilityCounts out;
    out.landmarkPixels.assign(landmarks_.size(), 0);
    const Eigen::Matrix3d r = pose.rotation();
    for (int v = 0; v < k_.height; ++v)
      for (int u = 0; u < k_.width; ++u) {
        const std::int64_t hit = march(pose.position(), r * k_.rayDirection(u + 0.5, v + 0.5));
        if (hit < 0) continue;
        if (s_.states()[hit] == VoxelState::Unknown) {
          ++out.unknownPixels;
          if (stamp_[hit] != generation_) {
            stamp_[hit] = generation_;
            ++out.unknownVoxels;
          }
        }
        auto it = landmarkAt_.find(hit);
        if (it != landmarkAt_.end())
          for (int i : it->second) ++out.landmarkPixels[i];
      }
    return out;
  }
  const char* backendName() const override { return "test-raymarch"; }
  std::int64_t calls() const { return calls_; }

 private:
  // Index of the first non-free voxel of the box along p + t·d (t ≥ 0), or −1 (none: the ray
  // leaves the box, or meets the ground outside it, which shows nothing countable).
  std::int64_t march(const Eigen::Vector3d& p, const Eigen::Vector3d& d) const {
    const Eigen::Vector3d lo = s_.origin(), hi = s_.upperCorner();
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-300) {
        if (p[a] < lo[a] || p[a] >= hi[a]) return -1;
        continue;
      }
      double ta = (lo[a] - p[a]) / d[a], tb = (hi[a] - p[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 >= t1) return -1;
    const double r = s_.resolution();
    const Eigen::Vector3d q = p + d * (t0 + 1e-12 * (1.0 + t0));
    Eigen::Vector3i c = s_.voxelOf(q);
    const Eigen::Vector3i n = s_.dims();
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(c[a], 0, n[a] - 1);
    Eigen::Vector3i step;
    Eigen::Vector3d tMax, tDelta;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) {
        step[a] = 1;
        tMax[a] = (lo[a] + r * (c[a] + 1) - p[a]) / d[a];
        tDelta[a] = r / d[a];
      } else if (d[a] < 0) {
        step[a] = -1;
        tMax[a] = (lo[a] + r * c[a] - p[a]) / d[a];
        tDelta[a] = -r / d[a];
      } else {
        step[a] = 0;
        tMax[a] = tDelta[a] = std::numeric_limits<double>::infinity();
      }
    }
    while (true) {
      const std::int64_t idx = s_.index(c.x(), c.y(), c.z());
      if (s_.states()[idx] != VoxelState::Free) return idx;
      int a = 0;
      if (tMax[1] < tMax[a]) a = 1;
      if (tMax[2] < tMax[a]) a = 2;
      c[a] += step[a];
      if (c[a] < 0 || c[a] >= n[a]) return -1;
      tMax[a] += tDelta[a];
    }
  }

  GridSnapshot s_;
  std::vector<Landmark> landmarks_;
  CameraIntrinsics k_;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t generation_ = 0;
  std::int64_t calls_ = 0;
  std::unordered_map<std::int64_t, std::vector<int>> landmarkAt_;
};

/// Returns fixed counts whatever the pose (for hand-computed term tests).
class FixedCounter : public VisibilityCounter {
 public:
  VisibilityCounts counts;
  VisibilityCounts count(const CameraPose&) override { return counts; }
  const char* backendName() const override { return "test-fixed"; }
};

}  // namespace hnbv::testing
