#pragma once
// Settings of the odometry-drift simulation and of the landmark registration (issue 17,
// docs/design.md §10): the "registration" section of a parameter file. Both are off by default,
// so that a run without the section is the run of earlier versions, bit for bit.
#include <cstdint>

#include "humanoid_nbv/core/options.h"

namespace hnbv {

/// Where a view's landmark measurements come from (RegistrationOptions::landmarks).
enum class LandmarkSource {
  Synthetic,  ///< the simulated re-detection of registration/landmark_tracks.h (fast)
  Features,   ///< ORB / SIFT on textured stereo renders (registration/stereo_features.h)
};

/// The feature detector of the feature path.
enum class FeatureDetector { ORB, SIFT };

const char* toString(FeatureDetector detector);

/// Field docs, units and ranges: table() and docs/configuration.md. The drift model
/// (registration/odometry.h): between two views the robot walks a distance d (m, horizontal, of
/// its believed camera position) and turns by |Δψ| (rad, believed yaw); the odometry error gains
/// an increment with standard deviations
///   σ_xy = sqrt((a_d·d)² + (a_ψ·|Δψ|)²)   per horizontal axis of the robot's heading frame, m,
///   σ_ψ  = sqrt((b_d·d)² + (b_ψ·|Δψ|)²)   yaw about the vertical through the robot, rad,
/// (the odometry motion model of Thrun, Burgard and Fox, Probabilistic Robotics §5.4, with
/// standard deviations proportional to the motion), accumulated view after view; plus a head
/// pose noise of each view (camera against body: joint encoders, calibration), not accumulated.
struct RegistrationOptions {
  /// Simulate the odometry drift: the sensor captures from the TRUE camera pose, the map
  /// integrates at the robot's BELIEVED pose (or the registered one, with registerViews).
  bool drift = false;
  double driftPositionPerMetre = 0.03;   ///< a_d, m of position error (σ) per m walked
  double driftPositionPerRadian = 0.01;  ///< a_ψ, m per rad turned
  double driftYawPerMetre = 0.01;        ///< b_d, rad of yaw error per m walked
  double driftYawPerRadian = 0.03;       ///< b_ψ, rad per rad turned
  double headPositionSigma = 0.002;      ///< m, per axis, per view (camera frame)
  double headAngleSigma = 0.003;         ///< rad, per Euler angle, per view
  /// Register every view (after the first) to the landmarks seen before and place it in the map
  /// at the registered pose; a view whose registration fails stays at the believed pose.
  bool registerViews = false;
  /// Synthetic re-detection (registration/landmark_tracks.h): the stereo matcher's disparity
  /// error (px, σ; the depth error is Z²/(f·b)·σ_d), the feature's image position error (px, σ;
  /// lateral error Z/f·σ_px) and the share of detections matched to a wrong landmark.
  double disparitySigma = 0.1;
  double pixelSigma = 0.3;
  double falseMatchFraction = 0.1;
  /// RANSAC around Eigen's umeyama (registration/rigid_ransac.h): minimum sample 3 matches,
  /// `ransacIterations` samples, inliers within `inlierThreshold` (m) of their landmark after
  /// the fit; a registration succeeds with at least `minInliers` inliers.
  int ransacIterations = 200;
  double inlierThreshold = 0.1;
  int minInliers = 6;
  /// ... on at least this many distinct landmarks (inliers within a few decimetres of each other
  /// barely constrain the rotation: the feature path keeps several features per landmark).
  int minInlierLandmarks = 3;
  /// The landmarks' measurements: the synthetic re-detection (the default: fast), or the
  /// real-image path — the object rendered with a procedural texture as the sensor's stereo pair
  /// (render/textured_stereo.h), features detected and matched left/right and triangulated,
  /// matched by descriptor to the features kept at the map's landmarks
  /// (registration/stereo_features.h), then the same RANSAC + Umeyama.
  LandmarkSource landmarks = LandmarkSource::Synthetic;
  FeatureDetector featureDetector = FeatureDetector::ORB;
  int maxFeatures = 1000;          ///< per image
  double epipolarTolerance = 1.5;  ///< px, |v_left − v_right| of a left/right match
  double matchRatio = 0.8;         ///< Lowe's ratio test (left/right and against the map)
  /// m: a feature of the view that picks a landmark is kept for that landmark (its map point and
  /// descriptor) when its map point lies within this distance of the landmark's point.
  double landmarkFeatureRadius = 0.15;
  int featuresPerLandmark = 8;  ///< at most, the nearest to the landmark's point
  int textureSeed = 1;          ///< the procedural texture's seed (render/textured_stereo.h)
  double textureCell = 0.03;    ///< m, the texture's coarse cube edge

  /// Drift or registration on: the session runs the registration stage at all.
  bool active() const { return drift || registerViews; }
  /// Registration on with the feature path: the session renders and detects every view.
  bool usesFeatures() const { return registerViews && landmarks == LandmarkSource::Features; }

  /// The field table (core/options.h); defaults are the member initialisers above.
  static const OptionTable<RegistrationOptions>& table();
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

}  // namespace hnbv
