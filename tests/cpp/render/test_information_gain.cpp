// Information-gain metrics (issue 16): hand-computed values on hand-built grids, and the fast
// engine against the exact reference.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "carved_house.h"
#include "humanoid_nbv/render/information_gain.h"
#include "test_support.h"

using namespace hnbv;

namespace {

const double kLn2 = std::log(2.0);
double entropyOf(double p) { return -p * std::log(p) - (1 - p) * std::log(1 - p); }

/// One pixel whose centre ray is the optical axis.
CameraIntrinsics onePixel() {
  CameraIntrinsics k;
  k.width = k.height = 1;
  k.fx = k.fy = 100.0;
  k.cx = k.cy = 0.5;
  return k;
}

RenderOptions native() {
  RenderOptions o;
  o.nearPlane = 0.05;
  return o;
}

/// A row of voxels (1 m) along x at y, z ∈ [0, 1): `states`, `probabilities`; the camera looks
/// along +x from x = −1.5 through the row's centre line.
struct Row {
  GridSnapshot snapshot;
  CameraPose camera{Eigen::Vector3d(-1.5, 0.5, 0.5), Eigen::Vector3d::Zero()};
  Row(const std::vector<VoxelState>& states, const std::vector<float>& p)
      : snapshot(Eigen::Vector3d::Zero(), 1.0, Eigen::Vector3i(int(states.size()), 1, 1), states) {
    snapshot.setProbabilities(p);
  }
  GainValues reference(const GainOptions& g = {}) const {
    return ReferenceGainEngine(snapshot, onePixel(), native(), g).evaluate(camera);
  }
  GainValues fast(const GainOptions& g = {}) const {
    return FastGainEngine(snapshot, onePixel(), native(), g).evaluate(camera);
  }
};

constexpr VoxelState F = VoxelState::Free, U = VoxelState::Unknown, O = VoxelState::Occupied;

void expectAllEqual(const GainValues& a, const GainValues& b, double rel) {
  for (int m = 0; m < 8; ++m) {
    const double x = a.value[m], y = b.value[m];
    EXPECT_NEAR(x, y, rel * std::max(1.0, std::abs(x))) << toString(static_cast<GainMetric>(m));
  }
  EXPECT_EQ(a.vgOccupied, b.vgOccupied);
  EXPECT_EQ(a.vgOccplane, b.vgOccplane);
  EXPECT_EQ(a.vgUnobserved, b.vgUnobserved);
  EXPECT_EQ(a.voxelVisits, b.voxelVisits);
}

/// The exact reference and the fast engine, vectorised where the CPU allows and scalar, over
/// one snapshot at width × height.
struct ThreeEngines {
  ReferenceGainEngine reference;
  FastGainEngine fast, scalar;
  ThreeEngines(const GridSnapshot& s, const RenderOptions& o)
      : reference(s, test::testIntrinsics(), o),
        fast(s, test::testIntrinsics(), o),
        scalar(s, test::testIntrinsics(), o) {
    scalar.setVectorised(false);
  }
  /// Both fast engines equal the reference at `pose` (1e-9 relative), through the full layout
  /// and each metric through its own (coarser) layout, as the planner's counter asks for it;
  /// returns the reference's values.
  GainValues expectAgreement(const CameraPose& pose, const std::string& what) {
    const GainValues a = reference.evaluate(pose);
    expectAllEqual(a, fast.evaluate(pose), 1e-9);
    expectAllEqual(a, scalar.evaluate(pose), 1e-9);
    for (int m = 0; m < 8; ++m) {
      const GainMetric metric = static_cast<GainMetric>(m);
      EXPECT_NEAR(fast.value(pose, metric), a[metric], 1e-9 * std::max(1.0, std::abs(a[metric])))
          << toString(metric) << what;
    }
    return a;
  }
};

}  // namespace

TEST(InformationGain, HandComputedRowWithARearSide) {
  // Free (P 0.2), unknown, unknown, occupied (0.9), unknown, unknown: the ray stops at voxel 3.
  Row row({F, U, U, O, U, U}, {0.2f, 0.5f, 0.5f, 0.9f, 0.5f, 0.5f});
  const double p0 = double(0.2f), p3 = double(0.9f);
  const double h0 = entropyOf(p0), h3 = entropyOf(p3);
  // P_v: 1, 1 − 0.2, (1 − 0.2)(1 − 0.5), (1 − 0.2)(1 − 0.5)(1 − 0.5).
  const double v1 = 1 - p0, v2 = v1 * 0.5, v3 = v2 * 0.5;
  GainOptions g;
  g.proximityDistance = 2.5;  // voxel 1 is 2 m from voxel 3, voxel 2 is 1 m
  for (const GainValues& x : {row.reference(g), row.fast(g)}) {
    EXPECT_NEAR(x[GainMetric::OcclusionAware], h0 + v1 * kLn2 + v2 * kLn2 + v3 * h3, 1e-12);
    EXPECT_NEAR(x[GainMetric::UnobservedVoxel], v1 + v2, 1e-12);
    EXPECT_EQ(x[GainMetric::RearSideVoxel], 1.0);
    EXPECT_NEAR(x[GainMetric::RearSideEntropy], (v1 + v2) * kLn2, 1e-12);
    EXPECT_NEAR(x[GainMetric::ProximityCount], (2.5 - 2.0) + (2.5 - 1.0), 1e-12);
    EXPECT_NEAR(x[GainMetric::Kriegel], h0 + 2 * kLn2 + h3, 1e-12);
    EXPECT_NEAR(x[GainMetric::AverageEntropy], (h0 + 2 * kLn2 + h3) / 4.0, 1e-12);
    EXPECT_EQ(x.voxelVisits, 4);
    // VG: voxel 2 (unknown beside the occupied voxel 3) is occplane and registers the ray.
    EXPECT_EQ(x.vgOccplane, 1);
    EXPECT_EQ(x.vgOccupied + x.vgUnobserved, 0);
    EXPECT_NEAR(x[GainMetric::VasquezGomez], areaFactor(0, 0.2) + areaFactor(1, 0.8), 1e-12);
  }
}

TEST(InformationGain, HandComputedRowsWithoutARearSide) {
  // Free then occupied: a front side (no RSV), VG counts an occupied ray.
  {
    Row row({F, F, O, U}, {0.3f, 0.12f, 0.97f, 0.5f});
    const double p0 = double(0.3f), p1 = double(0.12f), p2 = double(0.97f);
    for (const GainValues& x : {row.reference(), row.fast()}) {
      EXPECT_NEAR(x[GainMetric::OcclusionAware],
                  entropyOf(p0) + (1 - p0) * entropyOf(p1) + (1 - p0) * (1 - p1) * entropyOf(p2),
                  1e-12);
      EXPECT_EQ(x[GainMetric::UnobservedVoxel], 0.0);
      EXPECT_EQ(x[GainMetric::RearSideVoxel], 0.0);
      EXPECT_EQ(x[GainMetric::RearSideEntropy], 0.0);
      EXPECT_EQ(x[GainMetric::ProximityCount], 0.0);
      EXPECT_EQ(x.vgOccupied, 1);
      EXPECT_NEAR(x[GainMetric::VasquezGomez], areaFactor(1, 0.2), 1e-12);
    }
  }
  // Unknown, free, unknown ×3 (far from any occupied voxel): the RSE run restarts after the free
  // voxel; no occupied voxel, so no rear side and VG's ray is unobserved; all 5 voxels visited.
  {
    Row row({U, F, U, U, U}, {0.5f, 0.4f, 0.5f, 0.5f, 0.5f});
    const double p1 = double(0.4f);
    const double v = 0.5 * (1 - p1);  // P_v of voxel 2
    for (const GainValues& x : {row.reference(), row.fast()}) {
      EXPECT_NEAR(x[GainMetric::UnobservedVoxel], 1 + v * (1 + 0.5 + 0.25), 1e-12);
      EXPECT_NEAR(x[GainMetric::OcclusionAware],
                  kLn2 + 0.5 * entropyOf(p1) + v * (1 + 0.5 + 0.25) * kLn2, 1e-12);
      EXPECT_EQ(x[GainMetric::RearSideVoxel], 0.0);
      EXPECT_EQ(x[GainMetric::RearSideEntropy], 0.0);
      EXPECT_EQ(x.voxelVisits, 5);
      EXPECT_EQ(x.vgUnobserved, 1);
      EXPECT_EQ(x[GainMetric::VasquezGomez], 0.0);
    }
  }
  // Unknown, occupied: the rear side right at the box entry; the occupied voxel is not counted
  // by VG (its predecessor is unknown) but the unknown voxel beside it is occplane first.
  {
    Row row({U, O}, {0.5f, 0.9f});
    for (const GainValues& x : {row.reference(), row.fast()}) {
      EXPECT_EQ(x[GainMetric::RearSideVoxel], 1.0);
      EXPECT_NEAR(x[GainMetric::RearSideEntropy], kLn2, 1e-12);
      EXPECT_EQ(x.vgOccplane, 1);
    }
  }
}

TEST(InformationGain, AreaFactorShape) {
  for (double alpha : {0.2, 0.5, 0.8}) {
    EXPECT_NEAR(areaFactor(0.0, alpha), 0.0, 1e-12);
    EXPECT_NEAR(areaFactor(alpha, alpha), 1.0, 1e-12);
    EXPECT_NEAR(areaFactor(1.0, alpha), 0.0, 1e-12);
    EXPECT_LT(areaFactor(alpha - 0.05, alpha), 1.0);
    EXPECT_LT(areaFactor(alpha + 0.05, alpha), 1.0);
  }
  // f(x) = 3x²/α² − 2x³/α³ below α: at α = 0.2, x = 0.1: 0.75 − 0.25.
  EXPECT_NEAR(areaFactor(0.1, 0.2), 0.5, 1e-12);
}

TEST(InformationGain, NamesAndErrors) {
  EXPECT_EQ(gainMetricNames().size(), 8u);
  EXPECT_EQ(gainMetricFromString("RSE"), GainMetric::RearSideEntropy);
  EXPECT_EQ(gainMetricFromString("occlusion_aware"), GainMetric::OcclusionAware);
  EXPECT_THROW(gainMetricFromString("nuv"), std::invalid_argument);
  GainOptions g;
  g.proximityDistance = 0.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  g = {};
  g.vgOccplaneTarget = 1.0;
  EXPECT_THROW(g.validate(), std::invalid_argument);
  const GridSnapshot s = test::houseLikeSnapshot(0.2);
  EXPECT_THROW(makeGainCounter(GainMetric::None, "raycast", s, {}, test::testIntrinsics()),
               std::invalid_argument);
  EXPECT_THROW(makeGainCounter(GainMetric::Kriegel, "nope", s, {}, test::testIntrinsics()),
               std::invalid_argument);
}

TEST(InformationGain, FastAgreesWithTheReferenceOnTheHouseLikeGrid) {
  GridSnapshot s = test::houseLikeSnapshot(0.1);
  // Graded probabilities in part of the free space (several signatures, short runs), the
  // states' defaults elsewhere.
  std::vector<float> p = s.probabilities();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> misses(1, 5);
  for (std::size_t q = 0; q < p.size(); ++q)
    if (s.states()[q] == VoxelState::Free && q % 3 == 0)
      p[q] = occupancy::probabilityOfLogOdds(misses(rng) * occupancy::kMiss);
  s.setProbabilities(p);
  ThreeEngines e(s, RenderOptions::ofSize(64, 48));
  FastGainEngine& fast = e.fast;
  EXPECT_GT(fast.signatureCount(), 5u);
  // The metrics' own layouts read less, so they have fewer signatures and longer runs.
  EXPECT_LT(fast.signatureCount(GainMetric::RearSideVoxel), fast.signatureCount());
  EXPECT_GE(fast.meanReach(GainMetric::OcclusionAware), fast.meanReach());
  EXPECT_THROW(fast.value(test::randomPoses(s, 1, 3)[0], GainMetric::None), std::invalid_argument);
  EXPECT_FALSE(e.scalar.vectorised());
  int withRearSide = 0;
  for (const CameraPose& pose : test::randomPoses(s, 6, 3)) {
    const GainValues a = e.expectAgreement(pose, "");
    EXPECT_EQ(fast.evaluate(pose).traversalSteps, e.scalar.evaluate(pose).traversalSteps);
    EXPECT_EQ(fast.value(pose, GainMetric::RearSideVoxel), a[GainMetric::RearSideVoxel]);
    withRearSide += a[GainMetric::RearSideVoxel] > 0;
  }
  EXPECT_GT(withRearSide, 0);
}

// Tables of every size the vectorised traversal looks signatures up in (register permutations
// up to 8, 16 and 32 entries, gathers above): free voxels with 10 or 100 distinct P.
TEST(InformationGain, VectorisedAndScalarAgreeForManySignatures) {
  for (int levels : {10, 100}) {
    GridSnapshot s = test::houseLikeSnapshot(0.2);
    std::vector<float> p = s.probabilities();
    for (std::size_t q = 0; q < p.size(); ++q)
      if (s.states()[q] == VoxelState::Free)
        p[q] = 0.05f + 0.3f * static_cast<float>(q % levels) / static_cast<float>(levels);
    s.setProbabilities(p);
    ThreeEngines e(s, RenderOptions::ofSize(40, 30));
    EXPECT_EQ(e.fast.signatureCount(GainMetric::OcclusionAware), std::size_t(levels) + 2);
    EXPECT_GT(e.fast.signatureCount(), std::size_t(levels) + 2);
    EXPECT_EQ(e.fast.vectorisedFor(GainMetric::OcclusionAware),
              FastGainEngine::vectorisedAvailable());
    EXPECT_FALSE(e.scalar.vectorisedFor(GainMetric::OcclusionAware));
    for (const CameraPose& pose : test::randomPoses(s, 4, 9))
      e.expectAgreement(pose, ", " + std::to_string(levels) + " levels");
  }
}

// The check: on the benchmark's problem (the built-in house at 0.1 m after one view,
// 160×120, far plane at the stereo range; benchmarks/carved_house.h) and its 100 seeded poses,
// the fast engine — vectorised where the CPU allows, and scalar — equals the exact reference
// within 1e-9 relative for every metric, through the full layout and each metric's own, with
// identical counts (RSV, VG's ray classes, voxel visits).
TEST(InformationGain, FastEqualsTheReferenceOn100HousePoses) {
  const bench::CarvedHouse house(0.1);
  const std::vector<CameraPose> poses = bench::posesAroundBox(house.snapshot, 100, 11);
  const CameraIntrinsics& k = house.camera.intrinsics;
  ReferenceGainEngine reference(house.snapshot, k, house.render);
  FastGainEngine fast(house.snapshot, k, house.render), scalar(house.snapshot, k, house.render);
  scalar.setVectorised(false);
  EXPECT_EQ(fast.vectorised(), FastGainEngine::vectorisedAvailable());
  std::printf("vectorised traversal: %s\n", fast.vectorised() ? "yes (AVX-512)" : "no (scalar)");
  double worst = 0.0;
  auto relative = [](double a, double b) {
    return a == b ? 0.0 : std::abs(a - b) / std::max(std::abs(a), 1e-300);
  };
  for (const CameraPose& pose : poses) {
    const GainValues a = reference.evaluate(pose);
    for (FastGainEngine* e : {&fast, &scalar}) {
      const GainValues b = e->evaluate(pose);
      for (int m = 0; m < 8; ++m) {
        const GainMetric metric = static_cast<GainMetric>(m);
        const double own = e->value(pose, metric);
        worst = std::max({worst, relative(a.value[m], b.value[m]), relative(a.value[m], own)});
        EXPECT_LE(relative(a.value[m], own), 1e-9) << toString(metric);
      }
      expectAllEqual(a, b, 1e-9);
      EXPECT_EQ(e->value(pose, GainMetric::RearSideVoxel), a[GainMetric::RearSideVoxel]);
    }
  }
  std::printf("largest relative difference over 100 poses, 8 metrics, 2 paths: %.2e\n", worst);
}

TEST(InformationGain, CounterCarriesTheMetricAndTheInnerCounts) {
  const GridSnapshot s = test::houseLikeSnapshot(0.2);
  const auto landmarks = test::houseLandmarks(s);
  const RenderOptions o = RenderOptions::ofSize(40, 30);
  const CameraIntrinsics k = test::testIntrinsics();
  auto plain = makeVisibilityCounter("raycast", s, landmarks, k, o);
  auto counter = makeGainCounter(GainMetric::OcclusionAware, "raycast", s, landmarks, k, o,
                                 GainImplementation::Reference);
  EXPECT_STREQ(counter->backendName(), "raycast+occlusion_aware/reference");
  const CameraPose pose = test::randomPoses(s, 1, 5)[0];
  const VisibilityCounts a = plain->count(pose), b = counter->count(pose);
  EXPECT_EQ(a.unknownVoxels, b.unknownVoxels);
  EXPECT_EQ(a.landmarkPixels, b.landmarkPixels);
  EXPECT_EQ(a.gainMetric, GainMetric::None);
  EXPECT_EQ(b.gainMetric, GainMetric::OcclusionAware);
  EXPECT_EQ(b.gain, counter->gains(pose)[GainMetric::OcclusionAware]);
  EXPECT_GT(b.gain, 0.0);
}
