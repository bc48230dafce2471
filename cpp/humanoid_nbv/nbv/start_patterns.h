#pragma once
// Starting poses of the NBV search beyond the paper's local pattern (§II-E allows any sampling
// around the current pose; §III-B notes that a local pattern alone leaves the robot in a local
// minimum on a big object). Every pattern is a list of world starts (x, y, yaw) — at the
// current camera height, roll and pitch 0 — turned into offsets of NbvParameters::startOffsets
// (in the current pose's yaw frame) by one function, startOffsetsTo().
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

#include "humanoid_nbv/core/pose.h"

namespace hnbv {

/// A start in the world: camera position (x, y), m, and yaw (rad); the height `z` (m; NaN, the
/// default: the current camera's) and the pitch (rad, positive looks down; default 0); roll 0.
struct WorldStart {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  double yaw = 0.0;
  double z = std::numeric_limits<double>::quiet_NaN();
  double pitch = 0.0;
  /// Whether the start keeps the current camera height and a level gaze (the (x, y, yaw) form).
  bool planar() const { return std::isnan(z) && pitch == 0.0; }
};

/// The object-centred start patterns (counts ≥ 0; the lengths ≥ 0, inner_ring_scale > 0).
struct StartPatternOptions {
  /// `ringStarts` starts evenly in azimuth on a circle of radius `ringRadius` (m; 0 = half the
  /// object's larger footprint side plus half the camera's maxRange) around the object's
  /// centre, looking at it.
  int ringStarts = 0;
  double ringRadius = 0.0;
  /// `centreStarts` starts at the object's centre, yaws evenly from 0 (objects the camera can
  /// enter: the house).
  int centreStarts = 0;
  /// `innerRingStarts` starts evenly in azimuth on an ellipse whose half-axes are
  /// `innerRingScale` × the footprint's half sides, looking at the centre (close to the walls of
  /// an object the camera can enter, looking across its inside).
  int innerRingStarts = 0;
  double innerRingScale = 0.7;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  bool empty() const { return ringStarts <= 0 && centreStarts <= 0 && innerRingStarts <= 0; }
};

/// `count` starts evenly in azimuth (from 0) on the ellipse centre + scale·(a·cos φ, b·sin φ)
/// with (a, b) = `axes`, each looking at `centre` (a = b = 0: all at the centre, yaws evenly
/// from 0).
std::vector<WorldStart> ellipseStarts(const Eigen::Vector2d& centre, const Eigen::Vector2d& axes,
                                      int count, double scale = 1.0);

/// The starts of `options` around an object with bounds `objectBounds` (world, m), for a camera
/// whose maxRange is `cameraMaxRange` (m): ring, then centre, then inner ring.
std::vector<WorldStart> objectStarts(const Eigen::AlignedBox3d& objectBounds, double cameraMaxRange,
                                     const StartPatternOptions& options);

/// Offsets of NbvParameters::startOffsets that put a start of the pattern around `current` at
/// each world start (the position offset turned back by the current yaw, the height offset to
/// the start's z when it has one, the angle offsets cancelling the current roll and setting the
/// start's pitch).
std::vector<Vector6d> startOffsetsTo(const CameraPose& current,
                                     const std::vector<WorldStart>& starts);

}  // namespace hnbv
