#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "humanoid_nbv/core/pose.h"

namespace hnbv {
namespace {

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrapAngle(0.0), 0.0, 1e-15);
  EXPECT_NEAR(wrapAngle(kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), -kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(3.0 * kPi / 2.0), -kPi / 2.0, 1e-12);
  EXPECT_NEAR(wrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-12);
}

TEST(Euler, HandComputedYawPitchRoll) {
  // Yaw 90°: optical axis (head x) points along world +y, head y (left) along world −x.
  Eigen::Matrix3d yaw = rotationFromEuler({0, 0, kPi / 2});
  EXPECT_TRUE(yaw.col(0).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_TRUE(yaw.col(1).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  // Pitch +90° looks straight down.
  Eigen::Matrix3d pitch = rotationFromEuler({0, kPi / 2, 0});
  EXPECT_TRUE(pitch.col(0).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  // Roll +90° about the optical axis: head y (left) goes to world +z.
  Eigen::Matrix3d roll = rotationFromEuler({kPi / 2, 0, 0});
  EXPECT_TRUE(roll.col(1).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  // Composition order: R = Rz·Ry·Rx, so pitch down then yaw left keeps looking down-left.
  Eigen::Matrix3d both = rotationFromEuler({0, kPi / 4, kPi / 2});
  const double s = std::sqrt(0.5);
  EXPECT_TRUE(both.col(0).isApprox(Eigen::Vector3d(0, s, -s), 1e-12));
}

TEST(Euler, RoundTripOnRandomAngles) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-kPi, kPi), pitch(-1.5, 1.5);
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d a(angle(rng), pitch(rng), angle(rng));
    Eigen::Vector3d back = eulerFromRotation(rotationFromEuler(a));
    EXPECT_TRUE(rotationFromEuler(back).isApprox(rotationFromEuler(a), 1e-12));
    EXPECT_NEAR(back.x(), a.x(), 1e-9);
    EXPECT_NEAR(back.y(), a.y(), 1e-9);
    EXPECT_NEAR(back.z(), a.z(), 1e-9);
  }
}

TEST(Euler, GimbalLockKeepsTheRotation) {
  Eigen::Vector3d a(0.3, kPi / 2, -1.1);
  Eigen::Vector3d back = eulerFromRotation(rotationFromEuler(a));
  EXPECT_DOUBLE_EQ(back.x(), 0.0);
  EXPECT_TRUE(rotationFromEuler(back).isApprox(rotationFromEuler(a), 1e-9));
}

TEST(Euler, RejectsBadMatrices) {
  Eigen::Matrix3d scaled = 1.1 * Eigen::Matrix3d::Identity();
  EXPECT_THROW(eulerFromRotation(scaled), std::invalid_argument);
  Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_THROW(eulerFromRotation(reflection), std::invalid_argument);
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(eulerFromRotation(nan), std::invalid_argument);
  try {
    eulerFromRotation(scaled);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("orthonormal"), std::string::npos);
  }
}

TEST(CameraPose, MatrixRoundTrip) {
  CameraPose pose({1.0, -2.0, 1.3}, {0.1, 0.4, 2.5});
  Eigen::Matrix4d m = pose.matrix();
  EXPECT_TRUE((m.block<3, 1>(0, 3).isApprox(Eigen::Vector3d(1.0, -2.0, 1.3))));
  EXPECT_EQ(m.row(3), Eigen::RowVector4d(0, 0, 0, 1));
  CameraPose back = CameraPose::fromMatrix(m);
  EXPECT_TRUE(back.vector().isApprox(pose.vector(), 1e-12));
  EXPECT_TRUE(pose.isometry().matrix().isApprox(m));
  // p_world = C + R p_head: a point 2 m ahead of the camera lies along the view direction.
  Eigen::Vector3d ahead = pose.isometry() * Eigen::Vector3d(2, 0, 0);
  EXPECT_TRUE(ahead.isApprox(pose.position() + 2.0 * pose.viewDirection(), 1e-12));
}

TEST(CameraPose, ViewDirectionIsFirstColumn) {
  CameraPose pose({0, 0, 1}, {0.7, -0.3, 1.9});
  EXPECT_TRUE(pose.viewDirection().isApprox(pose.rotation().col(0), 1e-12));
  EXPECT_NEAR(pose.viewDirection().norm(), 1.0, 1e-12);
  CameraPose down({0, 0, 1}, {0, kPi / 2, 0});
  EXPECT_TRUE(down.viewDirection().isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
}

TEST(CameraPose, RejectsNonFiniteAndBadMatrix) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CameraPose({nan, 0, 0}, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(CameraPose({0, 0, 0}, {0, INFINITY, 0}), std::invalid_argument);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(3, 0) = 1.0;
  EXPECT_THROW(CameraPose::fromMatrix(m), std::invalid_argument);
}

TEST(CameraPose, L1DistanceWrapsAngles) {
  CameraPose a({0, 0, 0}, {0, 0, kPi - 0.1});
  CameraPose b({1, 0, 0}, {0, 0, -kPi + 0.1});
  EXPECT_NEAR(poseL1Distance(a, b), 1.2, 1e-12);
  EXPECT_NEAR(poseL1Distance(a, a), 0.0, 1e-15);
}

}  // namespace
}  // namespace hnbv
