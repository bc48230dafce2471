#include "humanoid_nbv/grid/landmark_picking.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>
#include <unordered_set>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

void requireCloud(const PointCloud& view) {
  requireArg(int(view.triangleIds.size()) == view.points.rows() &&
                 view.normals.rows() == view.points.rows(),
             "point cloud arrays disagree in length");
}

}  // namespace

std::vector<Landmark> pickLandmarks(OccupancyGrid& grid, const PointCloud& view,
                                    const CameraPose& pose, const CameraIntrinsics& k,
                                    const LandmarkRequest& request) {
  k.validate();
  requireArg(request.count >= 0, "landmark count must be ≥ 0, got ", request.count);
  requireArg(std::isfinite(request.pminFraction) && request.pminFraction > 0.0,
             "pmin fraction must be positive, got ", request.pminFraction);
  requireArg(pose.position().allFinite() && pose.angles().allFinite(),
             "view pose holds NaN or infinity");
  requireCloud(view);
  std::vector<Landmark> out;
  {
    // Exclusive: no carve may change the states being read (the per-voxel getters are not
    // guarded themselves). Released before appendLandmarks, which takes it again.
    const UseGuard::Exclusive busy(grid.useGuard());
    const Eigen::Vector3i dims = grid.dims();
    std::unordered_set<std::int64_t> taken;
    for (const Landmark& l : grid.landmarks()) {
      const Eigen::Vector3i& v = l.voxel;
      if ((v.array() >= 0).all() && (v.array() < dims.array()).all())
        taken.insert(grid.index(v.x(), v.y(), v.z()));
    }
    // Candidate voxels in order of first appearance; normals summed per voxel.
    std::vector<Eigen::Vector3i> candidates;
    std::vector<Eigen::Vector3d> normalSum;
    std::unordered_map<std::int64_t, int> where;
    for (Eigen::Index n = 0; n < view.points.rows(); ++n) {
      if (view.triangleIds[std::size_t(n)] < 0) continue;
      const std::optional<Eigen::Vector3i> v =
          grid.hitVoxel(view.points.row(n).transpose(), view.origin);
      if (!v) continue;
      const std::int64_t idx = grid.index(v->x(), v->y(), v->z());
      if (taken.count(idx) || grid.voxelState(v->x(), v->y(), v->z()) != VoxelState::Occupied)
        continue;
      auto it = where.find(idx);
      if (it == where.end()) {
        where.emplace(idx, int(candidates.size()));
        candidates.push_back(*v);
        normalSum.push_back(view.normals.row(n).transpose());
      } else {
        normalSum[it->second] += view.normals.row(n).transpose();
      }
    }
    std::vector<int> order(candidates.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
    std::mt19937_64 rng(request.seed);
    const int take = std::min<int>(request.count, int(order.size()));
    for (int i = 0; i < take; ++i) {  // partial Fisher–Yates
      std::uniform_int_distribution<int> pick(i, int(order.size()) - 1);
      std::swap(order[i], order[pick(rng)]);
    }
    const int firstId = request.firstId.value_or(int(grid.landmarks().size()));
    const double r = grid.resolution();
    for (int i = 0; i < take; ++i) {
      const int c = order[i];
      Landmark l;
      l.id = firstId + i;
      l.voxel = candidates[c];
      l.position = grid.origin() + r * (l.voxel.cast<double>().array() + 0.5).matrix();
      const Eigen::Vector3d& nrm = normalSum[c];
      l.normal = nrm.norm() > 0 ? nrm.normalized()
                                : Eigen::Vector3d(-(l.position - view.origin).normalized());
      l.minPixels =
          std::max(1.0, landmarkFacePixels(l.position, l.normal, pose, k, r, request.pminFraction));
      l.viewIndex = request.viewIndex;
      out.push_back(l);
    }
  }
  grid.appendLandmarks(out);
  return out;
}

double landmarkFacePixels(const Eigen::Vector3d& position, const Eigen::Vector3d& normal,
                          const CameraPose& pose, const CameraIntrinsics& k, double voxelSize,
                          double fraction) {
  const Eigen::Vector3d ray = position - pose.position();
  const Eigen::Matrix3d Rt = pose.rotation().transpose();
  const double z = (Rt * ray).x();  // depth along the optical axis (head frame x)
  const double side = z > 1e-9 ? voxelSize / z : 0.0;
  const double foreshortening = std::max(0.1, std::abs(normal.dot(ray.normalized())));
  // The product in pickLandmarks' original order (bit-identical pmin_i).
  return fraction * (k.fx * side) * (k.fy * side) * foreshortening;
}

int landmarksHit(const OccupancyGrid& grid, const PointCloud& view,
                 const std::vector<Landmark>& landmarks) {
  requireCloud(view);
  std::unordered_set<std::int64_t> hit;
  for (Eigen::Index n = 0; n < view.points.rows(); ++n) {
    if (view.triangleIds[std::size_t(n)] < 0) continue;
    if (const auto v = grid.hitVoxel(view.points.row(n).transpose(), view.origin))
      hit.insert(grid.index(v->x(), v->y(), v->z()));
  }
  int count = 0;
  for (const Landmark& l : landmarks)
    if (hit.count(grid.index(l.voxel.x(), l.voxel.y(), l.voxel.z()))) ++count;
  return count;
}

}  // namespace hnbv
