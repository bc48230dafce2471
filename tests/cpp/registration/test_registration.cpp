// The registration stage's parts against independent references: RANSAC + Umeyama recovers a
// known rigid transform exactly without noise and rejects false matches; the drift model and
// the head noise are identities without motion or sigmas and deterministic for a seed; the
// synthetic re-detection sees only what the ray caster sees.
#include <gtest/gtest.h>

#include <random>

#include "humanoid_nbv/registration/landmark_tracks.h"
#include "humanoid_nbv/registration/model_quality.h"
#include "humanoid_nbv/registration/odometry.h"
#include "humanoid_nbv/registration/rigid_ransac.h"
#include "humanoid_nbv/registration/view_registration.h"
#include "humanoid_nbv/scene/scene.h"

using namespace hnbv;

namespace {

Eigen::Isometry3d someTransform() {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotationFromEuler(Eigen::Vector3d(0.1, -0.2, 2.5));
  t.translation() = Eigen::Vector3d(3.0, -1.5, 0.7);
  return t;
}

Eigen::Matrix3Xd randomPoints(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  Eigen::Matrix3Xd p(3, n);
  for (int i = 0; i < n; ++i) p.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return p;
}

}  // namespace

TEST(RigidRansac, ZeroNoiseRecoversTheTransformExactly) {
  const Eigen::Isometry3d t = someTransform();
  const Eigen::Matrix3Xd src = randomPoints(12, 1);
  const Eigen::Matrix3Xd dst = t * src;
  RigidRansacOptions o;
  o.inlierThreshold = 1e-6;
  const RigidFit fit = ransacRigid(src, dst, o);
  ASSERT_TRUE(fit.success) << fit.reason;
  EXPECT_EQ(fit.inliers, 12);
  EXPECT_LT((fit.transform.matrix() - t.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(fit.rms, 1e-12);
}

TEST(RigidRansac, RejectsFalseMatches) {
  const Eigen::Isometry3d t = someTransform();
  const int n = 40;
  const Eigen::Matrix3Xd src = randomPoints(n, 2);
  Eigen::Matrix3Xd dst = t * src;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 0.005);
  for (int i = 0; i < n; ++i) dst.col(i) += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  // 12 of 40 (30 %) matched to another landmark: metres off.
  std::vector<bool> outlier(n, false);
  for (int i = 0; i < n; i += 3) {
    dst.col(i) = dst.col((i + 7) % n);
    outlier[std::size_t(i)] = true;
  }
  RigidRansacOptions o;
  o.inlierThreshold = 0.05;
  const RigidFit fit = ransacRigid(src, dst, o);
  ASSERT_TRUE(fit.success) << fit.reason;
  for (int i = 0; i < n; ++i) EXPECT_EQ(fit.inlier[std::size_t(i)], !outlier[std::size_t(i)]) << i;
  EXPECT_LT((fit.transform.translation() - t.translation()).norm(), 0.01);
  EXPECT_LT(Eigen::AngleAxisd(fit.transform.linear().transpose() * t.linear()).angle(), 0.005);
  // A plain least-squares fit over every match is metres off: RANSAC is doing the work.
  const Eigen::Matrix4d ls = Eigen::umeyama(src, dst, false);
  EXPECT_GT((ls.topRightCorner<3, 1>() - t.translation()).norm(), 0.1);
}

TEST(RigidRansac, TooFewMatchesFailAndBadInputThrows) {
  const Eigen::Matrix3Xd two = randomPoints(2, 4);
  const RigidFit fit = ransacRigid(two, two, RigidRansacOptions{});
  EXPECT_FALSE(fit.success);
  EXPECT_NE(fit.reason.find("fewer than 3"), std::string::npos);
  // Collinear points have no non-degenerate sample.
  Eigen::Matrix3Xd line(3, 5);
  for (int i = 0; i < 5; ++i) line.col(i) = Eigen::Vector3d(i, 0, 0);
  EXPECT_FALSE(ransacRigid(line, line, RigidRansacOptions{}).success);
  // Fewer inliers than min_inliers: a fit, but no success.
  const Eigen::Matrix3Xd four = randomPoints(4, 5);
  const RigidFit few = ransacRigid(four, four, RigidRansacOptions{});
  EXPECT_FALSE(few.success);
  EXPECT_EQ(few.inliers, 4);
  EXPECT_THROW(ransacRigid(randomPoints(3, 1), randomPoints(4, 1), {}), std::invalid_argument);
  Eigen::Matrix3Xd bad = randomPoints(5, 1);
  bad(0, 0) = std::nan("");
  EXPECT_THROW(ransacRigid(bad, bad, {}), std::invalid_argument);
  RigidRansacOptions o;
  o.minInliers = 2;
  EXPECT_THROW(ransacRigid(four, four, o), std::invalid_argument);
}

TEST(Odometry, NoMotionOrNoSigmaIsNoDriftAndSeedsRepeat) {
  RegistrationOptions o;
  const CameraPose a(Eigen::Vector3d(1, 2, 1.3), Eigen::Vector3d(0, 0.1, 0.5));
  const CameraPose b(Eigen::Vector3d(4, 6, 1.2), Eigen::Vector3d(0, 0.2, 2.0));
  const Eigen::Vector3d pivot(4, 6, 0);
  double d = 0, t = 0;
  EXPECT_TRUE(driftIncrement(o, a, a, pivot, 7, &d, &t).isApprox(Eigen::Isometry3d::Identity()));
  const Eigen::Isometry3d w1 = driftIncrement(o, a, b, pivot, 7, &d, &t);
  EXPECT_DOUBLE_EQ(d, 5.0);
  EXPECT_NEAR(t, 1.5, 1e-15);
  EXPECT_TRUE(w1.isApprox(driftIncrement(o, a, b, pivot, 7)));
  EXPECT_FALSE(w1.isApprox(driftIncrement(o, a, b, pivot, 8)));
  // The increment rotates about the vertical through the pivot: the pivot moves by δ only, in
  // the horizontal plane.
  EXPECT_NEAR((w1 * pivot - pivot).z(), 0.0, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(w1.linear()).axis().cwiseAbs().z(), 1.0, 1e-9);
  RegistrationOptions still = o;
  still.driftPositionPerMetre = still.driftPositionPerRadian = 0;
  still.driftYawPerMetre = still.driftYawPerRadian = 0;
  EXPECT_TRUE(driftIncrement(still, a, b, pivot, 7).isApprox(Eigen::Isometry3d::Identity()));
  still.headPositionSigma = still.headAngleSigma = 0;
  EXPECT_TRUE(headNoise(still, 3).isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_FALSE(headNoise(o, 3).isApprox(Eigen::Isometry3d::Identity()));
}

TEST(Odometry, DriftGrowsWithTheDistanceWalked) {
  // Spread of the position increment over many seeds ≈ σ_xy = a_d·d (a_ψ·0 for a straight
  // walk): 1 m vs 4 m of walk.
  RegistrationOptions o;
  const CameraPose a(Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d::Zero());
  auto spread = [&](double dist) {
    const CameraPose b(Eigen::Vector3d(dist, 0, 1.3), Eigen::Vector3d::Zero());
    double sq = 0;
    for (int s = 0; s < 2000; ++s) {
      const Eigen::Isometry3d w = driftIncrement(o, a, b, b.position(), std::uint64_t(s));
      sq += (w * b.position() - b.position()).squaredNorm();
    }
    return std::sqrt(sq / 2000 / 2);  // per axis
  };
  EXPECT_NEAR(spread(1.0), o.driftPositionPerMetre * 1.0, 0.1 * o.driftPositionPerMetre);
  EXPECT_NEAR(spread(4.0), o.driftPositionPerMetre * 4.0, 0.4 * o.driftPositionPerMetre);
}

TEST(Registration, TransformCloudMovesEveryPart) {
  PointCloud c;
  c.origin = Eigen::Vector3d(1, 2, 3);
  c.points.resize(2, 3);
  c.points << 1, 0, 0, 0, 1, 0;
  c.normals = c.points;
  c.freeRayEnds.resize(1, 3);
  c.freeRayEnds << 0, 0, 5;
  c.triangleIds = {0, 1};
  const Eigen::Isometry3d t = someTransform();
  const PointCloud m = transformCloud(c, t);
  EXPECT_TRUE(m.origin.isApprox(t * c.origin));
  EXPECT_TRUE(m.points.row(1).transpose().isApprox(t * Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(m.normals.row(0).transpose().isApprox(t.linear() * Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(m.freeRayEnds.row(0).transpose().isApprox(t * Eigen::Vector3d(0, 0, 5)));
  EXPECT_TRUE(m.rotation.isApprox(t.linear()));
  const PointCloud back = transformCloud(m, t.inverse());
  EXPECT_LT((back.points - c.points).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Registration, RedetectionSeesWhatTheRayCasterSees) {
  // A box; tracks on its front face (seen) and on its back face (occluded by the box itself).
  const Scene scene = builtinScene("small");
  const RayCaster caster(scene);
  const Eigen::AlignedBox3d b = scene.objectBounds();
  const CameraPose pose(Eigen::Vector3d(b.center().x(), b.min().y() - 3.0, b.center().z()),
                        Eigen::Vector3d(0, 0, kPi / 2));
  // The first hit along the optical axis, and a point 0.3 m behind it.
  const RayHit front = caster.cast(pose.position(), pose.viewDirection());
  ASSERT_TRUE(std::isfinite(front.distance));
  LandmarkTrack seen, hidden;
  seen.id = 0;
  seen.truePoint = pose.position() + front.distance * pose.viewDirection();
  seen.trueNormal = -pose.viewDirection();
  hidden = seen;
  hidden.id = 1;
  hidden.truePoint += 0.3 * pose.viewDirection();
  DetectionModel m;
  m.camera = StereoCamera::hrp2Default();
  m.renderIntrinsics = m.camera.intrinsics.scaled(160, 120);
  m.disparitySigma = m.pixelSigma = 0.0;
  m.falseMatchFraction = 0.0;
  const std::vector<LandmarkDetection> found =
      redetectLandmarks({seen, hidden}, pose, caster, m, 1);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].track, 0);
  EXPECT_FALSE(found[0].falseMatch());
  // Without noise the measurement is the point itself, in the head frame.
  const Eigen::Vector3d expected = pose.rotation().transpose() * (seen.truePoint - pose.position());
  EXPECT_LT((found[0].cameraPoint - expected).norm(), 1e-9);
  // A landmark behind the camera or beyond the range is never detected.
  LandmarkTrack behind = seen;
  behind.truePoint = pose.position() - pose.viewDirection();
  EXPECT_TRUE(redetectLandmarks({behind}, pose, caster, m, 1).empty());
}
