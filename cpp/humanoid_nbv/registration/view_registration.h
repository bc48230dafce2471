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
#include "humanoid_nbv/registration/stereo_features.h"
#include "humanoid_nbv/sensor/ray_caster.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// A feature kept at a landmark (the feature path): where the view that picked the landmark
/// placed it in the map, its descriptor, and (simulation only) where it truly is.
struct FeatureLandmark {
  int track = 0;                                        ///< index of its landmark's track
  Eigen::Vector3d mapPoint = Eigen::Vector3d::Zero();   ///< map frame, m (what registration uses)
  Eigen::Vector3d truePoint = Eigen::Vector3d::Zero();  ///< true world frame, m (simulation)
  std::vector<std::uint8_t> descriptor;                 ///< 32 (ORB) or 128 (SIFT) bytes
};

/// What the registration stage carries from view to view (checkpointed with the session).
struct RegistrationState {
  /// E after the last view (true world → map, 4×4 rigid; registration/odometry.h).
  Eigen::Matrix4d odometryError = Eigen::Matrix4d::Identity();
  /// The last view's believed camera pose (the drift increment's start); empty before view 0.
  std::optional<CameraPose> lastBelieved;
  std::vector<LandmarkTrack> tracks;      ///< one per landmark of the session, in id order
  std::vector<FeatureLandmark> features;  ///< the feature path's, by track then distance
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
  std::string reason;  ///< why it failed ("" on success or when not attempted)
  int candidates = 0;  ///< landmark tracks before this view
  /// Feature path: features detected in the left image, stereo features triangulated, and
  /// features kept at the map's landmarks before this view (0 with synthetic landmarks).
  int keypoints = 0, stereoFeatures = 0, mapFeatures = 0;
  int matches = 0;  ///< detections matched to a landmark
  /// Of them matched to a wrong landmark (known to the simulation). Feature path: a match whose
  /// two measurements, both in the true world frame, lie more than one voxel apart.
  int falseMatches = 0;
  int inliers = 0;
  int inlierLandmarks = 0;  ///< distinct landmark tracks among the inliers (0 without a fit)
  int falseInliers = 0;     ///< false matches RANSAC kept
  double residual = 0.0;    ///< m, RMS over the inliers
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

/// The same with the feature path's measurements: the view's stereo features (camera frame,
/// captured at `truePose`) matched by descriptor (matchDescriptors, options.matchRatio) to
/// state.features, then RANSAC + Umeyama from the features' points to their matched map points
/// as registerView. `voxelSize` (m) defines a false match for the record. Fills keypoints,
/// stereo and map feature counts too.
CameraPose registerViewFeatures(const RegistrationOptions& options, RegistrationState& state,
                                int view, const CameraPose& truePose, const CameraPose& believed,
                                const StereoFeatures& features, double voxelSize,
                                const RegistrationSeeds& seeds, RegistrationRecord& record);

/// Keeps the features of the view for the landmarks it just picked (state.tracks from
/// `firstTrack` on): each stereo feature (camera frame) is placed in the map at `mapPose` and in
/// the true world at `truePose`, and goes to the nearest of those tracks' map points when within
/// options.landmarkFeatureRadius; each track keeps its options.featuresPerLandmark nearest.
/// Appended to state.features by track, then by distance (ties: feature order). Returns how
/// many were kept.
int keepLandmarkFeatures(const RegistrationOptions& options, RegistrationState& state,
                         std::size_t firstTrack, const StereoFeatures& features,
                         const CameraPose& mapPose, const CameraPose& truePose);

}  // namespace hnbv
