#include "baselines/octomap_visibility_counter.h"

#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"
#include "humanoid_nbv/render/cpu_ray_counter_impl.h"
#include "humanoid_nbv/render/view_geometry.h"

namespace hnbv {

using detail::clipToBox;

namespace {

constexpr int kKeyOffset = 32768;  // OcTreeKey of lattice coordinate 0 (tree_max_val)
constexpr int kTreeDepth = 16;     // OctoMap's fixed depth: keys 0 … 2^16 − 1

/// An OcTree that takes free space as coarse leaves. OctoMap's public API inserts leaves at the
/// finest depth only (updateNode / setNodeValue); filling the surroundings of the ROI that way
/// would allocate one leaf per cell before prune() merges them (42 M cells at 0.05 m). Here
/// the tree is grown top-down instead: a node whose cube lies wholly in the free region
/// becomes a leaf at once, one that misses the region is not created, the others are split.
/// The protected root is why this is a subclass.
class SurroundedOcTree : public octomap::OcTree {
 public:
  using octomap::OcTree::OcTree;

  /// Makes every cell with key in [lo, hi) (per axis, half-open) and outside [holeLo, holeHi)
  /// a free leaf (log-odds of one miss, as updateNode(key, false) gives a new node), each
  /// as part of the largest aligned cube that fits.
  void insertFree(const int lo[3], const int hi[3], const int holeLo[3], const int holeHi[3]) {
    lo_ = lo;
    hi_ = hi;
    holeLo_ = holeLo;
    holeHi_ = holeHi;
    if (root == nullptr) {
      root = new octomap::OcTreeNode();
      ++tree_size;
      size_changed = true;
    }
    const int base[3] = {0, 0, 0};
    grow(root, 1 << kTreeDepth, base);
  }

 private:
  /// `node` covers keys [base, base + size) per axis.
  void grow(octomap::OcTreeNode* node, int size, const int base[3]) {
    const int half = size / 2;
    for (unsigned child = 0; child < 8; ++child) {
      // OctoMap's child index: bit 0 x, bit 1 y, bit 2 z.
      const int c[3] = {base[0] + ((child & 1) ? half : 0), base[1] + ((child & 2) ? half : 0),
                        base[2] + ((child & 4) ? half : 0)};
      // B = cube ∩ region; the cube holds free cells iff B is not empty and not inside the hole.
      bool meetsRegion = true, inRegion = true, bInHole = true, meetsHole = true;
      for (int a = 0; a < 3; ++a) {
        const int bLo = std::max(c[a], lo_[a]), bHi = std::min(c[a] + half, hi_[a]);
        meetsRegion = meetsRegion && bLo < bHi;
        inRegion = inRegion && c[a] >= lo_[a] && c[a] + half <= hi_[a];
        bInHole = bInHole && bLo >= holeLo_[a] && bHi <= holeHi_[a];
        meetsHole = meetsHole && c[a] < holeHi_[a] && c[a] + half > holeLo_[a];
      }
      if (!meetsRegion || bInHole) continue;
      octomap::OcTreeNode* next =
          nodeChildExists(node, child) ? getNodeChild(node, child) : createNodeChild(node, child);
      if (inRegion && !meetsHole)
        next->setLogOdds(getProbMissLog());
      else
        grow(next, half, c);  // half > 1: a single cell is either in the hole or free
    }
  }

  const int* lo_ = nullptr;
  const int* hi_ = nullptr;
  const int* holeLo_ = nullptr;
  const int* holeHi_ = nullptr;
};

}  // namespace

OctomapVisibilityCounter::OctomapVisibilityCounter(const GridSnapshot& snapshot,
                                                   const std::vector<Landmark>& landmarks,
                                                   const CameraIntrinsics& intrinsics,
                                                   RenderOptions options, OctomapRays rays)
    : CpuRayCounter(snapshot, landmarks, intrinsics, options),
      origin_(snapshot.origin()),
      resolution_(snapshot.resolution()),
      dims_(snapshot.dims()),
      states_(snapshot.states()),
      rays_(rays) {
  requireArg(dims_.maxCoeff() < kKeyOffset, "snapshot too large for an OcTree (at most ",
             kKeyOffset - 1, " voxels per axis)");
  const auto t0 = SteadyClock::now();
  auto tree = std::make_unique<SurroundedOcTree>(snapshot.resolution());
  if (rays_ == OctomapRays::FromCamera) {
    // The surroundings the robot stands in and looks through, free: the ROI grown by 8 m in x
    // and y (the benchmark's and the tests' cameras stand 1–7 m outside the ROI's footprint;
    // the modeling loop's first view 5.4 m from the house's ROI; its NBV search is unbounded,
    // and a camera beyond the margin sees nothing here) and from the ROI's bottom (not below the
    // ground, which the exact counter takes as occupied) to 2 m above its top (cameras stand at
    // head height, ≤ 1.8 m, inside the ROI's height). Beyond it castRay meets unknown space and
    // stops: rays that leave it see nothing, as rays that miss the ROI see nothing in the other
    // backends.
    const Margin m = surroundingsMargin();
    const int grow = static_cast<int>(std::ceil(m.horizontal / resolution_ - 1e-9));
    const int above = static_cast<int>(std::ceil(m.above / resolution_ - 1e-9));
    const int ground = static_cast<int>(std::ceil(-origin_.z() / resolution_ - 1e-9));
    // Outer faces rounded outward to multiples of kAlign cells (keys: lattice 0 is key 2^15),
    // so that they fall on the faces of 32³-cell nodes: the tree then needs finest-level
    // nodes along the ROI's faces only, not along the surroundings' (at 0.05 m: 15 MB → a
    // few MB). The margins grow by less than kAlign cells (1.6 m at 0.05 m, 3.2 m at 0.1 m).
    constexpr int kAlign = 32;
    auto down = [](int key) { return key / kAlign * kAlign; };  // keys are ≥ 0
    auto up = [](int key) { return (key + kAlign - 1) / kAlign * kAlign; };
    const int lo[3] = {down(kKeyOffset - grow), down(kKeyOffset - grow),
                       kKeyOffset + std::max(0, ground)};
    const int hi[3] = {up(kKeyOffset + dims_.x() + grow), up(kKeyOffset + dims_.y() + grow),
                       up(kKeyOffset + dims_.z() + above)};
    const int holeLo[3] = {kKeyOffset, kKeyOffset, kKeyOffset};
    const int holeHi[3] = {kKeyOffset + dims_.x(), kKeyOffset + dims_.y(), kKeyOffset + dims_.z()};
    requireArg(
        lo[0] >= 0 && hi[0] <= 2 * kKeyOffset && hi[1] <= 2 * kKeyOffset && hi[2] <= 2 * kKeyOffset,
        "snapshot and its surroundings too large for an OcTree");
    tree->insertFree(lo, hi, holeLo, holeHi);
  }
  for (int i = 0; i < dims_.x(); ++i)
    for (int j = 0; j < dims_.y(); ++j)
      for (int k = 0; k < dims_.z(); ++k) {
        const VoxelState s = states_[snapshot.index(i, j, k)];
        if (s == VoxelState::Unknown) continue;
        const octomap::OcTreeKey key(static_cast<octomap::key_type>(kKeyOffset + i),
                                     static_cast<octomap::key_type>(kKeyOffset + j),
                                     static_cast<octomap::key_type>(kKeyOffset + k));
        tree->updateNode(key, s == VoxelState::Occupied, /*lazy_eval=*/true);
      }
  tree->updateInnerOccupancy();
  tree->prune();
  tree_ = std::move(tree);
  buildSeconds_ = secondsSince(t0);
}

OctomapVisibilityCounter::~OctomapVisibilityCounter() = default;

std::size_t OctomapVisibilityCounter::treeBytes() const { return tree_->memoryUsage(); }
std::size_t OctomapVisibilityCounter::treeNodes() const { return tree_->size(); }

template <typename Visit>
void OctomapVisibilityCounter::castAll(const CameraPose& pose, Visit visit) const {
  const detail::ViewGeometry view =
      detail::makeViewGeometry(origin_, resolution_, dims_, pose, options_);
  const CameraIntrinsics& k = intrinsics_;
  const double inv = 1.0 / resolution_;
  const std::int64_t stride[3] = {static_cast<std::int64_t>(dims_.y()) * dims_.z(), dims_.z(), 1};
  // The hit: the voxel holding castRay's end point, when it is in the box and not free.
  auto hitAt = [&](const octomap::point3d& end) -> std::int64_t {
    octomap::OcTreeKey key;
    if (!tree_->coordToKeyChecked(end, key)) return -1;
    const int i = int(key[0]) - kKeyOffset, j = int(key[1]) - kKeyOffset,
              l = int(key[2]) - kKeyOffset;
    if (i < 0 || j < 0 || l < 0 || i >= dims_.x() || j >= dims_.y() || l >= dims_.z()) return -1;
    const std::int64_t index = i * stride[0] + j * stride[1] + l;
    return states_[index] != VoxelState::Free ? index : -1;
  };
  if (rays_ == OctomapRays::FromCamera) {
    const Eigen::Vector3d eyeM = view.eye * resolution_;  // lattice frame, m
    const octomap::point3d eye(float(eyeM.x()), float(eyeM.y()), float(eyeM.z()));
    // castRay from a cell that is not free stops there at once (and prints an error for a
    // point outside the tree's key range): such a camera sees nothing.
    octomap::OcTreeKey eyeKey;
    const octomap::OcTreeNode* eyeNode =
        tree_->coordToKeyChecked(eye, eyeKey) ? tree_->search(eyeKey) : nullptr;
    const bool blind = view.empty || eyeNode == nullptr || tree_->isNodeOccupied(eyeNode);
    for (int v = 0; v < k.height; ++v) {
      const double b = -(v + 0.5 - k.cy) / k.fy;
      for (int u = 0; u < k.width; ++u) {
        if (blind) {
          visit(u, v, std::int64_t(-1));
          continue;
        }
        const double a = -(u + 0.5 - k.cx) / k.fx;
        const Eigen::Vector3d dir = view.direction(a, b, 1.0);  // m per m of depth
        octomap::point3d end;
        tree_->castRay(eye, octomap::point3d(float(dir.x()), float(dir.y()), float(dir.z())), end,
                       /*ignoreUnknownCells=*/false, view.farPlane * dir.norm());
        visit(u, v, hitAt(end));
      }
    }
    return;
  }
  for (int v = 0; v < k.height; ++v) {
    const double b = -(v + 0.5 - k.cy) / k.fy;
    for (int u = 0; u < k.width; ++u) {
      std::int64_t hit = -1;
      const double a = -(u + 0.5 - k.cx) / k.fx;
      const Eigen::Vector3d d = view.direction(a, b, inv);  // lattice units per m of depth
      double tEnter, tExit;
      int enterAxis;
      if (!view.empty && clipToBox(view.eye, d, dims_, tEnter, tExit, enterAxis)) {
        double t0 = std::max(view.nearPlane, tEnter);
        const double t1 = std::min(view.farPlane, tExit);
        t0 += 1e-6 / d.norm();  // one micro-voxel inside, so that the start cell is in the box
        if (t0 < t1) {
          const Eigen::Vector3d start = (view.eye + t0 * d) * resolution_;  // lattice frame, m
          const Eigen::Vector3d dir = d * resolution_;
          const double range = (t1 - t0) * dir.norm();
          octomap::point3d end;
          tree_->castRay(octomap::point3d(float(start.x()), float(start.y()), float(start.z())),
                         octomap::point3d(float(dir.x()), float(dir.y()), float(dir.z())), end,
                         /*ignoreUnknownCells=*/false, range);
          hit = hitAt(end);
        }
      }
      visit(u, v, hit);
    }
  }
}

template class detail::CpuRayCounter<OctomapVisibilityCounter>;

std::vector<std::string> octomapBaselineNames() { return {"octomap", "octomap_camera"}; }

std::unique_ptr<VisibilityCounter> makeCounterOrBaseline(const std::string& backend,
                                                         const GridSnapshot& snapshot,
                                                         const std::vector<Landmark>& landmarks,
                                                         const CameraIntrinsics& intrinsics,
                                                         const RenderOptions& options) {
  if (backend == "octomap")
    return std::make_unique<OctomapVisibilityCounter>(snapshot, landmarks, intrinsics, options);
  if (backend == "octomap_camera")
    return std::make_unique<OctomapVisibilityCounter>(snapshot, landmarks, intrinsics, options,
                                                      OctomapRays::FromCamera);
  return makeVisibilityCounter(backend, snapshot, landmarks, intrinsics, options);
}

}  // namespace hnbv
