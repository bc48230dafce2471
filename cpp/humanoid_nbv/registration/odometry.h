#pragma once
// The odometry drift model (issue 17; the equations are in registration_options.h and
// docs/design.md §10).
//
// Frames. The robot's MAP frame is the frame its occupancy grid and its believed poses live in;
// the first view defines it (no drift, no head noise at view 0: the map frame is the true world
// frame then). The odometry error E is the rigid transform from the true world frame to the map
// frame, x_map = E·x_true (4×4 isometry, m). A view's believed camera pose B (the forward
// kinematics of the posture the robot reached, in its map) and its TRUE camera pose T satisfy
//   T = E⁻¹ · B · H,
// H the head pose noise of that view (camera frame, not accumulated). Between views E gains an
// increment W (world frame): E_v = E'_{v−1} · W_v, where E'_{v−1} is the error left after view
// v − 1 (its registration, when it succeeded, set E' = P·T⁻¹ with P the registered pose).
#include <Eigen/Geometry>
#include <cstdint>

#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/registration/registration_options.h"

namespace hnbv {

/// The drift increment of one move between two believed camera poses: d = |Δxy| (m) and
/// |Δψ| = |wrap(ψ_to − ψ_from)| (rad); σ_xy, σ_ψ as in RegistrationOptions; W rotates by
/// δψ ~ N(0, σ_ψ²) about the vertical through `pivot` (the robot's true position, world, m)
/// and translates by δ = Rz(ψ_to)·(δx, δy, 0), δx, δy ~ N(0, σ_xy²) (the heading frame's
/// forward and left axes). std::mt19937_64 seeded with `seed`, three normal draws in the order
/// δx, δy, δψ. `distance` and `turn` receive d and |Δψ| when not null.
Eigen::Isometry3d driftIncrement(const RegistrationOptions& options, const CameraPose& from,
                                 const CameraPose& to, const Eigen::Vector3d& pivot,
                                 std::uint64_t seed, double* distance = nullptr,
                                 double* turn = nullptr);

/// The head pose noise H of one view: a rigid transform of the camera frame, translation
/// N(0, head_position_sigma²) per axis and rotation Rz·Ry·Rx of angles N(0, head_angle_sigma²)
/// (std::mt19937_64 seeded with `seed`; 6 draws: x, y, z, θx, θy, θz). Identity when both
/// sigmas are 0.
Eigen::Isometry3d headNoise(const RegistrationOptions& options, std::uint64_t seed);

/// A CameraPose from a rigid head-to-world transform (rotation checked as in CameraPose).
CameraPose poseFromIsometry(const Eigen::Isometry3d& transform);

/// |C_a − C_b| (m) and the rotation angle of R_aᵀ·R_b (rad, in [0, π]).
double positionError(const CameraPose& a, const CameraPose& b);
double angleError(const CameraPose& a, const CameraPose& b);

}  // namespace hnbv
