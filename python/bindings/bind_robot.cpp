// humanoid_nbv._core.robot: humanoid model from URDF (floating base, kinematics, capsules).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <variant>

#include "copy_property.h"
#include "humanoid_nbv/robot/capsule_fit.h"
#include "humanoid_nbv/robot/mesh_bounds.h"
#include "humanoid_nbv/robot/robot_model.h"
#include "numpy_convert.h"

namespace hnbv::python {

namespace {

/// Array-like of shape (n,) → Eigen vector (ValueError naming `what` otherwise).
Eigen::VectorXd toVector(const py::handle& object, Eigen::Index n, const char* what) {
  DoubleArray array = asDoubleArray(object, what);
  requireArg(array.ndim() == 1 && array.shape(0) == n, what, " must have shape (", n, ",), got ",
             shapeString(array));
  return Eigen::Map<const Eigen::VectorXd>(array.data(), n);
}

using FrameRef = std::variant<int, std::string>;

int frameOf(const RobotModel& m, const FrameRef& frame) {
  if (const auto* name = std::get_if<std::string>(&frame)) return m.frameIndex(*name);
  const int i = std::get<int>(frame);
  requireArg(i >= 0 && i < static_cast<int>(m.linkNames().size()), "frame index ", i,
             " out of range [0, ", m.linkNames().size(), ")");
  return i;
}

}  // namespace

void bind_robot(py::module_ m) {
  m.doc() = R"doc(Humanoid robot model from URDF: floating base, forward kinematics, Jacobians,
centre of mass, collision capsules.

Configuration q (nq,) = (base x, y, z in m; base roll, pitch, yaw in rad with
R = Rz(yaw)·Ry(pitch)·Rx(roll); then the movable joints in the order of joint_names).
Jacobians (6, nq) are with respect to q: rows 0-2 the world-frame ∂position/∂q, rows 3-5 the
world-frame angular velocity per unit q̇.)doc";

  py::class_<Capsule>(m, "Capsule", "Points within `radius` (m) of segment [a, b] (link frame, m).")
      .def(py::init([](std::string link, const ArrayLike& a, const ArrayLike& b, double radius) {
             Capsule c;
             c.link = std::move(link);
             c.a = toFixed<3, 1>(a, "a");
             c.b = toFixed<3, 1>(b, "b");
             c.radius = radius;
             return c;
           }),
           py::arg("link"), py::arg("a"), py::arg("b"), py::arg("radius"))
      .def_readwrite("link", &Capsule::link)
      .def_property(
          "a", [](const Capsule& c) { return c.a; },
          [](Capsule& c, const ArrayLike& v) { c.a = toFixed<3, 1>(v, "a"); },
          "(3,), m, link frame")
      .def_property(
          "b", [](const Capsule& c) { return c.b; },
          [](Capsule& c, const ArrayLike& v) { c.b = toFixed<3, 1>(v, "b"); },
          "(3,), m, link frame")
      .def_readwrite("radius", &Capsule::radius, "m")
      .def_readonly("link_index", &Capsule::linkIndex, "frame index (set by RobotModel)")
      .def("__repr__", [](const Capsule& c) {
        return concat("Capsule(link='", c.link, "', a=[", c.a.x(), ", ", c.a.y(), ", ", c.a.z(),
                      "], b=[", c.b.x(), ", ", c.b.y(), ", ", c.b.z(), "], radius=", c.radius, ")");
      });

  py::class_<RobotFrames> robotFrames(m, "RobotFrames", R"doc(
What a URDF does not say: the camera frame (x optical axis, y left, z up), the two sole frames
(origin at the sole rectangle's centre on its contact plane, z up), the sole size (m), explicit
capsules (empty: from the URDF's collision geometry), excluded self-collision link pairs and the
reference (half-sitting) joint values (rad or m).)doc");
  robotFrames.def(py::init<>())
      .def_static("hrp2", &RobotFrames::hrp2, "The settings of the shipped HRP-2-like URDF.")
      .def_readwrite("camera", &RobotFrames::camera)
      .def_readwrite("camera_convention", &RobotFrames::cameraConvention,
                     "'body' (x optical axis, y left, z up) or 'optical' (z optical axis, x "
                     "right, y down)")
      .def_readwrite("left_sole", &RobotFrames::leftSole)
      .def_readwrite("right_sole", &RobotFrames::rightSole)
      .def_readwrite("sole_length", &RobotFrames::soleLength,
                     "m, along the sole's x (0 with sole_width 0: from the foot's geometry)")
      .def_readwrite("sole_width", &RobotFrames::soleWidth, "m, along the sole's y")
      .def_readwrite("excluded_pairs", &RobotFrames::excludedPairs)
      .def_readwrite("max_capsules_per_mesh", &RobotFrames::maxCapsulesPerMesh,
                     "mesh capsules: at most this many per collision mesh (1: one fit_capsule)")
      .def_readwrite("capsule_tolerance", &RobotFrames::capsuleTolerance,
                     "m: a mesh is split while a capsule reaches more than this beyond its "
                     "piece")
      .def_readwrite("self_collision_samples", &RobotFrames::selfCollisionSamples,
                     "random configurations for the never/always-in-contact pair test (0: off)")
      .def_readwrite("package_directories", &RobotFrames::packageDirectories,
                     "extra folders holding package:// packages")
      .def_readwrite("reference_posture", &RobotFrames::referencePosture, "joint name → value");
  defCopy(robotFrames, "capsules", &RobotFrames::capsules);  // copies (copy_property.h)

  py::class_<CollisionPairReason>(m, "CollisionPairReason",
                                  "Whether a pair of rigid bodies is checked for self-collision.")
      .def_readonly("link_a", &CollisionPairReason::linkA)
      .def_readonly("link_b", &CollisionPairReason::linkB)
      .def_readonly("reason", &CollisionPairReason::reason,
                    "checked, adjacent, disabled (SRDF), never or always (random samples)")
      .def_readonly("contact_fraction", &CollisionPairReason::contactFraction,
                    "fraction of the random samples in contact (-1: not sampled)")
      .def("__repr__", [](const CollisionPairReason& r) {
        return concat("CollisionPairReason('", r.linkA, "', '", r.linkB, "', '", r.reason, "', ",
                      r.contactFraction, ")");
      });

  py::class_<RobotModel::Mimic>(m, "Mimic", "A mimic joint: multiplier · q[master] + offset.")
      .def_readonly("master", &RobotModel::Mimic::master)
      .def_readonly("multiplier", &RobotModel::Mimic::multiplier)
      .def_readonly("offset", &RobotModel::Mimic::offset);

  auto points = [](const ArrayLike& array) {
    DoubleArray a = asDoubleArray(array, "points");
    requireArg(a.ndim() == 2 && a.shape(1) == 3 && a.shape(0) > 0,
               "points must have shape (N, 3) with N >= 1, got ", shapeString(a));
    std::vector<Eigen::Vector3d> out(static_cast<std::size_t>(a.shape(0)));
    auto r = a.unchecked<2>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i)
      out[i] = Eigen::Vector3d(r(i, 0), r(i, 1), r(i, 2));
    return out;
  };
  m.def(
      "fit_capsule", [points](const ArrayLike& p) { return fitCapsule(points(p)); },
      py::arg("points"),
      "Tight capsule enclosing points (N, 3), m: least volume along the principal axes "
      "(capsule_fit.h). `link` is left empty.");
  m.def(
      "bounding_box_capsule",
      [points](const ArrayLike& p) { return boundingBoxCapsule(points(p)); }, py::arg("points"),
      "Capsule around the points' axis-aligned bounding box (for comparison).");
  m.def(
      "capsule_excess",
      [points](const Capsule& c, const ArrayLike& p) { return capsuleExcess(c, points(p)); },
      py::arg("capsule"), py::arg("points"),
      "Largest distance (m) by which a point lies outside the capsule (<= 0: all enclosed).");
  m.def("capsule_volume", &capsuleVolume, py::arg("capsule"), "m³");
  m.def(
      "fit_capsules",
      [points](const ArrayLike& v, const std::vector<std::vector<int>>& faces, int maxPieces,
               double tolerance) { return fitCapsules(points(v), faces, maxPieces, tolerance); },
      py::arg("vertices"), py::arg("faces"), py::arg("max_pieces") = 8, py::arg("tolerance") = 0.01,
      "Capsules whose union encloses the surface (vertices (N, 3), faces: index lists) and "
      "the solid it bounds, split while a capsule reaches more than `tolerance` (m) beyond "
      "its piece, at most max_pieces (capsule_fit.h).");
  m.def(
      "capsule_set_excess",
      [points](const std::vector<Capsule>& c, const ArrayLike& p) {
        return capsuleSetExcess(c, points(p));
      },
      py::arg("capsules"), py::arg("points"),
      "Largest distance (m) by which a point lies outside every capsule (<= 0: each point is "
      "in one).");
  m.def(
      "mesh_faces", [](const std::string& path) { return meshSurface(path).faces; },
      py::arg("path"), "Faces of a mesh file, index lists into mesh_vertices(path) (same errors).");
  m.def(
      "mesh_vertices",
      [](const std::string& path) {
        const auto v = meshVertices(path);
        Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(v.size(), 3);
        for (std::size_t i = 0; i < v.size(); ++i) out.row(i) = v[i].transpose();
        return out;
      },
      py::arg("path"),
      "Vertices (N, 3) of a mesh file (Collada, STL, OBJ, PLY, ... through Assimp; node "
      "transforms and units applied). ValueError if it cannot be parsed, RuntimeError if it "
      "cannot be opened.");
  m.def("resolve_mesh_filename", &resolveMeshFilename, py::arg("filename"),
        py::arg("base_directory"), py::arg("package_directories") = std::vector<std::string>{},
        "The file a URDF mesh filename (package://, file://, relative) refers to; '' if none.");

  py::class_<RobotModel>(m, "RobotModel", R"doc(
A humanoid loaded from URDF with a floating base (see the module docstring for q and the
Jacobian convention). Frames are links, named or by index.)doc")
      .def_static(
          "from_urdf_file", &RobotModel::fromUrdfFile, py::arg("path"),
          py::arg("frames") = RobotFrames(),
          "Load a URDF file. ValueError (naming the file and the problem) if it is invalid, a "
          "frame is missing or the robot has no mass; RuntimeError if it cannot be read.")
      .def_static("from_urdf_string", &RobotModel::fromUrdfString, py::arg("xml"),
                  py::arg("frames") = RobotFrames(), py::arg("source_name") = "<URDF string>",
                  py::arg("base_directory") = ".",
                  "Load a URDF from text; relative collision-mesh filenames are resolved against "
                  "`base_directory` (package:// names through ROS_PACKAGE_PATH).")
      .def_static("hrp2_default", &RobotModel::hrp2Default,
                  "The shipped HRP-2-like humanoid (30 joints) with RobotFrames.hrp2().")
      .def_property_readonly("name", &RobotModel::name)
      .def_property_readonly("nq", &RobotModel::nq, "6 + number of movable joints")
      .def_property_readonly("num_joints", &RobotModel::numJoints)
      .def_property_readonly("joint_names", &RobotModel::jointNames, "q[6:] order")
      .def("joint_index", &RobotModel::jointIndex, py::arg("joint"), "Index of a joint in q.")
      .def_property_readonly("lower_limits", &RobotModel::lowerLimits, "(nq,), -inf for free")
      .def_property_readonly("upper_limits", &RobotModel::upperLimits, "(nq,), inf for free")
      .def_property_readonly("total_mass", &RobotModel::totalMass, "kg")
      .def_property_readonly("frames", &RobotModel::frames, py::return_value_policy::copy)
      .def_property_readonly("link_names", &RobotModel::linkNames, "frame names, index order")
      .def("has_frame", &RobotModel::hasFrame, py::arg("frame"))
      .def("frame_index", &RobotModel::frameIndex, py::arg("frame"))
      .def_property_readonly("camera_frame", &RobotModel::cameraFrame)
      .def_property_readonly("left_sole_frame", &RobotModel::leftSoleFrame)
      .def_property_readonly("right_sole_frame", &RobotModel::rightSoleFrame)
      .def(
          "parent_frame",
          [](const RobotModel& r, const FrameRef& frame) {
            return r.parentFrame(frameOf(r, frame));
          },
          py::arg("frame"), "Parent frame index (-1 for the root); ValueError out of range.")
      .def(
          "body_frame",
          [](const RobotModel& m, const FrameRef& f) { return m.bodyFrame(frameOf(m, f)); },
          py::arg("frame"),
          "Frame index of the rigid body a frame belongs to (nearest link at or above it with a "
          "movable parent joint, or the root).")
      .def(
          "frame_support",
          [](const RobotModel& r, const FrameRef& frame) {
            return r.frameSupport(frameOf(r, frame));
          },
          py::arg("frame"),
          "Indices of q that move the frame (the base's 6 and the joints on its chain), "
          "increasing.")
      .def("half_sitting", &RobotModel::halfSitting,
           "Reference posture (nq,): base at x = y = 0, yaw 0, soles on z = 0.")
      .def(
          "frame_pose",
          [](const RobotModel& r, const ArrayLike& q, const FrameRef& frame) {
            return Eigen::Matrix4d(
                r.framePose(toVector(q, r.nq(), "q"), frameOf(r, frame)).matrix());
          },
          py::arg("q"), py::arg("frame"), "Frame-to-world transform (4, 4) at q (nq,).")
      .def(
          "frame_jacobian",
          [](const RobotModel& r, const ArrayLike& q, const FrameRef& frame) {
            return Eigen::MatrixXd(r.frameJacobian(toVector(q, r.nq(), "q"), frameOf(r, frame)));
          },
          py::arg("q"), py::arg("frame"),
          "(6, nq): rows 0-2 ∂origin/∂q (world), rows 3-5 world angular velocity per q̇.")
      .def(
          "camera_pose",
          [](const RobotModel& r, const ArrayLike& q) {
            return r.cameraPose(toVector(q, r.nq(), "q"));
          },
          py::arg("q"), "Achieved CameraPose of the camera frame at q.")
      .def(
          "center_of_mass",
          [](const RobotModel& r, const ArrayLike& q) {
            return r.centerOfMass(Eigen::VectorXd(toVector(q, r.nq(), "q")));
          },
          py::arg("q"), "Centre of mass (3,), world, m.")
      .def(
          "center_of_mass_jacobian",
          [](const RobotModel& r, const ArrayLike& q) {
            return Eigen::MatrixXd(
                r.centerOfMassJacobian(Eigen::VectorXd(toVector(q, r.nq(), "q"))));
          },
          py::arg("q"), "(3, nq) Jacobian of the centre of mass.")
      .def_property_readonly("capsules", &RobotModel::capsules, py::return_value_policy::copy)
      .def_property_readonly("self_collision_pairs", &RobotModel::selfCollisionPairs,
                             "capsule index pairs checked for self-collision")
      .def_property_readonly("self_collision_report", &RobotModel::selfCollisionReport,
                             "every pair of bodies with capsules and why it is (not) checked")
      .def_property_readonly("mimic_joints", &RobotModel::mimicJoints,
                             "mimic joint name → Mimic(master, multiplier, offset)")
      .def(
          "capsule_segments",
          [](const RobotModel& r, const ArrayLike& q) {
            const RobotState s = r.state(toVector(q, r.nq(), "q"));
            const auto n = static_cast<py::ssize_t>(r.capsules().size());
            py::array_t<double> out({n, py::ssize_t(2), py::ssize_t(3)});
            auto w = out.mutable_unchecked<3>();
            for (py::ssize_t c = 0; c < n; ++c) {
              const auto [a, b] = r.capsuleSegment(s, static_cast<int>(c));
              for (int k = 0; k < 3; ++k) w(c, 0, k) = a[k], w(c, 1, k) = b[k];
            }
            return out;
          },
          py::arg("q"), "World endpoints (N, 2, 3), m, of every capsule at q.")
      .def(
          "sole_corners",
          [](const RobotModel& r, const ArrayLike& q, double inset) {
            const auto corners = r.soleCorners(r.state(toVector(q, r.nq(), "q")), inset);
            Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(corners.size(), 3);
            for (std::size_t i = 0; i < corners.size(); ++i) out.row(i) = corners[i].transpose();
            return out;
          },
          py::arg("q"), py::arg("inset") = 0.0,
          "World corners (8, 3) of the left then right sole rectangles, inset by `inset` m.")
      .def("__repr__", [](const RobotModel& r) {
        return concat("RobotModel(name='", r.name(), "', nq=", r.nq(), ", mass=", r.totalMass(),
                      ", capsules=", r.capsules().size(),
                      ", self_collision_pairs=", r.selfCollisionPairs().size(), ")");
      });
}

}  // namespace hnbv::python
