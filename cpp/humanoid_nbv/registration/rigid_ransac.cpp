#include "humanoid_nbv/registration/rigid_ransac.h"

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

Eigen::Isometry3d fit(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst) {
  const Eigen::Matrix4d m = Eigen::umeyama(src, dst, false);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = m.topLeftCorner<3, 3>();
  t.translation() = m.topRightCorner<3, 1>();
  return t;
}

/// Inliers of `t` and the sum of their squared distances.
int countInliers(const Eigen::Isometry3d& t, const Eigen::Matrix3Xd& src,
                 const Eigen::Matrix3Xd& dst, double threshold, std::vector<bool>* mask,
                 double* sumSq) {
  int n = 0;
  double s = 0.0;
  if (mask) mask->assign(std::size_t(src.cols()), false);
  for (Eigen::Index i = 0; i < src.cols(); ++i) {
    const double e = (t * src.col(i) - dst.col(i)).squaredNorm();
    if (e <= threshold * threshold) {
      ++n;
      s += e;
      if (mask) (*mask)[std::size_t(i)] = true;
    }
  }
  if (sumSq) *sumSq = s;
  return n;
}

bool degenerate(const Eigen::Matrix3Xd& p, int a, int b, int c) {
  return 0.5 * (p.col(b) - p.col(a)).cross(p.col(c) - p.col(a)).norm() < 1e-6;
}

Eigen::Matrix3Xd select(const Eigen::Matrix3Xd& p, const std::vector<bool>& mask, int count) {
  Eigen::Matrix3Xd out(3, count);
  int k = 0;
  for (Eigen::Index i = 0; i < p.cols(); ++i)
    if (mask[std::size_t(i)]) out.col(k++) = p.col(i);
  return out;
}

}  // namespace

RigidFit ransacRigid(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                     const RigidRansacOptions& o) {
  requireArg(src.cols() == dst.cols(), "ransacRigid: src has ", src.cols(), " points, dst ",
             dst.cols());
  requireArg(src.allFinite() && dst.allFinite(), "ransacRigid: points hold NaN or infinity");
  requireArg(o.iterations >= 1, "ransacRigid: iterations must be ≥ 1, got ", o.iterations);
  requireArg(std::isfinite(o.inlierThreshold) && o.inlierThreshold > 0,
             "ransacRigid: inlier threshold must be > 0, got ", o.inlierThreshold);
  requireArg(o.minInliers >= 3, "ransacRigid: min_inliers must be ≥ 3, got ", o.minInliers);
  RigidFit out;
  const int n = int(src.cols());
  out.matches = n;
  out.inlier.assign(std::size_t(n), false);
  if (n < 3) {
    out.reason = concat("fewer than 3 matches (", n, ")");
    return out;
  }
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int bestCount = 0;
  double bestSq = 0.0;
  Eigen::Isometry3d best = Eigen::Isometry3d::Identity();
  for (int it = 0; it < o.iterations; ++it) {
    const int a = pick(rng);
    int b = pick(rng);
    while (b == a) b = pick(rng);
    int c = pick(rng);
    while (c == a || c == b) c = pick(rng);
    if (degenerate(src, a, b, c) || degenerate(dst, a, b, c)) continue;
    Eigen::Matrix3Xd s(3, 3), d(3, 3);
    s << src.col(a), src.col(b), src.col(c);
    d << dst.col(a), dst.col(b), dst.col(c);
    const Eigen::Isometry3d t = fit(s, d);
    double sq = 0.0;
    const int count = countInliers(t, src, dst, o.inlierThreshold, nullptr, &sq);
    if (count > bestCount || (count == bestCount && count > 0 && sq < bestSq)) {
      bestCount = count;
      bestSq = sq;
      best = t;
    }
  }
  if (bestCount < 3) {
    out.reason = bestCount == 0 && n >= 3 ? "no non-degenerate sample of 3 matches agreed"
                                          : concat("best sample has ", bestCount, " inliers");
    return out;
  }
  // Refit on the inliers until the set is stable.
  std::vector<bool> mask;
  int count = countInliers(best, src, dst, o.inlierThreshold, &mask, nullptr);
  for (int round = 0; round < 5 && count >= 3; ++round) {
    const Eigen::Isometry3d t = fit(select(src, mask, count), select(dst, mask, count));
    std::vector<bool> next;
    const int c2 = countInliers(t, src, dst, o.inlierThreshold, &next, nullptr);
    if (c2 < 3) break;
    best = t;
    const bool same = next == mask;
    mask = std::move(next);
    count = c2;
    if (same) break;
  }
  double sq = 0.0;
  count = countInliers(best, src, dst, o.inlierThreshold, &mask, &sq);
  out.transform = best;
  out.inliers = count;
  out.inlier = mask;
  out.rms = count > 0 ? std::sqrt(sq / count) : 0.0;
  out.success = count >= o.minInliers;
  if (!out.success) out.reason = concat(count, " inliers, fewer than min_inliers ", o.minInliers);
  return out;
}

}  // namespace hnbv
