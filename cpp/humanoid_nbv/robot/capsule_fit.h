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

/// Several capsules whose union encloses a polygonal surface (every point of every face, and
/// so, for a closed mesh, the solid it bounds), for shapes one capsule fits badly (boxes,
/// plates, wide castings). `faces` index `vertices` (any number of indices ≥ 1 each; vertices
/// no face uses count as points). Greedy binary splitting: each piece (the faces clipped to a
/// convex cell) gets the least-volume capsule of its points along its principal and the mesh
/// frame's axes (fitCapsule's construction); its protrusion is how far that capsule reaches
/// beyond the whole surface's extent along ± those six axes (a square column's capsule
/// reaches (√2 − 1)/2 of its side beyond each face; reaching past a cut into the rest of the
/// mesh does not count). The piece that protrudes most is cut — by one
/// plane normal to one of its principal axes at 1/6 … 5/6 of its extent, or by two through its
/// middle normal to two of them (a square column halved once protrudes more, quartered less) —
/// where the worst child protrusion is least (then the volume); faces crossing the plane are
/// clipped (Sutherland–Hodgman) and the crossing points go to both sides, so each side's points
/// span the surface and the solid in its half-space. It stops when no piece protrudes more than
/// `tolerance` (m), no cut lowers a protrusion, or there are `maxPieces` pieces. (Volume is
/// no criterion here: splitting a square column across into four has the same volume excess,
/// the capsules' excess is scale-invariant, while the protrusion halves.) Deterministic.
/// Throws std::invalid_argument for no finite vertex, a face index out of range,
/// maxPieces < 1 or tolerance ≤ 0. `link` is left empty.
std::vector<Capsule> fitCapsules(const std::vector<Eigen::Vector3d>& vertices,
                                 const std::vector<std::vector<int>>& faces, int maxPieces,
                                 double tolerance);

/// Largest distance (m) by which a point lies outside every capsule of a set (≤ 0: each point
/// lies in at least one). Throws std::invalid_argument for an empty set.
double capsuleSetExcess(const std::vector<Capsule>& capsules,
                        const std::vector<Eigen::Vector3d>& points);

/// Largest distance (m) by which a point lies outside the capsule (≤ 0: all enclosed).
double capsuleExcess(const Capsule& capsule, const std::vector<Eigen::Vector3d>& points);

/// Volume of a capsule, m³.
double capsuleVolume(const Capsule& capsule);

}  // namespace hnbv
