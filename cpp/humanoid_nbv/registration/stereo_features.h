#pragma once
// The registration stage's real-image path (issue 17): features detected by OpenCV (ORB or
// SIFT) in the left and right textured renders (render/textured_stereo.h), matched along the
// epipolar lines of the rectified pair, their disparity refined to sub-pixel, triangulated, and
// matched by descriptor to the features kept at the map's landmarks. OpenCV stays inside the .cpp:
// descriptors are plain bytes here.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "humanoid_nbv/registration/registration_options.h"
#include "humanoid_nbv/render/textured_stereo.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

struct StereoFeatureOptions {
  FeatureDetector detector = FeatureDetector::ORB;
  int maxFeatures = 1000;          ///< per image (the detector's best by response)
  double epipolarTolerance = 1.5;  ///< px: |v_left − v_right| allowed for a left/right match
  double matchRatio = 0.8;         ///< Lowe's ratio test: best < ratio · second best
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// Triangulated features of one stereo pair, in the LEFT camera's head frame.
struct StereoFeatures {
  FeatureDetector detector = FeatureDetector::ORB;
  int leftKeypoints = 0, rightKeypoints = 0;  ///< what the detector found in each image
  Eigen::Matrix3Xd points;                    ///< head frame, m (x depth, y left, z up)
  Eigen::Matrix2Xd pixels;                    ///< left image points (u, v) of the features
  std::vector<double> disparity;              ///< px, sub-pixel
  int descriptorBytes = 0;                    ///< 32 (ORB) or 128 (SIFT)
  std::vector<std::uint8_t> descriptors;      ///< size()·descriptorBytes, one row per feature
  int size() const { return int(points.cols()); }
  const std::uint8_t* descriptor(int i) const {
    return descriptors.data() + std::size_t(i) * std::size_t(descriptorBytes);
  }
};

/// Detects features in both images (cv::ORB or cv::SIFT, at most maxFeatures each), matches
/// each left feature to the right features on its row (|Δv| ≤ epipolarTolerance, disparity in
/// the camera's [minDisparity, maxDisparity]) by descriptor with the ratio test and a mutual
/// best-match check, refines the disparity to sub-pixel (sum of absolute differences of a 7×7
/// window along the row at the left keypoint's pixel, parabola through the best three shifts)
/// and triangulates the pixel centre: Z = f·b/d, point Z·(1, −(u − cx)/fx, −(v − cy)/fy)
/// (sensor/stereo.h's convention), kept when Z is within [minRange, maxRange]. Deterministic
/// (OpenCV's detectors are, for the same image). The images must have the camera's size.
/// Throws std::invalid_argument on bad options or image sizes. Thread-safe for distinct calls.
StereoFeatures detectStereoFeatures(const StereoImages& images, const StereoCamera& camera,
                                    const StereoFeatureOptions& options);

/// Distance of two descriptors of `bytes` bytes: Hamming (ORB, bits) or Euclidean (SIFT).
double descriptorDistance(FeatureDetector detector, const std::uint8_t* a, const std::uint8_t* b,
                          int bytes);

struct DescriptorMatch {
  int query = 0, train = 0;
  double distance = 0.0;
};

/// For each of the `queries` descriptors (rows of `bytes` bytes) its nearest of the `train`
/// ones, kept when it passes the ratio test against the second nearest (a single train row
/// passes) and no other query claims the same train row more closely (ties: the first query).
/// In query order. Pure function.
std::vector<DescriptorMatch> matchDescriptors(FeatureDetector detector,
                                              const std::vector<std::uint8_t>& queries,
                                              const std::vector<std::uint8_t>& train, int bytes,
                                              double ratio);

}  // namespace hnbv
