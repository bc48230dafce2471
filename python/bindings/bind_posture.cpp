// humanoid_nbv._core.posture: the Ipopt whole-body posture generator (paper §II-F).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "humanoid_nbv/posture/posture_generator.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

Eigen::VectorXd toVectorN(const py::handle& object, Eigen::Index n, const char* what) {
  DoubleArray array = asDoubleArray(object, what);
  requireArg(array.ndim() == 1 && array.shape(0) == n, what, " must have shape (", n, ",), got ",
             shapeString(array));
  return Eigen::Map<const Eigen::VectorXd>(array.data(), n);
}

/// Obstacles from an (N, 2, 3) array of (min corner, max corner) rows (m, world), or a
/// sequence of such (2, 3) pairs, or of ObstacleBox objects when a stage binds that type.
std::vector<ObstacleBox> toObstacles(const py::handle& object) {
  std::vector<ObstacleBox> out;
  if (py::isinstance<py::array>(object)) {
    DoubleArray a = asDoubleArray(object, "obstacles");
    requireArg(a.ndim() == 3 && a.shape(1) == 2 && a.shape(2) == 3,
               "obstacles must have shape (N, 2, 3) (min and max corners), got ", shapeString(a));
    auto r = a.unchecked<3>();
    for (py::ssize_t i = 0; i < a.shape(0); ++i) {
      ObstacleBox o;
      o.box = Eigen::AlignedBox3d(Eigen::Vector3d(r(i, 0, 0), r(i, 0, 1), r(i, 0, 2)),
                                  Eigen::Vector3d(r(i, 1, 0), r(i, 1, 1), r(i, 1, 2)));
      o.name = concat("obstacle ", i);
      out.push_back(o);
    }
    return out;
  }
  std::size_t i = 0;
  for (py::handle item : object) {
    try {
      out.push_back(item.cast<ObstacleBox>());
    } catch (const py::cast_error&) {
      const auto corners = toFixed<2, 3>(item, "obstacle (min and max corners)");
      ObstacleBox o;
      o.box = Eigen::AlignedBox3d(corners.row(0).transpose(), corners.row(1).transpose());
      o.name = concat("obstacle ", i);
      out.push_back(o);
    }
    ++i;
  }
  return out;
}

}  // namespace

void bind_posture(py::module_ m) {
  m.doc() = R"doc(Whole-body posture generator (Ipopt): the head camera reaches a desired
CameraPose with both soles flat on the ground, the centre of mass inside the support polygon,
joint limits, no self-collision and no collision with obstacles or the grid's non-free voxels.)doc";

  auto options = bindOptions<PostureOptions>(m, "PostureOptions");
  py::enum_<PostureOptions::Hessian>(options, "Hessian", "Ipopt's Hessian of the Lagrangian.")
      .value("LIMITED_MEMORY", PostureOptions::Hessian::LimitedMemory)
      .value("OBJECTIVE", PostureOptions::Hessian::Objective);

  py::class_<PostureResult>(m, "PostureResult", "Outcome of one solve (failure is a result).")
      .def_readonly("success", &PostureResult::success,
                    "q satisfies every constraint within tolerance (checked independently)")
      .def_readonly("reason", &PostureResult::reason,
                    "'converged', 'out of reach', 'camera inside an obstacle', 'infeasible', "
                    "'iteration limit', 'time limit', ...")
      .def_readonly("q", &PostureResult::q, "(nq,) final configuration")
      .def_readonly("achieved_camera", &PostureResult::achievedCamera)
      .def_readonly("residuals", &PostureResult::residuals,
                    "worst violation per constraint block (m or rad, 0 = satisfied)")
      .def_readonly("iterations", &PostureResult::iterations)
      .def_readonly("seconds", &PostureResult::seconds, "wall-clock")
      .def_readonly("objective", &PostureResult::objective)
      .def("__bool__", [](const PostureResult& r) { return r.success; })
      .def("__repr__", &PostureResult::toString);

  py::class_<PostureProblem>(m, "PostureProblem", R"doc(
The NLP for one target: x = (q (nq,), λ (8,) support weights); constraint blocks (name, start,
size) documented in posture_problem.h. For inspection and derivative tests.)doc")
      .def_property_readonly("num_variables", &PostureProblem::numVariables)
      .def_property_readonly("num_constraints", &PostureProblem::numConstraints)
      .def_property_readonly(
          "blocks",
          [](const PostureProblem& p) {
            std::vector<std::tuple<std::string, int, int>> out;
            for (const auto& b : p.blocks()) out.emplace_back(b.name, b.start, b.size);
            return out;
          },
          "[(name, first row, rows)]")
      .def_property_readonly("variable_lower", &PostureProblem::variableLower)
      .def_property_readonly("variable_upper", &PostureProblem::variableUpper)
      .def_property_readonly("constraint_lower", &PostureProblem::constraintLower)
      .def_property_readonly("constraint_upper", &PostureProblem::constraintUpper)
      .def_property_readonly("row_support", &PostureProblem::rowSupport,
                             "columns that may be nonzero, per row")
      .def("start_point", &PostureProblem::startPoint,
           "Half-sitting moved to the target position and yaw, λ uniform (n,).")
      .def(
          "point_from_configuration",
          [](const PostureProblem& p, const ArrayLike& q) {
            return p.pointFromConfiguration(toVectorN(q, p.model().nq(), "q"));
          },
          py::arg("q"))
      .def(
          "objective",
          [](const PostureProblem& p, const ArrayLike& x) {
            return p.objective(toVectorN(x, p.numVariables(), "x"));
          },
          py::arg("x"))
      .def(
          "objective_gradient",
          [](const PostureProblem& p, const ArrayLike& x) {
            return p.objectiveGradient(toVectorN(x, p.numVariables(), "x"));
          },
          py::arg("x"))
      .def(
          "constraints",
          [](const PostureProblem& p, const ArrayLike& x) {
            return p.constraints(toVectorN(x, p.numVariables(), "x"));
          },
          py::arg("x"), "g(x) (m,)")
      .def(
          "constraint_jacobian",
          [](const PostureProblem& p, const ArrayLike& x) {
            return p.constraintJacobian(toVectorN(x, p.numVariables(), "x"));
          },
          py::arg("x"), "∂g/∂x (m, n), dense");

  py::class_<PostureGenerator> gen(m, "PostureGenerator", R"doc(
Whole-body posture generator for a RobotModel (copied). solve(target) starts from the
half-sitting posture moved to the target position and yaw (paper §II-F).)doc");
  gen.def(py::init<const RobotModel&, const PostureOptions&>(), py::arg("model"),
          py::arg("options") = PostureOptions())
      .def_property_readonly("model", &PostureGenerator::model)
      .def_property("options", &PostureGenerator::options, &PostureGenerator::setOptions,
                    py::return_value_policy::copy)
      .def(
          "set_obstacles",
          [](PostureGenerator& g, const py::object& boxes) { g.setObstacles(toObstacles(boxes)); },
          py::arg("boxes"),
          "Obstacle boxes (world, m): a sequence of ObstacleBox, or an (N, 2, 3) array of "
          "(min, max) corners, or a sequence of (2, 3) pairs. Every box blocks the robot, "
          "whether or not it occludes the view.")
      .def(
          "set_distance_field",
          [](PostureGenerator& g, const DistanceField* field) {
            g.setDistanceField(field ? std::make_shared<const DistanceField>(*field) : nullptr);
          },
          py::arg("field").none(true),
          "Distance field over the grid's non-free voxels (copied); None removes it.")
      .def(
          "solve",
          [](const PostureGenerator& g, const CameraPose& target, const py::object& start) {
            if (start.is_none()) {
              py::gil_scoped_release release;
              return g.solve(target);
            }
            const Eigen::VectorXd q = toVectorN(start, g.model().nq(), "start");
            py::gil_scoped_release release;
            return g.solve(target, q);
          },
          py::arg("target"), py::arg("start") = py::none(),
          "Solve for a target CameraPose (optionally from a start q (nq,)); a failure is a "
          "PostureResult with success False and a reason.")
      .def(
          "presolve",
          [](const PostureGenerator& g, const CameraPose& target, const ArrayLike& q0,
             int maxSteps) {
            return g.presolve(target, toVectorN(q0, g.model().nq(), "q0"), maxSteps);
          },
          py::arg("target"), py::arg("q0"), py::arg("max_steps") = 40,
          "The damped least-squares refinement of a start q0 (nq,) used before Ipopt.")
      .def("problem", &PostureGenerator::problem, py::arg("target"), py::keep_alive<0, 1>(),
           "The NLP for a target with every constraint row (no active set).")
      .def(
          "residuals",
          [](const PostureGenerator& g, const CameraPose& target, const ArrayLike& q) {
            return g.residuals(target, toVectorN(q, g.model().nq(), "q"));
          },
          py::arg("target"), py::arg("q"), "Worst violation per constraint block of q.")
      .def("feasible", &PostureGenerator::feasible, py::arg("residuals"))
      .def_property_readonly("max_camera_height", &PostureGenerator::maxCameraHeight,
                             "m, upper bound used by the out-of-reach pre-check");
  gen.def(
      "reachable_camera_height",
      [](const PostureGenerator& g, const std::vector<double>& pitches, double zLow, double zHigh,
         double tolerance) {
        py::gil_scoped_release release;
        return g.reachableCameraHeight(pitches, zLow, zHigh, tolerance);
      },
      py::arg("pitches"), py::arg("z_low"), py::arg("z_high"), py::arg("tolerance") = 0.01,
      "Highest camera height in [z_low, z_high] (m) at which a posture exists in free space for "
      "every pitch of `pitches` (rad; roll 0), by bisection to `tolerance` m; z_high when all "
      "solve there; ValueError when a pitch fails already at z_low.");
  gen.def(
      "reachable_camera_range",
      [](const PostureGenerator& g, const std::vector<double>& pitches, double zLow, double zHigh,
         double tolerance) {
        py::gil_scoped_release release;
        return g.reachableCameraRange(pitches, zLow, zHigh, tolerance);
      },
      py::arg("pitches"), py::arg("z_low"), py::arg("z_high"), py::arg("tolerance") = 0.01,
      "(lo, hi): the heights of [z_low, z_high] (m) at which a posture exists in free space for "
      "every pitch, both ends bisected to `tolerance` m; ValueError saying where the robot "
      "reaches and which way to move the range when no height does.");
}

}  // namespace hnbv::python
