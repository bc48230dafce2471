// Posture generator: every constraint block's Jacobian against central differences, solving
// for reachable targets, failures with reasons, bad input. (200-target test: tests/python.)
#include <gtest/gtest.h>

#include <random>

#include "humanoid_nbv/posture/posture_generator.h"

namespace hnbv {
namespace {

const RobotModel& hrp2() {
  static const RobotModel model = RobotModel::hrp2Default();
  return model;
}

TEST(PostureProblem, EveryBlockEqualsCentralDifferences) {
  const RobotModel& m = hrp2();
  Eigen::VectorXd q = m.halfSitting();
  q[m.jointIndex("l_elbow")] = -1.2;
  q[m.jointIndex("chest_pitch")] = 0.3;
  const CameraPose target(Eigen::Vector3d(0.3, 0.1, 1.2), Eigen::Vector3d(0.05, 0.3, 0.2));
  PostureGenerator gen(m);
  ObstacleBox box;
  box.box = Eigen::AlignedBox3d(Eigen::Vector3d(0.4, -0.4, 0.0), Eigen::Vector3d(0.8, 0.4, 1.0));
  gen.setObstacles({box});
  std::vector<VoxelState> states(20 * 20 * 20, VoxelState::Free);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) states[(i * 20 + j) * 20] = VoxelState::Occupied;
  gen.setDistanceField(std::make_shared<DistanceField>(
      GridSnapshot(Eigen::Vector3d(-0.5, -0.5, 0.3), 0.05, Eigen::Vector3i(20, 20, 20), states),
      DistanceField::Obstacles::NonFree, false));
  const PostureProblem p = gen.problem(target);
  Eigen::VectorXd x = p.pointFromConfiguration(q);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (int i = 0; i < m.nq(); ++i) x[i] += noise(rng);
  for (int k = 0; k < 8; ++k) x[m.nq() + k] = 0.05 + 0.02 * k;
  const Eigen::MatrixXd jac = p.constraintJacobian(x);
  const double h = 1e-6;
  Eigen::MatrixXd fd(jac.rows(), jac.cols());
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h, xm[k] -= h;
    fd.col(k) = (p.constraints(xp) - p.constraints(xm)) / (2 * h);
  }
  for (const ConstraintBlock& b : p.blocks()) {
    EXPECT_GT(b.size, 0) << b.name;
    const Eigen::MatrixXd d = jac.middleRows(b.start, b.size) - fd.middleRows(b.start, b.size);
    EXPECT_LT(d.cwiseAbs().maxCoeff(), 1e-6) << b.name;
  }
  Eigen::VectorXd g(x.size());
  for (int k = 0; k < x.size(); ++k) {
    Eigen::VectorXd xp = x, xm = x;
    xp[k] += h, xm[k] -= h;
    g[k] = (p.objective(xp) - p.objective(xm)) / (2 * h);
  }
  EXPECT_LT((p.objectiveGradient(x) - g).cwiseAbs().maxCoeff(), 1e-7);
}

// The orientation rows vanish only at the target rotation: |e| = 2 tan(θ/2) grows with the
// angle θ up to π (the former ½ Σ r_i × t_i = −sin θ n was zero again at θ = π, the 180° twin),
// and their ω-Jacobian equals central differences far from the target too.
TEST(PostureProblem, OrientationErrorHasNoTwin) {
  const Eigen::Matrix3d rt =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.3, -1.0, 0.2).normalized()).toRotationMatrix();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 0.5, -0.7).normalized();
  EXPECT_LT(orientationError(rt, rt).norm(), 1e-15);
  double previous = 0.0;
  for (double theta = 0.1; theta < kPi; theta += 0.1) {
    const Eigen::Matrix3d rc = Eigen::AngleAxisd(theta, axis).toRotationMatrix() * rt;
    const Eigen::Vector3d e = orientationError(rc, rt);
    EXPECT_NEAR(e.norm(), 2.0 * std::tan(0.5 * theta), 1e-9 * (1 + e.norm())) << theta;
    EXPECT_NEAR(std::abs(e.normalized().dot(axis)), 1.0, 1e-9) << theta;
    EXPECT_GT(e.norm(), previous) << theta;
    previous = e.norm();
  }
  const Eigen::Matrix3d twin = Eigen::AngleAxisd(kPi - 1e-3, axis).toRotationMatrix() * rt;
  EXPECT_GT(orientationError(twin, rt).norm(), 1e3);
  for (double theta : {0.3, 1.5, 2.8}) {
    const Eigen::Matrix3d rc = Eigen::AngleAxisd(theta, axis).toRotationMatrix() * rt;
    Eigen::Matrix3d d;
    orientationError(rc, rt, &d);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d dp = Eigen::AngleAxisd(h, Eigen::Vector3d::Unit(k)).toRotationMatrix();
      const Eigen::Vector3d fd =
          (orientationError(dp * rc, rt) - orientationError(dp.transpose() * rc, rt)) / (2 * h);
      EXPECT_LT((d.col(k) - fd).cwiseAbs().maxCoeff(), 1e-6 * (1 + fd.norm())) << theta;
    }
  }
}

TEST(PostureGenerator, ReachesTheHalfSittingCameraPoseMoved) {
  PostureGenerator gen(hrp2());
  Eigen::VectorXd q = hrp2().halfSitting();
  q[0] = 1.0, q[1] = -2.0, q[5] = 0.7;
  const PostureResult r = gen.solve(hrp2().cameraPose(q));
  EXPECT_TRUE(r.success) << r.toString();
  EXPECT_EQ(r.reason, "converged");
  EXPECT_LT(r.residuals.at("camera_position"), 1e-3);
}

TEST(PostureGenerator, ReachesALowerLookingDownPose) {
  PostureGenerator gen(hrp2());
  const CameraPose base = hrp2().cameraPose(hrp2().halfSitting());
  const CameraPose target(base.position() + Eigen::Vector3d(0.1, 0.05, -0.15),
                          Eigen::Vector3d(0.05, 0.4, 0.3));
  const PostureResult r = gen.solve(target);
  ASSERT_TRUE(r.success) << r.toString();
  EXPECT_LT((r.achievedCamera.position() - target.position()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(target.rotation().transpose() * r.achievedCamera.rotation()).angle(),
            0.1 * M_PI / 180);
}

TEST(PostureGenerator, FailuresAreResults) {
  PostureGenerator gen(hrp2());
  const PostureResult high =
      gen.solve(CameraPose(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(high.success);
  EXPECT_EQ(high.reason, "out of reach");
  const PostureResult tall = gen.solve(
      CameraPose(Eigen::Vector3d(0, 0, gen.maxCameraHeight() - 0.01), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(tall.success);
  EXPECT_FALSE(tall.reason.empty());
  EXPECT_LE(tall.iterations, gen.options().maxIterations * gen.options().maxActiveSetPasses);
  ObstacleBox box;
  box.box = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 2));
  gen.setObstacles({box});
  const PostureResult inside =
      gen.solve(CameraPose(Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(inside.success);
  EXPECT_EQ(inside.reason, "camera inside an obstacle");
}

TEST(PostureGenerator, BadInput) {
  PostureGenerator gen(hrp2());
  const CameraPose target(Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d::Zero());
  EXPECT_THROW(gen.solve(target, Eigen::VectorXd::Zero(4)), std::invalid_argument);
  Eigen::VectorXd start = hrp2().halfSitting();
  start[9] = NAN;
  EXPECT_THROW(gen.solve(target, start), std::invalid_argument);
  EXPECT_THROW(CameraPose(Eigen::Vector3d(NAN, 0, 1), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  PostureOptions bad;
  bad.timeLimit = 0;
  EXPECT_THROW(PostureGenerator(hrp2(), bad), std::invalid_argument);
  ObstacleBox empty;  // default AlignedBox3d is empty
  EXPECT_THROW(gen.setObstacles({empty}), std::invalid_argument);
}

TEST(PostureGenerator, ReachableCameraHeightBracketsTheReach) {
  PostureGenerator gen(hrp2());
  gen.setObstacles({ObstacleBox{Eigen::AlignedBox3d(
      Eigen::Vector3d(-5, -5, 0), Eigen::Vector3d(5, 5, 3))}});  // ignored: the probe is free space
  const std::vector<double> pitches = {-0.4, 0.2, 0.8};
  const double tol = 0.01;
  const double z = gen.reachableCameraHeight(pitches, 1.0, 1.7, tol);
  ASSERT_GT(z, 1.0);
  ASSERT_LT(z, 1.7);
  PostureGenerator free(hrp2());
  bool someFailsAbove = false;
  for (double pitch : pitches) {
    EXPECT_TRUE(free.solve(CameraPose({0, 0, z}, {0.0, pitch, 0.0})).success) << pitch;
    someFailsAbove |= !free.solve(CameraPose({0, 0, z + tol}, {0.0, pitch, 0.0})).success;
  }
  EXPECT_TRUE(someFailsAbove);
  // Every pitch reachable at the top: the top itself; one pitch impossible at the bottom: error.
  EXPECT_DOUBLE_EQ(gen.reachableCameraHeight({0.0}, 1.0, 1.2), 1.2);
  EXPECT_THROW(gen.reachableCameraHeight({0.0}, 1.8, 1.9), std::invalid_argument);
  EXPECT_THROW(gen.reachableCameraHeight({}, 1.0, 1.2), std::invalid_argument);
  EXPECT_THROW(gen.reachableCameraHeight({0.0}, 1.2, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
