#pragma once
// Landmarks that can be re-detected and matched (issue 17): the landmarks the grid picks
// (grid/landmark_picking.h) get a precise position in the map (the mean of the view's object
// points in their voxel, not the voxel centre) and, for the simulation only, the same point in
// the true world frame. A later view re-detects them synthetically: visible from the TRUE camera
// pose, detected with the probability of eq. 7–8, measured with the stereo error at their range,
// and a share of them matched to a wrong landmark.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/sensor/ray_caster.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

struct LandmarkTrack {
  int id = 0;                                             ///< Landmark::id
  Eigen::Vector3d mapPoint = Eigen::Vector3d::Zero();     ///< map frame, m (what registration uses)
  Eigen::Vector3d truePoint = Eigen::Vector3d::Zero();    ///< true world frame, m (simulation)
  Eigen::Vector3d trueNormal = Eigen::Vector3d::UnitZ();  ///< unit, true world frame
  double minPixels = 1.0;                                 ///< pmin_i (Landmark::minPixels)
};

/// Tracks of the landmarks just picked from `mapCloud` (the view's cloud in the map frame, as
/// carved) — `trueCloud` is the same cloud in the true world frame (same rows) and
/// `mapFromTrue` the rigid transform between them: per landmark, the mean of the object points
/// (triangle id ≥ 0) whose map point falls in its voxel (OccupancyGrid::hitVoxel from the map
/// cloud's origin), and the mean of the same rows of the true cloud; the normal turned back to
/// the true frame. A landmark none of whose points is found keeps its voxel centre (map) and
/// mapFromTrue⁻¹ of it (true). Throws std::invalid_argument when the clouds differ in size.
std::vector<LandmarkTrack> trackLandmarks(const OccupancyGrid& grid, const PointCloud& mapCloud,
                                          const PointCloud& trueCloud,
                                          const std::vector<Landmark>& picked,
                                          const Eigen::Isometry3d& mapFromTrue);

/// The re-detection model (RegistrationOptions' sigmas, NbvParameters' β and φ).
struct DetectionModel {
  StereoCamera camera;                ///< the sensor: intrinsics (px), baseline, range
  CameraIntrinsics renderIntrinsics;  ///< the pixels pmin_i is in (the visibility render's)
  double voxelSize = 0.1;             ///< m, the grid's resolution (landmark face size)
  double beta = 10.0, phi = 0.3;      ///< eq. 8
  double disparitySigma = 0.1;        ///< px
  double pixelSigma = 0.3;            ///< px
  double falseMatchFraction = 0.1;
};

struct LandmarkDetection {
  int track = 0;    ///< index of the detected track
  int matched = 0;  ///< index of the track it was matched to (== track unless a false match)
  Eigen::Vector3d cameraPoint = Eigen::Vector3d::Zero();  ///< measured, head frame, m
  double probability = 0.0;                               ///< ls_i·ln_i at detection
  bool falseMatch() const { return matched != track; }
};

/// Synthetic re-detection from the TRUE camera pose `truePose`. A track is a candidate when its
/// true point has depth Z (head x) in [minRange, maxRange], projects inside the sensor image and
/// is the first scene hit along its ray (RayCaster, within half a voxel). It is detected with
/// probability ls(pv, pmin)·ln(C_view·N, β, φ) (eq. 7–8, nbv/evaluation.h terms), pv the
/// pixels its voxel face covers now (landmarkFacePixels, render intrinsics). A detection is
/// measured through the stereo model: disparity f·b/Z + N(0, σ_d²), pixel (u, v) + N(0, σ_px²)
/// each, back-projected (sensor/stereo.h's ray convention). With probability
/// falseMatchFraction it is matched to another track (uniform). std::mt19937_64 seeded with
/// `seed`, tracks in order. Thread-safe for distinct outputs (reads only).
std::vector<LandmarkDetection> redetectLandmarks(const std::vector<LandmarkTrack>& tracks,
                                                 const CameraPose& truePose,
                                                 const RayCaster& caster,
                                                 const DetectionModel& model, std::uint64_t seed);

}  // namespace hnbv
