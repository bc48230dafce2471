#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "humanoid_nbv/grid/ground_truth.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/grid/observable_surface.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/sensor/stereo.h"

using namespace hnbv;

namespace {

const Eigen::Vector3d kBoxMin(-0.43, -0.33, 0.53), kBoxMax(0.37, 0.27, 1.33);

Scene boxScene() {
  Scene s;
  s.name = "box";
  s.object = TriangleMesh::box(Eigen::AlignedBox3d(kBoxMin, kBoxMax));
  return s;
}

StereoCamera smallCamera() {
  StereoCamera cam = StereoCamera::hrp2Default();
  cam.intrinsics = cam.intrinsics.scaled(160, 120);
  return cam;
}

/// Camera 3 m from the box centre along ±axis, looking at it.
CameraPose axisView(int axis, int sign) {
  const Eigen::Vector3d c = 0.5 * (kBoxMin + kBoxMax);
  Eigen::Vector3d p = c;
  p[axis] += 3.0 * sign;
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  if (axis == 0) angles.z() = sign > 0 ? M_PI : 0.0;
  if (axis == 1) angles.z() = sign > 0 ? -M_PI / 2 : M_PI / 2;
  if (axis == 2) angles.y() = sign > 0 ? M_PI / 2 : -M_PI / 2;  // pitch down / up
  return CameraPose(p, angles);
}

struct Fixture {
  Scene scene = boxScene();
  StereoSensor sensor{scene, smallCamera()};
  OccupancyGrid grid{OccupancyGrid::regionAround(scene, 0.5), 0.1};
};

}  // namespace

TEST(OccupancyGrid, LatticeAndInitialState) {
  OccupancyGrid g(
      Eigen::AlignedBox3d(Eigen::Vector3d(-1.04, -0.5, 0.3), Eigen::Vector3d(1.01, 0.5, 2.0)), 0.1);
  EXPECT_NEAR(g.origin().x(), -1.1, 1e-12);
  EXPECT_NEAR(g.origin().z(), 0.0, 1e-12);
  EXPECT_NEAR(g.region().max().x(), 1.1, 1e-12);
  EXPECT_EQ(g.dims(), Eigen::Vector3i(22, 10, 20));
  EXPECT_EQ(g.counts()[1], g.numVoxels());
  EXPECT_EQ(g.state(Eigen::Vector3d(0, 0, 1)), VoxelState::Unknown);
  EXPECT_EQ(g.state(Eigen::Vector3d(5, 0, 1)), VoxelState::Free);
  EXPECT_EQ(g.state(Eigen::Vector3d(0, 0, -0.05)), VoxelState::Occupied);
  const GridSnapshot s = g.snapshot();
  EXPECT_EQ(s.dims(), g.dims());
  EXPECT_EQ(s.counts()[1], g.numVoxels());
  EXPECT_THROW(
      OccupancyGrid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)), 0.0),
      std::invalid_argument);
  EXPECT_THROW(
      OccupancyGrid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, -2), Eigen::Vector3d(1, 1, -1)), 0.1),
      std::invalid_argument);
}

TEST(OccupancyGrid, SixAxisViewsCoverTheBox) {
  Fixture f;
  const SurfaceGroundTruth truth(f.scene.object, f.grid);
  ASSERT_GT(truth.size(), 200);
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) f.grid.carve(f.sensor.capture(axisView(axis, sign)));
  const GridSnapshot snap = f.grid.snapshot();
  EXPECT_GE(truth.coverage(snap), 0.95);
  // No occupied voxel farther than one voxel from the true surface (noise off).
  const auto& hit = truth.intersectedMask();
  const Eigen::Vector3i n = f.grid.dims();
  int occupied = 0;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        if (snap.state(i, j, k) != VoxelState::Occupied) continue;
        ++occupied;
        bool near = false;
        for (int a = -1; a <= 1 && !near; ++a)
          for (int b = -1; b <= 1 && !near; ++b)
            for (int c = -1; c <= 1 && !near; ++c)
              if (snap.contains(i + a, j + b, k + c)) near = hit[snap.index(i + a, j + b, k + c)];
        EXPECT_TRUE(near) << "occupied voxel " << i << " " << j << " " << k << " off the surface";
      }
  EXPECT_GT(occupied, 200);
  // Voxels inside the solid (neither intersected nor exterior) stay unknown.
  const auto& ext = truth.exteriorMask();
  int interior = 0;
  for (std::size_t q = 0; q < hit.size(); ++q)
    if (!hit[q] && !ext[q]) {
      ++interior;
      EXPECT_EQ(snap.states()[q], VoxelState::Unknown);
    }
  EXPECT_GT(interior, 50);
}

TEST(OccupancyGrid, VoxelsBehindTheSurfaceStayUnknown) {
  Fixture f;
  f.grid.carve(f.sensor.capture(axisView(0, +1)));  // from +x
  // In the box's shadow, behind it (x < box min), on the axis: unknown.
  EXPECT_EQ(f.grid.state(Eigen::Vector3d(-0.65, -0.03, 0.93)), VoxelState::Unknown);
  EXPECT_EQ(f.grid.state(Eigen::Vector3d(0.0, -0.03, 0.93)), VoxelState::Unknown);
  // In front of it: free; on the face: occupied.
  EXPECT_EQ(f.grid.state(Eigen::Vector3d(0.7, -0.03, 0.93)), VoxelState::Free);
  EXPECT_EQ(f.grid.state(Eigen::Vector3d(0.35, -0.03, 0.93)), VoxelState::Occupied);
  // Beside it, seen: free.
  EXPECT_EQ(f.grid.state(Eigen::Vector3d(0.7, 0.4, 0.93)), VoxelState::Free);
  // With the frustum test, a voxel at the image's edge (a corner outside the pixel rays) is
  // left alone, one wholly inside is free.
  OccupancyGrid g(OccupancyGrid::regionAround(f.scene, 0.5), 0.1);
  g.setFrustumCheck(true);
  g.carve(f.sensor.capture(axisView(0, +1)));
  EXPECT_EQ(g.state(Eigen::Vector3d(0.7, 0.45, 0.93)), VoxelState::Unknown);
  EXPECT_EQ(g.state(Eigen::Vector3d(1.0, 0.35, 0.93)), VoxelState::Free);
}

TEST(OccupancyGrid, CarvingTheSameViewTwiceChangesNothing) {
  Fixture f;
  const PointCloud pc = f.sensor.capture(axisView(1, -1));
  const CarveStats first = f.grid.carve(pc);
  EXPECT_GT(first.revealed, 0);
  EXPECT_GT(first.newlyOccupied, 0);
  EXPECT_EQ(first.revealed, first.newlyFree + first.newlyOccupied);
  const GridSnapshot before = f.grid.snapshot();
  const CarveStats second = f.grid.carve(pc);
  EXPECT_EQ(second.newlyFree, 0);
  EXPECT_EQ(second.newlyOccupied, 0);
  EXPECT_EQ(second.revealed, 0);
  EXPECT_EQ(f.grid.snapshot().states(), before.states());
}

TEST(OccupancyGrid, AgreesWithOctomapInsertPointCloud) {
  Fixture f;
  OccupancyGrid other = f.grid;
  const PointCloud pc = f.sensor.capture(axisView(0, -1));
  f.grid.carve(pc);
  other.carveWithOctomap(pc, pc.origin);
  const auto a = f.grid.snapshot().states(), b = other.snapshot().states();
  // carve() leaves the voxels in the shadow of the view's points alone, OctoMap frees every
  // voxel a ray crosses: they agree on the voxels carve() knows.
  int differ = 0, known = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == VoxelState::Unknown) continue;
    differ += a[i] != b[i];
    ++known;
  }
  EXPECT_GT(known, 500);
  EXPECT_LT(differ, 0.03 * known) << differ << " of " << known;
}

TEST(OccupancyGrid, OctreeMirrorsTheDenseStates) {
  Fixture f;
  f.grid.carve(f.sensor.capture(axisView(2, +1)));
  const octomap::OcTree& tree = f.grid.octree();
  const GridSnapshot s = f.grid.snapshot();
  int checked = 0;
  for (int i = 0; i < s.dims().x(); i += 2)
    for (int j = 0; j < s.dims().y(); j += 2)
      for (int k = 0; k < s.dims().z(); ++k) {
        const Eigen::Vector3d c = s.center(i, j, k);
        const octomap::OcTreeNode* node = tree.search(c.x(), c.y(), c.z());
        const VoxelState st = s.state(i, j, k);
        if (st == VoxelState::Unknown) {
          EXPECT_EQ(node, nullptr);
        } else {
          ASSERT_NE(node, nullptr);
          EXPECT_EQ(tree.isNodeOccupied(node), st == VoxelState::Occupied);
          ++checked;
        }
      }
  EXPECT_GT(checked, 100);
}

TEST(OccupancyGrid, SaveAndLoadBothFormats) {
  Fixture f;
  f.grid.carve(f.sensor.capture(axisView(0, +1)));
  f.grid.carve(f.sensor.capture(axisView(1, +1)));
  for (const char* ext : {".bt", ".ot"}) {
    const std::string path = testing::TempDir() + "grid_roundtrip" + ext;
    f.grid.save(path);
    const OccupancyGrid back = OccupancyGrid::load(path, f.grid.region());
    EXPECT_EQ(back.dims(), f.grid.dims());
    EXPECT_EQ(back.snapshot().states(), f.grid.snapshot().states()) << ext;
    const OccupancyGrid inferred = OccupancyGrid::load(path);
    EXPECT_GT(inferred.counts()[2], 0);
    std::remove(path.c_str());
  }
  EXPECT_THROW(f.grid.save(testing::TempDir() + "grid.txt"), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid::load("/nonexistent/grid.bt"), std::runtime_error);
  const std::string bad = testing::TempDir() + "corrupt.bt";
  {
    std::ofstream out(bad);
    out << "# Octomap OcTree binary file\nid OcTree\nsize 99999\nres 0.1\ndata\n\x01\x02";
  }
  EXPECT_THROW(OccupancyGrid::load(bad), std::invalid_argument);
  {
    std::ofstream out(bad);
    out << "hello";
  }
  EXPECT_THROW(OccupancyGrid::load(bad), std::invalid_argument);
  std::remove(bad.c_str());
}

TEST(OccupancyGrid, LandmarksAreSeenOccupiedVoxelsWithOutwardNormals) {
  Fixture f;
  const CameraPose pose = axisView(0, +1);
  const PointCloud pc = f.sensor.capture(pose);
  f.grid.carve(pc);
  const auto k = f.sensor.camera().intrinsics;
  LandmarkRequest request;
  request.count = 10;
  request.seed = 42;
  const auto a = pickLandmarks(f.grid, pc, pose, k, request);
  ASSERT_EQ(a.size(), 10u);
  for (std::size_t n = 0; n < a.size(); ++n) {
    EXPECT_EQ(a[n].id, int(n));
    EXPECT_EQ(f.grid.voxelState(a[n].voxel.x(), a[n].voxel.y(), a[n].voxel.z()),
              VoxelState::Occupied);
    EXPECT_NEAR(a[n].normal.x(), 1.0, 1e-9);  // the +x face
    // Voxel face 0.1 m at Z ≈ 3 m with f = fx: (f·0.1/3)² px, half of it, foreshortened by
    // the cosine between the face normal (+x) and the ray from the camera.
    const double side = k.fx * 0.1 / (pose.position().x() - a[n].position.x());
    const double cosine = std::abs((a[n].position - pose.position()).normalized().x());
    EXPECT_GT(cosine, 0.95);
    EXPECT_NEAR(a[n].minPixels, 0.5 * side * side * cosine, 1e-6);
    EXPECT_EQ(a[n].viewIndex, 0);
  }
  // Seeded; excludes voxels already taken.
  Fixture g;
  g.grid.carve(pc);
  const auto same = pickLandmarks(g.grid, pc, pose, k, request);
  for (std::size_t n = 0; n < a.size(); ++n) EXPECT_EQ(same[n].voxel, a[n].voxel);
  LandmarkRequest rest;
  rest.count = 1000;
  rest.seed = 1;
  rest.viewIndex = 1;
  const auto more = pickLandmarks(f.grid, pc, pose, k, rest);
  ASSERT_FALSE(more.empty());
  EXPECT_EQ(more.front().id, 10);  // firstId unset: continues the grid's ids
  EXPECT_EQ(more.front().viewIndex, 1);
  EXPECT_EQ(f.grid.landmarks().size(), 10u + more.size());
  for (const auto& m : more)
    for (const auto& l : a) EXPECT_NE(m.voxel, l.voxel);
  // The same view sees every landmark it gave again; the opposite view none of them.
  EXPECT_EQ(landmarksHit(f.grid, pc, f.grid.landmarks()), int(f.grid.landmarks().size()));
  EXPECT_EQ(landmarksHit(f.grid, f.sensor.capture(axisView(0, -1)), f.grid.landmarks()), 0);
  LandmarkRequest bad;
  bad.count = -1;
  EXPECT_THROW(pickLandmarks(f.grid, pc, pose, k, bad), std::invalid_argument);
  bad.count = 1;
  bad.pminFraction = 0.0;
  EXPECT_THROW(pickLandmarks(f.grid, pc, pose, k, bad), std::invalid_argument);
}

TEST(ObservableSurface, CameraSpaceBoundsTheObservableVoxelsAndCoverageCountsThem) {
  Fixture f;
  const SurfaceGroundTruth truth(f.scene.object, f.grid);
  const StereoCamera camera = smallCamera();
  ObservableOptions options;
  options.positionSpacing = 0.5;
  options.heights = 2;
  options.reach = 3.0;
  CameraConstraints around{0.5, 1.5, -0.4, 0.8, 0.5};
  const auto mask = computeObservableSurface(f.scene, truth, camera, around, options);
  ASSERT_EQ(mask.size(), truth.surfaceMask().size());
  std::int64_t observable = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (mask[i]) {
      EXPECT_TRUE(truth.surfaceMask()[i]);
    }
    observable += mask[i];
  }
  // Cameras at 0.5-1.5 m around a box standing 0.53-1.33 m see all four sides; its top needs a
  // pitch of about 0.2 rad down from 1.5 m: seen too. Its bottom face (0.53 m above the ground)
  // is seen from 0.5 m looking up (pitch -0.4 with half the 25° fov).
  EXPECT_GT(observable, truth.size() / 2);
  // Cameras only far above the box looking level (pitch 0 ± half the fov) see no top face and
  // none of the sides' lower voxels: fewer.
  CameraConstraints high{3.5, 3.5, 0.0, 0.0, 0.5};
  const auto highMask = computeObservableSurface(f.scene, truth, camera, high, options);
  std::int64_t highCount = 0;
  for (auto m : highMask) highCount += m;
  EXPECT_LT(highCount, observable);
  // Coverage: the observable voxels occupied after a view are at most those the view hit.
  EXPECT_EQ(coveredCount(mask, f.grid.snapshot()), 0);
  f.grid.carve(f.sensor.capture(axisView(0, +1)));
  const GridSnapshot snap = f.grid.snapshot();
  const std::int64_t covered = coveredCount(mask, snap);
  EXPECT_GT(covered, 0);
  EXPECT_LE(covered, truth.coveredCount(snap));
  EXPECT_THROW(coveredCount(std::vector<std::uint8_t>(3, 1), snap), std::invalid_argument);
  EXPECT_THROW(computeObservableSurface(f.scene, truth, camera, {1.5, 0.5, 0, 0, 0}, options),
               std::invalid_argument);
  EXPECT_THROW(computeObservableSurface(f.scene, truth, camera, {0.5, 1.5, 0, 0, -1}, options),
               std::invalid_argument);
}

TEST(SurfaceGroundTruth, BoxSurfaceCountAndErrors) {
  // The box [−0.43, 0.37] × [−0.33, 0.27] × [0.53, 1.33] overlaps voxels −5..3, −4..2, 5..13
  // of the 0.1 m lattice: its surface voxels are the shell of that 9 × 7 × 9 block.
  Fixture f;
  const SurfaceGroundTruth t(f.scene.object, f.grid);
  EXPECT_EQ(t.size(), 9 * 7 * 9 - 7 * 5 * 7);
  EXPECT_EQ(t.coverage(f.grid), 0.0);
  OccupancyGrid tiny(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0.3, 0.3)),
                     0.1);
  EXPECT_THROW(SurfaceGroundTruth(f.scene.object, tiny), std::invalid_argument);
}

TEST(GridSnapshot, ProbabilitiesFromLogOddsWithOctomapClamping) {
  // OctoMap's model by hand: P = 1 / (1 + e^−L), L clamped to [log(0.12/0.88), log(0.97/0.03)].
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(0.0f), 0.5f);
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(occupancy::kHit), 0.7f);
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(occupancy::kMiss), 0.4f);
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(-50.0f), 0.12f);  // clamped
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(50.0f), 0.97f);   // clamped
  EXPECT_FLOAT_EQ(occupancy::probabilityOfLogOdds(std::nanf("")), 0.5f);

  Fixture f;
  f.grid.setOccupiedIsFinal(false);  // plain log-odds: the probabilities follow the updates
  f.grid.carve(f.sensor.capture(axisView(0, +1)));
  const GridSnapshot snap = f.grid.snapshot();
  ASSERT_TRUE(snap.hasProbabilities());
  const Eigen::Vector3i n = f.grid.dims();
  int free = 0, occupied = 0, unknown = 0;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const float l = f.grid.logOdds(i, j, k);
        const float p = snap.probability(i, j, k);
        if (std::isnan(l)) {
          ++unknown;
          EXPECT_EQ(p, 0.5f);
          continue;
        }
        EXPECT_NEAR(p, 1.0 / (1.0 + std::exp(-double(l))), 1e-6);
        EXPECT_GE(p, 0.1192f);
        EXPECT_LE(p, 0.9707f);
        // State and probability agree: occupied iff P > 0.5.
        EXPECT_EQ(snap.state(i, j, k) == VoxelState::Occupied, p > 0.5f);
        (p > 0.5f ? occupied : free)++;
      }
  EXPECT_GT(free, 100);
  EXPECT_GT(occupied, 50);
  EXPECT_GT(unknown, 100);
  // Outside the box: certain (free above the ground, occupied below).
  EXPECT_EQ(snap.probability(-1, 0, 5), 0.0f);
  EXPECT_EQ(snap.probability(0, 0, -1), 1.0f);
}

TEST(GridSnapshot, DefaultProbabilitiesAndBadValues) {
  GridSnapshot s = GridSnapshot::filled(Eigen::Vector3d::Zero(), 0.1, {2, 1, 1}, VoxelState::Free);
  s.set(1, 0, 0, VoxelState::Occupied);
  EXPECT_FALSE(s.hasProbabilities());
  EXPECT_FLOAT_EQ(s.probability(0, 0, 0), 0.12f);
  EXPECT_FLOAT_EQ(s.probability(1, 0, 0), 0.97f);
  s.setProbabilities({0.3f, 0.8f});
  EXPECT_FLOAT_EQ(s.probability(0, 0, 0), 0.3f);
  s.set(0, 0, 0, VoxelState::Unknown);  // set() resets the voxel to its state's default
  EXPECT_FLOAT_EQ(s.probability(0, 0, 0), 0.5f);
  EXPECT_THROW(s.setProbabilities({0.3f}), std::invalid_argument);
  EXPECT_THROW(s.setProbabilities({0.3f, 1.5f}), std::invalid_argument);
  EXPECT_THROW(s.setProbabilities({std::nanf(""), 0.5f}), std::invalid_argument);
  s.setProbabilities({});
  EXPECT_FALSE(s.hasProbabilities());
}
