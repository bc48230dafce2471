#include "humanoid_nbv/robot/geometry.h"

#include <algorithm>
#include <cmath>

namespace hnbv {

double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                       const Eigen::Vector3d& q0, const Eigen::Vector3d& q1, Eigen::Vector3d* onP,
                       Eigen::Vector3d* onQ) {
  constexpr double eps = 1e-14;
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > eps * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const Eigen::Vector3d cp = p0 + s * d1, cq = q0 + t * d2;
  if (onP) *onP = cp;
  if (onQ) *onQ = cq;
  return (cp - cq).norm();
}

double boxSignedDistance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p,
                         Eigen::Vector3d* gradient) {
  const Eigen::Vector3d lo = box.min(), hi = box.max();
  const Eigen::Vector3d clamped = p.cwiseMax(lo).cwiseMin(hi);
  const Eigen::Vector3d outside = p - clamped;
  const double dOut = outside.norm();
  if (dOut > 0.0) {
    if (gradient) *gradient = outside / dOut;
    return dOut;
  }
  // Inside: the nearest face.
  double best = INFINITY;
  int axis = 0;
  double sign = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double toLo = p[k] - lo[k], toHi = hi[k] - p[k];
    if (toLo < best) best = toLo, axis = k, sign = -1.0;
    if (toHi < best) best = toHi, axis = k, sign = 1.0;
  }
  if (gradient) {
    gradient->setZero();
    (*gradient)[axis] = sign;
  }
  return -best;
}

}  // namespace hnbv
