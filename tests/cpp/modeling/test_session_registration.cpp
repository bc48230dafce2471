// The modeling loop with odometry drift and landmark registration (issue 17) on the small scene:
// off by default (the records of a session built without the options); with drift and no
// measurement noise the registered pose is the true pose to 1e-9; with noise the run is
// deterministic for a seed, and the map is carved at the believed pose without registration.
#include <gtest/gtest.h>

#include <iostream>

#include "humanoid_nbv/modeling/session.h"
#include "humanoid_nbv/registration/odometry.h"

using namespace hnbv;

namespace {

struct Small {
  Scene scene = builtinScene("small");
  RobotModel robot = RobotModel::hrp2Default();
  StereoCamera camera = StereoCamera::hrp2Default();
  NbvParameters nbv;
  PostureOptions posture;
  ModelingOptions options;
  Small() {
    camera.intrinsics = camera.intrinsics.scaled(160, 120);
    options.backend = "raycast";
    options.renderWidth = 40;
    options.renderHeight = 30;
    options.maxViews = 3;
    options.minExpectedGain = 1.0;
    options.landmarksPerView = 30;
    options.ringStarts = 0;
    options.framingStarts = 0;
    nbv.dMin = 0.5;
    nbv.maxRestarts = 0;
    nbv.maxEvaluationsPerRun = 20;
    posture.timeLimit = 10.0;
  }
  std::vector<ViewRecord> run(const RegistrationOptions& r) const {
    ModelingSession s(scene, robot, camera, nbv, posture, options, r);
    return s.run();
  }
};

/// A strong drift (so that every view is visibly off) without head noise.
RegistrationOptions strongDrift() {
  RegistrationOptions r;
  r.drift = true;
  r.driftPositionPerMetre = 0.1;
  r.driftYawPerRadian = 0.1;
  r.driftYawPerMetre = 0.05;
  return r;
}

}  // namespace

TEST(SessionRegistration, OffByDefaultChangesNothing) {
  const Small fx;
  ModelingSession plain(fx.scene, fx.robot, fx.camera, fx.nbv, fx.posture, fx.options);
  const std::vector<ViewRecord> a = plain.run();
  const std::vector<ViewRecord> b = fx.run(RegistrationOptions{});
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_FALSE(b[i].registration.active);
    EXPECT_EQ(a[i].achieved.vector(), b[i].achieved.vector());
    EXPECT_EQ(a[i].revealed, b[i].revealed);
    EXPECT_EQ(a[i].occupiedVoxels, b[i].occupiedVoxels);
  }
}

TEST(SessionRegistration, ZeroNoiseRegistrationRecoversTheTruePose) {
  const Small fx;
  RegistrationOptions r = strongDrift();
  r.headPositionSigma = r.headAngleSigma = 0.0;
  r.disparitySigma = r.pixelSigma = 0.0;
  r.falseMatchFraction = 0.0;
  r.registerViews = true;
  r.inlierThreshold = 1e-6;
  r.minInliers = 3;  // the small scene's second view sees few of the first view's landmarks
  const std::vector<ViewRecord> recs = fx.run(r);
  ASSERT_GE(recs.size(), 3u);
  int registered = 0;
  for (const ViewRecord& v : recs) {
    ASSERT_TRUE(v.registration.active);
    if (v.index == 0) {
      EXPECT_FALSE(v.registration.attempted);
      continue;
    }
    EXPECT_TRUE(v.registration.attempted);
    EXPECT_GT(v.registration.believedPositionError, 1e-4) << v.index;  // drifted
    ASSERT_TRUE(v.registration.success) << v.index << ": " << v.registration.reason;
    ++registered;
    EXPECT_LT(v.registration.positionError, 1e-9) << v.index;
    EXPECT_LT(v.registration.angleError, 1e-9) << v.index;
    EXPECT_EQ(v.registration.inliers, v.registration.matches);
    EXPECT_LT(v.registration.residual, 1e-9);
  }
  EXPECT_GE(registered, 2);
}

TEST(SessionRegistration, DriftWithRegistrationIsDeterministic) {
  const Small fx;
  RegistrationOptions r = strongDrift();
  r.registerViews = true;
  const std::vector<ViewRecord> a = fx.run(r), b = fx.run(r);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].registration.truePose.vector(), b[i].registration.truePose.vector());
    EXPECT_EQ(a[i].registration.correctedPose.vector(), b[i].registration.correctedPose.vector());
    EXPECT_EQ(a[i].registration.inliers, b[i].registration.inliers);
    EXPECT_EQ(a[i].occupiedVoxels, b[i].occupiedVoxels);
  }
  // Without registration the view is carved at the believed pose: its error is the drift's.
  RegistrationOptions off = strongDrift();
  const std::vector<ViewRecord> c = fx.run(off);
  for (const ViewRecord& v : c) {
    EXPECT_FALSE(v.registration.attempted);
    EXPECT_EQ(v.registration.correctedPose.vector(), v.registration.believedPose.vector());
    EXPECT_DOUBLE_EQ(v.registration.positionError, v.registration.believedPositionError);
  }
  // A registration succeeds with enough inliers, all within the threshold. (Whether it ends
  // closer to the truth than the belief depends on the landmarks' spread: on this 1 m object a
  // few centimetres of noise tilt the fit by degrees, metres away; BENCHMARKS.md
  // "Registration" measures it on the house and the sculpture.)
  int attempted = 0;
  for (const ViewRecord& v : a) {
    if (!v.registration.attempted) continue;
    ++attempted;
    EXPECT_EQ(v.registration.candidates,
              a[0].landmarksPicked + (v.index > 1 ? a[1].landmarksPicked : 0));
    if (v.registration.success) {
      EXPECT_GE(v.registration.inliers, r.minInliers);
      EXPECT_LE(v.registration.residual, r.inlierThreshold);
      EXPECT_NE(v.registration.correctedPose.vector(), v.registration.believedPose.vector());
    } else {
      EXPECT_EQ(v.registration.correctedPose.vector(), v.registration.believedPose.vector());
    }
  }
  EXPECT_EQ(attempted, int(a.size()) - 1);
}

TEST(SessionRegistration, BadOptionsAreRejected) {
  const Small fx;
  RegistrationOptions r;
  r.minInliers = 2;
  EXPECT_THROW(fx.run(r), std::invalid_argument);
  r = RegistrationOptions{};
  r.falseMatchFraction = 1.5;
  try {
    fx.run(r);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("registration.false_match_fraction"), std::string::npos)
        << e.what();
  }
}

TEST(SessionRegistration, FeaturePathWithoutDriftKeepsTheTruePose) {
  // The feature path (textured stereo renders, ORB, triangulation, descriptor matching) with
  // registration on and no drift: every registered view lands within 0.2 m and 0.05 rad of its
  // true pose — the triangulation's error (a centimetre at a few metres) over the small object's
  // 0.6–0.8 m tilts the fit by a degree or two, metres from it — and the run repeats bit for bit.
  Small fx;
  fx.camera = StereoCamera::hrp2Default();  // 320×240: enough pixels for the features
  RegistrationOptions r;
  r.registerViews = true;
  r.landmarks = LandmarkSource::Features;
  std::vector<ViewRecord> a;
  try {
    a = fx.run(r);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "no GL: " << e.what();
  }
  const std::vector<ViewRecord> b = fx.run(r);
  ASSERT_EQ(a.size(), b.size());
  int registered = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const RegistrationRecord& g = a[i].registration;
    ASSERT_TRUE(g.active);
    EXPECT_GT(g.keypoints, 50) << i;
    EXPECT_GT(g.stereoFeatures, 20) << i;
    EXPECT_GT(a[i].seconds.registration, 0.0);
    EXPECT_EQ(g.truePose.vector(), g.believedPose.vector());  // no drift
    EXPECT_EQ(g.correctedPose.vector(), b[i].registration.correctedPose.vector());
    EXPECT_EQ(g.matches, b[i].registration.matches);
    EXPECT_EQ(a[i].occupiedVoxels, b[i].occupiedVoxels);
    if (!g.attempted) continue;
    EXPECT_GT(g.mapFeatures, 0) << i;
    if (!g.success) continue;
    ++registered;
    std::cout << "view " << i << ": " << g.matches << " matches, " << g.inliers << " inliers, "
              << g.positionError << " m, " << g.angleError << " rad\n";
    EXPECT_LT(g.positionError, 0.2) << i;
    EXPECT_LT(g.angleError, 0.05) << i;
  }
  EXPECT_GE(registered, 1);
}
