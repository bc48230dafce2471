#include "humanoid_nbv/robot/capsule_fit.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"

namespace hnbv {

namespace {

struct Circle {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double r = 0.0;
  bool contains(const Eigen::Vector2d& p) const {
    return (p - c).norm() <= r + 1e-12 * std::max(1.0, r);
  }
};

Circle fromTwo(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return {0.5 * (a + b), 0.5 * (a - b).norm()};
}

Circle fromThree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a, ac = c - a;
  const double d = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  if (std::abs(d) < 1e-18) {  // collinear: the circle on the farthest pair
    Circle best = fromTwo(a, b);
    for (const Circle& k : {fromTwo(a, c), fromTwo(b, c)})
      if (k.r > best.r) best = k;
    return best;
  }
  const double ab2 = ab.squaredNorm(), ac2 = ac.squaredNorm();
  const Eigen::Vector2d o(ac.y() * ab2 - ab.y() * ac2, ab.x() * ac2 - ac.x() * ab2);
  const Eigen::Vector2d centre = a + o / d;
  return {centre, std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()})};
}

/// Smallest enclosing circle (Welzl, iterative move-to-front form; expected linear time on
/// the shuffled points).
Circle enclosingCircle(std::vector<Eigen::Vector2d> pts) {
  std::mt19937 rng(12345);
  std::shuffle(pts.begin(), pts.end(), rng);
  Circle c{pts[0], 0.0};
  for (std::size_t i = 1; i < pts.size(); ++i) {
    if (c.contains(pts[i])) continue;
    c = {pts[i], 0.0};
    for (std::size_t j = 0; j < i; ++j) {
      if (c.contains(pts[j])) continue;
      c = fromTwo(pts[i], pts[j]);
      for (std::size_t k = 0; k < j; ++k)
        if (!c.contains(pts[k])) c = fromThree(pts[i], pts[j], pts[k]);
    }
  }
  return c;
}

void checkPoints(const std::vector<Eigen::Vector3d>& points) {
  requireArg(!points.empty(), "capsule fit: no point given");
  for (const Eigen::Vector3d& p : points)
    requireArg(p.allFinite(), "capsule fit: the points must be finite");
}

/// The tightest capsule along unit axis u (see fitCapsule).
Capsule alongAxis(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& u) {
  const Eigen::Vector3d v = u.unitOrthogonal(), w = u.cross(v);
  std::vector<Eigen::Vector2d> plane;
  plane.reserve(points.size());
  for (const Eigen::Vector3d& p : points) plane.emplace_back(p.dot(v), p.dot(w));
  const Circle circle = enclosingCircle(plane);
  const double r = circle.r + 1e-9;
  double lo = -std::numeric_limits<double>::infinity();  // segment end ≥ t_i − h_i for all i
  double hi = std::numeric_limits<double>::infinity();   // segment start ≤ t_i + h_i
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double t = points[i].dot(u);
    const double rho2 = (plane[i] - circle.c).squaredNorm();
    const double h = std::sqrt(std::max(0.0, r * r - rho2));
    lo = std::max(lo, t - h);
    hi = std::min(hi, t + h);
  }
  // Segment [t0, t1] = [hi, lo] when hi ≤ lo; otherwise one point in [lo, hi] suffices.
  double t0 = hi, t1 = lo;
  if (hi > lo) t0 = t1 = 0.5 * (lo + hi);
  const Eigen::Vector3d centre = circle.c.x() * v + circle.c.y() * w;
  Capsule c;
  c.a = centre + t0 * u;
  c.b = centre + t1 * u;
  c.radius = r;
  return c;
}

}  // namespace

double capsuleVolume(const Capsule& c) {
  return kPi * c.radius * c.radius * ((c.b - c.a).norm() + 4.0 / 3.0 * c.radius);
}

double capsuleExcess(const Capsule& c, const std::vector<Eigen::Vector3d>& points) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double len2 = ab.squaredNorm();
  double worst = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& p : points) {
    const double t = len2 > 0 ? std::clamp((p - c.a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    worst = std::max(worst, (p - (c.a + t * ab)).norm() - c.radius);
  }
  return worst;
}

Capsule fitCapsule(const std::vector<Eigen::Vector3d>& points) {
  checkPoints(points);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Capsule best;
  double bestVolume = std::numeric_limits<double>::infinity();
  for (int k = 2; k >= 0; --k) {  // largest eigenvalue (the principal axis) first
    const Capsule c = alongAxis(points, eig.eigenvectors().col(k).normalized());
    const double v = capsuleVolume(c);
    if (v < bestVolume - 1e-15) bestVolume = v, best = c;
  }
  return best;
}

Capsule boundingBoxCapsule(const std::vector<Eigen::Vector3d>& points) {
  checkPoints(points);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : points) box.extend(p);
  const Eigen::Vector3d dims = box.sizes(), centre = box.center();
  int longest = 0;
  dims.maxCoeff(&longest);
  double sq = 0.0;
  for (int k = 0; k < 3; ++k)
    if (k != longest) sq += 0.25 * dims[k] * dims[k];
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
  half[longest] = 0.5 * dims[longest];
  Capsule c;
  c.a = centre - half;
  c.b = centre + half;
  c.radius = std::sqrt(sq);
  return c;
}

}  // namespace hnbv
