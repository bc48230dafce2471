// The modeling loop on the small scene (exact ray-cast visibility, small render): the loop's
// invariants, determinism for a seed, and resuming from a saved .ot checkpoint.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "humanoid_nbv/modeling/session.h"
#include "humanoid_nbv/modeling/view_planner.h"

using namespace hnbv;

namespace {

struct Fixture {
  Scene scene = builtinScene("small");
  RobotModel robot = RobotModel::hrp2Default();
  StereoCamera camera = StereoCamera::hrp2Default();
  NbvParameters nbv;
  PostureOptions posture;
  ModelingOptions options;
  Fixture() {
    camera.intrinsics = camera.intrinsics.scaled(160, 120);
    options.backend = "raycast";
    options.renderWidth = 40;
    options.renderHeight = 30;
    options.maxViews = 3;
    options.coverageTarget = 1.0;
    options.minExpectedGain = 1.0;
    options.landmarksPerView = 5;
    options.ringStarts = 0;  // the local pattern only: a quick loop
    options.framingStarts = 0;
    nbv.dMin = 0.5;
    nbv.maxRestarts = 1;
    nbv.maxEvaluationsPerRun = 60;
    // The landmark reward, δ and start pattern this loop's figures were set with: η 0.01, δ 5,
    // the current pose and ±3 m along the yaw frame's x and y.
    nbv.eta = 0.01;
    nbv.delta = 5.0;
    nbv.startOffsets.clear();
    for (const auto& o : {std::pair{0.0, 0.0}, {3.0, 0.0}, {-3.0, 0.0}, {0.0, 3.0}, {0.0, -3.0}}) {
      Vector6d v = Vector6d::Zero();
      v[0] = o.first;
      v[1] = o.second;
      nbv.startOffsets.push_back(v);
    }
    posture.timeLimit = 10.0;  // never the binding limit: determinism
  }
  ModelingSession make() const {
    return ModelingSession(scene, robot, camera, nbv, posture, options);
  }
};

}  // namespace

TEST(ModelingSession, LoopInvariantsOnTheSmallScene) {
  Fixture fx;
  ModelingSession s = fx.make();
  const CameraPose first = s.state().nextPose;
  // The default first pose: in front (-y) of the object, looking along +y. The half-sitting
  // camera's axis (1.39 m, level) passes over the small object (1.03 m high), so the session
  // looks at the object's centre from the same place, its height clamped to the fitted z_max.
  EXPECT_LT(first.position().y(), fx.scene.objectBounds().min().y());
  EXPECT_NEAR(wrapAngle(first.yaw() - M_PI / 2), 0.0, 2e-3);  // within the 0.1° tolerance
  EXPECT_LE(first.position().z(), fx.robot.cameraPose(fx.robot.halfSitting()).position().z());
  const Eigen::Vector3d toCentre =
      (fx.scene.objectBounds().center() - first.position()).normalized();
  const double halfFov =
      0.5 * fx.camera.intrinsics.verticalFovDeg() * M_PI / 180.0;  // the smaller one
  EXPECT_LT(std::acos(toCentre.dot(first.viewDirection())), halfFov + 1e-3);

  std::vector<ViewRecord> records = s.run();
  ASSERT_FALSE(records.empty());
  ASSERT_LE(records.size(), 3u);
  EXPECT_TRUE(s.finished());
  EXPECT_EQ(records.back().stopReason, s.stopReason());
  double lastCoverage = -1;
  // The grid starts all unknown; a voxel made known never becomes unknown again.
  const Eigen::Vector3i dims = s.grid().dims();
  std::int64_t unknownBefore = static_cast<std::int64_t>(dims.x()) * dims.y() * dims.z();
  for (std::size_t v = 0; v < records.size(); ++v) {
    const ViewRecord& r = records[v];
    EXPECT_EQ(r.index, static_cast<int>(v));
    // The view is sensed from the forward kinematics of its posture, not the desired pose.
    const CameraPose fk = fx.robot.cameraPose(r.q);
    EXPECT_LT((fk.position() - r.achieved.position()).norm(), 1e-9);
    EXPECT_GE(r.coverageAll, lastCoverage);  // occupied is final: coverage never drops
    lastCoverage = r.coverageAll;
    EXPECT_EQ(r.revealed, unknownBefore - r.unknownLeft) << "view " << v;
    unknownBefore = r.unknownLeft;
    if (v > 0) {
      EXPECT_GE(r.predictedUnknown, 0);
    }
    if (v + 1 < records.size()) {
      ASSERT_FALSE(r.attempts.empty());
      EXPECT_TRUE(r.attempts.back().success());
      // The next view's desired pose is this view's successful NBV.
      EXPECT_LT((records[v + 1].desired.position() - r.attempts.back().desired.position()).norm(),
                1e-12);
    }
  }
  EXPECT_GT(records.front().revealed, 0);
  EXPECT_GT(records.back().coverageAll, 0.2);
}

TEST(ModelingSession, SameSeedSameRunAndResumeFromCheckpoint) {
  Fixture fx;
  ModelingSession a = fx.make();
  const auto ra = a.run();

  ModelingSession b = fx.make();
  ViewRecord first = b.step();
  ASSERT_FALSE(b.finished());
  // The process id in the name: test suites of other checkouts may run beside this one.
  const std::string path =
      ::testing::TempDir() + "hnbv_modeling_checkpoint_" + std::to_string(::getpid()) + ".ot";
  b.grid().save(path);
  const SessionState state = b.state();

  ModelingSession c = fx.make();
  c.restore(OccupancyGrid::load(path, b.grid().region()), state);
  std::vector<ViewRecord> rc = {first};
  const auto rest = c.run();
  rc.insert(rc.end(), rest.begin(), rest.end());
  std::remove(path.c_str());

  ASSERT_EQ(ra.size(), rc.size());
  for (std::size_t v = 0; v < ra.size(); ++v) {
    EXPECT_EQ(ra[v].achieved.vector(), rc[v].achieved.vector()) << "view " << v;
    EXPECT_EQ(ra[v].revealed, rc[v].revealed) << "view " << v;
    EXPECT_EQ(ra[v].unknownLeft, rc[v].unknownLeft) << "view " << v;
  }
  EXPECT_EQ(a.grid().snapshot().states(), c.grid().snapshot().states());
  EXPECT_EQ(a.stopReason(), c.stopReason());
}

TEST(ModelingSession, LandmarkThresholdsAreInTheRenderPixels) {
  // pmin_i (eq. 7) must be in the pixels pv_i is counted in: the visibility render's. The same
  // first view at 40×30 and at 80×60 picks the same landmarks with 4× the pixels at 80×60.
  Fixture fx;
  fx.options.maxViews = 1;
  ModelingSession small = fx.make();
  small.step();
  fx.options.renderWidth = 80;
  fx.options.renderHeight = 60;
  ModelingSession large = fx.make();
  large.step();
  const auto& a = small.state().landmarks;
  const auto& b = large.state().landmarks;
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  int compared = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].voxel, b[i].voxel);
    if (a[i].minPixels > 1.0) {  // not clamped to the 1-pixel floor
      EXPECT_NEAR(b[i].minPixels / a[i].minPixels, 4.0, 1e-9);
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
  // The render has 1/16 of the 160×120 sensor's pixels: so has pmin (the sensor's fx would
  // give 16× the threshold).
  const CameraIntrinsics render = small.renderOptions().renderIntrinsics(fx.camera.intrinsics);
  EXPECT_EQ(render.width, 40);
  EXPECT_NEAR(render.fx * 4, fx.camera.intrinsics.fx, 1e-9);
}

TEST(ModelingSession, BadOptionsAreRejected) {
  Fixture fx;
  fx.options.maxViews = 0;
  EXPECT_THROW(fx.make(), std::invalid_argument);
  fx.options.maxViews = 2;
  fx.options.backend = "nope";
  EXPECT_THROW(fx.make(), std::invalid_argument);
  fx.options.backend = "raycast";
  fx.options.coverageTarget = 1.5;
  EXPECT_THROW(fx.make(), std::invalid_argument);
}

TEST(ModelingSession, InnerRingStartsLieInsideTheFootprintLookingAtTheCentre) {
  Fixture fx;
  fx.options.innerRingScale = 0.5;
  const std::size_t base =
      fx.make().viewParameters(fx.make().state().nextPose, 0).startOffsets.size();
  fx.options.innerRingStarts = 4;
  const ModelingSession s = fx.make();
  const CameraPose current = s.state().nextPose;
  const NbvParameters p = s.viewParameters(current, 0);
  ASSERT_EQ(p.startOffsets.size(), base + 4);
  const std::vector<CameraPose> starts = startingPoses(current, p);
  ASSERT_EQ(starts.size(), p.startOffsets.size());
  const Eigen::AlignedBox3d b = fx.scene.objectBounds();
  const Eigen::Vector2d centre = 0.5 * (b.min().head<2>() + b.max().head<2>());
  const Eigen::Vector2d half = 0.5 * (b.max().head<2>() - b.min().head<2>());
  for (int i = 0; i < 4; ++i) {
    const CameraPose& c = starts[base + i];
    const double azimuth = M_PI / 2 * i;
    const Eigen::Vector2d expected =
        centre + 0.5 * Eigen::Vector2d(half.x() * std::cos(azimuth), half.y() * std::sin(azimuth));
    EXPECT_NEAR((c.position().head<2>() - expected).norm(), 0.0, 1e-9) << i;
    EXPECT_NEAR(c.position().z(), current.position().z(), 1e-9);
    EXPECT_NEAR(wrapAngle(c.yaw() - (azimuth + M_PI)), 0.0, 1e-9) << i;
    EXPECT_NEAR(c.pitch(), 0.0, 1e-9);
    EXPECT_NEAR(c.roll(), 0.0, 1e-9);
  }
  fx.options.innerRingScale = 1.0;
  EXPECT_THROW(fx.make(), std::invalid_argument);
}

TEST(ModelingSession, FramingStartsAreTheBaselinesCandidateViews) {
  Fixture fx;
  const std::size_t base =
      fx.make().viewParameters(fx.make().state().nextPose, 0).startOffsets.size();
  fx.options.framingStarts = 5;
  const ModelingSession s = fx.make();
  const CameraPose current = s.state().nextPose;
  const NbvParameters p = s.viewParameters(current, 0);
  ASSERT_EQ(p.startOffsets.size(), base + 5);
  const std::vector<CameraPose> starts = startingPoses(current, p);
  // The ring2 sequence of the session's own (height-fitted) NBV ranges, height and pitch kept.
  const std::vector<CameraPose> ring2 =
      ring2Poses(fx.scene, fx.camera, s.nbvParameters(), fx.options.ringViews, 5);
  for (int i = 0; i < 5; ++i) {
    const CameraPose& c = starts[base + i];
    EXPECT_LT((c.position() - ring2[i].position()).norm(), 1e-9) << i;
    EXPECT_NEAR(c.pitch(), ring2[i].pitch(), 1e-12) << i;
    EXPECT_NEAR(wrapAngle(c.yaw() - ring2[i].yaw()), 0.0, 1e-12) << i;
    EXPECT_NEAR(c.roll(), 0.0, 1e-12);
  }
  // Alternating heights: z_min then z_max.
  EXPECT_NEAR(starts[base].position().z(), s.nbvParameters().zMin, 1e-9);
  EXPECT_NEAR(starts[base + 1].position().z(), s.nbvParameters().zMax, 1e-9);
}

TEST(ModelingSession, CoverageTargetStopsOnlyWhenAskedAndEmptyViewsBecomeForbidden) {
  Fixture fx;
  fx.options.coverageTarget = 0.01;  // reached by the first view
  fx.options.maxViews = 2;
  ModelingSession robotStop = fx.make();
  const ViewRecord first = robotStop.step();
  EXPECT_GE(first.coverageObservable, 0.01);
  EXPECT_FALSE(robotStop.finished());  // the truth is an evaluation, not the robot's stop
  fx.options.stopAtCoverageTarget = true;
  ModelingSession experiment = fx.make();
  experiment.step();
  EXPECT_TRUE(experiment.finished());
  EXPECT_EQ(experiment.stopReason(), StopReason::CoverageTarget);

  // The same view again reveals nothing: its desired pose joins the forbidden poses.
  fx.options.stopAtCoverageTarget = false;
  fx.options.maxViews = 3;
  ModelingSession s = fx.make();
  const SessionState start = s.state();
  s.step();
  SessionState again = s.state();
  const std::size_t forbiddenBefore = again.forbidden.size();
  again.nextDesired = start.nextDesired;
  again.nextPose = start.nextPose;
  again.nextQ = start.nextQ;
  s.restore(s.gridCopy(), again);
  const ViewRecord repeat = s.step();
  EXPECT_LT(repeat.revealed, fx.options.minExpectedGain);
  ASSERT_GE(s.state().forbidden.size(), forbiddenBefore + 1);
  EXPECT_LT((s.state().forbidden[forbiddenBefore].position() - start.nextDesired.position()).norm(),
            1e-12);
  fx.options.forbidEmptyViews = false;
  ModelingSession off = fx.make();
  off.step();
  off.restore(off.gridCopy(), again);
  off.step();
  for (const CameraPose& f : off.state().forbidden)
    EXPECT_GT((f.position() - start.nextDesired.position()).norm(), 1e-9);
}

TEST(ViewSeed, DependsOnEveryInput) {
  EXPECT_EQ(viewSeed(1, 2, 3), viewSeed(1, 2, 3));
  EXPECT_NE(viewSeed(1, 2, 3), viewSeed(2, 2, 3));
  EXPECT_NE(viewSeed(1, 2, 3), viewSeed(1, 3, 3));
  EXPECT_NE(viewSeed(1, 2, 3), viewSeed(1, 2, 4));
}
