#include "humanoid_nbv/grid/occupancy_grid.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/durable_file.h"
#include "humanoid_nbv/grid/silence_streams.h"

namespace hnbv {

namespace {
constexpr std::int64_t kMaxVoxels = std::int64_t(1) << 26;
constexpr int kKeyOffset = 32768;      // octomap's tree_max_val for 16 levels
constexpr int kShadowPixelStride = 4;  // shadows from one pixel in 4 × 4 (carve())
constexpr double kNudge =
    1e-6;  // m along the ray: a hit on a voxel boundary marks the voxel behind

inline VoxelState stateOf(float l) {
  if (std::isnan(l)) return VoxelState::Unknown;
  return l > 0.0f ? VoxelState::Occupied : VoxelState::Free;
}

std::unique_ptr<octomap::OcTree> makeTree(double resolution) {
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  tree->setProbHit(0.7);
  tree->setProbMiss(0.4);
  tree->setClampingThresMin(0.1192);
  tree->setClampingThresMax(0.971);
  tree->setOccupancyThres(0.5);
  return tree;
}

std::string extensionOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return "";
  std::string ext = path.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}
}  // namespace

OccupancyGrid::OccupancyGrid(const Eigen::AlignedBox3d& roi, double resolution)
    : resolution_(resolution) {
  requireArg(std::isfinite(resolution) && resolution > 0.0,
             "grid resolution must be positive and finite, got ", resolution, " m");
  requireArg(roi.min().allFinite() && roi.max().allFinite(),
             "region of interest holds NaN or infinity");
  requireArg(!roi.isEmpty() && (roi.max() - roi.min()).minCoeff() > 0.0,
             "region of interest is empty: min (", roi.min().transpose(), ") max (",
             roi.max().transpose(), ")");
  requireArg(roi.max().z() > 0.0,
             "region of interest lies below the ground (max z = ", roi.max().z(), " m)");
  Eigen::Vector3d lo = roi.min(), hi = roi.max();
  lo.z() = 0.0;
  Eigen::Vector3i kmin, kmax;
  for (int a = 0; a < 3; ++a) {
    const double l = std::floor(lo[a] / resolution + 1e-9),
                 h = std::ceil(hi[a] / resolution - 1e-9);
    requireArg(l > -kKeyOffset + 1 && h < kKeyOffset - 1, "region of interest exceeds OctoMap's ",
               "key range of ±", (kKeyOffset - 1) * resolution, " m at resolution ", resolution);
    kmin[a] = int(l);
    kmax[a] = std::max(int(h), int(l) + 1);
  }
  originKey_ = kmin;
  dims_ = kmax - kmin;
  const std::int64_t n = std::int64_t(dims_.x()) * dims_.y() * dims_.z();
  // The coarsest voxel size that fits scales with the cube root of the excess (a little more,
  // for the rounding of the bounds to whole voxels).
  requireArg(n <= kMaxVoxels, "region of interest holds ", n, " voxels at ", resolution,
             " m, more than the limit of ", kMaxVoxels, ": use a resolution of at least ",
             1.05 * resolution * std::cbrt(double(n) / double(kMaxVoxels)),
             " m or a smaller region (the region spans ", (hi - lo).transpose(),
             " m; if that is far larger than the object should be, check the mesh's scale: a "
             "file in millimetres needs scale 0.001)");
  origin_ = kmin.cast<double>() * resolution;
  region_ = Eigen::AlignedBox3d(origin_, kmax.cast<double>() * resolution);
  logOdds_.assign(std::size_t(n), std::numeric_limits<float>::quiet_NaN());
  visited_.assign(std::size_t((n + 63) / 64), 0u);
  dirtyFlag_.assign(std::size_t(n), 0u);
  tree_ = makeTree(resolution);
}

OccupancyGrid::~OccupancyGrid() = default;
OccupancyGrid::OccupancyGrid(OccupancyGrid&&) noexcept = default;
OccupancyGrid& OccupancyGrid::operator=(OccupancyGrid&&) noexcept = default;
OccupancyGrid::OccupancyGrid(const OccupancyGrid& o) : OccupancyGrid(o, UseGuard::Shared(o.use_)) {}
OccupancyGrid::OccupancyGrid(const OccupancyGrid& o, const UseGuard::Shared&)
    : resolution_(o.resolution_),
      region_(o.region_),
      origin_(o.origin_),
      dims_(o.dims_),
      originKey_(o.originKey_),
      logOdds_(o.logOdds_),
      visited_(o.visited_),
      occupiedIsFinal_(o.occupiedIsFinal_),
      shadowDepth_(o.shadowDepth_),
      frustumCheck_(o.frustumCheck_),
      dirty_(o.dirty_),
      dirtyFlag_(o.dirtyFlag_),
      tree_(std::make_unique<octomap::OcTree>(*o.tree_)),
      landmarks_(o.landmarks_) {}
OccupancyGrid& OccupancyGrid::operator=(const OccupancyGrid& o) {
  if (this != &o) *this = OccupancyGrid(o);
  return *this;
}

Eigen::AlignedBox3d OccupancyGrid::regionAround(const Scene& scene, double margin) {
  requireArg(std::isfinite(margin) && margin >= 0.0, "margin must be ≥ 0 m, got ", margin);
  requireArg(!scene.object.empty(), "scene '", scene.name, "' has an empty object");
  Eigen::AlignedBox3d b = scene.object.bounds();
  requireArg(b.min().allFinite() && b.max().allFinite(), "scene object bounds are not finite");
  b.min().array() -= margin;
  b.max().array() += margin;
  b.min().z() = 0.0;
  return b;
}

void OccupancyGrid::requireContains(const Eigen::AlignedBox3d& box, const char* what) const {
  const double eps = 1e-9;
  Eigen::Vector3d lo = box.min(), hi = box.max();
  lo.z() = std::max(lo.z(), 0.0);  // below the ground is known anyway
  requireArg(!box.isEmpty() && (lo.array() >= region_.min().array() - eps).all() &&
                 (hi.array() <= region_.max().array() + eps).all(),
             "the region of interest [", region_.min().transpose(), "] – [",
             region_.max().transpose(), "] does not contain the ", what, " [",
             box.min().transpose(), "] – [", box.max().transpose(), "]");
}

void OccupancyGrid::setShadowDepth(double metres) {
  requireArg(!std::isnan(metres) && metres >= 0.0,
             "shadow depth must be >= 0 m (inf: to the region's edge), got ", metres);
  shadowDepth_ = metres;
}

void OccupancyGrid::touch(std::int64_t idx) const {
  if (!dirtyFlag_[idx]) {
    dirtyFlag_[idx] = 1;
    dirty_.push_back(idx);
  }
}

CarveStats OccupancyGrid::carve(const PointCloud& cloud, const Eigen::Vector3d& o) {
  const UseGuard::Exclusive busy(use_);
  requireArg(o.allFinite(), "sensor origin holds NaN or infinity");
  requireArg(cloud.points.allFinite() && cloud.freeRayEnds.allFinite(),
             "point cloud holds NaN or infinity");
  CarveStats stats;
  stats.rays = cloud.points.rows() + cloud.freeRayEnds.rows();
  // visited_ (bitset over the ROI, all clear between calls) marks the voxels already queued in
  // this call: hits first, so rays crossing a hit voxel leave it alone (occupied wins).
  std::uint64_t* visited = visited_.data();
  auto testAndSet = [visited](std::int64_t idx) {
    std::uint64_t& word = visited[idx >> 6];
    const std::uint64_t bit = std::uint64_t(1) << (idx & 63);
    if (word & bit) return true;
    word |= bit;
    return false;
  };
  const double inv = 1.0 / resolution_;
  const int nx = dims_.x(), ny = dims_.y(), nz = dims_.z();
  const Eigen::Vector3d g0 = (o - origin_) * inv;  // origin in voxel units
  std::vector<std::int64_t> occList, freeList;
  occList.reserve(std::size_t(cloud.points.rows()));
  freeList.reserve(std::size_t(cloud.points.rows()) * 4);

  // End voxel of each hit (−1 when outside the ROI).
  const Eigen::Index nHits = cloud.points.rows();
  // Ground hits end free rays: the ground is known (z < 0 occupied), and a quantised ground
  // point a little above z = 0 must not mark a voxel of the ROI occupied.
  const bool groundIds = cloud.triangleIds.size() == static_cast<std::size_t>(cloud.points.rows());
  std::vector<Eigen::Vector3d> endPoint(static_cast<std::size_t>(nHits));  // nudged, voxel units
  const bool shadows = shadowDepth_ > 0.0;
  // In voxel units; an infinite depth ends at the ROI's far side (the walk is clipped anyway).
  const double shadowLength =
      std::min(shadowDepth_ * inv, double(dims_.x() + dims_.y() + dims_.z()));
  // Shadows of one pixel in kShadowPixelStride² (rows and columns multiple of it): pixels are
  // far denser than voxels (3.4 mm apart at 2.5 m for the HRP-2 camera, 14 mm for the shadows).
  const bool pixelsKnown = cloud.pixels.rows() == cloud.points.rows();
  for (Eigen::Index n = 0; n < nHits; ++n) {
    const Eigen::Vector3d p = cloud.points.row(n).transpose();
    Eigen::Vector3d d = p - o;
    const double len = d.norm();
    if (len > 0.0) d /= len;
    const Eigen::Vector3d g = (p + kNudge * d - origin_) * inv;
    endPoint[std::size_t(n)] = g;
    if (groundIds && cloud.triangleIds[std::size_t(n)] == kGroundHit) continue;  // known ground
    const Eigen::Vector3d f = g.array().floor();
    if ((f.array() < 0.0).any() || f.x() >= nx || f.y() >= ny || f.z() >= nz) continue;
    const std::int64_t idx = index(int(f.x()), int(f.y()), int(f.z()));
    if (!testAndSet(idx)) occList.push_back(idx);
  }

  // Amanatides–Woo traversal from the ray's end back to the sensor, clipped to the ROI, in voxel
  // units. The hit voxel (first on the way back) is already queued as a hit, so it is skipped.
  // (Stopping a ray at the first voxel an earlier ray made free, since rays of a view converge
  // on the sensor, runs 3× faster but loses 40 % of the free voxels: measured, rejected.)
  const std::int64_t stride[3] = {std::int64_t(ny) * nz, nz, 1};
  const int hiIdx[3] = {nx - 1, ny - 1, nz - 1};
  // Walks the segment from `ge` to `gs` and queues every voxel not queued yet into `list`.
  auto traverse = [&](const Eigen::Vector3d& ge, const Eigen::Vector3d& gs,
                      std::vector<std::int64_t>& list) {
    const Eigen::Vector3d d = gs - ge;
    double t0 = 0.0, t1 = 1.0;
    for (int a = 0; a < 3; ++a) {
      const double hi = hiIdx[a] + 1;
      if (d[a] == 0.0) {
        if (ge[a] < 0.0 || ge[a] >= hi) return;
        continue;
      }
      double ta = (0.0 - ge[a]) / d[a], tb = (hi - ge[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 >= t1) return;
    int v[3], step[3];
    double tMax[3], tDelta[3];
    int steps = 0;  // voxel boundaries crossed from the first to the last voxel
    for (int a = 0; a < 3; ++a) {
      v[a] = std::clamp(int(std::floor(ge[a] + t0 * d[a])), 0, hiIdx[a]);
      const int last = std::clamp(int(std::floor(ge[a] + t1 * d[a])), 0, hiIdx[a]);
      if (d[a] > 0.0) {
        step[a] = 1;
        tDelta[a] = 1.0 / d[a];
        tMax[a] = (v[a] + 1 - ge[a]) / d[a];
        steps += std::max(0, last - v[a]);
      } else if (d[a] < 0.0) {
        step[a] = -1;
        tDelta[a] = -1.0 / d[a];
        tMax[a] = (v[a] - ge[a]) / d[a];
        steps += std::max(0, v[a] - last);
      } else {
        step[a] = 0;
        tDelta[a] = tMax[a] = std::numeric_limits<double>::infinity();
      }
    }
    std::int64_t idx = v[0] * stride[0] + v[1] * stride[1] + v[2];
    // Scalars and branch-free selects: indexing small arrays by the chosen axis chains
    // store-to-load latencies, and a branch on the axis mispredicts about every other step.
    double tx = tMax[0], ty = tMax[1], tz = tMax[2];
    const double dx = tDelta[0], dy = tDelta[1], dz = tDelta[2];
    const std::int64_t sx = step[0] * stride[0], sy = step[1] * stride[1], sz = step[2];
    const std::uint64_t total = static_cast<std::uint64_t>(nx) * ny * nz;
    for (;;) {
      std::uint64_t& word = visited[idx >> 6];
      const std::uint64_t bit = std::uint64_t(1) << (idx & 63);
      if (!(word & bit)) {
        word |= bit;
        list.push_back(idx);
      }
      if (steps-- <= 0) return;
      const bool cx = tx <= ty && tx <= tz;
      const bool cy = !cx && ty <= tz;
      const bool cz = !cx && !cy;
      idx += cx ? sx : (cy ? sy : sz);
      tx += cx ? dx : 0.0;
      ty += cy ? dy : 0.0;
      tz += cz ? dz : 0.0;
      // The step count keeps the walk inside the ROI; this guards memory against rounding.
      if (static_cast<std::uint64_t>(idx) >= total) return;
    }
  };
  // Shadows first (after the hits): a voxel within shadowDepth_ behind a measured surface point
  // is queued in `shadowList`, which gets no update, so no ray of this view makes it free.
  std::vector<std::int64_t> shadowList;
  if (shadows) {
    for (Eigen::Index n = 0; n < nHits; ++n) {
      if (groundIds && cloud.triangleIds[std::size_t(n)] == kGroundHit) continue;
      if (pixelsKnown && (cloud.pixels(n, 0) % kShadowPixelStride != 0 ||
                          cloud.pixels(n, 1) % kShadowPixelStride != 0))
        continue;
      const Eigen::Vector3d& g = endPoint[std::size_t(n)];
      const Eigen::Vector3d d = (g - g0).normalized();  // voxel units are isotropic
      traverse(g + shadowLength * d, g, shadowList);
    }
  }
  for (Eigen::Index n = 0; n < nHits; ++n) traverse(endPoint[std::size_t(n)], g0, freeList);
  for (Eigen::Index n = 0; n < cloud.freeRayEnds.rows(); ++n)
    traverse((cloud.freeRayEnds.row(n).transpose() - origin_) * inv, g0, freeList);
  // Leave the bitset clear for the next call.
  for (std::int64_t idx : occList) visited[idx >> 6] = 0;
  for (std::int64_t idx : shadowList) visited[idx >> 6] = 0;
  for (std::int64_t idx : freeList) visited[idx >> 6] = 0;
  stats.shadowed = static_cast<std::int64_t>(shadowList.size());

  auto apply = [&](std::int64_t idx, float delta) {
    float& l = logOdds_[idx];
    const VoxelState before = stateOf(l);
    l = std::clamp((std::isnan(l) ? 0.0f : l) + delta, kClampMin, kClampMax);
    const VoxelState after = stateOf(l);
    stats.revealed += before == VoxelState::Unknown;
    if (after != before) {
      stats.newlyFree += after == VoxelState::Free;
      stats.newlyOccupied += after == VoxelState::Occupied;
    }
    touch(idx);
  };
  // A voxel partly outside the pyramid of the view's pixel rays (beside the image, beyond the
  // free rays' Z = maxRange, behind the camera) was only partly seen: no free update.
  const bool frustum = frustumCheck_ && cloud.hasView && (o - cloud.origin).norm() < 1e-9;
  Eigen::Matrix3d Rt = cloud.rotation.transpose();
  const CameraIntrinsics& K = cloud.intrinsics;
  // u = cx − fx·y/x and v = cy − fy·z/x of the pixel centres lie in [0.5, w − 0.5] × [0.5, h −
  // 0.5].
  const double uLo = 0.5, uHi = K.width - 0.5, vLo = 0.5, vHi = K.height - 0.5;
  const double zFar = cloud.maxRange > 0 ? cloud.maxRange : std::numeric_limits<double>::infinity();
  const Eigen::Vector3d base = Rt * (origin_ - o);  // camera frame of voxel (0, 0, 0)'s corner
  const Eigen::Matrix3d step = resolution_ * Rt;    // camera-frame step per voxel index
  const double halfDiagonal = 0.5 * std::sqrt(3.0) * resolution_;
  const double fMax = std::max(K.fx, K.fy);
  auto wholeInView = [&](std::int64_t idx) {
    const int i = int(idx / stride[0]), j = int((idx / nz) % ny), k = int(idx % nz);
    const Eigen::Vector3d c0 = base + step * Eigen::Vector3d(i, j, k);
    // Fast path: the voxel's bounding sphere projects inside the image (most voxels).
    const Eigen::Vector3d centre = c0 + 0.5 * (step.col(0) + step.col(1) + step.col(2));
    const double near = centre.x() - halfDiagonal;
    if (near > 0.0 && centre.x() + halfDiagonal <= zFar) {
      const double u = K.cx - K.fx * centre.y() / centre.x();
      const double v = K.cy - K.fy * centre.z() / centre.x();
      // The sphere's image lies within this many pixels of the centre's (a bound: the sphere
      // seen from its nearest depth, plus the centre's shift between depths).
      const double rad = fMax * halfDiagonal / near *
                         (1.0 + (std::abs(centre.y()) + std::abs(centre.z())) / centre.x());
      if (u - rad >= uLo && u + rad <= uHi && v - rad >= vLo && v + rad <= vHi) return true;
    }
    for (int corner = 0; corner < 8; ++corner) {
      Eigen::Vector3d c = c0;
      if (corner & 1) c += step.col(0);
      if (corner & 2) c += step.col(1);
      if (corner & 4) c += step.col(2);
      if (c.x() <= 0.0 || c.x() > zFar) return false;
      const double u = K.cx - K.fx * c.y() / c.x(), v = K.cy - K.fy * c.z() / c.x();
      if (u < uLo || u > uHi || v < vLo || v > vHi) return false;
    }
    return true;
  };
  for (std::int64_t idx : freeList) {
    ++stats.freeUpdates;
    if (occupiedIsFinal_ && logOdds_[idx] > 0.0f) continue;  // NaN > 0 is false
    if (frustum && !wholeInView(idx)) {
      ++stats.partlySeen;
      continue;
    }
    apply(idx, kMiss);
  }
  for (std::int64_t idx : occList) {
    ++stats.occupiedUpdates;
    if (occupiedIsFinal_ && logOdds_[idx] < 0.0f) logOdds_[idx] = 0.0f;  // a hit outweighs misses
    apply(idx, kHit);
  }
  return stats;
}

CarveStats OccupancyGrid::carveWithOctomap(const PointCloud& cloud, const Eigen::Vector3d& o) {
  const UseGuard::Exclusive busy(use_);
  requireArg(o.allFinite(), "sensor origin holds NaN or infinity");
  requireArg(cloud.points.allFinite() && cloud.freeRayEnds.allFinite(),
             "point cloud holds NaN or infinity");
  syncOctree();
  octomap::OcTree& tree = *tree_;
  const std::vector<float> before = logOdds_;
  octomap::Pointcloud pc;
  pc.reserve(std::size_t(cloud.points.rows()));
  for (Eigen::Index n = 0; n < cloud.points.rows(); ++n)
    pc.push_back(float(cloud.points(n, 0)), float(cloud.points(n, 1)), float(cloud.points(n, 2)));
  // No bounding-box limit: with one, OctoMap drops every ray whose end lies outside the box.
  const octomap::point3d origin(float(o.x()), float(o.y()), float(o.z()));
  tree.insertPointCloud(pc, origin, -1.0, false, false);
  // Free rays: OctoMap's maxrange truncation marks the truncated end free, not occupied.
  if (cloud.freeRayEnds.rows() > 0) {
    octomap::Pointcloud far;
    double maxLen = 0.0;
    for (Eigen::Index n = 0; n < cloud.freeRayEnds.rows(); ++n) {
      far.push_back(float(cloud.freeRayEnds(n, 0)), float(cloud.freeRayEnds(n, 1)),
                    float(cloud.freeRayEnds(n, 2)));
      maxLen = std::max(maxLen, (cloud.freeRayEnds.row(n).transpose() - o).norm());
    }
    // Each free ray end is at Z = maxRange, so at least maxRange from the origin: a range just
    // below maxRange truncates them all (free up to there, no hit). A second call, so unlike
    // carve() a free ray may clear a voxel that a hit of the same view marked.
    tree.insertPointCloud(far, origin, 0.999 * (cloud.maxRange > 0 ? cloud.maxRange : maxLen),
                          false, false);
  }
  // Copy back the ROI and count the changes.
  fromOctree(tree);
  CarveStats stats;
  stats.rays = cloud.points.rows() + cloud.freeRayEnds.rows();
  for (std::size_t i = 0; i < logOdds_.size(); ++i) {
    const VoxelState b = stateOf(before[i]), a = stateOf(logOdds_[i]);
    stats.revealed += b == VoxelState::Unknown && a != VoxelState::Unknown;
    if (a != b) {
      stats.newlyFree += a == VoxelState::Free;
      stats.newlyOccupied += a == VoxelState::Occupied;
    }
  }
  return stats;
}

VoxelState OccupancyGrid::voxelState(int i, int j, int k) const {
  if (i >= 0 && j >= 0 && k >= 0 && i < dims_.x() && j < dims_.y() && k < dims_.z())
    return stateOf(logOdds_[index(i, j, k)]);
  return origin_.z() + resolution_ * (k + 0.5) < 0.0 ? VoxelState::Occupied : VoxelState::Free;
}

VoxelState OccupancyGrid::state(const Eigen::Vector3d& p) const {
  requireArg(p.allFinite(), "point holds NaN or infinity");
  const Eigen::Vector3d f = ((p - origin_) / resolution_).array().floor();
  if (p.z() < 0.0) return VoxelState::Occupied;
  return voxelState(int(std::clamp(f.x(), -1.0, double(dims_.x()))),
                    int(std::clamp(f.y(), -1.0, double(dims_.y()))),
                    int(std::clamp(f.z(), -1.0, double(dims_.z()))));
}

float OccupancyGrid::logOdds(int i, int j, int k) const {
  requireArg(i >= 0 && j >= 0 && k >= 0 && i < dims_.x() && j < dims_.y() && k < dims_.z(),
             "voxel (", i, ", ", j, ", ", k, ") is outside the region of interest");
  return logOdds_[index(i, j, k)];
}

GridSnapshot OccupancyGrid::snapshot() const {
  const UseGuard::Shared reading(use_);
  std::vector<VoxelState> states(logOdds_.size());
  std::vector<float> probabilities(logOdds_.size());
  for (std::size_t i = 0; i < logOdds_.size(); ++i) {
    states[i] = stateOf(logOdds_[i]);
    probabilities[i] = occupancy::probabilityOfLogOdds(logOdds_[i]);
  }
  GridSnapshot s(origin_, resolution_, dims_, std::move(states));
  s.setProbabilities(std::move(probabilities));
  return s;
}

std::array<std::int64_t, 3> OccupancyGrid::counts() const {
  const UseGuard::Shared reading(use_);
  std::array<std::int64_t, 3> c{0, 0, 0};
  for (float l : logOdds_) ++c[static_cast<int>(stateOf(l))];
  return c;
}

std::optional<Eigen::Vector3i> OccupancyGrid::hitVoxel(const Eigen::Vector3d& p,
                                                       const Eigen::Vector3d& rayOrigin) const {
  Eigen::Vector3d d = p - rayOrigin;
  if (d.norm() > 0) d.normalize();
  const Eigen::Vector3d f = ((p + kNudge * d - origin_) / resolution_).array().floor();
  if (!f.allFinite() || (f.array() < 0.0).any() || f.x() >= dims_.x() || f.y() >= dims_.y() ||
      f.z() >= dims_.z())
    return std::nullopt;
  return f.cast<int>();
}

void OccupancyGrid::syncOctree() const {
  octomap::OcTree& tree = *tree_;
  for (std::int64_t idx : dirty_) {
    dirtyFlag_[idx] = 0;
    const int i = int(idx / (std::int64_t(dims_.y()) * dims_.z()));
    const int j = int((idx / dims_.z()) % dims_.y());
    const int k = int(idx % dims_.z());
    const octomap::OcTreeKey key(octomap::key_type(originKey_.x() + i + kKeyOffset),
                                 octomap::key_type(originKey_.y() + j + kKeyOffset),
                                 octomap::key_type(originKey_.z() + k + kKeyOffset));
    const float l = logOdds_[idx];
    if (std::isnan(l)) {
      tree.deleteNode(key);
    } else {
      tree.setNodeValue(key, l, true);
    }
  }
  if (!dirty_.empty()) tree.updateInnerOccupancy();
  dirty_.clear();
}

const octomap::OcTree& OccupancyGrid::octree() const {
  const UseGuard::Exclusive busy(use_);
  syncOctree();
  return *tree_;
}

void OccupancyGrid::fromOctree(const octomap::OcTree& tree) {
  std::fill(logOdds_.begin(), logOdds_.end(), std::numeric_limits<float>::quiet_NaN());
  const double r = resolution_;
  const octomap::point3d lo(float(region_.min().x() + 0.5 * r), float(region_.min().y() + 0.5 * r),
                            float(region_.min().z() + 0.5 * r));
  const octomap::point3d hi(float(region_.max().x() - 0.5 * r), float(region_.max().y() - 0.5 * r),
                            float(region_.max().z() - 0.5 * r));
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const double size = it.getSize();
    const int cells = std::max(1, int(std::lround(size / r)));
    const octomap::point3d c = it.getCoordinate();
    const int i0 = int(std::lround((c.x() - 0.5 * size) / r)) - originKey_.x();
    const int j0 = int(std::lround((c.y() - 0.5 * size) / r)) - originKey_.y();
    const int k0 = int(std::lround((c.z() - 0.5 * size) / r)) - originKey_.z();
    const float l = it->getLogOdds();
    for (int i = std::max(0, i0); i < std::min(dims_.x(), i0 + cells); ++i)
      for (int j = std::max(0, j0); j < std::min(dims_.y(), j0 + cells); ++j)
        for (int k = std::max(0, k0); k < std::min(dims_.z(), k0 + cells); ++k)
          logOdds_[index(i, j, k)] = l;
  }
  // The dense array now matches the tree: nothing to sync.
  for (std::int64_t idx : dirty_) dirtyFlag_[idx] = 0;
  dirty_.clear();
}

void OccupancyGrid::save(const std::string& path) const {
  const std::string ext = extensionOf(path);
  requireArg(ext == ".bt" || ext == ".ot", "grid files must end in .bt or .ot, got '", path, "'");
  const UseGuard::Exclusive busy(use_);
  syncOctree();
  // Serialised in memory first, then written durably (temporary name, fsync, rename): a full
  // disk is an exception naming the file and leaves a previous file intact (issue 18 W1).
  std::ostringstream out(std::ios::binary);
  bool ok;
  {
    detail::SilenceStreams quiet;
    ok = ext == ".bt" ? tree_->writeBinaryConst(out) : tree_->write(out);
  }
  if (!ok || !out)
    throw std::runtime_error(concat("could not serialise the grid for '", path, "'"));
  writeFileDurably(path, out.str());
}

namespace {

/// Structure check of an OcTree file's node data before OctoMap reads it (issue 18 W6).
/// OctoMap's readers trust the stream: past the end of a corrupt file each read leaves its
/// child bits as they were, so the recursion keeps creating nodes (GBs, tens of seconds) before
/// the stream error is noticed. This walk reads the same bits from the bytes in memory, with
/// the tree's 16 levels as depth bound, and fails as soon as it would read past the end: the
/// nodes it admits are at most one per 2 (.bt) or 5 (.ot) bytes of the file.
class NodeWalk {
 public:
  NodeWalk(const std::string& bytes, std::size_t at) : bytes_(bytes), at_(at) {}
  std::size_t at() const { return at_; }
  /// .ot: per node a float value (4 bytes), then a byte of child flags.
  bool full(int depth) {
    if (bytes_.size() - at_ < 5) return false;
    const auto children = static_cast<unsigned char>(bytes_[at_ + 4]);
    at_ += 5;
    if (children != 0 && depth >= kDepth) return false;
    for (int i = 0; i < 8; ++i)
      if ((children >> i) & 1u)
        if (!full(depth + 1)) return false;
    return true;
  }
  /// .bt: per inner node two bytes of 2-bit child codes (11 = inner child, read next).
  bool binary(int depth) {
    if (bytes_.size() - at_ < 2) return false;
    const auto lo = static_cast<unsigned char>(bytes_[at_]);
    const auto hi = static_cast<unsigned char>(bytes_[at_ + 1]);
    at_ += 2;
    for (int i = 0; i < 8; ++i) {
      const unsigned code = ((i < 4 ? lo : hi) >> (2 * (i % 4))) & 3u;
      if (code == 3u && (depth + 1 >= kDepth || !binary(depth + 1))) return false;
    }
    return true;
  }

 private:
  static constexpr int kDepth = 16;  // octomap::OcTree's tree depth
  const std::string& bytes_;
  std::size_t at_;
};

/// Checks the header of an OctoMap file held in `bytes` and the structure of its node data;
/// throws std::invalid_argument naming the problem.
void checkTreeFile(const std::string& path, const std::string& bytes, bool binary) {
  std::size_t at = bytes.find('\n') + 1;
  std::string id;
  bool data = false;
  for (int line = 0; line < 64 && at < bytes.size() && !data; ++line) {
    const std::size_t end = bytes.find('\n', at);
    if (end == std::string::npos) break;
    const std::string text = bytes.substr(at, end - at);
    at = end + 1;
    if (text.rfind("id ", 0) == 0) id = text.substr(3);
    if (text == "data") data = true;
  }
  const char* kind = binary ? ".bt" : ".ot";
  if (!data)
    throw std::invalid_argument(concat("'", path, "' is not a valid OctoMap ", kind,
                                       " file (no 'data' line in its header)"));
  if (!id.empty() && id != "OcTree")
    throw std::invalid_argument(concat("'", path, "' holds an OctoMap ", id, ", not an OcTree"));
  NodeWalk walk(bytes, at);
  if (at < bytes.size() && !(binary ? walk.binary(0) : walk.full(0)))
    throw std::invalid_argument(concat("'", path, "' is not a valid OctoMap ", kind,
                                       " file (corrupt or truncated: its nodes run past the end "
                                       "of the file's ",
                                       bytes.size(), " bytes)"));
}

std::unique_ptr<octomap::OcTree> readTree(const std::string& path) {
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(concat("cannot open grid file '", path, "'"));
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw std::runtime_error(concat("cannot read grid file '", path, "'"));
  }
  const std::string first = bytes.substr(0, bytes.find('\n'));
  const bool binaryHeader = first.rfind("# Octomap OcTree binary file", 0) == 0;
  if (binaryHeader || first.rfind("# Octomap OcTree file", 0) == 0)
    checkTreeFile(path, bytes, binaryHeader);
  // OctoMap reports few read errors itself (a truncated .ot loads as a partial tree): a read
  // that ran past the end of the file, or that left bytes unread, means a corrupt file.
  auto consumedExactly = [](std::istream& s) {
    if (s.fail()) return false;
    s.peek();
    return s.eof();
  };
  if (first.rfind("# Octomap OcTree binary file", 0) == 0) {
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    std::istringstream s(bytes, std::ios::binary);
    bool read;
    {
      detail::SilenceStreams quiet;
      read = tree->readBinary(s);
    }
    if (!read || !consumedExactly(s))
      throw std::invalid_argument(
          concat("'", path, "' is not a valid OctoMap .bt file (corrupt or truncated)"));
    return tree;
  }
  if (first.rfind("# Octomap OcTree file", 0) == 0) {
    std::istringstream s(bytes, std::ios::binary);
    std::unique_ptr<octomap::AbstractOcTree> abstract;
    {
      detail::SilenceStreams quiet;
      abstract.reset(octomap::AbstractOcTree::read(s));
    }
    if (!abstract || !consumedExactly(s))
      throw std::invalid_argument(
          concat("'", path, "' is not a valid OctoMap .ot file (corrupt or truncated)"));
    auto* tree = dynamic_cast<octomap::OcTree*>(abstract.get());
    if (!tree)
      throw std::invalid_argument(
          concat("'", path, "' holds an OctoMap ", abstract->getTreeType(), ", not an OcTree"));
    abstract.release();
    return std::unique_ptr<octomap::OcTree>(tree);
  }
  throw std::invalid_argument(
      concat("'", path, "' is not an OctoMap .bt/.ot file (no OctoMap header)"));
}
}  // namespace

OccupancyGrid OccupancyGrid::load(const std::string& path, const Eigen::AlignedBox3d& roi) {
  auto tree = readTree(path);
  const double r = tree->getResolution();
  requireArg(std::isfinite(r) && r > 0.0, "'", path, "' has an invalid resolution ", r);
  OccupancyGrid grid(roi, r);
  grid.fromOctree(*tree);
  grid.tree_ = std::move(tree);
  return grid;
}

OccupancyGrid OccupancyGrid::load(const std::string& path) {
  auto tree = readTree(path);
  requireArg(tree->getNumLeafNodes() > 0, "'", path,
             "' holds an empty tree: pass the region of interest");
  double x0, y0, z0, x1, y1, z1;
  tree->getMetricMin(x0, y0, z0);
  tree->getMetricMax(x1, y1, z1);
  const double r = tree->getResolution();
  OccupancyGrid grid(Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, std::max(0.0, z0)),
                                         Eigen::Vector3d(x1, y1, std::max(z1, r))),
                     r);
  grid.fromOctree(*tree);
  grid.tree_ = std::move(tree);
  return grid;
}

}  // namespace hnbv
