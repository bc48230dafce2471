// The NEWUOA search (§II-E) on a constructed grid whose best view is known.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "humanoid_nbv/nbv/landscape.h"
#include "humanoid_nbv/nbv/search.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "raymarch_counter.h"
#include "window_scene.h"

namespace hnbv {
namespace {

// The render stage's exact CPU ray cast at the scene's 32×24 (cross-checked against this
// stage's own ray march below).
std::unique_ptr<VisibilityCounter> raycast(const testing::WindowScene& scene,
                                           const std::vector<Landmark>& landmarks) {
  const RenderOptions o = RenderOptions::ofSize(scene.intrinsics.width, scene.intrinsics.height);
  return makeVisibilityCounter("raycast", scene.snapshot, landmarks, scene.intrinsics, o);
}

// The window scene seen by the ray-cast counter. Landmarks on (withLandmarks) or off:
// without them K_l is constant, so the best f_e is the best N_uv among feasible views.
struct Problem {
  testing::WindowScene scene;
  DistanceField field{scene.snapshot};
  std::vector<Landmark> landmarks;
  std::unique_ptr<VisibilityCounter> counterPtr;
  VisibilityCounter& counter;
  NbvParameters parameters;
  // The robot's last view: in front of the wall, off to the side, the window out of view.
  CameraPose current{{-3.0, 1.5, 1.3}, {0.0, 0.0, 0.0}};
  explicit Problem(bool withLandmarks = true)
      : landmarks(withLandmarks ? scene.landmarks : std::vector<Landmark>{}),
        counterPtr(raycast(scene, landmarks)),
        counter(*counterPtr) {
    parameters.nlmMin = 1.0;
    // The starting pattern is set for the object's size (§II-E: starting poses are chosen
    // manually): the default ring of ±3 m suits the 8 m house; this scene is 2.5 times smaller.
    for (Vector6d& o : parameters.startOffsets) o.head<2>() *= 0.5;
  }
};

// The best N_uv among 100,000 seeded uniform poses over the region in front of the wall with
// every constraint satisfied (roll 0, z and pitch in range, d ≥ d_min), on two threads.
std::int64_t denseBest(const testing::WindowScene& scene, const DistanceField& field,
                       const NbvParameters& p, CameraPose* bestPose) {
  std::int64_t best[2] = {0, 0};
  CameraPose poses[2];
  auto work = [&](int t) {
    auto counterPtr = raycast(scene, {});
    VisibilityCounter& counter = *counterPtr;
    std::mt19937_64 rng(1234 + t);
    std::uniform_real_distribution<double> x(-5.0, -0.7), y(-3.0, 3.0), z(p.zMin, p.zMax),
        pitch(p.pitchMin, p.pitchMax), yaw(-kPi / 2, kPi / 2);
    for (int n = 0; n < 50000;) {
      const Eigen::Vector3d c(x(rng), y(rng), z(rng));
      const CameraPose pose(c, {0.0, pitch(rng), yaw(rng)});
      if (field.distance(c) < p.dMin) continue;
      ++n;
      const std::int64_t v = counter.count(pose).unknownVoxels;
      if (v > best[t]) {
        best[t] = v;
        poses[t] = pose;
      }
    }
  };
  std::thread other(work, 1);
  work(0);
  other.join();
  const int w = best[1] > best[0] ? 1 : 0;
  if (bestPose) *bestPose = poses[w];
  return best[w];
}

TEST(Search, RenderRaycastAgreesWithThisStagesRayMarch) {
  testing::WindowScene scene;
  testing::RayMarchCounter march(scene.snapshot, scene.landmarks, scene.intrinsics);
  auto cast = raycast(scene, scene.landmarks);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> x(-5.0, -0.7), y(-3.0, 3.0), z(1.0, 1.6), pitch(-0.4, 0.8),
      yaw(-1.0, 1.0);
  int same = 0, seeing = 0;
  for (int n = 0; n < 200; ++n) {
    const CameraPose pose({x(rng), y(rng), z(rng)}, {0.0, pitch(rng), yaw(rng)});
    const VisibilityCounts a = march.count(pose), b = cast->count(pose);
    seeing += a.unknownVoxels > 0;
    same += a.unknownVoxels == b.unknownVoxels && a.unknownPixels == b.unknownPixels &&
            a.landmarkPixels == b.landmarkPixels;
  }
  EXPECT_GT(seeing, 20);
  EXPECT_GE(same, 196);  // pixel-centre ties on voxel edges may differ
}

TEST(Search, FindsNinetyPercentOfDenseBestWithFivePercentOfEvaluations) {
  Problem pr(/*withLandmarks=*/false);
  CameraPose densePose;
  const std::int64_t dense = denseBest(pr.scene, pr.field, pr.parameters, &densePose);
  ASSERT_GT(dense, 20) << "the constructed scene should show unknown voxels through the window";
  EvaluationFunction f(pr.counter, pr.field, {}, {}, pr.parameters);
  ASSERT_EQ(f.evaluate(pr.current).unknownVoxels, 0) << "the start should not see the window";
  const NbvSearchResult r = searchNextBestView(f, pr.current, pr.parameters);
  const TermBreakdown& b = r.breakdown;
  std::cout << "dense best N_uv " << dense << " at " << densePose.toString() << "\nsearch N_uv "
            << b.unknownVoxels << " at " << r.best.toString() << " in " << r.evaluations
            << " evaluations; " << r.stopReason << "\n";
  EXPECT_GE(b.unknownVoxels, 0.9 * dense);
  EXPECT_LE(r.evaluations, 5000);  // 5% of the dense sampling
  // A view the robot can take: the constraints hold (to within a few voxels' worth).
  EXPECT_LT(b.weightedCz + b.weightedThetaX + b.weightedThetaY + b.weightedD, 0.05 * dense);
  EXPECT_LT(b.pose.position().x(), 0.0);  // in front of the wall, looking through the window
  EXPECT_EQ(r.starts.size(), pr.parameters.startOffsets.size());
  EXPECT_EQ(r.nonFiniteEvaluations, 0);
  EXPECT_EQ(r.evaluations, f.evaluations() - 1);  // all but the check of the start above
  EXPECT_EQ(static_cast<std::int64_t>(r.history.size()) + 1, r.evaluations);
  for (const StartResult& s : r.starts) EXPECT_GE(s.runs, 1);
}

TEST(Search, ForbiddenPoseAtTheOptimumMovesTheResultAway) {
  Problem pr(/*withLandmarks=*/false);
  EvaluationFunction f(pr.counter, pr.field, {}, {}, pr.parameters);
  const NbvSearchResult first = searchNextBestView(f, pr.current, pr.parameters);
  ASSERT_GT(first.breakdown.unknownVoxels, 20);

  // δ = 5: the forbidden pose costs λf = 1000, far above any N_uv here; it decays by e per
  // 0.2 (m + rad).
  f.addForbidden(first.best);
  EXPECT_NEAR(f.evaluate(first.best).kF, 1.0, 1e-12);
  const NbvSearchResult moved = searchNextBestView(f, pr.current, pr.parameters);
  const double d = poseL1Distance(moved.best, first.best);
  std::cout << "moved by D = " << d << " to " << moved.best.toString() << " (N_uv "
            << moved.breakdown.unknownVoxels << ", K_f " << moved.breakdown.kF << ")\n";
  EXPECT_GT(d, 0.5);
  EXPECT_LT(moved.breakdown.weightedF, 5.0);
  EXPECT_GT(moved.breakdown.unknownVoxels, 0.5 * first.breakdown.unknownVoxels);

  // δ = 1e-4: K_f ≈ 1 − δ·D is nearly the same constant everywhere, so f_e is the initial
  // evaluation shifted by ≈ λf: the optimum stays where it was. (A new multi-start search may
  // still land elsewhere: on a piecewise-constant f_e any perturbation changes NEWUOA's path;
  // so the claim is checked on the function and by a local search from the optimum.)
  NbvParameters small = pr.parameters;
  small.delta = 1e-4;
  EvaluationFunction plain(pr.counter, pr.field, {}, {}, pr.parameters);
  EvaluationFunction shifted(pr.counter, pr.field, {}, {first.best}, small);
  std::vector<CameraPose> candidates = {first.best};
  for (const StartResult& s : first.starts) candidates.push_back(s.best);
  for (const StartResult& s : moved.starts) candidates.push_back(s.best);
  std::size_t argPlain = 0, argShifted = 0;
  std::vector<double> vPlain, vShifted;
  for (const CameraPose& c : candidates) {
    vPlain.push_back(plain(c));
    vShifted.push_back(shifted(c));
    EXPECT_NEAR(vShifted.back() - vPlain.back(), small.lambdaF,
                small.lambdaF * small.delta * poseL1Distance(c, first.best) + 1e-9);
  }
  for (std::size_t i = 1; i < candidates.size(); ++i) {
    if (vPlain[i] < vPlain[argPlain]) argPlain = i;
    if (vShifted[i] < vShifted[argShifted]) argShifted = i;
  }
  EXPECT_EQ(argShifted, argPlain);
  NbvParameters local = small;
  local.startOffsets = {Vector6d::Zero()};
  const NbvSearchResult kept = searchNextBestView(shifted, first.best, local);
  std::cout << "small delta, from the optimum: D = " << poseL1Distance(kept.best, first.best)
            << ", N_uv " << kept.breakdown.unknownVoxels << " (was "
            << first.breakdown.unknownVoxels << ")\n";
  // It stays on the optimum's plateau: as good as the optimum for the initial evaluation
  // (it may slide along the plateau, where N_uv is constant, by the tiny slope of K_f).
  EXPECT_GE(kept.breakdown.unknownVoxels, first.breakdown.unknownVoxels);
  EXPECT_LE(plain(kept.best), plain(first.best) + 1e-6);
  // The same local search with the large δ does move away.
  EvaluationFunction strong(pr.counter, pr.field, {}, {first.best}, pr.parameters);
  NbvParameters localStrong = pr.parameters;
  localStrong.startOffsets = {Vector6d::Zero()};
  const NbvSearchResult away = searchNextBestView(strong, first.best, localStrong);
  EXPECT_GT(poseL1Distance(away.best, first.best), 0.5);
  EXPECT_LT(away.breakdown.weightedF, 5.0);
}

TEST(Search, ComparisonMethodsRunThroughTheSameEntryPoint) {
  Problem pr;
  EvaluationFunction f(pr.counter, pr.field, pr.scene.landmarks, {}, pr.parameters);
  for (NbvMethod m : {NbvMethod::BOBYQA, NbvMethod::COBYLA, NbvMethod::NelderMead, NbvMethod::Sbplx,
                      NbvMethod::RandomSampling}) {
    NbvParameters p = pr.parameters;
    p.method = m;
    p.randomSamples = 500;
    const NbvSearchResult r = searchNextBestView(f, pr.current, p);
    std::cout << toString(m) << ": f_e " << r.breakdown.fE << ", N_uv " << r.breakdown.unknownVoxels
              << ", " << r.evaluations << " evaluations\n";
    EXPECT_TRUE(std::isfinite(r.breakdown.fE)) << toString(m);
    EXPECT_LE(r.breakdown.fE, f(pr.current) + 1e-9) << toString(m);
    if (m == NbvMethod::RandomSampling) {
      EXPECT_EQ(r.evaluations, 501);
      // Seeded: the same seed gives the same result.
      const NbvSearchResult again = searchNextBestView(f, pr.current, p);
      EXPECT_EQ(again.best.vector(), r.best.vector());
    }
  }
}

// NLopt returns roundoff_limited with x and f set (NEWUOA only when an interpolation weight is
// exactly 0, BOBYQA on cancellation in a denominator). Reproducible case, found by fuzzing
// NLopt 2.7: BOBYQA on the indicator of an ellipsoid over 4 variables from a fixed start.
// The run must keep the best point it saw, with its value.
class EllipsoidCounter : public VisibilityCounter {
 public:
  VisibilityCounts count(const CameraPose& pose) override {
    const Vector6d v = pose.vector();
    double s = 0.0;
    for (int i = 0; i < 4; ++i) s += (i + 1) * (v[i] - 0.3) * (v[i] - 0.3);
    VisibilityCounts c;
    c.unknownVoxels = s < 1.0 ? 1 : 0;
    return c;
  }
  const char* backendName() const override { return "test-ellipsoid"; }
};

TEST(Search, RoundoffLimitedKeepsTheBestPoint) {
  EllipsoidCounter counter;
  DistanceField none;
  NbvParameters p;
  for (double* w : {&p.lambdaZ, &p.lambdaX, &p.lambdaY, &p.lambdaD, &p.lambdaL, &p.lambdaF})
    *w = 0.0;  // f_e = −N_uv exactly
  p.method = NbvMethod::BOBYQA;
  p.positionScale = p.angleScale = 1.0;
  p.initialRadius = 0.28114054202068489;
  p.finalRadius = 0.00036560929299358851;
  p.maxEvaluationsPerRun = 3000;
  EvaluationFunction f(counter, none, {}, {}, p);
  const CameraPose start({0.13362808931288117, 0.25403069665708644, -0.033596667780974698},
                         {0.31016720133929732, 0.0, 0.0});
  const LocalRunResult r = runLocalSearch(f, start, p, {true, true, true, true, false, false});
  EXPECT_EQ(r.stopReason, "roundoff_limited") << "NLopt's behaviour changed: find a new case";
  EXPECT_EQ(r.nloptResult, -4);
  // x and f belong together, and are the best seen (no worse than the start).
  EXPECT_EQ(r.value, f(r.best));
  EXPECT_LE(r.value, f(start));
  EXPECT_GT(r.evaluations, 0);
  EXPECT_EQ(r.value, -1.0);  // it did find the inside
}

TEST(Search, NonFiniteValuesNeverReachNlopt) {
  // Every evaluation the optimiser sees must be finite; a start 1e300 m up gives inf terms.
  Problem pr;
  EvaluationFunction f(pr.counter, pr.field, pr.scene.landmarks, {}, pr.parameters);
  NbvParameters p = pr.parameters;
  p.startOffsets = {Vector6d::Zero()};
  p.maxRestarts = 1;
  const CameraPose far({-3.0, 0.0, 1e300}, {0, 0, 0});
  const NbvSearchResult r = searchNextBestView(f, far, p);
  EXPECT_GT(r.nonFiniteEvaluations, 0);
  for (double v : r.history) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_LE(v, EvaluationFunction::kMaxValue);
  }
  EXPECT_TRUE(r.best.vector().allFinite());
}

TEST(Search, ExceptionsFromTheCounterPropagate) {
  class Throwing : public VisibilityCounter {
   public:
    int calls = 0;
    VisibilityCounts count(const CameraPose&) override {
      if (++calls > 5) throw std::runtime_error("GL context lost");
      return {};
    }
    const char* backendName() const override { return "test-throwing"; }
  } counter;
  DistanceField none;
  EvaluationFunction f(counter, none, {}, {}, NbvParameters{});
  EXPECT_THROW(searchNextBestView(f, CameraPose({0, 0, 1.3}, {0, 0, 0})), std::runtime_error);
}

TEST(Landscape, OrientationSearchPerPositionAndRanges) {
  Problem pr;
  EvaluationFunction f(pr.counter, pr.field, pr.scene.landmarks, {}, pr.parameters);
  LandscapeOptions o;
  o.lookAt = {1.4, 0.0, 1.3};
  const std::vector<double> xs = {-3.0, -2.0}, ys = {-1.0, 0.0, 1.0};
  NbvParameters p = pr.parameters;
  p.maxRestarts = 1;
  const Landscape all = computeLandscape(f, xs, ys, 1.3, p, o);
  ASSERT_EQ(all.fE.size(), 6u);
  for (double v : all.fE) EXPECT_TRUE(std::isfinite(v));
  // In front of the window (y = 0) more unknown is visible than off to the side.
  EXPECT_GT(all.unknownVoxels[1 * 2 + 1], 0.0);
  // Two halves computed separately and merged equal the whole.
  Landscape merged = computeLandscape(f, xs, ys, 1.3, p, o, 0, 3);
  mergeLandscape(merged, computeLandscape(f, xs, ys, 1.3, p, o, 3, 6));
  EXPECT_EQ(merged.fE, all.fE);
  EXPECT_EQ(merged.yaw, all.yaw);
  // Threads with a counter each give the same arrays.
  const Landscape threaded =
      computeLandscapeThreads([&] { return raycast(pr.scene, pr.scene.landmarks); }, pr.field,
                              pr.scene.landmarks, {}, p, xs, ys, 1.3, o, 2);
  EXPECT_EQ(threaded.fE, all.fE);
  EXPECT_THROW(computeLandscape(f, xs, ys, 1.3, p, o, 4, 9), std::invalid_argument);
  EXPECT_THROW(computeLandscape(f, {}, ys, 1.3, p, o), std::invalid_argument);
}

}  // namespace
}  // namespace hnbv

namespace hnbv {
namespace {

TEST(Search, StartingPatternTurnsWithTheCurrentYaw) {
  NbvParameters p;
  p.startOffsets.clear();  // the current pose and ±3 m along the yaw frame's x and y
  for (const auto& o : {std::pair{0.0, 0.0}, {3.0, 0.0}, {-3.0, 0.0}, {0.0, 3.0}, {0.0, -3.0}}) {
    Vector6d v = Vector6d::Zero();
    v[0] = o.first;
    v[1] = o.second;
    p.startOffsets.push_back(v);
  }
  const CameraPose current({1.0, 2.0, 1.3}, {0.0, 0.1, kPi / 2});  // looking along +y
  const std::vector<CameraPose> starts = startingPoses(current, p);
  ASSERT_EQ(starts.size(), 5u);
  EXPECT_TRUE(starts[0].vector().isApprox(current.vector()));
  // Offset (3, 0) = 3 m forward = +y in the world.
  EXPECT_TRUE(starts[1].position().isApprox(Eigen::Vector3d(1.0, 5.0, 1.3), 1e-12));
  EXPECT_TRUE(starts[3].position().isApprox(Eigen::Vector3d(-2.0, 2.0, 1.3), 1e-12));  // left
  EXPECT_NEAR(starts[1].yaw(), kPi / 2, 1e-12);
  Vector6d turn = Vector6d::Zero();
  turn[5] = 0.5;
  p.startOffsets = {turn};
  EXPECT_NEAR(startingPoses(current, p)[0].yaw(), kPi / 2 + 0.5, 1e-12);
}

TEST(Search, UsesItsParametersAndRestoresTheFunctions) {
  testing::FixedCounter counter;
  counter.counts.unknownVoxels = 10;
  counter.counts.unknownPixels = 100;
  DistanceField none;
  NbvParameters own;
  EvaluationFunction f(counter, none, {}, {}, own);
  NbvParameters p = own;
  p.lambdaP = 0.5;  // a term parameter: must act during the search
  p.startOffsets = {Vector6d::Zero()};
  p.maxRestarts = 0;
  const NbvSearchResult r = searchNextBestView(f, CameraPose({0, 0, 1.3}, {0, 0, 0}), p);
  EXPECT_NEAR(r.breakdown.weightedPixels, -50.0, 1e-12);
  EXPECT_EQ(f.parameters().lambdaP, 0.0);  // restored
  NbvParameters bad = p;
  bad.zMin = 5.0;
  EXPECT_THROW(searchNextBestView(f, CameraPose({0, 0, 1.3}, {0, 0, 0}), bad),
               std::invalid_argument);
  EXPECT_EQ(f.parameters().zMin, own.zMin);
}

TEST(Search, AgreementTolerances) {
  NbvParameters p;
  const CameraPose a({0, 0, 1.3}, {0, 0, kPi - 0.001});
  p.positionAgreement = 0.02;
  p.angleAgreement = 0.01;
  EXPECT_TRUE(posesAgree(a, CameraPose({0.01, 0, 1.3}, {0, 0, -kPi + 0.001}), p));  // wrapped
  EXPECT_FALSE(posesAgree(a, CameraPose({0.03, 0, 1.3}, {0, 0, kPi - 0.001}), p));
  EXPECT_FALSE(posesAgree(a, CameraPose({0, 0, 1.3}, {0.02, 0, kPi - 0.001}), p));
}

}  // namespace
}  // namespace hnbv
