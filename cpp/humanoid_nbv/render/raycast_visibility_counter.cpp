#include "humanoid_nbv/render/raycast_visibility_counter.h"

#include <octomap/OcTree.h>

#include <cmath>
#include <limits>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

namespace {

/// Parameters [tEnter, tExit] of the ray eye + t·d inside the lattice box [0, n]; false if it
/// misses. enterAxis: the axis whose slab is entered last (−1 when the eye is inside).
bool clipToBox(const Eigen::Vector3d& eye, const Eigen::Vector3d& d, const Eigen::Vector3i& n,
               double& tEnter, double& tExit, int& enterAxis) {
  tEnter = -std::numeric_limits<double>::infinity();
  tExit = std::numeric_limits<double>::infinity();
  enterAxis = -1;
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (eye[a] < 0.0 || eye[a] > n[a]) return false;
      continue;
    }
    double t1 = (0.0 - eye[a]) / d[a], t2 = (n[a] - eye[a]) / d[a];
    if (t1 > t2) std::swap(t1, t2);
    if (t1 > tEnter) {
      tEnter = t1;
      enterAxis = a;
    }
    tExit = std::min(tExit, t2);
  }
  return tEnter <= tExit;
}

}  // namespace

RaycastVisibilityCounter::RaycastVisibilityCounter(const GridSnapshot& snapshot,
                                                   const std::vector<Landmark>& landmarks,
                                                   const CameraIntrinsics& intrinsics,
                                                   RenderOptions options)
    : snapshot_(snapshot),
      intrinsics_(options.renderIntrinsics(intrinsics)),
      options_(options),
      ids_(snapshot, landmarks) {
  tally_.reset(&ids_);
}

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

VisibilityCounts RaycastVisibilityCounter::count(const CameraPose& pose) {
  tally_.begin();
  castAll(pose, [&](int, int, std::int64_t index) {
    if (index >= 0) tally_.add(ids_.idOfVoxel(index, stateOf(index)));
  });
  return tally_.result();
}

std::vector<std::int64_t> RaycastVisibilityCounter::visibleUnknownIds(const CameraPose& pose) {
  count(pose);
  return tally_.visibleUnknownIds();
}

IdImage RaycastVisibilityCounter::renderIds(const CameraPose& pose) {
  IdImage image;
  image.width = intrinsics_.width;
  image.height = intrinsics_.height;
  image.ids.assign(static_cast<std::size_t>(image.width) * image.height, 0u);
  castAll(pose, [&](int u, int v, std::int64_t index) {
    if (index >= 0)
      image.ids[static_cast<std::size_t>(v) * image.width + u] =
          ids_.idOfVoxel(index, stateOf(index));
  });
  return image;
}

// ---------------------------------------------------------------------------------------------

namespace {
constexpr int kKeyOffset = 32768;  // OcTreeKey of lattice coordinate 0 (tree_max_val)
}

OctomapVisibilityCounter::OctomapVisibilityCounter(const GridSnapshot& snapshot,
                                                   const std::vector<Landmark>& landmarks,
                                                   const CameraIntrinsics& intrinsics,
                                                   RenderOptions options)
    : origin_(snapshot.origin()),
      resolution_(snapshot.resolution()),
      dims_(snapshot.dims()),
      states_(snapshot.states()),
      intrinsics_(options.renderIntrinsics(intrinsics)),
      options_(options),
      ids_(snapshot, landmarks),
      tree_(std::make_unique<octomap::OcTree>(snapshot.resolution())) {
  requireArg(dims_.maxCoeff() < kKeyOffset, "snapshot too large for an OcTree (at most ",
             kKeyOffset - 1, " voxels per axis)");
  tally_.reset(&ids_);
  for (int i = 0; i < dims_.x(); ++i)
    for (int j = 0; j < dims_.y(); ++j)
      for (int k = 0; k < dims_.z(); ++k) {
        const VoxelState s = states_[snapshot.index(i, j, k)];
        if (s == VoxelState::Unknown) continue;
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(kKeyOffset + i),
                                     static_cast<octomap::key_type>(kKeyOffset + j),
                                     static_cast<octomap::key_type>(kKeyOffset + k));
        tree_->updateNode(key, s == VoxelState::Occupied, /*lazy_eval=*/true);
      }
  tree_->updateInnerOccupancy();
  tree_->prune();
}

OctomapVisibilityCounter::~OctomapVisibilityCounter() = default;

std::size_t OctomapVisibilityCounter::treeBytes() const { return tree_->memoryUsage(); }

template <typename Visit>
void OctomapVisibilityCounter::castAll(const CameraPose& pose, Visit visit) const {
  const detail::ViewGeometry view =
      detail::makeViewGeometry(origin_, resolution_, dims_, pose, options_);
  const CameraIntrinsics& k = intrinsics_;
  const double inv = 1.0 / resolution_;
  const std::int64_t stride[3] = {static_cast<std::int64_t>(dims_.y()) * dims_.z(), dims_.z(), 1};
  for (int v = 0; v < k.height; ++v) {
    const double b = -(v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      std::int64_t hit = -1;
      const double a = -(u + 0.5 - k.cx) / k.fx;
      const Eigen::Vector3d d = view.direction(a, b, inv);  // lattice units per m of depth
      double tEnter, tExit;
      int enterAxis;
      if (!view.empty && clipToBox(view.eye, d, dims_, tEnter, tExit, enterAxis)) {
        double t0 = std::max(view.nearPlane, tEnter);
        const double t1 = std::min(view.farPlane, tExit);
        t0 += 1e-6 / d.norm();  // one micro-voxel inside, so that the start cell is in the box
        if (t0 < t1) {
          const Eigen::Vector3d start = (view.eye + t0 * d) * resolution_;  // lattice frame, m
          const Eigen::Vector3d dir = d * resolution_;
          const double range = (t1 - t0) * dir.norm();
          octomap::point3d end;
          tree_->castRay(octomap::point3d(float(start.x()), float(start.y()), float(start.z())),
                         octomap::point3d(float(dir.x()), float(dir.y()), float(dir.z())), end,
                         /*ignoreUnknownCells=*/false, range);
          octomap::OcTreeKey key;
          if (tree_->coordToKeyChecked(end, key)) {
            const int i = int(key[0]) - kKeyOffset, j = int(key[1]) - kKeyOffset,
                      kk = int(key[2]) - kKeyOffset;
            if (i >= 0 && j >= 0 && kk >= 0 && i < dims_.x() && j < dims_.y() && kk < dims_.z()) {
              const std::int64_t index = i * stride[0] + j * stride[1] + kk;
              if (states_[index] != VoxelState::Free) hit = index;
            }
          }
        }
      }
      visit(u, v, hit);
    }
  }
}

VisibilityCounts OctomapVisibilityCounter::count(const CameraPose& pose) {
  tally_.begin();
  castAll(pose, [&](int, int, std::int64_t index) {
    if (index >= 0) tally_.add(ids_.idOfVoxel(index, stateOf(index)));
  });
  return tally_.result();
}

std::vector<std::int64_t> OctomapVisibilityCounter::visibleUnknownIds(const CameraPose& pose) {
  count(pose);
  return tally_.visibleUnknownIds();
}

IdImage OctomapVisibilityCounter::renderIds(const CameraPose& pose) {
  IdImage image;
  image.width = intrinsics_.width;
  image.height = intrinsics_.height;
  image.ids.assign(static_cast<std::size_t>(image.width) * image.height, 0u);
  castAll(pose, [&](int u, int v, std::int64_t index) {
    if (index >= 0)
      image.ids[static_cast<std::size_t>(v) * image.width + u] =
          ids_.idOfVoxel(index, stateOf(index));
  });
  return image;
}

}  // namespace hnbv
