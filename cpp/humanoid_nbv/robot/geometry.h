#pragma once
// Small geometric helpers of the robot model and the posture generator: closest points between
// segments (capsule distances) and signed distances to boxes. World or any common frame, m.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hnbv {

/// Distance (m) between segments [p0, p1] and [q0, q1]; the closest points go to *onP / *onQ
/// when given. Degenerate segments (points) are allowed. Ericson, Real-Time Collision
/// Detection §5.1.9.
double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1,
                       Eigen::Vector3d* onP = nullptr, Eigen::Vector3d* onQ = nullptr);

/// Signed distance (m) from p to an axis-aligned box: positive outside (Euclidean distance to
/// the box), negative inside (minus the distance to the nearest face). If `gradient` is given it
/// receives ∂distance/∂p (3,), a unit vector (the nearest face's normal inside).
double boxSignedDistance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p,
                         Eigen::Vector3d* gradient = nullptr);

}  // namespace hnbv
