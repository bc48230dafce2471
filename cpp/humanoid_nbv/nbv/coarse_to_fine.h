#pragma once
// Coarse-to-fine counting for the NBV search (issue 20, opt-in): the search runs on a planner
// whose visibility renders are `factor` times smaller in each direction (factor² fewer pixels:
// each evaluation is cheaper), then the best few starts' poses are counted again at the full
// resolution and the lowest full-resolution f_e wins. N_uv at the coarse resolution misses
// voxels smaller than a coarse pixel, so the search may end elsewhere than at full resolution:
// this is a trade of planning quality for time, measured in BENCHMARKS.md "NBV worker pool".
#include <memory>
#include <vector>

#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/nbv/planner.h"
#include "humanoid_nbv/nbv/search.h"

namespace hnbv {

/// The render of a coarse search: width and height divided by `factor` (rounded, at least 1
/// pixel), the far plane kept. factor ≥ 1.
RenderOptions coarseRender(const RenderOptions& full, const CameraIntrinsics& sensor, int factor);

/// The landmarks with pmin_i (eq. 7, pixels) in the pixels of `coarse` instead of `full`: each
/// scaled by the ratio of the pixel areas (coarse fx·fy over full fx·fy), at least 1 pixel as
/// when picked.
std::vector<Landmark> landmarksForRender(std::vector<Landmark> landmarks,
                                         const CameraIntrinsics& full,
                                         const CameraIntrinsics& coarse);

/// `coarse` (a search's result on the coarse planner) finished on the full planner: the
/// `candidates` best starts (lowest coarse value first, start order on ties) have their best
/// pose (bestWrapped) evaluated on `full` with `parameters` installed (the whole search's:
/// full.parametersAt(current)); the lowest full-resolution f_e wins (the better start on ties).
/// The result's best and breakdown are the winner's (at full resolution), its starts and history
/// the coarse search's, evaluations + the candidates' evaluations.
NbvSearchResult refineAtFullResolution(NbvPlanner& full, NbvSearchResult coarse,
                                       const NbvParameters& parameters, int candidates);

}  // namespace hnbv
