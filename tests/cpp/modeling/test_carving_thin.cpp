// Carving frees only what a view saw whole (OccupancyGrid: shadows, and the opt-in frustum
// test): on the thin "figure" (limbs of 5–8 cm) at 0.1 m voxels, no observable surface voxel is
// ever made FREE by a ring of views, so every one stays recoverable (OCCUPIED, or UNKNOWN for a
// later view); plain carving clears some of them (the loss the rules prevent).
#include <gtest/gtest.h>

#include <cmath>

#include "humanoid_nbv/modeling/session.h"

using namespace hnbv;

namespace {

struct RingRun {
  std::int64_t maxFreeObservable = 0;   ///< most observable surface voxels FREE after any view
  std::int64_t occupiedObservable = 0;  ///< observable surface voxels OCCUPIED at the end
  std::int64_t observable = 0;
};

RingRun carveRing(double shadowDepth, bool frustumCheck) {
  const Scene scene = builtinScene("figure");
  const StereoCamera camera = StereoCamera::hrp2Default();
  OccupancyGrid grid(OccupancyGrid::regionAround(scene, 0.5), 0.1);
  grid.setShadowDepth(shadowDepth);
  grid.setFrustumCheck(frustumCheck);
  const SurfaceGroundTruth truth(scene.object, grid);
  ObservableOptions obs;
  obs.reach = 4.0;
  const std::vector<std::uint8_t> observable =
      computeObservableSurface(scene, truth, camera, NbvParameters().cameraConstraints(), obs);
  const StereoSensor sensor(scene, camera);
  RingRun out;
  for (std::uint8_t m : observable) out.observable += m;
  // 12 views on a ring of radius 2.5 m around the figure, two heights, aimed at z = 0.9 m.
  for (int i = 0; i < 12; ++i) {
    const double azimuth = 2 * kPi * i / 12;
    const double z = i % 2 ? 1.0 : 1.35;
    const Eigen::Vector3d c(2.5 * std::cos(azimuth), 2.5 * std::sin(azimuth), z);
    const double pitch = std::atan2(z - 0.9, 2.5);
    grid.carve(sensor.capture(CameraPose(c, Eigen::Vector3d(0, pitch, azimuth + kPi)), i));
    const GridSnapshot snap = grid.snapshot();
    std::int64_t freeObs = 0, occObs = 0;
    for (std::size_t v = 0; v < observable.size(); ++v) {
      if (!observable[v]) continue;
      freeObs += snap.states()[v] == VoxelState::Free;
      occObs += snap.states()[v] == VoxelState::Occupied;
    }
    out.maxFreeObservable = std::max(out.maxFreeObservable, freeObs);
    out.occupiedObservable = occObs;
  }
  return out;
}

}  // namespace

TEST(CarvingThinObject, NoObservableSurfaceVoxelIsMadeFree) {
  const RingRun whole = carveRing(1.0, true);  // shadows of 1 m + the frustum test
  ASSERT_GT(whole.observable, 50);
  EXPECT_EQ(whole.maxFreeObservable, 0);
  // The ring (two heights only) hits more than half of them; the rules keep voxels unknown,
  // they take no hit away (the same count as plain carving, below).
  EXPECT_GT(whole.occupiedObservable, 0.5 * whole.observable);

  const RingRun plain = carveRing(0.0, false);  // plain carving loses surface on this figure
  EXPECT_GT(plain.maxFreeObservable, 10);
  EXPECT_EQ(plain.occupiedObservable, whole.occupiedObservable);

  // Shadows alone keep all but the voxels at the images' edges.
  const RingRun shadows = carveRing(1.0, false);
  EXPECT_LT(shadows.maxFreeObservable, plain.maxFreeObservable / 4);
}

TEST(CarvingThinObject, ShadowDepthIsValidated) {
  OccupancyGrid grid(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)), 0.1);
  EXPECT_THROW(grid.setShadowDepth(-1.0), std::invalid_argument);
  EXPECT_THROW(grid.setShadowDepth(std::nan("")), std::invalid_argument);
  grid.setShadowDepth(0.0);
  EXPECT_EQ(grid.shadowDepth(), 0.0);
  EXPECT_EQ(OccupancyGrid(grid).shadowDepth(), 0.0);  // copies keep it
  grid.setShadowDepth(1.0);
  EXPECT_EQ(OccupancyGrid(grid).shadowDepth(), 1.0);
}
