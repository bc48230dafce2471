#pragma once
// A tight capsule around a point set (a collision mesh's vertices), and the capsule around its
// bounding box for comparison. Frames: the points' own (the link frame for RobotModel), m.
#include <Eigen/Core>
#include <vector>

#include "humanoid_nbv/robot/robot_model.h"

namespace hnbv {

/// The capsule of least volume among those along each of the points' three principal axes
/// (eigenvectors of their covariance) that enclose every point. For one axis u the radius is
/// that of the smallest circle enclosing the points projected on the plane normal to u
/// (Welzl's algorithm, exact; the axis passes through its centre), and the segment along u is
/// the shortest for that radius: [max_i(t_i − h_i), min_i(t_i + h_i)] reversed, with t_i the
/// coordinate along u and h_i = √(r² − ρ_i²) the half-chord at the point's distance ρ_i from
/// the axis (a sphere when that interval is empty the other way). Deterministic. The radius
/// is enlarged by 1e-9 m so that rounding cannot leave a vertex outside. Throws
/// std::invalid_argument if `points` is empty or holds a non-finite point. `link` is left
/// empty.
Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points);

/// The capsule along the longest edge of the points' axis-aligned bounding box through its
/// centre, with the cross-section's half-diagonal as radius (what RobotModel used before
/// fitCapsule; kept for comparisons). Same errors.
Capsule boundingBoxCapsule(const std::vector<Eigen::Vector3d>& points);

/// Largest distance (m) by which a point lies outside the capsule (≤ 0: all enclosed).
double capsuleExcess(const Capsule& capsule, const std::vector<Eigen::Vector3d>& points);

/// Volume of a capsule, m³.
double capsuleVolume(const Capsule& capsule);

}  // namespace hnbv
