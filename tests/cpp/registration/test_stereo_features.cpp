// The registration stage's feature path (issue 17) on a textured built-in scene: ORB (and SIFT)
// find features in the textured stereo renders, match them left/right and triangulate them onto
// the ray caster's surface; the features of a second view match the first view's by descriptor
// and RANSAC + Umeyama recovers the second view's pose from them; the descriptor matcher's ratio
// and one-to-one rules; bad options are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "humanoid_nbv/registration/odometry.h"
#include "humanoid_nbv/registration/registration_options.h"
#include "humanoid_nbv/registration/rigid_ransac.h"
#include "humanoid_nbv/registration/stereo_features.h"
#include "humanoid_nbv/registration/view_registration.h"
#include "humanoid_nbv/sensor/ray_caster.h"

namespace hnbv {
namespace {

CameraPose frontView() { return CameraPose(Eigen::Vector3d(0.2, -5.0, 1.6), {0.0, 0.0, kPi / 2}); }
/// 0.4 m to the side and 0.3 m closer, turned by 4° and tilted by 2°.
CameraPose secondView() {
  return CameraPose(Eigen::Vector3d(-0.2, -4.7, 1.7), {0.0, 0.035, kPi / 2 + 0.07});
}

struct Fixture {
  Scene scene = builtinScene("sculpture");
  StereoCamera camera = StereoCamera::hrp2Default();
  RayCaster caster{scene};
  std::unique_ptr<TexturedStereoRenderer> renderer;
  Fixture() {
    try {
      renderer = std::make_unique<TexturedStereoRenderer>(scene, camera.intrinsics,
                                                          SurfaceTexture{}, defaultGLBackend());
    } catch (const std::runtime_error& e) {
      std::cout << "[ skipped ] no GL: " << e.what() << "\n";
    }
  }
  StereoFeatures features(const CameraPose& pose, FeatureDetector d = FeatureDetector::ORB) {
    StereoFeatureOptions o;
    o.detector = d;
    return detectStereoFeatures(renderer->renderStereo(pose, camera.baseline), camera, o);
  }
};

/// |Z_feature − Z_ray| per feature: the depth error against the ray caster's depth at the
/// feature's pixel (NaN where that pixel's ray misses the object).
std::vector<double> depthErrors(const Fixture& fx, const StereoFeatures& f,
                                const CameraPose& pose) {
  const DepthImage depth = fx.caster.render(pose, fx.camera.intrinsics);
  std::vector<double> out;
  for (int i = 0; i < f.size(); ++i) {
    const int u = int(f.pixels(0, i)), v = int(f.pixels(1, i));
    out.push_back(depth.idAt(u, v) >= 0 ? std::abs(f.points(0, i) - depth.at(u, v)) : std::nan(""));
  }
  return out;
}

TEST(StereoFeatures, FoundAndTriangulatedOnTheTexturedSculpture) {
  Fixture fx;
  if (!fx.renderer) GTEST_SKIP() << "no GL";
  for (FeatureDetector d : {FeatureDetector::ORB, FeatureDetector::SIFT}) {
    const StereoFeatures f = fx.features(frontView(), d);
    std::cout << toString(d) << ": " << f.leftKeypoints << " / " << f.rightKeypoints
              << " keypoints, " << f.size() << " stereo features\n";
    EXPECT_GT(f.leftKeypoints, 300) << toString(d);
    EXPECT_GT(f.size(), 100) << toString(d);
    EXPECT_EQ(f.descriptorBytes, d == FeatureDetector::ORB ? 32 : 128);
    EXPECT_EQ(f.descriptors.size(), std::size_t(f.size()) * std::size_t(f.descriptorBytes));
    // On the object, at the ray caster's depth: at 4–6 m a disparity error of 0.25 px is
    // 7–10 cm of depth (Z²/(f·b)·δd), so most features lie within 0.1 m, and the median far
    // closer (measured: 0.8 cm for ORB, 0.9 cm for SIFT).
    std::vector<double> errors = depthErrors(fx, f, frontView());
    const int onObject =
        int(std::count_if(errors.begin(), errors.end(), [](double e) { return !std::isnan(e); }));
    EXPECT_GT(onObject, int(0.8 * f.size())) << toString(d);
    errors.erase(
        std::remove_if(errors.begin(), errors.end(), [](double e) { return std::isnan(e); }),
        errors.end());
    std::sort(errors.begin(), errors.end());
    const double median = errors[errors.size() / 2];
    const double within =
        double(std::count_if(errors.begin(), errors.end(), [](double e) { return e < 0.1; })) /
        double(errors.size());
    std::cout << "  depth error: median " << median << " m, " << within << " within 0.1 m\n";
    EXPECT_LT(median, 0.02) << toString(d);
    EXPECT_GT(within, 0.8) << toString(d);
  }
}

TEST(StereoFeatures, SecondViewMatchesTheFirstAndRecoversItsPose) {
  Fixture fx;
  if (!fx.renderer) GTEST_SKIP() << "no GL";
  const StereoFeatures a = fx.features(frontView()), b = fx.features(secondView());
  // The first view's features in the world (its pose is the map's frame here).
  const Eigen::Isometry3d A = frontView().isometry(), B = secondView().isometry();
  const std::vector<DescriptorMatch> m =
      matchDescriptors(FeatureDetector::ORB, b.descriptors, a.descriptors, 32, 0.8);
  Eigen::Matrix3Xd src(3, Eigen::Index(m.size())), dst(3, Eigen::Index(m.size()));
  int right = 0;
  for (std::size_t i = 0; i < m.size(); ++i) {
    src.col(Eigen::Index(i)) = b.points.col(m[i].query);
    dst.col(Eigen::Index(i)) = A * a.points.col(m[i].train);
    right += (B * b.points.col(m[i].query) - dst.col(Eigen::Index(i))).norm() < 0.1 ? 1 : 0;
  }
  std::cout << m.size() << " matches, " << right << " within 0.1 m of their mate\n";
  EXPECT_GT(int(m.size()), 40);
  EXPECT_GT(right, int(m.size()) / 2);
  RigidRansacOptions o;
  o.seed = 1;
  const RigidFit fit = ransacRigid(src, dst, o);
  ASSERT_TRUE(fit.success) << fit.reason;
  const CameraPose found = poseFromIsometry(fit.transform);
  std::cout << "pose error " << positionError(found, secondView()) << " m, "
            << angleError(found, secondView()) << " rad, " << fit.inliers << " inliers\n";
  // The matches cluster on the nearest pillar, 4.5 m away and 0.8 m wide: a centimetre of
  // triangulation error across it tilts the fit by about a degree, 8 cm at the camera (with the
  // ray caster's exact depths at the same pixels: 2 cm, 4 mrad). Measured: 0.079 m, 0.017 rad.
  EXPECT_LT(positionError(found, secondView()), 0.15);
  EXPECT_LT(angleError(found, secondView()), 0.03);
}

TEST(StereoFeatures, RegistrationWithoutDriftReturnsTheTruePose) {
  // registerViewFeatures on the state that keepLandmarkFeatures builds from the first view
  // (carved at its true pose: no drift): the second view's registered pose is its true pose
  // within 0.2 m and 0.04 rad (the triangulation's error at 4.5–5 m over one pillar, as above;
  // fewer matches than there: only the features near the landmarks are kept).
  Fixture fx;
  if (!fx.renderer) GTEST_SKIP() << "no GL";
  RegistrationOptions o;
  o.registerViews = true;
  o.landmarks = LandmarkSource::Features;
  o.landmarkFeatureRadius = 0.5;
  o.featuresPerLandmark = 50;
  RegistrationState s;
  const StereoFeatures a = fx.features(frontView());
  // Landmarks: a 3×3 grid of points on the sculpture seen from the first view.
  const DepthImage depth = fx.caster.render(frontView(), fx.camera.intrinsics);
  for (int v = 40; v < 240; v += 80)
    for (int u = 40; u < 320; u += 100) {
      if (depth.idAt(u, v) < 0) continue;
      LandmarkTrack t;
      t.id = int(s.tracks.size());
      t.mapPoint = t.truePoint =
          frontView().isometry() *
          (depth.at(u, v) * fx.camera.intrinsics.rayDirection(u + 0.5, v + 0.5));
      s.tracks.push_back(t);
    }
  ASSERT_GE(s.tracks.size(), 4u);
  const int kept = keepLandmarkFeatures(o, s, 0, a, frontView(), frontView());
  EXPECT_EQ(kept, int(s.features.size()));
  EXPECT_GT(kept, 60);
  for (const FeatureLandmark& f : s.features) {
    EXPECT_LE((f.mapPoint - s.tracks[std::size_t(f.track)].mapPoint).norm(), 0.5);
    EXPECT_EQ(f.descriptor.size(), 32u);
  }
  RegistrationRecord rec;
  const CameraPose truth = secondView();
  const CameraPose believed(truth.position() + Eigen::Vector3d(0.5, -0.3, 0), truth.angles());
  rec.correctedPose = believed;
  const CameraPose carved = registerViewFeatures(o, s, 1, truth, believed, fx.features(truth), 0.1,
                                                 RegistrationSeeds{}, rec);
  ASSERT_TRUE(rec.success) << rec.reason;
  EXPECT_EQ(rec.mapFeatures, kept);
  EXPECT_GE(rec.inliers, o.minInliers);
  EXPECT_LE(rec.falseInliers, rec.inliers / 10);
  std::cout << "registered: " << positionError(carved, truth) << " m, " << angleError(carved, truth)
            << " rad from the true pose\n";
  EXPECT_LT(positionError(carved, truth), 0.2);  // measured: 0.127 m, 0.0275 rad
  EXPECT_LT(angleError(carved, truth), 0.04);
  EXPECT_GT(positionError(believed, truth), 0.5);  // far closer than the belief
  EXPECT_GE(rec.inlierLandmarks, o.minInlierLandmarks);
  // The error left after it is the registration's.
  EXPECT_LT((Eigen::Matrix4d(s.odometryError) - Eigen::Matrix4d::Identity()).norm(), 0.2);

  // The same with the map's features of one landmark only: enough inliers, but on one landmark
  // (a patch a decimetre or two wide): refused, the believed pose kept.
  std::vector<int> perTrack(s.tracks.size(), 0);
  for (const FeatureLandmark& f : s.features) ++perTrack[std::size_t(f.track)];
  const int busiest = int(std::max_element(perTrack.begin(), perTrack.end()) - perTrack.begin());
  RegistrationState one;
  one.tracks = s.tracks;
  for (const FeatureLandmark& f : s.features)
    if (f.track == busiest) one.features.push_back(f);
  o.minInliers = 4;
  RegistrationRecord rec1;
  rec1.correctedPose = believed;
  const CameraPose unchanged = registerViewFeatures(o, one, 1, truth, believed, fx.features(truth),
                                                    0.1, RegistrationSeeds{}, rec1);
  ASSERT_GE(rec1.inliers, o.minInliers) << rec1.reason;
  EXPECT_FALSE(rec1.success);
  EXPECT_EQ(rec1.inlierLandmarks, 1);
  EXPECT_NE(rec1.reason.find("on 1 landmarks, fewer than min_inlier_landmarks 3"),
            std::string::npos)
      << rec1.reason;
  EXPECT_EQ(unchanged.vector(), believed.vector());
}

TEST(StereoFeatures, DescriptorMatchingKeepsDistinctNearestMatches) {
  // Three 32-byte ORB rows: train 0 all zeros, train 1 all ones, train 2 = 0x0F per byte.
  std::vector<std::uint8_t> train(96, 0);
  std::fill(train.begin() + 32, train.begin() + 64, 0xFF);
  std::fill(train.begin() + 64, train.end(), 0x0F);
  // Query 0: zeros with one bit set (nearest train 0: 1 bit, next 127); query 1: the same
  // (claims train 0 too, equally close: the first keeps it); query 2: 0x0F with 0x3F in byte 0
  // (train 2 at 2 bits, train 0 at 130: kept); query 3: 0x3F everywhere — 64 bits from train 2,
  // 64 from train 1: the ratio test drops it.
  std::vector<std::uint8_t> q(128, 0);
  q[0] = 1;
  q[32] = 1;
  std::fill(q.begin() + 64, q.begin() + 96, 0x0F);
  q[64] = 0x3F;
  std::fill(q.begin() + 96, q.end(), 0x3F);
  const std::vector<DescriptorMatch> m = matchDescriptors(FeatureDetector::ORB, q, train, 32, 0.8);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].query, 0);
  EXPECT_EQ(m[0].train, 0);
  EXPECT_EQ(m[0].distance, 1.0);
  EXPECT_EQ(m[1].query, 2);
  EXPECT_EQ(m[1].train, 2);
  EXPECT_EQ(m[1].distance, 2.0);
  EXPECT_DOUBLE_EQ(descriptorDistance(FeatureDetector::SIFT, q.data(), train.data() + 32, 2),
                   std::sqrt(254.0 * 254.0 + 255.0 * 255.0));
  EXPECT_THROW(matchDescriptors(FeatureDetector::ORB, q, train, 30, 0.8), std::invalid_argument);
}

TEST(StereoFeatures, BadOptionsAreRejectedWithTheirName) {
  RegistrationOptions o;
  const auto& table = RegistrationOptions::table();
  try {
    table.field("landmarks").set(o, OptionValue(std::string("sift")));
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("registration.landmarks 'sift' (choose synthetic, "
                                         "features)"),
              std::string::npos)
        << e.what();
  }
  table.field("landmarks").set(o, OptionValue(std::string("Features")));  // case-insensitive
  EXPECT_EQ(o.landmarks, LandmarkSource::Features);
  EXPECT_THROW(table.field("feature_detector").set(o, OptionValue(std::string("surf"))),
               std::invalid_argument);
  o.maxFeatures = 0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("registration.max_features"), std::string::npos)
        << e.what();
  }
  o = RegistrationOptions{};
  o.textureCell = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  StereoFeatureOptions f;
  f.matchRatio = 1.5;
  EXPECT_THROW(f.validate(), std::invalid_argument);
  Fixture fx;
  if (!fx.renderer) return;
  StereoImages wrong;
  wrong.left.width = wrong.right.width = 10;
  wrong.left.height = wrong.right.height = 10;
  wrong.left.pixels.assign(100, 0);
  wrong.right.pixels.assign(100, 0);
  EXPECT_THROW(detectStereoFeatures(wrong, fx.camera, StereoFeatureOptions{}),
               std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
