#pragma once
// A constructed planning snapshot whose best view is known: a known (occupied) wall at
// x ∈ [0, 0.2] m with one window (y ∈ [−0.4, 0.4], z ∈ [1.0, 1.6]); behind it a free gap
// (default 2 m), then an unknown block 0.8 m deep spanning the room; every other voxel of the
// box is known occupied, so the unknown region is visible only through the window, from x < 0.
// Through the window a camera sees a patch of the block's face that grows as it comes closer
// (magnification (D + gap)/D) until the 25° field of view no longer covers the window.
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/snapshot.h"

namespace hnbv::testing {

struct WindowScene {
  GridSnapshot snapshot;
  std::vector<Landmark> landmarks;
  CameraIntrinsics intrinsics;

  explicit WindowScene(int width = 32, int height = 24, int gapVoxels = 10)
      : intrinsics(CameraIntrinsics::fromHorizontalFov(25.0, width, height)) {
    const double r = 0.2;
    const int blockEnd = 1 + gapVoxels + 4;
    // x ∈ [0, 0.2·(blockEnd + 1)], y ∈ [−1.6, 1.6], z ∈ [0, 3.2].
    snapshot =
        GridSnapshot::filled({0.0, -1.6, 0.0}, r, {blockEnd + 1, 16, 16}, VoxelState::Occupied);
    for (int i = 1; i < blockEnd; ++i)
      for (int j = 2; j < 14; ++j)
        for (int k = 1; k < 14; ++k)
          snapshot.set(i, j, k, i <= gapVoxels ? VoxelState::Free : VoxelState::Unknown);
    for (int j = 6; j < 10; ++j)  // window y ∈ [−0.4, 0.4]
      for (int k = 5; k < 8; ++k) snapshot.set(0, j, k, VoxelState::Free);  // z ∈ [1.0, 1.6]
    // Three landmarks on the wall's front face around the window, facing −x.
    const int voxels[3][3] = {{0, 4, 6}, {0, 11, 6}, {0, 8, 9}};
    for (int n = 0; n < 3; ++n) {
      Landmark l;
      l.id = n;
      l.voxel = {voxels[n][0], voxels[n][1], voxels[n][2]};
      l.position = snapshot.center(l.voxel.x(), l.voxel.y(), l.voxel.z());
      l.normal = {-1.0, 0.0, 0.0};
      l.minPixels = 2.0;
      landmarks.push_back(l);
    }
  }
};

}  // namespace hnbv::testing
