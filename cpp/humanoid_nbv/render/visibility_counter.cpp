#include "humanoid_nbv/render/visibility_counter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

const OptionTable<RenderOptions>& RenderOptions::table() {
  using O = RenderOptions;
  using R = OptionRange;
  static const OptionTable<O> t = [] {
    OptionTable<O> t("RenderOptions", "render",
                     "Resolution and clipping of the visibility render (N_uv and pv_i).");
    t.optionalInteger("width", &O::width, "px", R::closed(1, 8192),
                      "Render width: the sensor intrinsics are rescaled to width × height; None "
                      "(both): the sensor's own size.")
        .optionalInteger("height", &O::height, "px", R::closed(1, 8192),
                         "Render height (see width).")
        .optionalReal("scale", &O::scale, "", R::leftOpen(0, 16),
                      "When set, overrides width/height: the sensor's size times this, rounded; "
                      "None: width/height.")
        .real("near_plane", &O::nearPlane, "m", R::above(0),
              "Depth along the optical axis below which nothing is seen.")
        .optionalReal("far_plane", &O::farPlane, "m", R::above(0),
                      "Depth beyond which nothing is seen; None: no limit (everything in the "
                      "snapshot box).")
        .check([](const O& o) {
          requireArg(o.width.has_value() == o.height.has_value(),
                     "render.width and render.height must both be set or both None (the "
                     "sensor's size), got ",
                     o.width ? std::to_string(*o.width) : "None", " × ",
                     o.height ? std::to_string(*o.height) : "None");
          if (o.farPlane)
            requireArg(*o.farPlane > o.nearPlane, "render.far_plane (", *o.farPlane,
                       " m) must be larger than render.near_plane (", o.nearPlane, " m)");
        });
    return t;
  }();
  return t;
}

void RenderOptions::validate() const { table().validate(*this); }

CameraIntrinsics RenderOptions::renderIntrinsics(const CameraIntrinsics& sensor) const {
  validate();
  sensor.validate();
  if (scale) {
    const int w = std::max(1, static_cast<int>(std::lround(sensor.width * *scale)));
    const int h = std::max(1, static_cast<int>(std::lround(sensor.height * *scale)));
    requireArg(w <= 8192 && h <= 8192, "render.scale ", *scale, " gives ", w, "×", h,
               " pixels, more than 8192");
    return sensor.scaled(w, h);
  }
  if (!width) return sensor;  // both unset (validated)
  return sensor.scaled(*width, *height);
}

// ---------------------------------------------------------------------------------------------

VoxelIds::VoxelIds(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks)
    : dims_(snapshot.dims()) {
  landmarkIds_.reserve(landmarks.size());
  for (std::size_t n = 0; n < landmarks.size(); ++n) {
    const Eigen::Vector3i& v = landmarks[n].voxel;
    requireArg(snapshot.contains(v.x(), v.y(), v.z()), "landmark ", n, " voxel (", v.x(), ", ",
               v.y(), ", ", v.z(), ") is outside the snapshot");
    const std::int64_t index = snapshot.index(v.x(), v.y(), v.z());
    auto it = std::find(landmarkIdVoxels_.begin(), landmarkIdVoxels_.end(), index);
    if (it == landmarkIdVoxels_.end()) {
      landmarkIdVoxels_.push_back(index);
      landmarkIds_.push_back(static_cast<std::uint32_t>(landmarkIdVoxels_.size()));
    } else {
      landmarkIds_.push_back(static_cast<std::uint32_t>(it - landmarkIdVoxels_.begin()) + 1);
    }
  }
  requireArg(snapshot.size() + static_cast<std::int64_t>(landmarks.size()) < 0xFFFFFFF0ll,
             "snapshot too large for 32-bit voxel ids: ", snapshot.size(), " voxels");
  voxelCount_ = static_cast<std::uint32_t>(snapshot.size());
  landmarksByVoxel_.reserve(landmarkIdVoxels_.size());
  for (std::size_t n = 0; n < landmarkIdVoxels_.size(); ++n)
    landmarksByVoxel_.emplace_back(landmarkIdVoxels_[n], static_cast<std::uint32_t>(n + 1));
  std::sort(landmarksByVoxel_.begin(), landmarksByVoxel_.end());
}

std::int64_t VoxelIds::voxelOfId(std::uint32_t id) const {
  if (isLandmarkId(id)) return landmarkIdVoxels_[id - 1];
  if (isUnknownId(id)) return static_cast<std::int64_t>(id - unknownIdBase());
  return -1;
}

Eigen::Vector3i VoxelIds::voxelCoordsOfId(std::uint32_t id) const {
  const std::int64_t index = voxelOfId(id);
  requireArg(index >= 0, "id ", id, " names no voxel (valid: 1 … ", idCount() - 1, ")");
  const std::int64_t plane = static_cast<std::int64_t>(dims_.y()) * dims_.z();
  return {static_cast<int>(index / plane), static_cast<int>((index % plane) / dims_.z()),
          static_cast<int>(index % dims_.z())};
}

std::size_t VoxelIds::byteSize() const {
  return sizeof(*this) + landmarkIdVoxels_.capacity() * sizeof(std::int64_t) +
         landmarkIds_.capacity() * sizeof(std::uint32_t) +
         landmarksByVoxel_.capacity() * sizeof(landmarksByVoxel_[0]);
}

void VoxelIds::landmarkPixelsFromIdCounts(const std::vector<std::int32_t>& perId,
                                          std::vector<std::int32_t>& out) const {
  out.resize(landmarkIds_.size());
  for (std::size_t n = 0; n < landmarkIds_.size(); ++n) out[n] = perId[landmarkIds_[n]];
}

// ---------------------------------------------------------------------------------------------

IdTally::IdTally(const VoxelIds* ids) { reset(ids); }

void IdTally::reset(const VoxelIds* ids) {
  ids_ = ids;
  landmarkIdCount_ = ids ? ids->landmarkIdCount() : 0;
  stamps_.assign(ids ? ids->idCount() : 1, 0u);
  landmarkIdPixels_.assign(landmarkIdCount_ + 1, 0);
  generation_ = 0;
  seen_.clear();
  unknownPixels_ = 0;
}

void IdTally::begin() {
  if (++generation_ == 0) {  // wrapped after 2^32 views: clear once
    std::fill(stamps_.begin(), stamps_.end(), 0u);
    generation_ = 1;
  }
  std::fill(landmarkIdPixels_.begin(), landmarkIdPixels_.end(), 0);
  unknownPixels_ = 0;
  seen_.clear();
}

VisibilityCounts IdTally::result() const {
  VisibilityCounts c;
  c.unknownVoxels = static_cast<std::int64_t>(seen_.size());
  c.unknownPixels = unknownPixels_;
  if (ids_) ids_->landmarkPixelsFromIdCounts(landmarkIdPixels_, c.landmarkPixels);
  return c;
}

std::vector<std::int64_t> IdTally::visibleUnknownIds() const {
  std::vector<std::int64_t> out(seen_.begin(), seen_.end());
  std::sort(out.begin(), out.end());
  return out;
}

// ---------------------------------------------------------------------------------------------

VisibilityCounter::~VisibilityCounter() = default;  // key function: one vtable, in this library

IdImage VisibilityCounter::renderIds(const CameraPose&) {
  throw std::logic_error(concat("the '", backendName(), "' backend does not produce id images"));
}

std::vector<std::int64_t> VisibilityCounter::visibleUnknownIds(const CameraPose& pose) {
  const IdImage image = renderIds(pose);
  const VoxelIds& ids = voxelIds();
  std::vector<std::int64_t> out;
  for (std::uint32_t id : image.ids)
    if (ids.isUnknownId(id)) out.push_back(id);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

const VoxelIds& VisibilityCounter::voxelIds() const {
  throw std::logic_error(concat("the '", backendName(), "' backend has no voxel id numbering"));
}

std::vector<VisibilityCounts> countBatch(VisibilityCounter& counter,
                                         const std::vector<CameraPose>& poses) {
  std::vector<VisibilityCounts> out;
  out.reserve(poses.size());
  for (const CameraPose& pose : poses) out.push_back(counter.count(pose));
  return out;
}

}  // namespace hnbv
