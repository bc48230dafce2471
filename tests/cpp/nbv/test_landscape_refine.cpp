// refineLandscape(): Fig. 3's pair with shared starts is monotone (f_e after ≥ before at every
// position, exactly), and a stored orientation is the pose its f_e was evaluated at.
#include <gtest/gtest.h>

#include <cmath>

#include "humanoid_nbv/nbv/landscape.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "window_scene.h"

namespace hnbv {
namespace {

std::unique_ptr<VisibilityCounter> raycastCounter(const testing::WindowScene& scene) {
  const RenderOptions o = RenderOptions::ofSize(scene.intrinsics.width, scene.intrinsics.height);
  return makeVisibilityCounter("raycast", scene.snapshot, scene.landmarks, scene.intrinsics, o);
}

CameraPose storedPose(const Landscape& l, std::size_t i) {
  const std::size_t nx = l.xs.size();
  return CameraPose({l.xs[i % nx], l.ys[i / nx], l.height}, {l.roll[i], l.pitch[i], l.yaw[i]});
}

TEST(Landscape, SharedStartsMakeTheForbiddenPosePairMonotone) {
  testing::WindowScene scene;
  DistanceField field(scene.snapshot);
  auto counter = raycastCounter(scene);
  NbvParameters p;
  p.nlmMin = 1.0;
  p.maxRestarts = 1;
  p.maxEvaluationsPerRun = 40;
  p.delta = 2.0;
  LandscapeOptions o;
  o.lookAt = {1.4, 0.0, 1.3};
  const std::vector<double> xs = {-4.0, -3.0, -2.0}, ys = {-1.0, 0.0, 1.0};
  EvaluationFunction plain(*counter, field, scene.landmarks, {}, p);
  const Landscape before = computeLandscape(plain, xs, ys, 1.3, p, o);
  for (std::size_t i = 0; i < before.fE.size(); ++i)  // stored pose ↔ stored value, exactly
    EXPECT_EQ(plain.evaluate(storedPose(before, i)).fE, before.fE[i]) << i;

  // The forbidden pose: the one found in front of the window (x = -3, y = 0).
  EvaluationFunction forbidden(*counter, field, scene.landmarks, {storedPose(before, 4)}, p);
  const Landscape after = computeLandscape(forbidden, xs, ys, 1.3, p, o);
  EXPECT_GT(after.fE[4], before.fE[4]);
  const Landscape after2 = refineLandscape(forbidden, after, before, p);
  const Landscape before2 = refineLandscape(plain, before, after2, p);
  EXPECT_EQ(after2.begin, 0);
  EXPECT_EQ(after2.end, 9);
  for (std::size_t i = 0; i < before.fE.size(); ++i) {
    EXPECT_LE(after2.fE[i], after.fE[i]) << i;  // a position only ever improves
    EXPECT_LE(before2.fE[i], before.fE[i]) << i;
    EXPECT_LE(before2.fE[i], after2.fE[i]) << i;  // the monotonicity of Fig. 3, tolerance 0
    EXPECT_EQ(forbidden.evaluate(storedPose(after2, i)).fE, after2.fE[i]) << i;
    EXPECT_EQ(plain.evaluate(storedPose(before2, i)).fE, before2.fE[i]) << i;
    EXPECT_GE(after2.evaluations[i], after.evaluations[i]);
  }
  // A range refines only that range; seeds equal to the landscape change nothing.
  const Landscape part = refineLandscape(plain, before, after2, p, 3, 6);
  EXPECT_EQ(part.begin, 3);
  EXPECT_EQ(part.end, 6);
  const Landscape same = refineLandscape(plain, before, before, p);
  EXPECT_EQ(same.fE, before.fE);
  EXPECT_EQ(same.totalEvaluations, 0);
  // Errors: other axes, a range outside the landscape, random sampling.
  const Landscape other = computeLandscape(plain, {-4.0}, ys, 1.3, p, o);
  EXPECT_THROW(refineLandscape(plain, before, other, p), std::invalid_argument);
  EXPECT_THROW(refineLandscape(plain, before, after, p, 4, 12), std::invalid_argument);
  EXPECT_THROW(refineLandscape(plain, part, after, p, 0, 9), std::invalid_argument);
  NbvParameters random = p;
  random.method = NbvMethod::RandomSampling;
  EXPECT_THROW(refineLandscape(plain, before, after, random), std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
