#include "humanoid_nbv/core/pose.h"

#include <cmath>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

bool allFinite(const Eigen::Ref<const Eigen::MatrixXd>& values) { return values.allFinite(); }
}  // namespace

double wrapAngle(double angle) {
  double wrapped = std::fmod(angle + kPi, 2.0 * kPi);
  if (wrapped < 0.0) wrapped += 2.0 * kPi;
  return wrapped - kPi;
}

Eigen::Matrix3d rotationFromEuler(const Eigen::Vector3d& angles) {
  return (Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d eulerFromRotation(const Eigen::Matrix3d& r, double tolerance) {
  requireArg(allFinite(r), "rotation matrix holds NaN or infinity");
  requireArg(tolerance > 0.0, "tolerance must be positive, got ", tolerance);
  const double orthogonality =
      (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  requireArg(orthogonality <= tolerance,
             "rotation matrix is not orthonormal: max |RᵀR − I| = ", orthogonality, " > tolerance ",
             tolerance);
  requireArg(r.determinant() > 0.0, "rotation matrix has determinant ", r.determinant(),
             " (a reflection, not a rotation)");
  // R = Rz(γ)Ry(β)Rx(α): R(2,0) = −sin β, R(2,1) = cos β sin α, R(2,2) = cos β cos α,
  // R(1,0) = sin γ cos β, R(0,0) = cos γ cos β.
  const double cosBeta = std::hypot(r(0, 0), r(1, 0));
  const double beta = std::atan2(-r(2, 0), cosBeta);
  double alpha, gamma;
  if (cosBeta > 1e-9) {
    alpha = std::atan2(r(2, 1), r(2, 2));
    gamma = std::atan2(r(1, 0), r(0, 0));
  } else {  // gimbal lock: only α ∓ γ is defined; put it all in the yaw
    alpha = 0.0;
    gamma = std::atan2(-r(0, 1), r(1, 1));
  }
  return {wrapAngle(alpha), beta, wrapAngle(gamma)};
}

CameraPose::CameraPose(const Eigen::Vector3d& position, const Eigen::Vector3d& angles)
    : position_(position), angles_(angles) {
  requireArg(position.allFinite(), "camera position holds NaN or infinity: [", position.x(), ", ",
             position.y(), ", ", position.z(), "]");
  requireArg(angles.allFinite(), "camera angles hold NaN or infinity: [", angles.x(), ", ",
             angles.y(), ", ", angles.z(), "]");
}

CameraPose CameraPose::fromVector(const Vector6d& v) { return {v.head<3>(), v.tail<3>()}; }

CameraPose CameraPose::fromRotation(const Eigen::Vector3d& position,
                                    const Eigen::Matrix3d& rotation, double tolerance) {
  return {position, eulerFromRotation(rotation, tolerance)};
}

CameraPose CameraPose::fromMatrix(const Eigen::Matrix4d& m, double tolerance) {
  requireArg(m.allFinite(), "pose matrix holds NaN or infinity");
  const Eigen::RowVector4d lastRow = m.row(3);
  requireArg((lastRow - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() <= tolerance,
             "pose matrix last row must be (0, 0, 0, 1), got (", lastRow(0), ", ", lastRow(1), ", ",
             lastRow(2), ", ", lastRow(3), ")");
  return fromRotation(m.block<3, 1>(0, 3), m.block<3, 3>(0, 0), tolerance);
}

Vector6d CameraPose::vector() const {
  Vector6d v;
  v << position_, angles_;
  return v;
}

Eigen::Matrix4d CameraPose::matrix() const {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<3, 3>(0, 0) = rotation();
  m.block<3, 1>(0, 3) = position_;
  return m;
}

Eigen::Isometry3d CameraPose::isometry() const { return Eigen::Isometry3d(matrix()); }

Eigen::Vector3d CameraPose::viewDirection() const {
  // First column of Rz·Ry·Rx: Rx leaves e_x unchanged.
  const double cy = std::cos(angles_.y()), sy = std::sin(angles_.y());
  const double cz = std::cos(angles_.z()), sz = std::sin(angles_.z());
  return {cz * cy, sz * cy, -sy};
}

CameraPose CameraPose::wrapped() const {
  return {position_, {wrapAngle(angles_.x()), wrapAngle(angles_.y()), wrapAngle(angles_.z())}};
}

std::string CameraPose::toString() const {
  return concat("CameraPose(position=[", position_.x(), ", ", position_.y(), ", ", position_.z(),
                "], angles=[", angles_.x(), ", ", angles_.y(), ", ", angles_.z(), "])");
}

double poseL1Distance(const CameraPose& a, const CameraPose& b) {
  double d = (a.position() - b.position()).cwiseAbs().sum();
  for (int i = 0; i < 3; ++i) d += std::abs(wrapAngle(a.angles()[i] - b.angles()[i]));
  return d;
}

}  // namespace hnbv
