// The thread model of the planning objects (docs/thread_model.md; issue 18 C2/W4): counters
// are safe to share (calls serialised), an evaluation function or a search on it refuses a
// second concurrent caller with std::logic_error, and searches on per-thread evaluation
// functions sharing one counter give the sequential results.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "baselines/octomap_visibility_counter.h"
#include "humanoid_nbv/nbv/search.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "window_scene.h"

namespace hnbv {
namespace {

RenderOptions sceneOptions(const testing::WindowScene& scene) {
  const RenderOptions o = RenderOptions::ofSize(scene.intrinsics.width, scene.intrinsics.height);
  return o;
}

std::vector<CameraPose> posesInFront(int n) {
  std::vector<CameraPose> out;
  for (int i = 0; i < n; ++i)
    out.emplace_back(Eigen::Vector3d(-1.0 - 0.05 * i, -0.5 + 0.02 * i, 1.1 + 0.01 * i),
                     Eigen::Vector3d(0.0, 0.05 * (i % 5), -0.2 + 0.01 * i));
  return out;
}

/// 4 threads count the same poses on one counter; every count must equal the sequential one
/// (before the counters were serialised: 2 475 / 4 000 wrong, then a double free).
void expectSharedCounterExact(const std::string& backend) {
  testing::WindowScene scene;
  auto counter = makeCounterOrBaseline(backend, scene.snapshot, scene.landmarks, scene.intrinsics,
                                       sceneOptions(scene));
  const std::vector<CameraPose> poses = posesInFront(50);
  std::vector<VisibilityCounts> expected;
  for (const CameraPose& p : poses) expected.push_back(counter->count(p));
  std::vector<int> wrong(4, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int round = 0; round < 5; ++round)
        for (std::size_t n = 0; n < poses.size(); ++n) {
          const VisibilityCounts c = counter->count(poses[n]);
          const std::vector<std::int64_t> ids = counter->visibleUnknownIds(poses[n]);
          if (c.unknownVoxels != expected[n].unknownVoxels ||
              c.landmarkPixels != expected[n].landmarkPixels ||
              static_cast<std::int64_t>(ids.size()) != expected[n].unknownVoxels)
            ++wrong[t];
        }
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < 4; ++t) EXPECT_EQ(wrong[t], 0) << backend << " thread " << t;
}

}  // namespace

TEST(ThreadModel, RaycastCounterIsSafeToShare) { expectSharedCounterExact("raycast"); }
TEST(ThreadModel, OctomapCounterIsSafeToShare) { expectSharedCounterExact("octomap"); }

TEST(ThreadModel, EvaluationFunctionRefusesASecondConcurrentCaller) {
  testing::WindowScene scene;
  auto counter = makeVisibilityCounter("raycast", scene.snapshot, scene.landmarks, scene.intrinsics,
                                       sceneOptions(scene));
  DistanceField field(scene.snapshot);
  EvaluationFunction f(*counter, field, scene.landmarks, {}, NbvParameters{});
  const CameraPose pose = posesInFront(1)[0];
  const double alone = f(pose);
  std::string what;
  {
    // What a running search holds: another thread's evaluate must not slip in.
    const UseGuard::Exclusive searching(f.useGuard());
    EXPECT_EQ(f(pose), alone);  // re-entry on the owning thread is fine
    std::thread other([&] {
      try {
        f(pose);
      } catch (const std::logic_error& e) {
        what = e.what();
      }
    });
    other.join();
  }
  EXPECT_NE(what.find("EvaluationFunction is in use by another thread"), std::string::npos) << what;
  EXPECT_EQ(f(pose), alone);  // free again
}

TEST(ThreadModel, SearchesOnOneEvaluationFunctionNeverMixTheirParameters) {
  // Two threads search on one f with their own parameters (different seeds and weights):
  // before the guard 21/24 such searches returned another thread's answer. Now each search
  // either gives exactly its sequential result or is refused with std::logic_error.
  testing::WindowScene scene;
  auto counter = makeVisibilityCounter("raycast", scene.snapshot, scene.landmarks, scene.intrinsics,
                                       sceneOptions(scene));
  DistanceField field(scene.snapshot);
  EvaluationFunction f(*counter, field, scene.landmarks, {}, NbvParameters{});
  NbvParameters p[2];
  for (int t = 0; t < 2; ++t) {
    p[t].nlmMin = 1.0;
    p[t].maxRestarts = 0;
    p[t].maxEvaluationsPerRun = 60;
    p[t].startOffsets.resize(2);
    p[t].seed = 7 + t;
    p[t].lambdaN = t == 0 ? 1.0 : 3.0;
  }
  const CameraPose current({-3.0, 1.5, 1.3}, {0.0, 0.0, 0.0});
  NbvSearchResult sequential[2];
  for (int t = 0; t < 2; ++t) sequential[t] = searchNextBestView(f, current, p[t]);
  int refused = 0, exact = 0, wrong = 0;
  for (int round = 0; round < 4; ++round) {
    NbvSearchResult got[2];
    bool ok[2] = {false, false};
    std::vector<std::thread> pool;
    for (int t = 0; t < 2; ++t)
      pool.emplace_back([&, t] {
        try {
          got[t] = searchNextBestView(f, current, p[t]);
          ok[t] = true;
        } catch (const std::logic_error&) {
        }
      });
    for (auto& th : pool) th.join();
    for (int t = 0; t < 2; ++t) {
      if (!ok[t]) {
        ++refused;
        continue;
      }
      const bool same = got[t].best.vector() == sequential[t].best.vector() &&
                        got[t].evaluations == sequential[t].evaluations;
      ++(same ? exact : wrong);
    }
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(exact, 0);
  EXPECT_EQ(refused + exact, 8);
  EXPECT_EQ(f.parameters().seed, NbvParameters{}.seed);  // its own parameters restored
}

TEST(ThreadModel, PerThreadEvaluationFunctionsOnOneCounterGiveSequentialResults) {
  testing::WindowScene scene;
  auto counter = makeVisibilityCounter("raycast", scene.snapshot, scene.landmarks, scene.intrinsics,
                                       sceneOptions(scene));
  DistanceField field(scene.snapshot);
  NbvParameters p;
  p.nlmMin = 1.0;
  p.maxRestarts = 0;
  p.maxEvaluationsPerRun = 60;
  p.startOffsets.resize(3);
  const CameraPose current({-3.0, 1.5, 1.3}, {0.0, 0.0, 0.0});
  EvaluationFunction alone(*counter, field, scene.landmarks, {}, p);
  const NbvSearchResult expected = searchNextBestView(alone, current);
  std::vector<NbvSearchResult> got(4);
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      EvaluationFunction mine(*counter, field, scene.landmarks, {}, p);
      got[t] = searchNextBestView(mine, current);
    });
  for (auto& th : pool) th.join();
  for (int t = 0; t < 4; ++t) {
    EXPECT_EQ(got[t].best.vector(), expected.best.vector()) << t;
    EXPECT_EQ(got[t].evaluations, expected.evaluations) << t;
  }
}

}  // namespace hnbv
