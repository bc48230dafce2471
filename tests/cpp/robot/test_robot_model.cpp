// Robot model: Jacobians and CoM Jacobian against finite differences of the forward kinematics,
// the shipped URDF, geometry helpers, bad input. (Pinocchio comparison: tests/python.)
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "humanoid_nbv/robot/geometry.h"
#include "humanoid_nbv/robot/robot_model.h"

namespace hnbv {
namespace {

const RobotModel& hrp2() {
  static const RobotModel model = RobotModel::hrp2Default();
  return model;
}

Eigen::VectorXd randomConfiguration(const RobotModel& m, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < 3; ++i) q[i] = 2 * u(rng);
  q[3] = 1.2 * u(rng), q[4] = 1.2 * u(rng), q[5] = 3 * u(rng);
  for (int i = 6; i < m.nq(); ++i) {
    const double lo = m.lowerLimits()[i], hi = m.upperLimits()[i];
    q[i] = lo + (hi - lo) * 0.5 * (u(rng) + 1.0);
  }
  return q;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& s) {
  return 0.5 * Eigen::Vector3d(s(2, 1) - s(1, 2), s(0, 2) - s(2, 0), s(1, 0) - s(0, 1));
}

TEST(RobotModel, JacobiansEqualFiniteDifferences) {
  const RobotModel& m = hrp2();
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = randomConfiguration(m, rng);
    for (int frame : {m.cameraFrame(), m.leftSoleFrame(), m.frameIndex("r_hand")}) {
      const auto jac = m.frameJacobian(q, frame);
      const Eigen::Isometry3d t = m.framePose(q, frame);
      for (int k = 0; k < m.nq(); ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp[k] += h, qm[k] -= h;
        const Eigen::Isometry3d tp = m.framePose(qp, frame), tm = m.framePose(qm, frame);
        const Eigen::Vector3d dp = (tp.translation() - tm.translation()) / (2 * h);
        const Eigen::Vector3d w =
            vee((tp.linear() - tm.linear()) / (2 * h) * t.linear().transpose());
        EXPECT_LT((jac.block<3, 1>(0, k) - dp).norm(), 1e-7) << "frame " << frame << " q" << k;
        EXPECT_LT((jac.block<3, 1>(3, k) - w).norm(), 1e-7) << "frame " << frame << " q" << k;
      }
    }
    const Eigen::Matrix3Xd jcom = m.centerOfMassJacobian(q);
    for (int k = 0; k < m.nq(); ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h, qm[k] -= h;
      const Eigen::Vector3d d = (m.centerOfMass(qp) - m.centerOfMass(qm)) / (2 * h);
      EXPECT_LT((jcom.col(k) - d).norm(), 1e-7) << "CoM q" << k;
    }
  }
}

TEST(RobotModel, BoundingSpheresGiveTheClearanceLowerBound) {
  // The broad phase of the posture problem and its residuals: |c_i − c_j| − r_i − r_j of the
  // spheres equals clearanceLowerBound, and never exceeds the exact clearance.
  const RobotModel& m = hrp2();
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    const RobotState s = m.state(randomConfiguration(m, rng));
    const auto seg = m.capsuleSegments(s);
    const Eigen::Matrix4Xd spheres = m.boundingSpheres(seg);
    ASSERT_EQ(spheres.cols(), static_cast<Eigen::Index>(m.capsules().size()));
    for (int i = 0; i < spheres.cols(); ++i) {
      for (int j = i + 1; j < spheres.cols(); ++j) {
        const double bound = (spheres.col(i).head<3>() - spheres.col(j).head<3>()).norm() -
                             spheres(3, i) - spheres(3, j);
        EXPECT_NEAR(bound, m.clearanceLowerBound(seg, i, j), 1e-12);
        const double exact =
            segmentDistance(seg[i].first, seg[i].second, seg[j].first, seg[j].second) -
            m.capsules()[i].radius - m.capsules()[j].radius;
        EXPECT_LE(bound, exact + 1e-12);
      }
    }
  }
}

TEST(RobotModel, ShippedFileEqualsBuiltIn) {
  const RobotModel file =
      RobotModel::fromUrdfFile(RobotModel::hrp2UrdfPath(HNBV_SOURCE_DIR), RobotFrames::hrp2());
  EXPECT_EQ(file.nq(), 36);
  EXPECT_EQ(file.jointNames(), hrp2().jointNames());
  EXPECT_NEAR(file.totalMass(), 58.0, 1e-9);
  std::mt19937 rng(1);
  const Eigen::VectorXd q = randomConfiguration(file, rng);
  EXPECT_TRUE(file.framePose(q, "camera").isApprox(hrp2().framePose(q, "camera"), 1e-14));
  // The camera pose at half-sitting: level, looking along +x.
  const CameraPose pose = hrp2().cameraPose(hrp2().halfSitting());
  EXPECT_NEAR(pose.viewDirection().x(), 1.0, 1e-12);
  EXPECT_GT(pose.position().z(), 1.3);
}

TEST(Geometry, SegmentAndBoxDistances) {
  Eigen::Vector3d a, b;
  EXPECT_NEAR(segmentDistance({0, 0, 0}, {1, 0, 0}, {0.5, 1, -1}, {0.5, 1, 1}, &a, &b), 1.0, 1e-12);
  EXPECT_TRUE(a.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_NEAR(segmentDistance({0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}), 1.0, 1e-12);
  EXPECT_NEAR(segmentDistance({0, 0, 0}, {0, 0, 0}, {0, 3, 4}, {0, 3, 4}), 5.0, 1e-12);
  EXPECT_NEAR(segmentDistance({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}), 1.0, 1e-12);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3));
  Eigen::Vector3d g;
  EXPECT_NEAR(boxSignedDistance(box, {2, 1, 1}, &g), 1.0, 1e-12);
  EXPECT_TRUE(g.isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_NEAR(boxSignedDistance(box, {0.5, 1.9, 1.5}, &g), -0.1, 1e-12);
  EXPECT_TRUE(g.isApprox(Eigen::Vector3d(0, 1, 0)));
}

TEST(RobotModel, BadInput) {
  try {
    RobotModel::fromUrdfString("<robot name='x'><link name='a'></robot>", {}, "file 'x.urdf'");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("file 'x.urdf' is not a valid URDF: "), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(RobotModel::fromUrdfFile("/nonexistent/robot.urdf"), std::runtime_error);
  RobotFrames frames = RobotFrames::hrp2();
  frames.leftSole = "left_toe";
  std::ifstream in(RobotModel::hrp2UrdfPath(HNBV_SOURCE_DIR));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    RobotModel::fromUrdfString(text, frames);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left sole frame 'left_toe'"), std::string::npos);
  }
  const std::string massless =
      "<robot name='g'><link name='camera'/><link name='l_sole'/><link name='r_sole'/>"
      "<joint name='a' type='fixed'><parent link='camera'/><child link='l_sole'/></joint>"
      "<joint name='b' type='fixed'><parent link='camera'/><child link='r_sole'/></joint>"
      "</robot>";
  EXPECT_THROW(RobotModel::fromUrdfString(massless), std::invalid_argument);
  EXPECT_THROW(hrp2().framePose(Eigen::VectorXd::Zero(3), "camera"), std::invalid_argument);
  Eigen::VectorXd q = hrp2().halfSitting();
  q[8] = NAN;
  EXPECT_THROW(hrp2().centerOfMass(q), std::invalid_argument);
  EXPECT_THROW(hrp2().frameIndex("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
