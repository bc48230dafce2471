#pragma once
// Internal: one pose's viewing geometry in the snapshot's lattice coordinates
// (g = (p_world − origin) / r), shared by the GL and ray-cast backends so that both clip and
// sample the same way.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv::detail {

struct ViewGeometry {
  Eigen::Matrix3d rotation;  ///< head → world
  Eigen::Vector3d eye;       ///< camera position, lattice units
  double nearPlane = 0.05;   ///< m of depth along the optical axis
  double farPlane = 1.0;     ///< m; resolved (never 0)
  bool empty = false;        ///< the whole box is behind the near plane or beyond the far one

  /// Lattice-unit direction whose parameter t is the head-frame depth x (m): the point at t is
  /// eye + t·direction(a, b) for the head ray (1, a, b). Written out term by term,
  /// (R(i,0) + R(i,1)·a + R(i,2)·b) / r, so that the gain engine's vectorised set-up
  /// (information_gain_avx512.cpp) computes the same rays bit for bit.
  Eigen::Vector3d direction(double a, double b, double invResolution) const {
    const Eigen::Matrix3d& R = rotation;
    return Eigen::Vector3d((R(0, 0) + R(0, 1) * a + R(0, 2) * b) * invResolution,
                           (R(1, 0) + R(1, 1) * a + R(1, 2) * b) * invResolution,
                           (R(2, 0) + R(2, 1) * a + R(2, 2) * b) * invResolution);
  }
};

inline ViewGeometry makeViewGeometry(const Eigen::Vector3d& origin, double resolution,
                                     const Eigen::Vector3i& dims, const CameraPose& pose,
                                     const RenderOptions& options) {
  ViewGeometry g;
  g.rotation = pose.rotation();
  g.eye = (pose.position() - origin) / resolution;
  g.nearPlane = options.nearPlane;
  // Depth range of the box: its corners' depths along the optical axis.
  const Eigen::Vector3d axis = g.rotation.col(0);
  double maxDepth = -1e300;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner =
        origin + resolution * Eigen::Vector3d((c & 1) ? dims.x() : 0, (c & 2) ? dims.y() : 0,
                                              (c & 4) ? dims.z() : 0);
    maxDepth = std::max(maxDepth, (corner - pose.position()).dot(axis));
  }
  const double boxFar = maxDepth + resolution;  // margin: depth-buffer rounding at the back
  g.farPlane = options.farPlane.value_or(boxFar);
  if (g.farPlane > boxFar) g.farPlane = boxFar;  // tighter depth range, same visible set
  if (g.farPlane <= g.nearPlane) {
    g.empty = true;
    g.farPlane = 2.0 * g.nearPlane;
  }
  return g;
}

/// Parameters [tEnter, tExit] of the ray eye + t·d inside the lattice box [0, n]; false if it
/// misses. enterAxis: the axis whose slab is entered last (−1 when the eye is inside).
inline bool clipToBox(const Eigen::Vector3d& eye, const Eigen::Vector3d& d,
                      const Eigen::Vector3i& n, double& tEnter, double& tExit, int& enterAxis) {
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

}  // namespace hnbv::detail
