#pragma once
// The occupancy grid of the modeling session (paper §II-A): unknown / free / occupied voxels over
// a region of interest (ROI) around the object, carved from the virtual stereo point clouds.
//
// Storage. The ROI's log-odds live in a dense array on the same voxel lattice as OctoMap's keys
// (voxel boundaries at integer multiples of the resolution), which carving and snapshots read
// and write directly; an octomap::OcTree mirrors them and is brought up to date lazily, when
// octree() or save() is called (only the voxels changed since the last sync are written).
// BENCHMARKS.md ("Space carving") measures this against OcTree::insertPointCloud.
//
// Voxel states. Inside the ROI a voxel is UNKNOWN until a ray has updated it once; it is then
// KNOWN, and OCCUPIED when its log-odds is > 0 (probability > 0.5, OctoMap's default occupancy
// threshold), FREE otherwise. Updates use OctoMap's defaults: a hit adds log(0.7/0.3) ≈ +0.847,
// a miss adds log(0.4/0.6) ≈ −0.405, clamped to [log(0.12/0.88), log(0.97/0.03)] ≈ [−1.99, 3.48].
//
// Occupied is final (default; setOccupiedIsFinal(false) restores plain log-odds). The virtual
// sensor is exact up to its quantisation, so a hit means the voxel holds surface, while a ray
// crossing the free part of a voxel that holds surface elsewhere (grazing a face from another
// view) is no evidence against it. Plain log-odds let two or three such grazing rays clear
// face voxels seen once (measured: 6-view box coverage 0.66 instead of 1.0). So in carve() a hit
// first raises a negative log-odds to 0 and then adds kHit, and a miss leaves an OCCUPIED voxel
// alone: a voxel ever hit is OCCUPIED, whatever the order of the views. With a noisy sensor this
// keeps spurious hits too (they lie within about a depth-noise of the surface).
//
// A view frees only what it saw whole. A voxel may hold surface that a view cannot see while
// its rays cross the voxel's empty part: the back of a limb thinner than a voxel, hidden by its
// front; a limb behind another; surface just outside the image while the border rays cross the
// voxel's other part. Plain carving makes such a voxel FREE; no view then counts it as unknown,
// so no planner goes to look at it, and it is lost for good (measured on the thin "figure" at
// 0.1 m: 28 of 109 observable surface voxels of a run ended free). OctoMap's insertPointCloud
// only makes a hit win over free passes of the same scan (as carve() does). So carve() also
// leaves alone (UNKNOWN, or what they were) the voxels that the view saw only in part:
//   - shadows (opt-in, setShadowDepth(), e.g. 1 m): the voxels within that distance behind a
//     measured object point along its ray, unless a point of the view hits them;
//   - the frustum (opt-in, setFrustumCheck()): voxels with a corner outside the pyramid of the
//     view's pixel rays (beside the image, beyond Z = maxRange, behind the camera).
// A later view that sees into them hits or clears them. With both rules no observable surface
// voxel of the figure is ever made free by a ring of views (tests/cpp/modeling). Both are off by
// default: the voxels they keep unknown (behind walls seen through windows, at the images'
// edges) draw the NBV on the house — measured, 66 views to 90 % instead of 59 with either —
// so they are for thin objects (ModelingOptions::shadowDepth, frustumCheck). Cost:
// BENCHMARKS.md "Space carving".
//
// Outside the ROI the environment is known: voxels whose centre is below z = 0 are the ground
// (OCCUPIED), everything else FREE (as GridSnapshot).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/core/use_guard.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace octomap {
class OcTree;
}

namespace hnbv {

/// Voxels whose state changed in one carve() (each voxel counted once per call).
struct CarveStats {
  std::int64_t newlyFree = 0;        ///< became FREE (from UNKNOWN or OCCUPIED)
  std::int64_t newlyOccupied = 0;    ///< became OCCUPIED (from UNKNOWN or FREE)
  std::int64_t revealed = 0;         ///< were UNKNOWN and are now known
  std::int64_t freeUpdates = 0;      ///< distinct ROI voxels updated as free (miss)
  std::int64_t occupiedUpdates = 0;  ///< distinct ROI voxels updated as occupied (hit)
  std::int64_t rays = 0;             ///< rays cast (hits + free rays)
  std::int64_t shadowed = 0;         ///< distinct ROI voxels left alone in a hit's shadow (not hit)
  std::int64_t partlySeen = 0;       ///< free updates skipped: voxel partly outside the view's rays
};

class OccupancyGrid {
 public:
  /// Log-odds of OctoMap's defaults (see the file comment).
  static constexpr float kHit = occupancy::kHit, kMiss = occupancy::kMiss;
  static constexpr float kClampMin = occupancy::kClampMin, kClampMax = occupancy::kClampMax;

  /// `regionOfInterest` (world, m) is grown to whole voxels of the lattice (min down, max up),
  /// and its z range always starts at 0. Throws std::invalid_argument on a non-positive or
  /// non-finite resolution, a non-finite or empty ROI, an ROI entirely below z = 0, or more
  /// than 2^26 voxels (about 0.3 GB) or outside OctoMap's key range.
  explicit OccupancyGrid(const Eigen::AlignedBox3d& regionOfInterest, double resolution = 0.1);
  ~OccupancyGrid();
  OccupancyGrid(OccupancyGrid&&) noexcept;
  OccupancyGrid& operator=(OccupancyGrid&&) noexcept;
  OccupancyGrid(const OccupancyGrid& other);
  OccupancyGrid& operator=(const OccupancyGrid& other);

  /// The scene object's bounds grown by `margin` (m, ≥ 0) on every side (z from 0).
  static Eigen::AlignedBox3d regionAround(const Scene& scene, double margin = 0.5);

  double resolution() const { return resolution_; }
  /// The aligned ROI (world, m) and its voxel counts (nx, ny, nz); voxel (i, j, k) spans
  /// origin + r·[i, i+1) × … as in GridSnapshot.
  const Eigen::AlignedBox3d& region() const { return region_; }
  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  std::int64_t numVoxels() const { return static_cast<std::int64_t>(logOdds_.size()); }
  /// Throws std::invalid_argument unless `box` (e.g. the object's bounds) lies inside the ROI.
  void requireContains(const Eigen::AlignedBox3d& box, const char* what = "object") const;

  /// Space carving of one view: every ray from `sensorOrigin` to a point of the cloud makes the
  /// ROI voxels it crosses free and the voxel holding the point occupied (the point is nudged
  /// 1 µm along the ray so that a surface on a voxel boundary marks the voxel behind it); every
  /// free ray (cloud.freeRayEnds) makes the voxels up to its end free. Within one call a voxel
  /// is updated once, and occupied wins over free (as OctoMap's insertPointCloud), so carving
  /// the same view twice changes no state. Points of the ground (triangle id kGroundHit) only
  /// clear their ray: the ground is known, and depth quantisation puts some of them just above
  /// z = 0. A voxel the view saw only in part (in a shadow, or partly outside the pyramid of
  /// the pixel rays when sensorOrigin is the cloud's own origin) gets no update (file comment).
  /// Points or rays outside the ROI update nothing outside it. Throws on a non-finite origin or
  /// point.
  CarveStats carve(const PointCloud& cloud, const Eigen::Vector3d& sensorOrigin);
  CarveStats carve(const PointCloud& cloud) { return carve(cloud, cloud.origin); }

  /// The baseline: the same update through octomap::OcTree::insertPointCloud on the octree
  /// (points with maxrange −1, then the free ray ends truncated at just under maxRange; no
  /// bounding-box limit, which would drop every ray ending outside it), then the ROI copied back
  /// into the dense array. Same states as carve() up to ray-traversal differences; kept for the
  /// benchmark and as a test oracle.
  CarveStats carveWithOctomap(const PointCloud& cloud, const Eigen::Vector3d& sensorOrigin);

  /// See the file comment (default true). carveWithOctomap() always uses plain log-odds.
  void setOccupiedIsFinal(bool value) { occupiedIsFinal_ = value; }
  bool occupiedIsFinal() const { return occupiedIsFinal_; }

  /// Shadow depth, m (default 0 = off; 1 m keeps the thin figure's surface; inf = to the
  /// region's edge; NaN or < 0 →
  /// std::invalid_argument). In carve(), the voxels that the segment from an object point
  /// (triangle id ≥ 0) to `shadowDepth` behind it along its ray crosses, and that no point of
  /// the view hits, get no update from the view: the part of such a voxel behind the measured
  /// surface was hidden from this view, so rays crossing its other part are no evidence that it
  /// holds no surface (see the file comment: thin parts). Shadows are walked from the pixels
  /// whose row and column are multiples of 4 (all points when the cloud has no pixels).
  /// carveWithOctomap() has neither shadows nor the frustum test.
  void setShadowDepth(double metres);
  double shadowDepth() const { return shadowDepth_; }
  /// The frustum test (default off): carve() gives no free update to a voxel with a corner
  /// outside the pyramid of the view's pixel rays (beside the image, beyond Z = maxRange,
  /// behind the camera; clouds made by toPointCloud). It keeps the surface just outside the
  /// image from being cleared by the border rays, but it also leaves about 13 % of a view's
  /// free voxels unknown (the house's first view), whose unknown bands then draw the NBV:
  /// measured, the house run took 66 views to 90 % instead of 59, so it is opt-in.
  void setFrustumCheck(bool value) { frustumCheck_ = value; }
  bool frustumCheck() const { return frustumCheck_; }

  /// State of the voxel holding a world point (m); outside the ROI the known environment.
  VoxelState state(const Eigen::Vector3d& point) const;
  /// State of ROI voxel (i, j, k) (outside: the known environment, as GridSnapshot::state).
  VoxelState voxelState(int i, int j, int k) const;
  /// Log-odds of ROI voxel (i, j, k); NaN when unknown. Throws outside the ROI.
  float logOdds(int i, int j, int k) const;
  /// Dense states over the ROI (same lattice: origin(), resolution(), dims()), with every
  /// voxel's occupancy probability from its log-odds (occupancy::probabilityOfLogOdds:
  /// OctoMap's clamping; 0.5 for unknown voxels).
  GridSnapshot snapshot() const;
  /// Voxel counts (free, unknown, occupied) inside the ROI.
  std::array<std::int64_t, 3> counts() const;

  /// The ROI voxel (i, j, k) that a measured point marks when carved: the voxel holding `point`
  /// nudged 1 µm further along its ray from `rayOrigin` (a surface on a voxel boundary marks the
  /// voxel behind it); nullopt outside the ROI.
  std::optional<Eigen::Vector3i> hitVoxel(const Eigen::Vector3d& point,
                                          const Eigen::Vector3d& rayOrigin) const;

  /// Every landmark picked on this grid (pickLandmarks, grid/landmark_picking.h), in order
  /// (persists across views; not saved in files).
  const std::vector<Landmark>& landmarks() const { return landmarks_; }
  /// Replaces the landmark list (a resumed session restores the landmarks of its checkpoint so
  /// that pickLandmarks() excludes the same voxels as in an uninterrupted run).
  void setLandmarks(std::vector<Landmark> landmarks) {
    const UseGuard::Exclusive busy(use_);
    landmarks_ = std::move(landmarks);
  }
  /// Appends to the landmark list (pickLandmarks does).
  void appendLandmarks(const std::vector<Landmark>& landmarks) {
    const UseGuard::Exclusive busy(use_);
    landmarks_.insert(landmarks_.end(), landmarks.begin(), landmarks.end());
  }

  /// Writes the octree: ".bt" OctoMap binary (max-likelihood free/occupied, viewable in
  /// octovis) or ".ot" (full log-odds). Other extensions → std::invalid_argument; a file that
  /// cannot be written → std::runtime_error. Only the ROI's voxels are in the tree.
  void save(const std::string& path) const;
  /// Reads a .bt or .ot file written by save() (or any OctoMap OcTree file) into a grid over
  /// `regionOfInterest` at the file's resolution; the voxels of the ROI absent from the tree are
  /// unknown. A missing/unreadable file → std::runtime_error; a file that is not a valid OcTree
  /// (corrupt, truncated, another tree type) → std::invalid_argument.
  static OccupancyGrid load(const std::string& path, const Eigen::AlignedBox3d& regionOfInterest);
  /// As above with the ROI = the bounds of the tree's leaves (z from 0).
  static OccupancyGrid load(const std::string& path);

  /// The OctoMap octree holding the same log-odds (synced on each call; for castRay users).
  const octomap::OcTree& octree() const;

  /// Thread model (docs/thread_model.md): readers (snapshot, counts, copies, and the Python
  /// bindings of state / log_odds) may run on several threads at once; a writer (carve,
  /// carveWithOctomap, setLandmarks, appendLandmarks (and so pickLandmarks), and octree() and
  /// save(), which sync the octree mirror although const) overlapping any other call from another
  /// thread throws std::logic_error (UseGuard) instead of corrupting the grid. The per-voxel
  /// getters (voxelState, state, logOdds) are not checked, for speed: hold useGuard() shared around
  /// loops of them when another thread may carve.
  const UseGuard& useGuard() const { return use_; }

  std::int64_t index(int i, int j, int k) const {
    return (static_cast<std::int64_t>(i) * dims_.y() + j) * dims_.z() + k;
  }

 private:
  OccupancyGrid(const OccupancyGrid& other, const UseGuard::Shared& reading);  // copy, guarded
  void syncOctree() const;
  void fromOctree(const octomap::OcTree& tree);
  void touch(std::int64_t idx) const;

  double resolution_ = 0.1;
  Eigen::AlignedBox3d region_;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();
  Eigen::Vector3i originKey_ = Eigen::Vector3i::Zero();  // lattice index of voxel (0, 0, 0)
  std::vector<float> logOdds_;                           // NaN = unknown, C-order like snapshots
  std::vector<std::uint64_t> visited_;  // per-carve dedup bitset, all clear between calls

  bool occupiedIsFinal_ = true;
  double shadowDepth_ = 0.0;  // m
  bool frustumCheck_ = false;
  mutable std::vector<std::int64_t> dirty_;  // voxels changed since the last sync
  mutable std::vector<std::uint8_t> dirtyFlag_;
  mutable std::unique_ptr<octomap::OcTree> tree_;
  std::vector<Landmark> landmarks_;
  UseGuard use_{"OccupancyGrid"};
};

}  // namespace hnbv
