#include "humanoid_nbv/registration/landmark_tracks.h"

#include <cmath>
#include <random>
#include <unordered_map>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/nbv/evaluation.h"

namespace hnbv {

std::vector<LandmarkTrack> trackLandmarks(const OccupancyGrid& grid, const PointCloud& mapCloud,
                                          const PointCloud& trueCloud,
                                          const std::vector<Landmark>& picked,
                                          const Eigen::Isometry3d& mapFromTrue) {
  requireArg(mapCloud.points.rows() == trueCloud.points.rows() &&
                 mapCloud.triangleIds.size() == std::size_t(mapCloud.points.rows()),
             "trackLandmarks: the map and true clouds differ in size");
  std::unordered_map<std::int64_t, int> where;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    const Eigen::Vector3i& v = picked[i].voxel;
    where.emplace(grid.index(v.x(), v.y(), v.z()), int(i));
  }
  std::vector<Eigen::Vector3d> mapSum(picked.size(), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> trueSum(picked.size(), Eigen::Vector3d::Zero());
  std::vector<int> count(picked.size(), 0);
  for (Eigen::Index n = 0; n < mapCloud.points.rows(); ++n) {
    if (mapCloud.triangleIds[std::size_t(n)] < 0) continue;
    const auto v = grid.hitVoxel(mapCloud.points.row(n).transpose(), mapCloud.origin);
    if (!v) continue;
    const auto it = where.find(grid.index(v->x(), v->y(), v->z()));
    if (it == where.end()) continue;
    mapSum[std::size_t(it->second)] += mapCloud.points.row(n).transpose();
    trueSum[std::size_t(it->second)] += trueCloud.points.row(n).transpose();
    ++count[std::size_t(it->second)];
  }
  const Eigen::Isometry3d trueFromMap = mapFromTrue.inverse();
  std::vector<LandmarkTrack> out;
  for (std::size_t i = 0; i < picked.size(); ++i) {
    LandmarkTrack t;
    t.id = picked[i].id;
    t.minPixels = picked[i].minPixels;
    if (count[i] > 0) {
      t.mapPoint = mapSum[i] / double(count[i]);
      t.truePoint = trueSum[i] / double(count[i]);
    } else {
      t.mapPoint = picked[i].position;
      t.truePoint = trueFromMap * picked[i].position;
    }
    t.trueNormal = (trueFromMap.linear() * picked[i].normal).normalized();
    out.push_back(t);
  }
  return out;
}

std::vector<LandmarkDetection> redetectLandmarks(const std::vector<LandmarkTrack>& tracks,
                                                 const CameraPose& truePose,
                                                 const RayCaster& caster, const DetectionModel& m,
                                                 std::uint64_t seed) {
  m.camera.validate();
  m.renderIntrinsics.validate();
  requireArg(m.voxelSize > 0 && m.disparitySigma >= 0 && m.pixelSigma >= 0 &&
                 m.falseMatchFraction >= 0 && m.falseMatchFraction <= 1,
             "redetectLandmarks: bad detection model (voxel size > 0, sigmas ≥ 0, false-match "
             "fraction in [0, 1])");
  const CameraIntrinsics& k = m.camera.intrinsics;
  const Eigen::Matrix3d R = truePose.rotation();
  const Eigen::Matrix3d Rt = R.transpose();
  const Eigen::Vector3d C = truePose.position();
  const Eigen::Vector3d view = truePose.viewDirection();
  const double fb = m.camera.focalBaseline();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<LandmarkDetection> out;
  for (std::size_t i = 0; i < tracks.size(); ++i) {
    const LandmarkTrack& t = tracks[i];
    const Eigen::Vector3d ray = t.truePoint - C;
    const Eigen::Vector3d p = Rt * ray;  // head frame: x depth, y left, z up
    const double Z = p.x();
    if (!(Z >= m.camera.minRange && Z <= m.camera.maxRange)) continue;
    const double u = k.cx - k.fx * p.y() / Z, v = k.cy - k.fy * p.z() / Z;
    if (!(u >= 0 && u < k.width && v >= 0 && v < k.height)) continue;
    const double range = ray.norm();
    const RayHit hit = caster.cast(C, ray / range, 0.0, range + m.voxelSize);
    if (hit.distance < range - 0.5 * m.voxelSize) continue;  // occluded
    const double pv =
        landmarkFacePixels(t.truePoint, t.trueNormal, truePose, m.renderIntrinsics, m.voxelSize);
    const double prob = terms::landmarkSurface(pv, t.minPixels) *
                        terms::landmarkNormal(view.dot(t.trueNormal), m.beta, m.phi);
    if (u01(rng) >= prob) continue;
    LandmarkDetection d;
    d.track = int(i);
    d.matched = int(i);
    d.probability = prob;
    const double disparity = fb / Z + m.disparitySigma * n01(rng);
    const double un = u + m.pixelSigma * n01(rng), vn = v + m.pixelSigma * n01(rng);
    const double Zm = disparity > 0 ? fb / disparity : Z;  // a non-positive disparity: no change
    d.cameraPoint = Zm * Eigen::Vector3d(1.0, -(un - k.cx) / k.fx, -(vn - k.cy) / k.fy);
    if (tracks.size() > 1 && u01(rng) < m.falseMatchFraction) {
      std::uniform_int_distribution<int> other(0, int(tracks.size()) - 2);
      const int j = other(rng);
      d.matched = j >= int(i) ? j + 1 : j;
    }
    out.push_back(d);
  }
  return out;
}

}  // namespace hnbv
