#include "humanoid_nbv/registration/registration_options.h"

namespace hnbv {

const char* toString(FeatureDetector detector) {
  return detector == FeatureDetector::ORB ? "orb" : "sift";
}

const OptionTable<RegistrationOptions>& RegistrationOptions::table() {
  using O = RegistrationOptions;
  using R = OptionRange;
  static const OptionTable<O> t = [] {
    OptionTable<O> t("RegistrationOptions", "registration",
                     "Odometry drift and landmark registration (issue 17): the believed pose "
                     "drifts from the true one with the distance walked and the turn between "
                     "views; landmarks seen again register each view. Off by default.");
    t.flag("drift", &O::drift,
           "Simulate odometry drift: the sensor captures from the true pose, the map integrates "
           "at the believed pose (or the registered one).")
        .real("drift_position_per_metre", &O::driftPositionPerMetre, "m/m", R::atLeast(0),
              "Position error (σ, per horizontal axis of the heading frame) per metre walked.")
        .real("drift_position_per_radian", &O::driftPositionPerRadian, "m/rad", R::atLeast(0),
              "Position error (σ) per radian turned.")
        .real("drift_yaw_per_metre", &O::driftYawPerMetre, "rad/m", R::atLeast(0),
              "Yaw error (σ) per metre walked.")
        .real("drift_yaw_per_radian", &O::driftYawPerRadian, "rad/rad", R::atLeast(0),
              "Yaw error (σ) per radian turned.")
        .real("head_position_sigma", &O::headPositionSigma, "m", R::atLeast(0),
              "Head pose noise of each view (camera against body), per axis, not accumulated.")
        .real("head_angle_sigma", &O::headAngleSigma, "rad", R::atLeast(0),
              "Head pose noise of each view, per Euler angle, not accumulated.")
        .flag("register_views", &O::registerViews,
              "Register each view to the landmarks seen before (RANSAC + Umeyama) and carve at "
              "the registered pose; a failed registration keeps the believed pose.")
        .real("disparity_sigma", &O::disparitySigma, "px", R::atLeast(0),
              "Landmark re-detection: disparity error (σ); depth error Z²/(f·b)·σ.")
        .real("pixel_sigma", &O::pixelSigma, "px", R::atLeast(0),
              "Landmark re-detection: image position error (σ); lateral error Z/f·σ.")
        .real("false_match_fraction", &O::falseMatchFraction, "", R::closed(0, 1),
              "Share of detections matched to a wrong landmark.")
        .integer("ransac_iterations", &O::ransacIterations, "", R::closed(1, 100000),
                 "RANSAC samples of 3 matches.")
        .real("inlier_threshold", &O::inlierThreshold, "m", R::above(0),
              "A match is an inlier when its landmark lies within this of the fitted pose's "
              "measurement.")
        .integer("min_inliers", &O::minInliers, "", R::closed(3, 100000),
                 "Inliers needed for a registration to succeed (minimum sample: 3).")
        .integer("min_inlier_landmarks", &O::minInlierLandmarks, "", R::closed(1, 100000),
                 "Distinct landmarks the inliers must lie on for a registration to succeed "
                 "(inliers on one or two landmarks barely constrain the rotation).")
        .choice("landmarks", &O::landmarks,
                {{LandmarkSource::Synthetic, "synthetic"}, {LandmarkSource::Features, "features"}},
                "Landmark measurements: the synthetic re-detection (fast), or features (ORB / "
                "SIFT) found in textured stereo renders of the object, triangulated and matched "
                "by descriptor to the features kept at the map's landmarks.")
        .choice("feature_detector", &O::featureDetector,
                {{FeatureDetector::ORB, "orb"}, {FeatureDetector::SIFT, "sift"}},
                "Feature path: OpenCV's detector and descriptor (ORB: Hamming distance; SIFT: "
                "Euclidean).")
        .integer("max_features", &O::maxFeatures, "", R::closed(1, 100000),
                 "Feature path: features detected per image at most.")
        .real("epipolar_tolerance", &O::epipolarTolerance, "px", R::atLeast(0),
              "Feature path: row difference allowed between a left and a right feature (the "
              "renders are a rectified pair).")
        .real("match_ratio", &O::matchRatio, "", R::closed(0.01, 1),
              "Feature path: Lowe's ratio test (best distance < ratio · second best), left/right "
              "and against the map's features.")
        .real("landmark_feature_radius", &O::landmarkFeatureRadius, "m", R::above(0),
              "Feature path: a feature of the view that picks a landmark is kept for it when its "
              "map point lies within this distance of the landmark's point.")
        .integer("features_per_landmark", &O::featuresPerLandmark, "", R::closed(1, 1000),
                 "Feature path: features kept per landmark at most (the nearest to its point).")
        .integer("texture_seed", &O::textureSeed, "", R::closed(0, 2147483647),
                 "Feature path: seed of the object's procedural texture.")
        .real("texture_cell", &O::textureCell, "m", R::closed(0.001, 10),
              "Feature path: edge of the procedural texture's coarse cubes (fine ones: 0.4 of "
              "it).");
    return t;
  }();
  return t;
}

void RegistrationOptions::validate() const { table().validate(*this); }

}  // namespace hnbv
