#pragma once
// The registration stage of one view (issue 17, docs/design.md §10), as the modeling session
// runs it (modeling/session.cpp): the TRUE camera pose from the believed one and the odometry
// error (registration/odometry.h), the synthetic re-detection of the landmarks seen before
// (registration/landmark_tracks.h), RANSAC + Umeyama (registration/rigid_ransac.h), and the
// pose the view is carved at: the registered pose when registration is on and succeeded, else
// the believed pose.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/registration/landmark_tracks.h"
#include "humanoid_nbv/registration/registration_options.h"
#include "humanoid_nbv/sensor/ray_caster.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// What the registration stage carries from view to view (checkpointed with the session).
struct RegistrationState {
  /// E after the last view (true world → map, 4×4 rigid; registration/odometry.h).
  Eigen::Matrix4d odometryError = Eigen::Matrix4d::Identity();
  /// The last view's believed camera pose (the drift increment's start); empty before view 0.
  std::optional<CameraPose> lastBelieved;
  std::vector<LandmarkTrack> tracks;  ///< one per landmark of the session, in id order
};

/// Everything logged about one view's registration (run_log.json "registration").
struct RegistrationRecord {
  bool active = false;       ///< RegistrationOptions::active(); the other fields are set then
  CameraPose truePose;       ///< the camera pose the sensor captured from
  CameraPose believedPose;   ///< the robot's belief before registration (FK of q in its map)
  CameraPose correctedPose;  ///< the pose the view was carved at (registered or believed)
  double walked = 0.0;       ///< m, horizontal distance between this and the last believed pose
  double turned = 0.0;       ///< rad, |yaw change| between them
  bool attempted = false;    ///< registration on and a view after the first
  bool success = false;
  std::string reason;    ///< why it failed ("" on success or when not attempted)
  int candidates = 0;    ///< landmark tracks before this view
  int matches = 0;       ///< detections matched to a landmark
  int falseMatches = 0;  ///< of them matched to a wrong landmark (known to the simulation)
  int inliers = 0;
  int falseInliers = 0;                                          ///< false matches RANSAC kept
  double residual = 0.0;                                         ///< m, RMS over the inliers
  double believedPositionError = 0.0, believedAngleError = 0.0;  ///< m, rad: believed vs true
  double positionError = 0.0, angleError = 0.0;  ///< m, rad: corrected (carved) vs true
  /// Model quality after carving this view (registration/model_quality.h).
  std::int64_t surfaceOccupied = 0, occupiedOffSurface = 0, occupiedFarFromSurface = 0;
};

/// The cloud with every point, normal, free-ray end, the origin and the view rotation mapped
/// through the rigid transform `t` (world → world).
PointCloud transformCloud(const PointCloud& cloud, const Eigen::Isometry3d& t);

/// Seeds of one view's draws (the session derives them from its seed: viewSeed stages 4–7).
struct RegistrationSeeds {
  std::uint64_t drift = 0, head = 0, detection = 0, ransac = 0;
};

/// Begins view `view`: the drift increment since state.lastBelieved (none at view 0; the map
/// frame is the first view's), the head noise (none at view 0), the true pose
/// T = E⁻¹·B·H; updates state.odometryError and state.lastBelieved, fills the record's poses,
/// walked/turned and believed errors, and returns T. Without drift, T = B exactly.
CameraPose beginRegistrationView(const RegistrationOptions& options, RegistrationState& state,
                                 int view, const CameraPose& believed,
                                 const RegistrationSeeds& seeds, RegistrationRecord& record);

/// Registers the view captured at `truePose` (registration on and view > 0): re-detects the
/// tracks, fits RANSAC + Umeyama from the measured camera-frame points to their matched map
/// points — the fitted transform IS the camera pose in the map — and returns the pose to carve
/// at: the registered pose on success (state.odometryError becomes P·T⁻¹, the error left), the
/// believed pose otherwise. Fills the record's match counts, residual, success, corrected pose
/// and errors.
CameraPose registerView(const RegistrationOptions& options, RegistrationState& state, int view,
                        const CameraPose& truePose, const CameraPose& believed,
                        const RayCaster& caster, const DetectionModel& model,
                        const RegistrationSeeds& seeds, RegistrationRecord& record);

}  // namespace hnbv
