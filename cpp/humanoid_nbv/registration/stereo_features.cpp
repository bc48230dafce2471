#include "humanoid_nbv/registration/stereo_features.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

constexpr int kWindow = 3;  // half size of the 7×7 window of the sub-pixel refinement
constexpr int kSearch = 2;  // integer shifts tried on each side of the matched disparity

cv::Mat asMat(const GrayImage& image) {
  // OpenCV reads the pixels in place (no copy); the detectors do not write their input.
  return cv::Mat(image.height, image.width, CV_8UC1,
                 const_cast<std::uint8_t*>(image.pixels.data()));
}

struct Detected {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;  // CV_8U rows
};

Detected detect(const GrayImage& image, const StereoFeatureOptions& o) {
  Detected d;
  const cv::Mat mat = asMat(image);
  if (o.detector == FeatureDetector::ORB) {
    cv::Ptr<cv::ORB> orb = cv::ORB::create(o.maxFeatures);
    orb->detectAndCompute(mat, cv::noArray(), d.keypoints, d.descriptors);
  } else {
    cv::Ptr<cv::SIFT> sift = cv::SIFT::create(o.maxFeatures);
    cv::Mat floats;
    sift->detectAndCompute(mat, cv::noArray(), d.keypoints, floats);
    // SIFT's descriptor entries lie in [0, 255] (OpenCV scales them by 512/|v| after clipping
    // at 0.2): bytes lose nothing that matters for the matching.
    if (!floats.empty()) floats.convertTo(d.descriptors, CV_8U);
  }
  if (d.descriptors.empty()) d.keypoints.clear();
  return d;
}

/// Sum of absolute differences of the 7×7 windows at (u, v) in `left` and (u − shift, v) in
/// `right`; -1 when a window leaves its image.
double sad(const GrayImage& left, const GrayImage& right, int u, int v, int shift) {
  const int ur = u - shift;
  if (u - kWindow < 0 || u + kWindow >= left.width || ur - kWindow < 0 ||
      ur + kWindow >= right.width || v - kWindow < 0 || v + kWindow >= left.height)
    return -1.0;
  int sum = 0;
  for (int dv = -kWindow; dv <= kWindow; ++dv)
    for (int du = -kWindow; du <= kWindow; ++du)
      sum += std::abs(int(left.at(u + du, v + dv)) - int(right.at(ur + du, v + dv)));
  return double(sum);
}

/// Whether the left window at (u, v) holds a pixel where nothing was hit (no disparity there).
bool touchesSky(const GrayImage& left, int u, int v) {
  for (int dv = -kWindow; dv <= kWindow; ++dv)
    for (int du = -kWindow; du <= kWindow; ++du)
      if (left.at(u + du, v + dv) == kSkyGray) return true;
  return false;
}

/// The sub-pixel disparity around `d0` (px), NaN when it cannot be measured (window outside the
/// image, touching the sky, or the best shift at the end of the search range).
double refineDisparity(const GrayImage& left, const GrayImage& right, int u, int v, int d0) {
  if (u - kWindow < 0 || u + kWindow >= left.width || v - kWindow < 0 ||
      v + kWindow >= left.height || touchesSky(left, u, v))
    return std::numeric_limits<double>::quiet_NaN();
  double cost[2 * kSearch + 3];
  for (int k = 0; k < 2 * kSearch + 3; ++k) cost[k] = sad(left, right, u, v, d0 - kSearch - 1 + k);
  int best = -1;
  for (int k = 1; k <= 2 * kSearch + 1; ++k)
    if (cost[k] >= 0 && (best < 0 || cost[k] < cost[best])) best = k;
  if (best < 0 || cost[best - 1] < 0 || cost[best + 1] < 0 || cost[best - 1] <= cost[best] ||
      cost[best + 1] < cost[best])
    return std::numeric_limits<double>::quiet_NaN();  // no interior minimum
  const double a = cost[best - 1], b = cost[best], c = cost[best + 1];
  const double denominator = a >= c ? a - b : c - b;  // equiangular (V) fit: SAD is V-shaped
  const double delta = denominator > 0 ? std::clamp(0.5 * (a - c) / denominator, -0.5, 0.5) : 0.0;
  return double(d0 - kSearch - 1 + best) + delta;
}

}  // namespace

void StereoFeatureOptions::validate() const {
  requireArg(maxFeatures >= 1 && maxFeatures <= 100000, "max_features must be in [1, 100000], got ",
             maxFeatures);
  requireArg(std::isfinite(epipolarTolerance) && epipolarTolerance >= 0,
             "epipolar_tolerance must be ≥ 0 px, got ", epipolarTolerance);
  requireArg(std::isfinite(matchRatio) && matchRatio > 0 && matchRatio <= 1,
             "match_ratio must be in (0, 1], got ", matchRatio);
}

double descriptorDistance(FeatureDetector detector, const std::uint8_t* a, const std::uint8_t* b,
                          int bytes) {
  if (detector == FeatureDetector::ORB) {
    int bits = 0;
    int i = 0;
    for (; i + 8 <= bytes; i += 8) {
      std::uint64_t x, y;
      std::memcpy(&x, a + i, 8);
      std::memcpy(&y, b + i, 8);
      bits += __builtin_popcountll(x ^ y);
    }
    for (; i < bytes; ++i) bits += __builtin_popcount(unsigned(a[i] ^ b[i]));
    return double(bits);
  }
  int sum = 0;
  for (int i = 0; i < bytes; ++i) {
    const int d = int(a[i]) - int(b[i]);
    sum += d * d;
  }
  return std::sqrt(double(sum));
}

std::vector<DescriptorMatch> matchDescriptors(FeatureDetector detector,
                                              const std::vector<std::uint8_t>& queries,
                                              const std::vector<std::uint8_t>& train, int bytes,
                                              double ratio) {
  requireArg(bytes > 0 && queries.size() % std::size_t(bytes) == 0 &&
                 train.size() % std::size_t(bytes) == 0,
             "matchDescriptors: descriptor arrays must hold whole rows of ", bytes, " bytes");
  const int nq = int(queries.size() / std::size_t(bytes));
  const int nt = int(train.size() / std::size_t(bytes));
  std::vector<DescriptorMatch> candidates;
  std::vector<int> owner(std::size_t(nt), -1);  // index into candidates of the closest claim
  for (int q = 0; q < nq; ++q) {
    double best = std::numeric_limits<double>::infinity(), second = best;
    int bestTrain = -1;
    const std::uint8_t* a = queries.data() + std::size_t(q) * std::size_t(bytes);
    for (int t = 0; t < nt; ++t) {
      const double d = descriptorDistance(
          detector, a, train.data() + std::size_t(t) * std::size_t(bytes), bytes);
      if (d < best) {
        second = best;
        best = d;
        bestTrain = t;
      } else if (d < second) {
        second = d;
      }
    }
    if (bestTrain < 0 || !(best < ratio * second || nt == 1)) continue;
    const int o = owner[std::size_t(bestTrain)];
    if (o >= 0 && candidates[std::size_t(o)].distance <= best) continue;
    if (o >= 0) candidates[std::size_t(o)].query = -1;  // displaced by a closer query
    owner[std::size_t(bestTrain)] = int(candidates.size());
    candidates.push_back({q, bestTrain, best});
  }
  std::vector<DescriptorMatch> out;
  for (const DescriptorMatch& m : candidates)
    if (m.query >= 0) out.push_back(m);
  return out;
}

StereoFeatures detectStereoFeatures(const StereoImages& images, const StereoCamera& camera,
                                    const StereoFeatureOptions& o) {
  o.validate();
  camera.validate();
  const CameraIntrinsics& k = camera.intrinsics;
  for (const GrayImage* image : {&images.left, &images.right})
    requireArg(image->width == k.width && image->height == k.height &&
                   image->pixels.size() == std::size_t(k.width) * std::size_t(k.height),
               "detectStereoFeatures: the images must be ", k.width, "×", k.height,
               " (the camera's), got ", image->width, "×", image->height);
  const Detected left = detect(images.left, o), right = detect(images.right, o);
  StereoFeatures out;
  out.detector = o.detector;
  out.leftKeypoints = int(left.keypoints.size());
  out.rightKeypoints = int(right.keypoints.size());
  out.descriptorBytes = left.descriptors.empty() ? (o.detector == FeatureDetector::ORB ? 32 : 128)
                                                 : left.descriptors.cols;
  const int bytes = out.descriptorBytes;
  const double dMin = camera.minDisparity(), dMax = camera.maxDisparity();
  const int nl = out.leftKeypoints, nr = out.rightKeypoints;

  // Left → right along the rows, then right → left for the mutual check.
  auto candidate = [&](int i, int j) {
    const cv::Point2f& a = left.keypoints[std::size_t(i)].pt;
    const cv::Point2f& b = right.keypoints[std::size_t(j)].pt;
    const double d = double(a.x) - double(b.x);
    return std::abs(double(a.y) - double(b.y)) <= o.epipolarTolerance && d >= dMin - 1.0 &&
           d <= dMax + 1.0;
  };
  auto dist = [&](int i, int j) {
    return descriptorDistance(o.detector, left.descriptors.ptr<std::uint8_t>(i),
                              right.descriptors.ptr<std::uint8_t>(j), bytes);
  };
  std::vector<int> bestLeftOf(std::size_t(nr), -1);
  std::vector<double> bestLeftDistance(std::size_t(nr), std::numeric_limits<double>::infinity());
  std::vector<int> match(std::size_t(nl), -1);
  for (int i = 0; i < nl; ++i) {
    double best = std::numeric_limits<double>::infinity(), second = best;
    int bestRight = -1;
    for (int j = 0; j < nr; ++j) {
      if (!candidate(i, j)) continue;
      const double d = dist(i, j);
      if (d < bestLeftDistance[std::size_t(j)]) {
        bestLeftDistance[std::size_t(j)] = d;
        bestLeftOf[std::size_t(j)] = i;
      }
      if (d < best) {
        second = best;
        best = d;
        bestRight = j;
      } else if (d < second) {
        second = d;
      }
    }
    if (bestRight >= 0 && best < o.matchRatio * second) match[std::size_t(i)] = bestRight;
  }

  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> pixels;
  for (int i = 0; i < nl; ++i) {
    const int j = match[std::size_t(i)];
    if (j < 0 || bestLeftOf[std::size_t(j)] != i) continue;  // not mutual
    const cv::Point2f& a = left.keypoints[std::size_t(i)].pt;
    const cv::Point2f& b = right.keypoints[std::size_t(j)].pt;
    // OpenCV's keypoint coordinates put pixel centres at integers: the pixel is the rounding.
    const int u = int(std::lround(a.x)), v = int(std::lround(a.y));
    const double d = refineDisparity(images.left, images.right, u, v,
                                     int(std::lround(double(a.x) - double(b.x))));
    if (!(d >= dMin && d <= dMax)) continue;
    const double Z = camera.focalBaseline() / d;
    const Eigen::Vector2d image(u + 0.5, v + 0.5);
    points.push_back(Z * k.rayDirection(image.x(), image.y()));
    pixels.push_back(image);
    out.disparity.push_back(d);
    const std::uint8_t* row = left.descriptors.ptr<std::uint8_t>(i);
    out.descriptors.insert(out.descriptors.end(), row, row + bytes);
  }
  out.points.resize(3, Eigen::Index(points.size()));
  out.pixels.resize(2, Eigen::Index(points.size()));
  for (std::size_t n = 0; n < points.size(); ++n) {
    out.points.col(Eigen::Index(n)) = points[n];
    out.pixels.col(Eigen::Index(n)) = pixels[n];
  }
  return out;
}

}  // namespace hnbv
