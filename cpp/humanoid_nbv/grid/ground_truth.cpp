#include "humanoid_nbv/grid/ground_truth.h"

#include <algorithm>
#include <cmath>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

/// Akenine-Möller triangle / box overlap (separating axis theorem), box centred at the origin
/// with half size h; v0..v2 relative to the box centre.
bool triangleBoxOverlap(const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
                        const Eigen::Vector3d& v2, const Eigen::Vector3d& h) {
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  const Eigen::Vector3d v[3] = {v0, v1, v2};
  // 9 cross-product axes.
  for (int i = 0; i < 3; ++i)
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d axis = Eigen::Vector3d::Unit(a).cross(e[i]);
      if (axis.squaredNorm() < 1e-30) continue;
      double mn = axis.dot(v[0]), mx = mn;
      for (int k = 1; k < 3; ++k) {
        const double p = axis.dot(v[k]);
        mn = std::min(mn, p);
        mx = std::max(mx, p);
      }
      const double rad = h.cwiseProduct(axis.cwiseAbs()).sum();
      if (mn > rad || mx < -rad) return false;
    }
  // Box face normals.
  for (int a = 0; a < 3; ++a) {
    const double mn = std::min({v0[a], v1[a], v2[a]}), mx = std::max({v0[a], v1[a], v2[a]});
    if (mn > h[a] || mx < -h[a]) return false;
  }
  // Triangle plane.
  const Eigen::Vector3d n = e[0].cross(e[1]);
  const double d = n.dot(v0);
  const double rad = h.cwiseProduct(n.cwiseAbs()).sum();
  return std::abs(d) <= rad;
}

constexpr double kInset = 1e-6;  // m, the faces' move inwards (see the header)

}  // namespace

SurfaceGroundTruth::SurfaceGroundTruth(const TriangleMesh& object, const OccupancyGrid& grid)
    : SurfaceGroundTruth((grid.requireContains(object.bounds()), object), grid.origin(),
                         grid.resolution(), grid.dims()) {}

SurfaceGroundTruth::SurfaceGroundTruth(const TriangleMesh& mesh, const Eigen::Vector3d& origin,
                                       double resolution, const Eigen::Vector3i& dims)
    : origin_(origin), resolution_(resolution), dims_(dims) {
  requireArg(origin.allFinite(), "lattice origin holds NaN or infinity");
  requireArg(std::isfinite(resolution) && resolution > 0.0,
             "grid resolution must be positive and finite, got ", resolution, " m");
  requireArg(dims.minCoeff() > 0, "lattice dims must be positive");
  mesh.validate();
  requireArg(!mesh.empty(), "ground truth needs a non-empty mesh");
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t n = std::size_t(nx) * ny * nz;
  auto idx = [&](int i, int j, int k) { return (std::size_t(i) * ny + j) * nz + k; };
  intersected_.assign(n, 0);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * resolution);
  for (int f = 0; f < mesh.numFaces(); ++f) {
    const Eigen::Vector3d inset = -kInset * mesh.faceNormal(f);
    const Eigen::Vector3d a = mesh.corner(f, 0) + inset, b = mesh.corner(f, 1) + inset,
                          c = mesh.corner(f, 2) + inset;
    const Eigen::Vector3d lo = a.cwiseMin(b).cwiseMin(c), hi = a.cwiseMax(b).cwiseMax(c);
    Eigen::Vector3i i0, i1;
    for (int ax = 0; ax < 3; ++ax) {
      i0[ax] = std::max(0, int(std::floor((lo[ax] - origin[ax]) / resolution)));
      i1[ax] = std::min(dims[ax] - 1, int(std::floor((hi[ax] - origin[ax]) / resolution)));
    }
    for (int i = i0.x(); i <= i1.x(); ++i)
      for (int j = i0.y(); j <= i1.y(); ++j)
        for (int k = i0.z(); k <= i1.z(); ++k) {
          const Eigen::Vector3d ctr =
              origin + resolution * (Eigen::Vector3d(i, j, k).array() + 0.5).matrix();
          if (triangleBoxOverlap(a - ctr, b - ctr, c - ctr, half)) intersected_[idx(i, j, k)] = 1;
        }
  }
  // Exterior: flood fill from the ROI boundary through non-intersected voxels.
  exterior_.assign(n, 0);
  std::vector<std::size_t> queue;
  auto seed = [&](int i, int j, int k) {
    const std::size_t q = idx(i, j, k);
    if (!intersected_[q] && !exterior_[q]) {
      exterior_[q] = 1;
      queue.push_back(q);
    }
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k)
        if (i == 0 || j == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) seed(i, j, k);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::size_t q = queue[head];
    const int i = int(q / (std::size_t(ny) * nz)), j = int((q / nz) % ny), k = int(q % nz);
    if (i > 0) seed(i - 1, j, k);
    if (i < nx - 1) seed(i + 1, j, k);
    if (j > 0) seed(i, j - 1, k);
    if (j < ny - 1) seed(i, j + 1, k);
    if (k > 0) seed(i, j, k - 1);
    if (k < nz - 1) seed(i, j, k + 1);
  }
  // Surface: intersected voxels next to the exterior (or to free space outside the ROI).
  surfaceMask_.assign(n, 0);
  auto open = [&](int i, int j, int k) {
    if (k < 0)
      return origin.z() + resolution * (k + 0.5) >= 0.0;  // below: ground unless ROI starts above
    if (i < 0 || j < 0 || i >= nx || j >= ny || k >= nz) return true;
    return exterior_[idx(i, j, k)] != 0;
  };
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!intersected_[idx(i, j, k)]) continue;
        if (open(i - 1, j, k) || open(i + 1, j, k) || open(i, j - 1, k) || open(i, j + 1, k) ||
            open(i, j, k - 1) || open(i, j, k + 1)) {
          surfaceMask_[idx(i, j, k)] = 1;
          surface_.emplace_back(i, j, k);
        }
      }
}

void SurfaceGroundTruth::checkLattice(const GridSnapshot& s) const {
  requireArg(s.dims() == dims_ && std::abs(s.resolution() - resolution_) < 1e-12 &&
                 (s.origin() - origin_).cwiseAbs().maxCoeff() < 1e-9,
             "snapshot lattice (dims, resolution, origin) differs from the ground truth's");
}

std::int64_t SurfaceGroundTruth::coveredCount(const GridSnapshot& s) const {
  checkLattice(s);
  std::int64_t c = 0;
  for (const auto& v : surface_) c += s.state(v.x(), v.y(), v.z()) == VoxelState::Occupied;
  return c;
}

double SurfaceGroundTruth::coverage(const GridSnapshot& s) const {
  if (surface_.empty()) return 0.0;
  return double(coveredCount(s)) / double(surface_.size());
}

std::int64_t SurfaceGroundTruth::exteriorUnknown(const GridSnapshot& s) const {
  checkLattice(s);
  std::int64_t c = 0;
  const auto& st = s.states();
  for (std::size_t i = 0; i < st.size(); ++i) c += exterior_[i] && st[i] == VoxelState::Unknown;
  return c;
}

std::int64_t unknownCount(const GridSnapshot& s) { return s.counts()[1]; }

}  // namespace hnbv
