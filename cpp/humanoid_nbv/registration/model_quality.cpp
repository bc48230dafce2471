#include "humanoid_nbv/registration/model_quality.h"

#include "humanoid_nbv/core/check.h"

namespace hnbv {

ModelQuality modelQuality(const SurfaceGroundTruth& truth, const GridSnapshot& s) {
  requireArg(s.dims() == truth.dims() && (s.origin() - truth.origin()).norm() < 1e-9 &&
                 std::abs(s.resolution() - truth.resolution()) < 1e-12,
             "modelQuality: the snapshot's lattice is not the ground truth's");
  ModelQuality q;
  q.surfaceVoxels = truth.size();
  q.surfaceOccupied = truth.coveredCount(s);
  const std::vector<std::uint8_t>& hit = truth.intersectedMask();
  const Eigen::Vector3i d = s.dims();
  for (int i = 0; i < d.x(); ++i)
    for (int j = 0; j < d.y(); ++j)
      for (int k = 0; k < d.z(); ++k) {
        const std::int64_t idx = s.index(i, j, k);
        if (s.states()[std::size_t(idx)] != VoxelState::Occupied) continue;
        ++q.occupiedVoxels;
        if (hit[std::size_t(idx)]) continue;
        ++q.occupiedOffSurface;
        bool near = false;
        for (int a = -1; a <= 1 && !near; ++a)
          for (int b = -1; b <= 1 && !near; ++b)
            for (int c = -1; c <= 1 && !near; ++c)
              if (s.contains(i + a, j + b, k + c) && hit[std::size_t(s.index(i + a, j + b, k + c))])
                near = true;
        if (!near) ++q.occupiedFarFromSurface;
      }
  return q;
}

}  // namespace hnbv
