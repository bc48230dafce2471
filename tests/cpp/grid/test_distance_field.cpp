#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "humanoid_nbv/grid/distance_field.h"

namespace hnbv {
namespace {

GridSnapshot randomSnapshot(std::mt19937& rng, Eigen::Vector3i dims, double occupiedFraction) {
  GridSnapshot s = GridSnapshot::filled({-1.0, -0.5, 0.0}, 0.1, dims, VoxelState::Free);
  std::bernoulli_distribution occupied(occupiedFraction);
  for (auto& state : s.mutableStates())
    if (occupied(rng)) state = VoxelState::Unknown;
  return s;
}

TEST(GridSnapshot, IndexingAndOutsideRule) {
  GridSnapshot s = GridSnapshot::filled({0, 0, 0}, 0.5, {2, 3, 4}, VoxelState::Unknown);
  EXPECT_EQ(s.size(), 24);
  EXPECT_EQ(s.index(1, 2, 3), (1 * 3 + 2) * 4 + 3);
  EXPECT_EQ(s.state(-1, 0, 0), VoxelState::Free);      // outside, above ground
  EXPECT_EQ(s.state(0, 0, -1), VoxelState::Occupied);  // outside, below ground
  EXPECT_EQ(s.stateAt({0.7, 1.2, 1.9}), VoxelState::Unknown);
  EXPECT_TRUE(s.center(0, 0, 0).isApprox(Eigen::Vector3d(0.25, 0.25, 0.25)));
  EXPECT_EQ(s.voxelOf({0.7, 1.2, -0.1}), Eigen::Vector3i(1, 2, -1));
  auto counts = s.counts();
  EXPECT_EQ(counts[1], 24);
  // Every voxel touching the free outside (above ground) is a border voxel.
  EXPECT_TRUE(s.isBorder(0, 1, 1));
  EXPECT_FALSE(
      GridSnapshot::filled({0, 0, 0}, 0.5, {3, 3, 3}, VoxelState::Unknown).isBorder(1, 1, 1));
  EXPECT_THROW(GridSnapshot({0, 0, 0}, 0.0, {1, 1, 1}, {VoxelState::Free}), std::invalid_argument);
  EXPECT_THROW(GridSnapshot({0, 0, 0}, 0.1, {2, 1, 1}, {VoxelState::Free}), std::invalid_argument);
}

TEST(DistanceField, MatchesBruteForceAtVoxelCentres) {
  std::mt19937 rng(11);
  const Eigen::Vector3i dims(9, 7, 6);
  GridSnapshot s = randomSnapshot(rng, dims, 0.05);
  DistanceField field(s, DistanceField::Obstacles::NonFree, false);
  for (int i = 0; i < dims.x(); ++i)
    for (int j = 0; j < dims.y(); ++j)
      for (int k = 0; k < dims.z(); ++k) {
        double best = INFINITY;
        for (int a = 0; a < dims.x(); ++a)
          for (int b = 0; b < dims.y(); ++b)
            for (int c = 0; c < dims.z(); ++c)
              if (s.state(a, b, c) != VoxelState::Free)
                best = std::min(best, (s.center(a, b, c) - s.center(i, j, k)).norm());
        ASSERT_NEAR(field.centreDistance(i, j, k), best, 1e-12) << i << " " << j << " " << k;
      }
}

TEST(DistanceField, GradientMatchesFiniteDifferences) {
  std::mt19937 rng(5);
  GridSnapshot s = randomSnapshot(rng, {12, 10, 8}, 0.03);
  DistanceField field(s);
  std::uniform_real_distribution<double> ux(-1.3, 0.4), uy(-0.8, 0.7), uz(0.05, 1.0);
  int checked = 0;
  for (int n = 0; n < 300; ++n) {
    Eigen::Vector3d p(ux(rng), uy(rng), uz(rng)), g;
    const double d = field.distance(p, &g);
    if (d <= 0.0) continue;
    const double h = 1e-6;
    Eigen::Vector3d fd;
    bool smooth = true;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = h;
      const double plus = field.distance(p + e), minus = field.distance(p - e);
      fd[a] = (plus - minus) / (2 * h);
      // Skip points on a cell boundary (kink of the piecewise-trilinear function).
      smooth = smooth && std::abs((plus - d) - (d - minus)) < 1e-9;
    }
    if (!smooth) continue;
    EXPECT_TRUE(g.isApprox(fd, 1e-5) || (g - fd).norm() < 1e-6) << p.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 200);
}

TEST(DistanceField, GroundAndOutside) {
  GridSnapshot s = GridSnapshot::filled({0, 0, 0}, 0.1, {10, 10, 10}, VoxelState::Free);
  s.set(5, 5, 5, VoxelState::Occupied);
  DistanceField withGround(s), noGround(s, DistanceField::Obstacles::Occupied, false);
  // Centre of voxel (5,5,5) is (0.55, 0.55, 0.55); 1 m above it along z, outside the box.
  const Eigen::Vector3d above(0.55, 0.55, 1.55);
  EXPECT_NEAR(noGround.distance(above), 1.0 - 0.05, 1e-9);
  EXPECT_NEAR(withGround.distance({0.05, 0.05, 0.02}), 0.02, 1e-12);  // ground is nearest
  Eigen::Vector3d g;
  withGround.distance({0.05, 0.05, 0.02}, &g);
  EXPECT_TRUE(g.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(noGround.distance({0.55, 0.55, 0.55}), 0.0);
}

}  // namespace
}  // namespace hnbv
