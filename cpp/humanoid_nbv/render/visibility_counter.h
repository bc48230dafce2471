#pragma once
// What the NBV search asks of a camera pose (paper §II-A): one render gives N_uv, the unknown
// pixel count and every landmark's visible pixels pv_i (eq. 7).
#include <cstdint>
#include <vector>

#include "humanoid_nbv/core/pose.h"

namespace hnbv {

struct VisibilityCounts {
  std::int64_t unknownVoxels = 0;   ///< N_uv: distinct unknown voxels visible
  std::int64_t unknownPixels = 0;   ///< pixels showing an unknown voxel (earlier criterion)
  std::vector<std::int32_t> landmarkPixels;  ///< pv_i, indexed like the landmark list
};

/// Interface of every visibility backend (GL renderers, exact CPU ray cast, OctoMap castRay).
/// Implementations are bound to one planning snapshot and its landmarks.
class VisibilityCounter {
 public:
  virtual ~VisibilityCounter();
  virtual VisibilityCounts count(const CameraPose& pose) = 0;
  /// Name of the backend ("osmesa", "egl", "raycast", "octomap").
  virtual const char* backendName() const = 0;
};

}  // namespace hnbv
