#pragma once
// Model quality against the ground truth (issue 17): what a misregistered map gets wrong.
#include <cstdint>

#include "humanoid_nbv/grid/ground_truth.h"
#include "humanoid_nbv/grid/snapshot.h"

namespace hnbv {

struct ModelQuality {
  std::int64_t surfaceVoxels = 0;    ///< surface voxels of the ground truth
  std::int64_t surfaceOccupied = 0;  ///< of them OCCUPIED in the map ("correct")
  std::int64_t occupiedVoxels = 0;   ///< OCCUPIED voxels of the ROI
  /// OCCUPIED ROI voxels the true mesh does not intersect (SurfaceGroundTruth::intersectedMask):
  /// "misplaced" — occupied voxels outside the true surface.
  std::int64_t occupiedOffSurface = 0;
  /// Of those, the ones with no intersected voxel among their 26 neighbours either: more than
  /// one voxel off the true surface (a one-voxel error is the lattice's own quantisation).
  std::int64_t occupiedFarFromSurface = 0;
};

/// Throws std::invalid_argument when the snapshot's lattice is not the ground truth's.
ModelQuality modelQuality(const SurfaceGroundTruth& truth, const GridSnapshot& snapshot);

}  // namespace hnbv
