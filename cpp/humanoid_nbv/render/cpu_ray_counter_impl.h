#pragma once
// Member definitions of detail::CpuRayCounter (raycast_visibility_counter.h), for the translation
// units that instantiate it for their caster: the exact ray cast (render/) and the OctoMap
// castRay baseline of the tests and benchmarks (benchmarks/baselines/).
#include <mutex>

#include "humanoid_nbv/render/raycast_visibility_counter.h"

namespace hnbv {

namespace detail {

template <typename Derived>
CpuRayCounter<Derived>::CpuRayCounter(const GridSnapshot& snapshot,
                                      const std::vector<Landmark>& landmarks,
                                      const CameraIntrinsics& intrinsics,
                                      const RenderOptions& options)
    : intrinsics_(options.renderIntrinsics(intrinsics)),
      options_(options),
      ids_(snapshot, landmarks) {
  tally_.reset(&ids_);
}

template <typename Derived>
VisibilityCounts CpuRayCounter<Derived>::count(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  return countLocked(pose);
}

template <typename Derived>
VisibilityCounts CpuRayCounter<Derived>::countLocked(const CameraPose& pose) {
  tally_.begin();
  self().castAll(pose, [&](int, int, std::int64_t index) {
    if (index >= 0) tally_.add(ids_.idOfVoxel(index, self().stateOf(index)));
  });
  return tally_.result();
}

template <typename Derived>
std::vector<std::int64_t> CpuRayCounter<Derived>::visibleUnknownIds(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);
  countLocked(pose);
  return tally_.visibleUnknownIds();
}

template <typename Derived>
IdImage CpuRayCounter<Derived>::renderIds(const CameraPose& pose) {
  std::lock_guard<std::mutex> lock(mutex_);  // castAll may use per-counter scratch
  IdImage image;
  image.width = intrinsics_.width;
  image.height = intrinsics_.height;
  image.ids.assign(static_cast<std::size_t>(image.width) * image.height, 0u);
  self().castAll(pose, [&](int u, int v, std::int64_t index) {
    if (index >= 0)
      image.ids[static_cast<std::size_t>(v) * image.width + u] =
          ids_.idOfVoxel(index, self().stateOf(index));
  });
  return image;
}

}  // namespace detail

}  // namespace hnbv
