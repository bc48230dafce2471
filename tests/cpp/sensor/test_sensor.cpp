#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "humanoid_nbv/sensor/stereo.h"

using namespace hnbv;

namespace {
Scene boxScene() {
  Scene s;
  s.name = "box";
  s.object = TriangleMesh::box(
      Eigen::AlignedBox3d(Eigen::Vector3d(-0.43, -0.33, 0.53), Eigen::Vector3d(0.37, 0.27, 1.33)));
  return s;
}

/// Brute-force first hit over every triangle (no BVH), the caster's oracle.
double bruteForce(const TriangleMesh& m, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  int* id) {
  double best = std::numeric_limits<double>::infinity();
  *id = -1;
  for (int f = 0; f < m.numFaces(); ++f) {
    const Eigen::Vector3d a = m.corner(f, 0), e1 = m.corner(f, 1) - a, e2 = m.corner(f, 2) - a;
    const Eigen::Matrix3d M = (Eigen::Matrix3d() << -d, e1, e2).finished();
    if (std::abs(M.determinant()) < 1e-14) continue;
    const Eigen::Vector3d x = M.lu().solve(o - a);  // t, u, v
    if (x[0] > 0 && x[1] >= 0 && x[2] >= 0 && x[1] + x[2] <= 1 && x[0] < best) {
      best = x[0];
      *id = f;
    }
  }
  return best;
}
/// Equal element by element, NaN equal to NaN.
bool sameValues(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}
}  // namespace

TEST(RayCaster, MatchesBruteForceOnTheSculpture) {
  const Scene s = builtinScene("sculpture");
  const RayCaster caster(s, false);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  int hits = 0;
  for (int n = 0; n < 2000; ++n) {
    const Eigen::Vector3d o(4 * U(rng), 4 * U(rng), 1.5 + 2 * U(rng));
    const Eigen::Vector3d target(U(rng), U(rng), 1.5 + 1.5 * U(rng));
    const Eigen::Vector3d d = (target - o).normalized();
    int id;
    const double ref = bruteForce(s.object, o, d, &id);
    const RayHit h = caster.cast(o, d);
    if (std::isinf(ref)) {
      EXPECT_EQ(h.triangleId, kNoHit);
    } else {
      ++hits;
      EXPECT_NEAR(h.distance, ref, 1e-9);
    }
  }
  EXPECT_GT(hits, 500);
}

TEST(RayCaster, DepthIsAlongTheOpticalAxis) {
  const Scene s = boxScene();
  const RayCaster caster(s);
  const auto k = CameraIntrinsics::fromHorizontalFov(25.0, 64, 48);
  // Looking along −x at the face x = 0.37 from x = 3.37: every pixel on the face has Z = 3.
  const CameraPose pose(Eigen::Vector3d(3.37, -0.03, 0.93), Eigen::Vector3d(0, 0, M_PI));
  const DepthImage img = caster.render(pose, k);
  ASSERT_EQ(img.depth.size(), 64u * 48u);
  EXPECT_NEAR(img.at(32, 24), 3.0, 1e-9);
  EXPECT_NEAR(img.at(20, 30), 3.0, 1e-9);
  EXPECT_GE(img.idAt(32, 24), 0);
  const DepthImage two = caster.render(pose, k, 2);
  EXPECT_EQ(two.depth, img.depth);
  EXPECT_EQ(two.triangleIds, img.triangleIds);
}

TEST(RayCaster, SeesTheGroundAndOccludingObstaclesOnly) {
  Scene s = boxScene();
  ObstacleBox wall{Eigen::AlignedBox3d(Eigen::Vector3d(1.5, -2, 0), Eigen::Vector3d(1.7, 2, 3)),
                   true, "w"};
  s.obstacles.push_back(wall);
  const RayCaster occluded(s);
  const Eigen::Vector3d o(3.37, -0.03, 0.93), d(-1, 0, 0);
  EXPECT_EQ(occluded.cast(o, d).triangleId, kObstacleHit);
  EXPECT_NEAR(occluded.cast(o, d).distance, 3.37 - 1.7, 1e-9);
  s.obstacles[0].occludesView = false;
  const RayCaster open(s);
  EXPECT_GE(open.cast(o, d).triangleId, 0);
  const RayHit g = open.cast(Eigen::Vector3d(5, 5, 2), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(g.triangleId, kGroundHit);
  EXPECT_NEAR(g.distance, 2.0, 1e-12);
}

TEST(Stereo, DisparityQuantisationNoiseAndRange) {
  const Scene s = boxScene();
  StereoCamera cam = StereoCamera::hrp2Default();
  EXPECT_NEAR(cam.intrinsics.horizontalFovDeg(), 25.0, 1e-9);
  EXPECT_EQ(cam.intrinsics.width, 320);
  cam.intrinsics = cam.intrinsics.scaled(64, 48);
  const StereoSensor sensor(s, cam);
  const CameraPose pose(Eigen::Vector3d(3.37, -0.03, 0.93), Eigen::Vector3d(0, 0, M_PI));
  const DisparityMap d = sensor.disparity(pose, 1);
  const double fb = cam.focalBaseline();
  const double centre = d.disparity[24 * 64 + 32];
  EXPECT_NEAR(centre, fb / 3.0, 0.5 * cam.disparityStep + 1e-12);
  EXPECT_NEAR(std::fmod(centre, cam.disparityStep), 0.0, 1e-9);
  // Noise is seeded: same seed, same map; another seed, another map.
  cam.noiseSigma = 0.3;
  const StereoSensor noisy(s, cam);
  EXPECT_TRUE(sameValues(noisy.disparity(pose, 7).disparity, noisy.disparity(pose, 7).disparity));
  EXPECT_FALSE(sameValues(noisy.disparity(pose, 7).disparity, noisy.disparity(pose, 8).disparity));
  // Too close → NaN (no measurement); beyond maxRange → 0 (free ray).
  cam.noiseSigma = 0.0;
  cam.maxRange = 2.5;
  const StereoSensor shortRange(s, cam);
  const DisparityMap far = shortRange.disparity(pose, 0);
  EXPECT_EQ(far.validCount(), 0);
  const PointCloud pc = shortRange.capture(pose, 0);
  EXPECT_EQ(pc.size(), 0);
  EXPECT_GT(pc.freeRayEnds.rows(), 0);
  cam.maxRange = 10.0;
  cam.minRange = 3.5;
  const DisparityMap near = StereoSensor(s, cam).disparity(pose, 0);
  EXPECT_TRUE(std::isnan(near.disparity[24 * 64 + 32]));
}

TEST(Stereo, PointCloudLiesOnTheSurfaceWithCameraFacingNormals) {
  const Scene s = boxScene();
  StereoCamera cam = StereoCamera::hrp2Default();
  cam.intrinsics = cam.intrinsics.scaled(80, 60);
  cam.disparityStep = 0.0;  // exact
  const StereoSensor sensor(s, cam);
  const CameraPose pose(Eigen::Vector3d(3.37, -0.03, 0.93), Eigen::Vector3d(0, 0, M_PI));
  const PointCloud pc = sensor.capture(pose);
  ASSERT_GT(pc.size(), 100);
  for (int n = 0; n < pc.size(); ++n) {
    if (pc.triangleIds[n] < 0) continue;
    EXPECT_NEAR(pc.points(n, 0), 0.37, 1e-9);
    EXPECT_NEAR(pc.normals(n, 0), 1.0, 1e-12);
  }
  EXPECT_EQ(pc.size() + pc.freeRayEnds.rows(), 80 * 60 - 0);
  for (Eigen::Index n = 0; n < pc.freeRayEnds.rows(); ++n) {
    const Eigen::Vector3d head =
        pose.rotation().transpose() * (pc.freeRayEnds.row(n).transpose() - pose.position());
    EXPECT_NEAR(head.x(), cam.maxRange, 1e-9);
  }
  EXPECT_THROW(toPointCloud(DisparityMap{}, pose, cam), std::invalid_argument);
}
