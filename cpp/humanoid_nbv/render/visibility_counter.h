#pragma once
// What the NBV search asks of a camera pose (paper §II-A): one render gives N_uv, the unknown
// pixel count and every landmark's visible pixels pv_i (eq. 7).
//
// What "visible" means, for every backend alike: through the pixel centre (u + 0.5, v + 0.5)
// of the render resolution (CameraIntrinsics' image convention), the ray from the camera
// C + t·R·(1, −(u+0.5−cx)/fx, −(v+0.5−cy)/fy), t ∈ [near, far] being the depth along the optical
// axis (m), sees the first voxel face that it crosses from a free voxel into a non-free one
// (unknown or occupied) — exactly the faces that the GL backends draw (faces bordering free
// space, back faces culled, clipped by the near and far planes).
#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/snapshot.h"

namespace hnbv {

/// The volumetric information-gain metrics of Delmerico et al. 2018 and Kriegel et al. 2015
/// (definitions and sources: render/information_gain.h, docs/information_gain.md). None: the
/// counter computes N_uv only.
enum class GainMetric : std::int8_t {
  None = -1,
  OcclusionAware = 0,   ///< OA
  UnobservedVoxel = 1,  ///< UV
  RearSideVoxel = 2,    ///< RSV
  RearSideEntropy = 3,  ///< RSE
  ProximityCount = 4,   ///< PC
  AverageEntropy = 5,   ///< AE
  VasquezGomez = 6,     ///< VG (area factor)
  Kriegel = 7,          ///< Kriegel's entropy sum
};

struct VisibilityCounts {
  std::int64_t unknownVoxels = 0;  ///< N_uv: distinct unknown voxels visible
  std::int64_t unknownPixels = 0;  ///< pixels showing an unknown voxel (earlier criterion)
  std::vector<std::int32_t> landmarkPixels;  ///< pv_i, indexed like the landmark list
  /// Which information-gain metric `gain` holds (None for the plain visibility backends).
  GainMetric gainMetric = GainMetric::None;
  double gain = 0.0;  ///< that metric's value at the pose (units: information_gain.h)
};

/// Resolution and clipping of the visibility render.
struct RenderOptions {
  /// Pixels: the sensor intrinsics are rescaled to width × height. Both unset (the default):
  /// the sensor's own intrinsics; one set alone is an error. NBV searches usually render smaller
  /// than the sensor (160×120 for a 320×240 camera: a quarter of the cost, BENCHMARKS.md).
  std::optional<int> width;
  std::optional<int> height;
  /// When set, overrides width/height: the sensor's own resolution times `scale`
  /// (e.g. 0.5 for half the sensor's size), rounded; in (0, 16].
  std::optional<double> scale;
  double nearPlane = 0.05;  ///< m, depth along the optical axis below which nothing is seen
  /// m; nullopt = no limit (everything in the snapshot box is in range).
  std::optional<double> farPlane;

  /// width × height pixels, every other field its default.
  static RenderOptions ofSize(int width, int height) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    return o;
  }
  /// The field table (core/options.h); defaults are the member initialisers above.
  static const OptionTable<RenderOptions>& table();
  /// Throws std::invalid_argument naming the bad field ("render.far_plane ...").
  void validate() const;
  /// The intrinsics used for rendering: `sensor` rescaled to this resolution.
  CameraIntrinsics renderIntrinsics(const CameraIntrinsics& sensor) const;
};

/// Per-pixel ids of one render: width × height, row-major, row 0 the top image row (v = 0).
/// Id 0: nothing, or a known occupied voxel; 1 ≤ id ≤ VoxelIds::landmarkIdCount(): a landmark
/// voxel; larger ids: one border unknown voxel each (see VoxelIds for the mapping to voxels).
struct IdImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> ids;
  std::uint32_t at(int u, int v) const { return ids[static_cast<std::size_t>(v) * width + u]; }
};

/// The id numbering shared by every backend of one snapshot: landmark voxels first (one id per
/// distinct voxel, 1 … L; landmarks sharing a voxel share it; a landmark takes precedence over
/// the voxel's state), then every unknown voxel: id = 1 + L + its linear index
/// (GridSnapshot::index), an affine function of (i, j, k), so that the GL backend can draw a
/// whole rectangle of unknown faces as one quad and compute each pixel's id in the shader.
class VoxelIds {
 public:
  VoxelIds() = default;
  /// Throws std::invalid_argument if a landmark's voxel is outside the snapshot or the ids do
  /// not fit in 32 bits.
  VoxelIds(const GridSnapshot& snapshot, const std::vector<Landmark>& landmarks);

  /// Largest id + 1 (ids are 0 … idCount() − 1).
  std::uint32_t idCount() const { return 1 + landmarkIdCount() + voxelCount_; }
  std::uint32_t landmarkIdCount() const {
    return static_cast<std::uint32_t>(landmarkIdVoxels_.size());
  }
  std::size_t landmarkCount() const { return landmarkIds_.size(); }
  bool isLandmarkId(std::uint32_t id) const { return id >= 1 && id <= landmarkIdCount(); }
  bool isUnknownId(std::uint32_t id) const { return id > landmarkIdCount() && id < idCount(); }
  /// The id of landmark number `landmark` (index in the landmark list).
  std::uint32_t idOfLandmark(std::size_t landmark) const { return landmarkIds_[landmark]; }
  /// Id of the voxel with linear index `index` and state `state`: its landmark id, else
  /// 1 + L + index when unknown, else 0.
  /// O(log L) (a sorted copy of the landmark voxels): the face mesh asks it for every border
  /// voxel and the ray cast for every pixel, with hundreds of landmarks late in a run.
  std::uint32_t idOfVoxel(std::int64_t index, VoxelState state) const {
    if (!landmarksByVoxel_.empty()) {
      const auto it = std::lower_bound(landmarksByVoxel_.begin(), landmarksByVoxel_.end(), index,
                                       [](const std::pair<std::int64_t, std::uint32_t>& e,
                                          std::int64_t i) { return e.first < i; });
      if (it != landmarksByVoxel_.end() && it->first == index) return it->second;
    }
    return state == VoxelState::Unknown ? 1 + landmarkIdCount() + static_cast<std::uint32_t>(index)
                                        : 0u;
  }
  /// The id that unknown voxel `index` gets when it is not a landmark.
  std::uint32_t unknownIdBase() const { return 1 + landmarkIdCount(); }
  /// Linear voxel index of a non-zero id; −1 for 0 or an id out of range.
  std::int64_t voxelOfId(std::uint32_t id) const;
  /// Voxel coordinates (i, j, k) of a non-zero id (std::invalid_argument for 0 or out of range).
  Eigen::Vector3i voxelCoordsOfId(std::uint32_t id) const;
  /// Linear index of landmark id `id` (1 … L).
  std::int64_t landmarkVoxel(std::uint32_t id) const { return landmarkIdVoxels_[id - 1]; }
  /// Bytes held.
  std::size_t byteSize() const;

  /// Landmark pixel counts from per-id counts (ids 1 … landmarkIdCount()).
  void landmarkPixelsFromIdCounts(const std::vector<std::int32_t>& perId,
                                  std::vector<std::int32_t>& out) const;

 private:
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  std::uint32_t voxelCount_ = 0;
  std::vector<std::int64_t> landmarkIdVoxels_;  // linear index of landmark id (1 + n)
  // (linear index, landmark id), sorted by index: idOfVoxel's lookup.
  std::vector<std::pair<std::int64_t, std::uint32_t>> landmarksByVoxel_;
  std::vector<std::uint32_t> landmarkIds_;  // per landmark in the list: its id
};

/// Counts distinct ids with a stamp array (no clearing between views: one generation number
/// per view) and gathers the pixel counts of one view.
class IdTally {
 public:
  explicit IdTally(const VoxelIds* ids = nullptr);
  void reset(const VoxelIds* ids);
  /// Starts a view.
  void begin();
  void add(std::uint32_t id) { addRun(id, 1); }
  /// add(id) `n` times (a run of equal pixels: one stamp check).
  void addRun(std::uint32_t id, std::int64_t n) {
    if (id == 0 || n <= 0) return;
    if (id <= landmarkIdCount_) {
      landmarkIdPixels_[id] += static_cast<std::int32_t>(n);
      return;
    }
    if (id >= stamps_.size()) return;  // cannot happen with a consistent renderer; ignore
    unknownPixels_ += n;
    if (stamps_[id] != generation_) {
      stamps_[id] = generation_;
      seen_.push_back(id);
    }
  }
  /// Ends the view.
  VisibilityCounts result() const;
  /// Distinct unknown ids of the view, sorted.
  std::vector<std::int64_t> visibleUnknownIds() const;

 private:
  const VoxelIds* ids_ = nullptr;
  std::uint32_t landmarkIdCount_ = 0;
  std::vector<std::uint32_t> stamps_;
  std::uint32_t generation_ = 0;
  std::int64_t unknownPixels_ = 0;
  std::vector<std::uint32_t> seen_;
  std::vector<std::int32_t> landmarkIdPixels_;  // indexed by id (0 unused)
};

/// Interface of every visibility backend (GL renderers, exact CPU ray cast, OctoMap castRay).
/// Implementations are bound to one planning snapshot and its landmarks. Every backend of
/// this library is safe to share between threads: its queries are serialised by a mutex (one
/// counter counts one view at a time; for parallel counting use one counter per thread, or
/// processes for GL: docs/thread_model.md).
class VisibilityCounter {
 public:
  virtual ~VisibilityCounter();
  virtual VisibilityCounts count(const CameraPose& pose) = 0;
  /// Name of the backend ("osmesa", "egl", "raycast"; the baselines "octomap", "octomap_camera").
  virtual const char* backendName() const = 0;

  /// The per-pixel ids of one view (the render backends implement it; the default throws
  /// std::logic_error).
  virtual IdImage renderIds(const CameraPose& pose);
  /// Sorted distinct unknown ids visible from `pose` (map them to voxels with voxelIds()).
  /// The default derives them from renderIds().
  virtual std::vector<std::int64_t> visibleUnknownIds(const CameraPose& pose);
  /// The id numbering (the default throws std::logic_error).
  virtual const VoxelIds& voxelIds() const;
};

/// Counts for many poses, in order (sequential; see ParallelCounter in Python for both cores).
std::vector<VisibilityCounts> countBatch(VisibilityCounter& counter,
                                         const std::vector<CameraPose>& poses);

/// Names accepted by makeVisibilityCounter: "gl" (defaultGLBackend(), falling back to the other
/// GL backend), "osmesa", "egl" and "raycast" (the exact CPU reference). The OctoMap castRay
/// baselines that the benchmarks compare against are not user backends
/// (benchmarks/baselines/octomap_visibility_counter.h).
std::vector<std::string> visibilityBackendNames();

/// A counter of the named backend (std::invalid_argument listing the valid names otherwise;
/// std::runtime_error when a GL backend cannot start, saying what was tried).
std::unique_ptr<VisibilityCounter> makeVisibilityCounter(const std::string& backend,
                                                         const GridSnapshot& snapshot,
                                                         const std::vector<Landmark>& landmarks,
                                                         const CameraIntrinsics& intrinsics,
                                                         const RenderOptions& options = {});

}  // namespace hnbv
