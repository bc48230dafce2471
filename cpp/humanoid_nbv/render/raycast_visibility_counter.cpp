#include "humanoid_nbv/render/raycast_visibility_counter.h"

#include <cmath>
#include <limits>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/cpu_ray_counter_impl.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

using detail::clipToBox;

RaycastVisibilityCounter::RaycastVisibilityCounter(const GridSnapshot& snapshot,
                                                   const std::vector<Landmark>& landmarks,
                                                   const CameraIntrinsics& intrinsics,
                                                   RenderOptions options)
    : CpuRayCounter(snapshot, landmarks, intrinsics, options), snapshot_(snapshot) {}

std::int64_t RaycastVisibilityCounter::cast(const Eigen::Vector3d& eye, const Eigen::Vector3d& d,
                                            double tNear, double tFar) const {
  const Eigen::Vector3i& n = snapshot_.dims();
  double tEnter, tExit;
  int enterAxis;
  if (!clipToBox(eye, d, n, tEnter, tExit, enterAxis)) return -1;
  const double t0 = std::max(tNear, tEnter), t1 = std::min(tFar, tExit);
  if (!(t0 < t1)) return -1;
  const bool entered = tEnter > tNear;  // the box boundary is crossed in range
  Eigen::Vector3i v;
  int step[3];
  double tMax[3], tDelta[3];
  const Eigen::Vector3d p = eye + t0 * d;
  for (int a = 0; a < 3; ++a) {
    v[a] = std::min(std::max(static_cast<int>(std::floor(p[a])), 0), n[a] - 1);
    step[a] = d[a] > 0 ? 1 : (d[a] < 0 ? -1 : 0);
  }
  if (entered) v[enterAxis] = step[enterAxis] > 0 ? 0 : n[enterAxis] - 1;
  for (int a = 0; a < 3; ++a) {
    if (step[a] == 0) {
      tMax[a] = tDelta[a] = std::numeric_limits<double>::infinity();
    } else {
      tDelta[a] = 1.0 / std::abs(d[a]);
      tMax[a] = ((step[a] > 0 ? v[a] + 1 : v[a]) - eye[a]) / d[a];
    }
  }
  const auto& states = snapshot_.states();
  std::int64_t index = snapshot_.index(v.x(), v.y(), v.z());
  bool previousFree;
  if (entered) {
    Eigen::Vector3i before = v;
    before[enterAxis] -= step[enterAxis];
    previousFree = snapshot_.state(before.x(), before.y(), before.z()) == VoxelState::Free;
    if (previousFree && states[index] != VoxelState::Free) return index;
  }
  previousFree = states[index] == VoxelState::Free;
  const std::int64_t stride[3] = {static_cast<std::int64_t>(n.y()) * n.z(), n.z(), 1};
  for (;;) {
    // Tie rule: strict '<' steps x before y before z when crossing parameters are equal.
    int a = 0;
    if (tMax[1] < tMax[a]) a = 1;
    if (tMax[2] < tMax[a]) a = 2;
    if (tMax[a] > t1) return -1;
    v[a] += step[a];
    if (v[a] < 0 || v[a] >= n[a]) return -1;
    index += step[a] * stride[a];
    tMax[a] += tDelta[a];
    const bool free = states[index] == VoxelState::Free;
    if (previousFree && !free) return index;
    previousFree = free;
  }
}

template <typename Visit>
void RaycastVisibilityCounter::castAll(const CameraPose& pose, Visit visit) const {
  const detail::ViewGeometry view = detail::makeViewGeometry(
      snapshot_.origin(), snapshot_.resolution(), snapshot_.dims(), pose, options_);
  const CameraIntrinsics& k = intrinsics_;
  const double inv = 1.0 / snapshot_.resolution();
  for (int v = 0; v < k.height; ++v) {
    const double b = -(v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      if (view.empty) {
        visit(u, v, std::int64_t(-1));
        continue;
      }
      const double a = -(u + 0.5 - k.cx) / k.fx;
      visit(u, v, cast(view.eye, view.direction(a, b, inv), view.nearPlane, view.farPlane));
    }
  }
}

std::int64_t RaycastVisibilityCounter::castPixel(const CameraPose& pose, double u, double v) const {
  const detail::ViewGeometry view = detail::makeViewGeometry(
      snapshot_.origin(), snapshot_.resolution(), snapshot_.dims(), pose, options_);
  if (view.empty) return -1;
  const Eigen::Vector3d head = intrinsics_.rayDirection(u, v);
  return cast(view.eye, view.direction(head.y(), head.z(), 1.0 / snapshot_.resolution()),
              view.nearPlane, view.farPlane);
}

template class detail::CpuRayCounter<RaycastVisibilityCounter>;

}  // namespace hnbv
