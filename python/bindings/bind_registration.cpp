// humanoid_nbv._core.registration: odometry drift and landmark registration (issue 17): the
// options, RANSAC + Umeyama, the drift model, the per-view record and state, model quality.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "copy_property.h"
#include "humanoid_nbv/registration/model_quality.h"
#include "humanoid_nbv/registration/odometry.h"
#include "humanoid_nbv/registration/registration_options.h"
#include "humanoid_nbv/registration/rigid_ransac.h"
#include "humanoid_nbv/registration/view_registration.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

/// A (4, 4) rigid transform from Python, checked (rotation orthonormal, last row 0 0 0 1).
Eigen::Matrix4d rigidFrom(const py::handle& m, const char* what) {
  const Eigen::Matrix4d t = toFixed<4, 4>(m, what);
  CameraPose::fromMatrix(t);  // throws std::invalid_argument unless rigid
  return t;
}

Eigen::Matrix3Xd columnsFrom(const py::handle& points, const char* what) {
  return toRows(points, 3, what).transpose();
}

}  // namespace

void bind_registration(py::module_ m) {
  m.doc() =
      "Odometry drift and landmark registration (issue 17, docs/design.md §10): the believed "
      "pose drifts from the true one; landmarks seen again register each view (RANSAC + "
      "Umeyama) before it is carved.";

  bindOptions<RegistrationOptions>(m, "RegistrationOptions")
      .def_property_readonly("active", &RegistrationOptions::active,
                             "drift or register_views on: the session runs the stage");

  py::class_<RigidFit>(m, "RigidFit", "Result of ransac_rigid: dst ≈ transform · src.")
      .def_readonly("success", &RigidFit::success)
      .def_property_readonly(
          "transform", [](const RigidFit& f) -> Eigen::Matrix4d { return f.transform.matrix(); },
          "(4, 4) rigid transform (identity when no fit)")
      .def_readonly("matches", &RigidFit::matches)
      .def_readonly("inliers", &RigidFit::inliers)
      .def_readonly("rms", &RigidFit::rms, "m, over the inliers")
      .def_readonly("inlier", &RigidFit::inlier, "per match")
      .def_readonly("reason", &RigidFit::reason, "why it failed ('' on success)");

  m.def(
      "ransac_rigid",
      [](const py::object& src, const py::object& dst, int iterations, double inlierThreshold,
         int minInliers, std::uint64_t seed) {
        RigidRansacOptions o;
        o.iterations = iterations;
        o.inlierThreshold = inlierThreshold;
        o.minInliers = minInliers;
        o.seed = seed;
        return ransacRigid(columnsFrom(src, "src"), columnsFrom(dst, "dst"), o);
      },
      py::arg("src"), py::arg("dst"), py::arg("iterations") = 200,
      py::arg("inlier_threshold") = 0.1, py::arg("min_inliers") = 6, py::arg("seed") = 0,
      "RANSAC around Eigen's umeyama: the rigid transform mapping src (N, 3) onto dst (N, 3) "
      "(m), minimum sample 3, inliers within inlier_threshold (m) (registration/rigid_ransac.h).");

  m.def(
      "drift_increment",
      [](const RegistrationOptions& o, const CameraPose& from, const CameraPose& to,
         const ArrayLike& pivot, std::uint64_t seed) -> Eigen::Matrix4d {
        return driftIncrement(o, from, to, toFixed<3, 1>(pivot, "pivot"), seed).matrix();
      },
      py::arg("options"), py::arg("from_pose"), py::arg("to_pose"), py::arg("pivot"),
      py::arg("seed"),
      "(4, 4) world-frame increment W of the odometry error for a move between two believed "
      "camera poses, rotating about the vertical through pivot (3,) (registration/odometry.h).");
  m.def(
      "head_noise",
      [](const RegistrationOptions& o, std::uint64_t seed) -> Eigen::Matrix4d {
        return headNoise(o, seed).matrix();
      },
      py::arg("options"), py::arg("seed"), "(4, 4) head pose noise H of one view (camera frame).");
  m.def(
      "transform_cloud",
      [](const PointCloud& c, const py::object& t) {
        return transformCloud(c, Eigen::Isometry3d(rigidFrom(t, "transform")));
      },
      py::arg("cloud"), py::arg("transform"),
      "The cloud (points, normals, free-ray ends, origin, view rotation) moved by a (4, 4) "
      "rigid transform.");

  py::class_<LandmarkTrack>(m, "LandmarkTrack",
                            "A landmark's precise position in the map and, for the simulation, "
                            "in the true world (registration/landmark_tracks.h).")
      .def(py::init([](int id, const ArrayLike& mapPoint, const ArrayLike& truePoint,
                       const ArrayLike& trueNormal, double minPixels) {
             LandmarkTrack t;
             t.id = id;
             t.mapPoint = toFixed<3, 1>(mapPoint, "map_point");
             t.truePoint = toFixed<3, 1>(truePoint, "true_point");
             t.trueNormal = toFixed<3, 1>(trueNormal, "true_normal");
             t.minPixels = minPixels;
             requireArg(t.mapPoint.allFinite() && t.truePoint.allFinite() &&
                            t.trueNormal.allFinite() && t.trueNormal.norm() > 0 &&
                            std::isfinite(minPixels),
                        "landmark track points and normal must be finite, the normal non-zero");
             return t;
           }),
           py::arg("id"), py::arg("map_point"), py::arg("true_point"), py::arg("true_normal"),
           py::arg("min_pixels"))
      .def_readonly("id", &LandmarkTrack::id)
      .def_readonly("map_point", &LandmarkTrack::mapPoint, "(3,) map frame, m")
      .def_readonly("true_point", &LandmarkTrack::truePoint, "(3,) true world frame, m")
      .def_readonly("true_normal", &LandmarkTrack::trueNormal, "(3,) unit, true world frame")
      .def_readonly("min_pixels", &LandmarkTrack::minPixels, "pmin_i");

  py::class_<FeatureLandmark>(m, "FeatureLandmark",
                              "A feature kept at a landmark (the feature path): its map point, "
                              "true point (simulation) and descriptor "
                              "(registration/view_registration.h).")
      .def(py::init([](int track, const ArrayLike& mapPoint, const ArrayLike& truePoint,
                       const py::bytes& descriptor) {
             FeatureLandmark f;
             f.track = track;
             f.mapPoint = toFixed<3, 1>(mapPoint, "map_point");
             f.truePoint = toFixed<3, 1>(truePoint, "true_point");
             const std::string bytes = descriptor;
             requireArg(f.mapPoint.allFinite() && f.truePoint.allFinite(),
                        "feature landmark points must be finite");
             requireArg(track >= 0, "feature landmark track must be ≥ 0, got ", track);
             requireArg(bytes.size() == 32 || bytes.size() == 128,
                        "feature landmark descriptor must be 32 (ORB) or 128 (SIFT) bytes, got ",
                        bytes.size());
             f.descriptor.assign(bytes.begin(), bytes.end());
             return f;
           }),
           py::arg("track"), py::arg("map_point"), py::arg("true_point"), py::arg("descriptor"))
      .def_readonly("track", &FeatureLandmark::track, "index of its landmark's track")
      .def_readonly("map_point", &FeatureLandmark::mapPoint, "(3,) map frame, m")
      .def_readonly("true_point", &FeatureLandmark::truePoint, "(3,) true world frame, m")
      .def_property_readonly(
          "descriptor",
          [](const FeatureLandmark& f) {
            return py::bytes(reinterpret_cast<const char*>(f.descriptor.data()),
                             f.descriptor.size());
          },
          "32 (ORB) or 128 (SIFT) bytes");

  py::class_<RegistrationState> registrationState(
      m, "RegistrationState", "What the registration stage carries between views.");
  registrationState.def(py::init<>())
      .def_property(
          "odometry_error", [](const RegistrationState& s) { return s.odometryError; },
          [](RegistrationState& s, const py::object& t) {
            s.odometryError = rigidFrom(t, "odometry_error");
          },
          "(4, 4) E: true world → map (registration/odometry.h)");
  // Copies (copy_property.h): a kept track list must not point into a vector that grows.
  defCopy(registrationState, "last_believed", &RegistrationState::lastBelieved,
          "the last view's believed (or registered) camera pose; None before view 0");
  defCopy(registrationState, "tracks", &RegistrationState::tracks, "LandmarkTrack per landmark");
  defCopy(registrationState, "features", &RegistrationState::features,
          "FeatureLandmark list (the feature path; empty otherwise)");

  py::class_<RegistrationRecord>(m, "RegistrationRecord",
                                 "One view's drift and registration (the run log's "
                                 "'registration').")
      .def(py::init<>())
      .def_readonly("active", &RegistrationRecord::active)
      .def_readonly("true_pose", &RegistrationRecord::truePose, "the pose the sensor captured from")
      .def_readonly("believed_pose", &RegistrationRecord::believedPose,
                    "the robot's belief before registration (FK of q in its map)")
      .def_readonly("corrected_pose", &RegistrationRecord::correctedPose,
                    "the pose the view was carved at (registered, or believed)")
      .def_readonly("walked", &RegistrationRecord::walked, "m since the last view")
      .def_readonly("turned", &RegistrationRecord::turned, "rad since the last view")
      .def_readonly("attempted", &RegistrationRecord::attempted)
      .def_readonly("success", &RegistrationRecord::success)
      .def_readonly("reason", &RegistrationRecord::reason)
      .def_readonly("candidates", &RegistrationRecord::candidates, "landmark tracks before it")
      .def_readonly("keypoints", &RegistrationRecord::keypoints,
                    "feature path: features detected in the left image")
      .def_readonly("stereo_features", &RegistrationRecord::stereoFeatures,
                    "feature path: features matched left/right and triangulated")
      .def_readonly("map_features", &RegistrationRecord::mapFeatures,
                    "feature path: features kept at the map's landmarks before this view")
      .def_readonly("matches", &RegistrationRecord::matches)
      .def_readonly("false_matches", &RegistrationRecord::falseMatches)
      .def_readonly("inliers", &RegistrationRecord::inliers)
      .def_readonly("inlier_landmarks", &RegistrationRecord::inlierLandmarks,
                    "distinct landmark tracks among the inliers")
      .def_readonly("false_inliers", &RegistrationRecord::falseInliers)
      .def_readonly("residual", &RegistrationRecord::residual, "m, RMS over the inliers")
      .def_readonly("believed_position_error", &RegistrationRecord::believedPositionError, "m")
      .def_readonly("believed_angle_error", &RegistrationRecord::believedAngleError, "rad")
      .def_readonly("position_error", &RegistrationRecord::positionError, "m, corrected vs true")
      .def_readonly("angle_error", &RegistrationRecord::angleError, "rad, corrected vs true")
      .def_readonly("surface_occupied", &RegistrationRecord::surfaceOccupied)
      .def_readonly("occupied_off_surface", &RegistrationRecord::occupiedOffSurface)
      .def_readonly("occupied_far_from_surface", &RegistrationRecord::occupiedFarFromSurface);

  py::class_<ModelQuality>(m, "ModelQuality", "A map against the ground truth.")
      .def_readonly("surface_voxels", &ModelQuality::surfaceVoxels)
      .def_readonly("surface_occupied", &ModelQuality::surfaceOccupied)
      .def_readonly("occupied_voxels", &ModelQuality::occupiedVoxels)
      .def_readonly("occupied_off_surface", &ModelQuality::occupiedOffSurface,
                    "occupied voxels the true mesh does not intersect")
      .def_readonly("occupied_far_from_surface", &ModelQuality::occupiedFarFromSurface,
                    "... nor any of their 26 neighbours");
  m.def("model_quality", &modelQuality, py::arg("truth"), py::arg("snapshot"),
        "Surface voxels occupied and occupied voxels off the true surface "
        "(registration/model_quality.h).");
}

}  // namespace hnbv::python
