#pragma once
// RANSAC around Eigen's umeyama (issue 17): the rigid transform that maps measured points onto
// their matched landmarks, robust to false matches.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

namespace hnbv {

struct RigidRansacOptions {
  int iterations = 200;          ///< samples of 3 matches (the minimum sample of a rigid fit)
  double inlierThreshold = 0.1;  ///< m: |T·src_i − dst_i| ≤ this makes match i an inlier
  int minInliers = 6;            ///< inliers needed for success (≥ 3)
  std::uint64_t seed = 0;        ///< std::mt19937_64 seed of the samples
};

struct RigidFit {
  bool success = false;
  /// dst ≈ transform · src (rotation and translation, no scale); identity when no fit.
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  int matches = 0;  ///< columns given
  int inliers = 0;
  double rms = 0.0;          ///< m, RMS of |T·src − dst| over the inliers (0 without a fit)
  std::vector<bool> inlier;  ///< per match
  std::string reason;        ///< why it failed ("" on success)
};

/// Matches are the columns of `src` and `dst` (3×N, same N, finite). Each iteration draws 3
/// distinct matches (uniformly, seeded), skips samples whose triangle is degenerate (area below
/// 1e-6 m² in src or dst), fits Eigen::umeyama (no scaling) and counts the inliers; the sample
/// with the most inliers (ties: the smaller sum of squared inlier distances) wins, then the
/// fit is redone on its inliers until the inlier set stops changing (at most 5 rounds). With
/// N ≤ 3 or no non-degenerate sample it fails. Throws std::invalid_argument on mismatched
/// shapes, non-finite points or bad options. Pure function; thread-safe.
RigidFit ransacRigid(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                     const RigidRansacOptions& options);

}  // namespace hnbv
