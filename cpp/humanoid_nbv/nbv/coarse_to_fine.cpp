#include "humanoid_nbv/nbv/coarse_to_fine.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"

namespace hnbv {

RenderOptions coarseRender(const RenderOptions& full, const CameraIntrinsics& sensor, int factor) {
  requireArg(factor >= 1, "coarse render factor must be >= 1, got ", factor);
  const CameraIntrinsics k = full.renderIntrinsics(sensor);
  RenderOptions coarse = full;
  coarse.width = std::max(1, static_cast<int>(std::lround(double(k.width) / factor)));
  coarse.height = std::max(1, static_cast<int>(std::lround(double(k.height) / factor)));
  return coarse;
}

std::vector<Landmark> landmarksForRender(std::vector<Landmark> landmarks,
                                         const CameraIntrinsics& full,
                                         const CameraIntrinsics& coarse) {
  const double area = (coarse.fx * coarse.fy) / (full.fx * full.fy);
  requireArg(std::isfinite(area) && area > 0, "landmarksForRender: invalid intrinsics");
  for (Landmark& l : landmarks) l.minPixels = std::max(1.0, l.minPixels * area);
  return landmarks;
}

NbvSearchResult refineAtFullResolution(NbvPlanner& full, NbvSearchResult coarse,
                                       const NbvParameters& parameters, int candidates) {
  requireArg(candidates >= 1, "refine candidates must be >= 1, got ", candidates);
  requireArg(!coarse.starts.empty(), "refineAtFullResolution: the search has no starts");
  const auto t0 = SteadyClock::now();
  std::vector<std::size_t> order(coarse.starts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return coarse.starts[a].value < coarse.starts[b].value;
  });
  order.resize(std::min(order.size(), static_cast<std::size_t>(candidates)));
  EvaluationFunction& f = full.evaluationFunction();
  const ScopedParameters scoped(f, parameters);
  bool first = true;
  for (std::size_t s : order) {
    const TermBreakdown b = f.evaluate(coarse.starts[s].bestWrapped);
    ++coarse.evaluations;
    if (first || b.fE < coarse.breakdown.fE) {
      coarse.best = coarse.starts[s].bestWrapped;
      coarse.breakdown = b;
      if (!first)
        coarse.stopReason = concat(coarse.stopReason, "; at full resolution start ", s, " won");
      first = false;
    }
  }
  coarse.seconds += secondsSince(t0);
  return coarse;
}

}  // namespace hnbv
