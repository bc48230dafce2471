#include "humanoid_nbv/registration/odometry.h"

#include <cmath>
#include <random>

namespace hnbv {

Eigen::Isometry3d driftIncrement(const RegistrationOptions& o, const CameraPose& from,
                                 const CameraPose& to, const Eigen::Vector3d& pivot,
                                 std::uint64_t seed, double* distance, double* turn) {
  const double d = (to.position() - from.position()).head<2>().norm();
  const double t = std::abs(wrapAngle(to.yaw() - from.yaw()));
  if (distance) *distance = d;
  if (turn) *turn = t;
  const double sxy = std::hypot(o.driftPositionPerMetre * d, o.driftPositionPerRadian * t);
  const double spsi = std::hypot(o.driftYawPerMetre * d, o.driftYawPerRadian * t);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dx = sxy * n01(rng), dy = sxy * n01(rng), dpsi = spsi * n01(rng);
  const Eigen::Matrix3d heading = Eigen::AngleAxisd(to.yaw(), Eigen::Vector3d::UnitZ()).matrix();
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(dpsi, Eigen::Vector3d::UnitZ()).matrix();
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.linear() = rot;
  // W(x) = Rz(δψ)·(x − pivot) + pivot + δ.
  w.translation() = pivot - rot * pivot + heading * Eigen::Vector3d(dx, dy, 0.0);
  return w;
}

Eigen::Isometry3d headNoise(const RegistrationOptions& o, std::uint64_t seed) {
  Eigen::Isometry3d h = Eigen::Isometry3d::Identity();
  if (o.headPositionSigma == 0.0 && o.headAngleSigma == 0.0) return h;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d t, a;
  for (int k = 0; k < 3; ++k) t[k] = o.headPositionSigma * n01(rng);
  for (int k = 0; k < 3; ++k) a[k] = o.headAngleSigma * n01(rng);
  h.linear() = rotationFromEuler(a);
  h.translation() = t;
  return h;
}

CameraPose poseFromIsometry(const Eigen::Isometry3d& transform) {
  return CameraPose::fromRotation(transform.translation(), transform.linear());
}

double positionError(const CameraPose& a, const CameraPose& b) {
  return (a.position() - b.position()).norm();
}

double angleError(const CameraPose& a, const CameraPose& b) {
  return Eigen::AngleAxisd(a.rotation().transpose() * b.rotation()).angle();
}

}  // namespace hnbv
