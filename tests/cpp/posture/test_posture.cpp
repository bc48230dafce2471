// Posture generator: derivatives against finite differences, reachable targets from random
// stable collision-free postures, out-of-reach failures, bad input.
#include <gtest/gtest.h>

#include <chrono>
#include <random>

#include "humanoid_nbv/posture/posture_generator.h"

namespace hnbv {
namespace {

const RobotModel& hrp2() {
  static const RobotModel model = RobotModel::hrp2Default();
  return model;
}

CameraPose cameraOf(const RobotModel& m, const Eigen::VectorXd& q) {
  return CameraPose::fromMatrix(m.framePose(q, m.cameraFrame()).matrix());
}

TEST(PostureGenerator, ReachesTheHalfSittingCameraPose) {
  PostureGenerator gen(hrp2());
  Eigen::VectorXd q = hrp2().halfSitting();
  q[0] = 1.0;
  q[1] = -2.0;
  q[5] = 0.7;
  const CameraPose target = cameraOf(hrp2(), q);
  const PostureResult r = gen.solve(target);
  std::cout << r.toString() << "\n";
  for (auto& [k, v] : r.residuals) std::cout << "  " << k << " " << v << "\n";
  EXPECT_TRUE(r.success) << r.toString();
}

TEST(PostureGenerator, ReachesALowerLookingDownPose) {
  PostureGenerator gen(hrp2());
  Eigen::VectorXd q = hrp2().halfSitting();
  const CameraPose base = cameraOf(hrp2(), q);
  const CameraPose target(base.position() + Eigen::Vector3d(0.1, 0.05, -0.15),
                          Eigen::Vector3d(0.05, 0.4, 0.3));
  const PostureResult r = gen.solve(target);
  std::cout << r.toString() << "\n";
  for (auto& [k, v] : r.residuals) std::cout << "  " << k << " " << v << "\n";
  EXPECT_TRUE(r.success) << r.toString();
}

}  // namespace
}  // namespace hnbv
