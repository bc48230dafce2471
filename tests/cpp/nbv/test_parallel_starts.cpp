// Starts run elsewhere and combined (nbv/parallel_starts.h; issue 20): the same search, bit for
// bit, whatever executes the starts and in whatever order they finish.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "humanoid_nbv/nbv/coarse_to_fine.h"
#include "humanoid_nbv/nbv/parallel_starts.h"
#include "humanoid_nbv/nbv/planner.h"
#include "window_scene.h"

namespace hnbv {
namespace {

NbvPlanner windowPlanner() {
  testing::WindowScene scene;
  NbvParameters p;
  p.nlmMin = 1.0;
  for (Vector6d& o : p.startOffsets) o.head<2>() *= 0.5;  // the 2.5× smaller scene (test_search)
  const RenderOptions render =
      RenderOptions::ofSize(scene.intrinsics.width, scene.intrinsics.height);
  return NbvPlanner(scene.snapshot, scene.landmarks, p, "raycast", scene.intrinsics, render, {},
                    {{Eigen::Vector2d(-2.0, -1.0), 0.3}});
}

// Each start on a planner of its own (as a worker process builds one), in a shuffled order.
class ShuffledExecutor : public StartExecutor {
 public:
  std::vector<StartOutcome> runStarts(const NbvPlanner& planner, const NbvParameters& parameters,
                                      const std::vector<CameraPose>& starts,
                                      const StartDone& done) override {
    std::vector<std::size_t> order(starts.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), std::mt19937(7));
    std::vector<StartOutcome> out(starts.size());
    for (std::size_t i : order) {
      NbvPlanner own(planner.snapshot(), planner.landmarks(), planner.parameters(), "raycast",
                     planner.sensorIntrinsics(), planner.renderOptions(), planner.forbidden(),
                     planner.worldStarts());
      out[i] = runStart(own, parameters, starts[i]);
      if (done) done(static_cast<int>(i), out[i]);
      ++calls;
    }
    return out;
  }
  int calls = 0;
};

void expectSameSearch(const NbvSearchResult& a, const NbvSearchResult& b) {
  EXPECT_EQ(a.best.vector(), b.best.vector());
  EXPECT_EQ(a.breakdown.fE, b.breakdown.fE);
  EXPECT_EQ(a.breakdown.unknownVoxels, b.breakdown.unknownVoxels);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.nonFiniteEvaluations, b.nonFiniteEvaluations);
  EXPECT_EQ(a.history, b.history);
  EXPECT_EQ(a.stopReason, b.stopReason);
  ASSERT_EQ(a.starts.size(), b.starts.size());
  for (std::size_t s = 0; s < a.starts.size(); ++s) {
    EXPECT_EQ(a.starts[s].best.vector(), b.starts[s].best.vector()) << "start " << s;
    EXPECT_EQ(a.starts[s].value, b.starts[s].value) << "start " << s;
    EXPECT_EQ(a.starts[s].runs, b.starts[s].runs) << "start " << s;
  }
}

TEST(ParallelStarts, AnyExecutorGivesTheOneProcessSearch) {
  NbvPlanner planner = windowPlanner();
  const CameraPose current({-3.0, 1.5, 1.3}, {0.0, 0.0, 0.0});
  const NbvSearchResult reference = planner.plan(current);
  ASSERT_GT(reference.breakdown.unknownVoxels, 0);
  ASSERT_EQ(reference.starts.size(), planner.parameters().startOffsets.size() + 1);

  SerialStartExecutor serial;
  expectSameSearch(planWithExecutor(planner, serial, current), reference);

  ShuffledExecutor shuffled;
  int reported = 0;
  const NbvSearchResult r =
      planWithExecutor(planner, shuffled, current, [&](const SearchProgress& p) {
        ++reported;
        EXPECT_EQ(p.starts, static_cast<int>(reference.starts.size()));
      });
  expectSameSearch(r, reference);
  EXPECT_EQ(shuffled.calls, static_cast<int>(reference.starts.size()));
  EXPECT_EQ(reported, shuffled.calls);

  // With a forbidden pose at the optimum, both change the same way.
  planner.addForbidden(reference.best);
  expectSameSearch(planWithExecutor(planner, shuffled, current), planner.plan(current));
}

class ShortExecutor : public StartExecutor {
 public:
  std::vector<StartOutcome> runStarts(const NbvPlanner&, const NbvParameters&,
                                      const std::vector<CameraPose>&, const StartDone&) override {
    return {StartOutcome{}};
  }
};

TEST(ParallelStarts, AMissingOutcomeIsAnError) {
  NbvPlanner planner = windowPlanner();
  ShortExecutor shortExecutor;
  EXPECT_THROW(planWithExecutor(planner, shortExecutor, CameraPose({-3.0, 1.5, 1.3}, {0, 0, 0})),
               std::runtime_error);
  EXPECT_THROW(combineStarts(planner.evaluationFunction(), planner.parameters(), {}),
               std::invalid_argument);
}

TEST(CoarseToFine, RenderAndLandmarkPixelsScaleTogether) {
  const CameraIntrinsics sensor = CameraIntrinsics::fromHorizontalFov(25.0, 320, 240);
  const RenderOptions full = RenderOptions::ofSize(160, 120);
  const RenderOptions small = coarseRender(full, sensor, 2);
  EXPECT_EQ(small.width, 80);
  EXPECT_EQ(small.height, 60);
  EXPECT_EQ(small.farPlane, full.farPlane);
  EXPECT_THROW(coarseRender(full, sensor, 0), std::invalid_argument);
  Landmark a, b;
  a.minPixels = 40.0;
  b.minPixels = 2.0;
  const auto scaled =
      landmarksForRender({a, b}, full.renderIntrinsics(sensor), small.renderIntrinsics(sensor));
  EXPECT_NEAR(scaled[0].minPixels, 10.0, 1e-9);  // a quarter of the pixels
  EXPECT_EQ(scaled[1].minPixels, 1.0);           // at least one pixel, as when picked
}

TEST(CoarseToFine, TheFullResolutionValueChoosesAmongTheBestStarts) {
  NbvPlanner planner = windowPlanner();
  const CameraPose current({-3.0, 1.5, 1.3}, {0.0, 0.0, 0.0});
  const NbvParameters p = planner.parametersAt(current);
  const NbvSearchResult search = planner.plan(current);
  // One candidate: the search's own winner, evaluated once more.
  const NbvSearchResult one = refineAtFullResolution(planner, search, p, 1);
  EXPECT_EQ(one.best.vector(), search.best.vector());
  EXPECT_EQ(one.breakdown.fE, search.breakdown.fE);
  EXPECT_EQ(one.evaluations, search.evaluations + 1);
  // Every start a candidate: the lowest f_e among their poses, which is the winner's here.
  const int n = static_cast<int>(search.starts.size());
  const NbvSearchResult all = refineAtFullResolution(planner, search, p, n);
  EXPECT_EQ(all.evaluations, search.evaluations + n);
  for (const StartResult& s : search.starts)
    EXPECT_LE(all.breakdown.fE, planner.evaluate(s.bestWrapped).fE);
  EXPECT_THROW(refineAtFullResolution(planner, search, p, 0), std::invalid_argument);
}

// Every pose a search evaluates, for checking where the optimiser went.
class RecordingCounter : public VisibilityCounter {
 public:
  explicit RecordingCounter(VisibilityCounter& inner) : inner_(inner) {}
  VisibilityCounts count(const CameraPose& pose) override {
    poses.push_back(pose);
    return inner_.count(pose);
  }
  const char* backendName() const override { return "recording"; }
  std::vector<CameraPose> poses;

 private:
  VisibilityCounter& inner_;
};

TEST(BobyqaBounds, EveryEvaluationStaysInTheHeightRollPitchBox) {
  NbvPlanner planner = windowPlanner();
  RecordingCounter counter(planner.counter());
  NbvParameters p = planner.parameters();
  p.method = NbvMethod::BOBYQA;
  p.bobyqaBounds = true;
  EvaluationFunction f(counter, *planner.distanceField(), planner.landmarks(), {}, p);
  // The start lies above z_max and rolled beyond roll_max: the run starts clamped into the box.
  const CameraPose start({-3.0, 1.5, p.zMax + 0.5}, {p.rollMax + 0.3, 0.0, 0.2});
  const LocalRunResult r = runLocalSearch(f, start, p);
  ASSERT_GT(r.evaluations, 10);
  ASSERT_EQ(counter.poses.size(), static_cast<std::size_t>(r.evaluations));
  for (const CameraPose& q : counter.poses) {
    EXPECT_GE(q.position().z(), p.zMin - 1e-9);
    EXPECT_LE(q.position().z(), p.zMax + 1e-9);
    EXPECT_GE(q.angles().x(), p.rollMin - 1e-9);
    EXPECT_LE(q.angles().x(), p.rollMax + 1e-9);
    EXPECT_GE(q.angles().y(), p.pitchMin - 1e-9);
    EXPECT_LE(q.angles().y(), p.pitchMax + 1e-9);
  }
  // Without the bounds BOBYQA leaves the box from the same start (the behaviour kept by default).
  counter.poses.clear();
  p.bobyqaBounds = false;
  f.setParameters(p);
  runLocalSearch(f, start, p);
  EXPECT_TRUE(std::any_of(counter.poses.begin(), counter.poses.end(),
                          [&](const CameraPose& q) { return q.position().z() > p.zMax + 1e-9; }));
}

}  // namespace
}  // namespace hnbv
