// humanoid_nbv._core.core: camera pose and angle conventions (design.md §2).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "humanoid_nbv/core/pose.h"
#include "numpy_convert.h"

namespace hnbv::python {

void bind_core(py::module_ m) {
  m.doc() = "Core types: the camera pose and its Euler convention R = Rz(θz)·Ry(θy)·Rx(θx).";

  m.def("wrap_angle", &wrapAngle, py::arg("angle"), "Wrap an angle (rad) to [-π, π).");
  m.def(
      "rotation_from_euler",
      [](const ArrayLike& angles) { return rotationFromEuler(toFixed<3, 1>(angles, "angles")); },
      py::arg("angles"),
      "Head-to-world rotation (3, 3) from angles (θx roll, θy pitch, θz yaw) (3,), rad, as\n"
      "R = Rz(θz)·Ry(θy)·Rx(θx).");
  m.def(
      "euler_from_rotation",
      [](const ArrayLike& rotation, double tolerance) {
        return eulerFromRotation(toFixed<3, 3>(rotation, "rotation"), tolerance);
      },
      py::arg("rotation"), py::arg("tolerance") = 1e-6,
      "Angles (θx, θy, θz) (3,), rad, of a rotation matrix (3, 3), with θy in [-π/2, π/2].\n"
      "Raises ValueError if the matrix is not a rotation within `tolerance`.");

  py::class_<CameraPose>(m, "CameraPose", R"doc(
Camera pose: position C (world frame, metres) and angles Θ = (θx, θy, θz) (radians).

The head frame has x along the optical axis, y to the left and z up; its orientation in the
world is R = Rz(θz)·Ry(θy)·Rx(θx): θx is the roll, θy the pitch (positive looks down) and
θz the yaw. World z is up and the ground is z = 0.
)doc")
      .def(py::init([](const ArrayLike& position, const ArrayLike& angles) {
             return CameraPose(toFixed<3, 1>(position, "position"),
                               toFixed<3, 1>(angles, "angles"));
           }),
           py::arg("position") = Eigen::Vector3d::Zero().eval(),
           py::arg("angles") = Eigen::Vector3d::Zero().eval(),
           "position (3,) in metres, angles (θx, θy, θz) (3,) in radians.")
      .def_static(
          "from_vector",
          [](const ArrayLike& v) { return CameraPose::fromVector(toFixed<6, 1>(v, "vector")); },
          py::arg("vector"), "From (x, y, z, θx, θy, θz) (6,).")
      .def_static(
          "from_matrix",
          [](const ArrayLike& mat, double tolerance) {
            return CameraPose::fromMatrix(toFixed<4, 4>(mat, "matrix"), tolerance);
          },
          py::arg("matrix"), py::arg("tolerance") = 1e-6,
          "From a 4×4 head-to-world homogeneous transform (checked to be rigid).")
      .def_static(
          "from_rotation",
          [](const ArrayLike& position, const ArrayLike& rotation, double tolerance) {
            return CameraPose::fromRotation(toFixed<3, 1>(position, "position"),
                                            toFixed<3, 3>(rotation, "rotation"), tolerance);
          },
          py::arg("position"), py::arg("rotation"), py::arg("tolerance") = 1e-6,
          "From a position (3,) and a head-to-world rotation matrix (3, 3).")
      .def_property_readonly("position", &CameraPose::position, "C (3,), world frame, m.")
      .def_property_readonly("angles", &CameraPose::angles, "(θx, θy, θz) (3,), rad.")
      .def_property_readonly("roll", &CameraPose::roll, "θx, rad.")
      .def_property_readonly("pitch", &CameraPose::pitch, "θy, rad (positive looks down).")
      .def_property_readonly("yaw", &CameraPose::yaw, "θz, rad.")
      .def("vector", &CameraPose::vector, "(x, y, z, θx, θy, θz) (6,).")
      .def("rotation", &CameraPose::rotation, "Head-to-world rotation (3, 3).")
      .def("matrix", &CameraPose::matrix, "Head-to-world homogeneous transform (4, 4).")
      .def("view_direction", &CameraPose::viewDirection,
           "Unit optical axis in the world frame (3,): R·(1, 0, 0).")
      .def("wrapped", &CameraPose::wrapped, "The same pose with angles wrapped to [-π, π).")
      .def("__repr__", &CameraPose::toString)
      .def(
          "__eq__",
          [](const CameraPose& a, const CameraPose& b) { return a.vector() == b.vector(); },
          py::arg("other"))
      .def(py::pickle([](const CameraPose& p) { return p.vector(); },
                      [](const Vector6d& v) { return CameraPose::fromVector(v); }));

  m.def("pose_l1_distance", &poseL1Distance, py::arg("a"), py::arg("b"),
        "Σ|a − b| over the 6 pose components, angles wrapped (m + rad): D_fp of eq. 12.");
}

}  // namespace hnbv::python
