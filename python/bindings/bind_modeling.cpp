// humanoid_nbv._core.modeling: the modeling loop of §III-B (sense → carve → landmarks → NBV →
// posture, forbidden poses on failure), its per-view records and checkpoint state (the
// observable-surface ground truth is in bind_grid).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "copy_property.h"
#include "gl_probe.h"
#include "humanoid_nbv/modeling/session.h"
#include "humanoid_nbv/modeling/view_planner.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

py::array_t<std::uint8_t> maskArray(const std::vector<std::uint8_t>& mask,
                                    const Eigen::Vector3i& dims) {
  py::array_t<std::uint8_t> out({dims.x(), dims.y(), dims.z()});
  if (!mask.empty()) std::copy(mask.begin(), mask.end(), out.mutable_data());
  return out;
}

std::vector<std::uint8_t> maskFrom(const py::object& mask) {
  if (mask.is_none()) return {};
  auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(mask);
  requireArg(static_cast<bool>(a), "observable mask must be an array of 0/1");
  return std::vector<std::uint8_t>(a.data(), a.data() + a.size());
}

/// A records.h enum: its values, str() = the run log's text (set as the type's __str__: a
/// .def would only add an overload behind pybind11's own __str__, which accepts every value),
/// parse(text) and names() (the texts in order) from the C++ functions.
template <class E>
void bindRecordEnum(py::module_ m, const char* name, const char* doc,
                    std::initializer_list<std::pair<const char*, E>> values,
                    E (*parse)(const std::string&), std::vector<std::string> (*names)()) {
  py::enum_<E> e(m, name, doc);
  for (const auto& [label, value] : values) e.value(label, value);
  e.def_static("parse", parse, py::arg("text"),
               "The value of a run log's text; ValueError for another text.");
  e.def_static("names", names, "The run log's texts, in order.");
  e.attr("__str__") = py::cpp_function([](E v) { return std::string(toString(v)); },
                                       py::name("__str__"), py::is_method(e));
}

}  // namespace

void bind_modeling(py::module_ m) {
  m.doc() =
      "The modeling loop (paper §III-B, docs/design.md §6): a ModelingSession senses, carves, "
      "picks "
      "landmarks, searches the next best view and solves the posture, view after view.";

  bindOptions<ModelingOptions>(m, "ModelingOptions");

  m.def("view_planner_names", &viewPlannerNames,
        "Names of ModelingOptions.planner: nbv (the paper's search) and the baselines.");
  m.def(
      "ring_poses",
      [](const Scene& scene, const StereoCamera& camera, const NbvParameters& nbv, int count,
         double azimuth0, double cameraZ,
         double aimZ) { return ringPoses(scene, camera, nbv, count, azimuth0, cameraZ, aimZ); },
      py::arg("scene"), py::arg("camera"), py::arg("nbv"), py::arg("count"), py::arg("azimuth0"),
      py::arg("camera_z"), py::arg("aim_z"),
      "The baselines' ring: count poses from azimuth0 (rad) at camera_z (m, clamped to the "
      "height range) aimed at aim_z (m) on the object's axis (modeling/view_planner.h).");
  m.def("framing_far_plane", &framingFarPlane, py::arg("scene"), py::arg("camera"), py::arg("nbv"),
        "The visibility render's default far plane, m (ModelingOptions.render_far_plane None): "
        "the camera's max_range, or for an object too big to frame within 0.6 max_range the "
        "framing ring's radius plus half the footprint's larger side when nearer "
        "(modeling/view_planner.h).");
  m.def("view_seed", &viewSeed, py::arg("seed"), py::arg("view"), py::arg("stage"),
        "Seed of one draw: SplitMix64 mix of the session seed, the view index and the stage "
        "(0 sensor noise, 1 landmarks, 2 NBV random sampling).");

  bindRecordEnum<StopReason>(m, "StopReason",
                             "Why the modeling loop stopped (modeling/records.h); str() is the "
                             "run log's text ('' for NONE), parse() its inverse.",
                             {{"NONE", StopReason::None},
                              {"COVERAGE_TARGET", StopReason::CoverageTarget},
                              {"MAX_VIEWS", StopReason::MaxViews},
                              {"LOW_GAIN", StopReason::LowGain},
                              {"POSTURE_FAILED", StopReason::PostureFailed}},
                             &parseStopReason, &stopReasonNames);
  bindRecordEnum<PostureStatus>(m, "PostureStatus",
                                "What became of one attempt's posture (modeling/records.h); "
                                "str() is the run log's text, parse() its inverse.",
                                {{"REACHED", PostureStatus::Reached},
                                 {"FAILED", PostureStatus::Failed},
                                 {"NOT_ATTEMPTED", PostureStatus::NotAttempted}},
                                &parsePostureStatus, &postureStatusNames);

  py::class_<PostureAttempt>(m, "PostureAttempt", "One NBV search + posture attempt.")
      .def(py::init<>())
      .def_readonly("desired", &PostureAttempt::desired, "the NBV's best pose")
      .def_readonly("expected_unknown", &PostureAttempt::expectedUnknown,
                    "the criterion's count at desired")
      .def_readonly("expected_unknown_voxels", &PostureAttempt::expectedUnknownVoxels,
                    "N_uv at desired")
      .def_readonly("f_e", &PostureAttempt::fE)
      .def_readonly("nbv_evaluations", &PostureAttempt::nbvEvaluations)
      .def_readonly("nbv_seconds", &PostureAttempt::nbvSeconds)
      .def_readonly("nbv_stop_reason", &PostureAttempt::nbvStopReason)
      .def_readonly("status", &PostureAttempt::status,
                    "PostureStatus: reached, failed or not "
                    "attempted")
      .def_property_readonly("success", &PostureAttempt::success, "posture found (REACHED)")
      .def_readonly("reason", &PostureAttempt::reason, "posture result or why not attempted")
      .def_readonly("posture_iterations", &PostureAttempt::postureIterations)
      .def_readonly("posture_seconds", &PostureAttempt::postureSeconds)
      .def_readonly("achieved", &PostureAttempt::achieved, "FK camera pose of the posture")
      .def_readonly("position_error", &PostureAttempt::positionError, "m");

  py::class_<StageTimes>(m, "StageTimes", "Wall-clock seconds per stage of one view.")
      .def(py::init<>())
      .def_readonly("sense", &StageTimes::sense)
      .def_readonly("carve", &StageTimes::carve)
      .def_readonly("landmarks", &StageTimes::landmarks)
      .def_readonly("snapshot", &StageTimes::snapshot, "snapshot, distance field and counter")
      .def_readonly("nbv", &StageTimes::nbv)
      .def_readonly("posture", &StageTimes::posture)
      .def_readonly("registration", &StageTimes::registration,
                    "drift, landmark measurements, RANSAC, tracks, model quality (0 when off)")
      .def_readonly("total", &StageTimes::total);

  py::class_<ViewRecord>(m, "ViewRecord", "Everything logged about one view.")
      .def(py::init<>())
      .def_readonly("index", &ViewRecord::index)
      .def_readonly("desired", &ViewRecord::desired, "pose asked for (view 0: initial pose)")
      .def_readonly("achieved", &ViewRecord::achieved, "pose sensed from (FK of q)")
      .def_readonly("q", &ViewRecord::q, "(nq,) robot posture")
      .def_readonly("predicted_unknown", &ViewRecord::predictedUnknown,
                    "N_uv predicted at desired by the NBV that chose this view (-1 for view 0)")
      .def_readonly("predicted_unknown_at_achieved", &ViewRecord::predictedUnknownAtAchieved,
                    "N_uv of that planning snapshot at achieved (-1 for view 0)")
      .def_readonly("revealed", &ViewRecord::revealed, "unknown voxels made known")
      .def_readonly("newly_occupied", &ViewRecord::newlyOccupied)
      .def_readonly("points", &ViewRecord::points)
      .def_readonly("unknown_left", &ViewRecord::unknownLeft)
      .def_readonly("free_voxels", &ViewRecord::freeVoxels)
      .def_readonly("occupied_voxels", &ViewRecord::occupiedVoxels)
      .def_readonly("surface_covered", &ViewRecord::surfaceCovered)
      .def_readonly("observable_covered", &ViewRecord::observableCovered)
      .def_readonly("coverage_all", &ViewRecord::coverageAll)
      .def_readonly("coverage_observable", &ViewRecord::coverageObservable)
      .def_readonly("landmarks_visible", &ViewRecord::landmarksVisible)
      .def_readonly("landmarks_picked", &ViewRecord::landmarksPicked)
      .def_readonly("landmarks_total", &ViewRecord::landmarksTotal)
      .def_readonly("attempts", &ViewRecord::attempts)
      .def_readonly("nbv_evaluations", &ViewRecord::nbvEvaluations)
      .def_readonly("stop_reason", &ViewRecord::stopReason, "set on the last view")
      .def_readonly("registration", &ViewRecord::registration,
                    "registration.RegistrationRecord (active only with drift or registration)")
      .def_readonly("seconds", &ViewRecord::seconds);

  // The poses, joint vector, lists and the registration state are copies (copy_property.h).
  py::class_<SessionState> sessionState(m, "SessionState",
                                        "Where the loop stands between two views.");
  sessionState.def(py::init<>())
      .def_readwrite("next_view", &SessionState::nextView)
      .def_readwrite("next_predicted", &SessionState::nextPredicted)
      .def_readwrite("next_predicted_at_achieved", &SessionState::nextPredictedAtAchieved)
      .def_readwrite("finished", &SessionState::finished)
      .def_readwrite("stop_reason", &SessionState::stopReason);
  defCopy(sessionState, "next_desired", &SessionState::nextDesired);
  defCopy(sessionState, "next_pose", &SessionState::nextPose);
  defCopy(sessionState, "next_q", &SessionState::nextQ);
  defCopy(sessionState, "landmarks", &SessionState::landmarks);
  defCopy(sessionState, "forbidden", &SessionState::forbidden);
  defCopy(sessionState, "registration", &SessionState::registration,
          "registration.RegistrationState (odometry error, landmark tracks)");

  py::class_<ModelingEvent>(m, "ModelingEvent", "Given to the progress callback.")
      .def_readonly("stage", &ModelingEvent::stage)
      .def_readonly("view", &ModelingEvent::view)
      .def_readonly("attempt", &ModelingEvent::attempt)
      .def_property_readonly(
          "search",
          [](const ModelingEvent& e) -> py::object {
            return e.search ? py::cast(*e.search) : py::none();
          },
          "SearchProgress during the NBV search, else None");

  auto wrapCallback = [](const py::object& cb) -> ModelingCallback {
    if (cb.is_none()) return {};
    auto fn = cb.cast<py::function>();
    return [fn](const ModelingEvent& e) {
      py::gil_scoped_acquire gil;
      fn(e);
    };
  };

  py::class_<ModelingSession>(m, "ModelingSession", R"doc(
The modeling loop of §III-B. step() senses the next view from the achieved camera pose, carves,
picks landmarks, and plans the view after it (NBV search, posture generator; a failed posture
makes the desired pose forbidden and the search runs again). Deterministic for a seed.
)doc")
      .def(py::init([](const Scene& scene, const RobotModel& robot, const StereoCamera& camera,
                       const NbvParameters& nbv, const PostureOptions& posture,
                       const ModelingOptions& options, const RegistrationOptions& registration) {
             // Each step() makes a counter of options.backend in this process.
             guardGL(options.backend);
             return std::make_unique<ModelingSession>(scene, robot, camera, nbv, posture, options,
                                                      registration);
           }),
           py::arg("scene"), py::arg("robot"), py::arg("camera"), py::arg("nbv"),
           py::arg("posture"), py::arg("options"), py::arg("registration") = RegistrationOptions{},
           "registration: odometry drift and landmark registration (off by default).")
      .def_static("default_initial_posture", &ModelingSession::defaultInitialPosture,
                  py::arg("scene"), py::arg("robot"), py::arg("camera"), py::arg("nbv"),
                  "(nq,) half-sitting posture on the object's -y side, facing +y.")
      .def(
          "step",
          [wrapCallback](ModelingSession& s, const py::object& cb) {
            ModelingCallback c = wrapCallback(cb);
            py::gil_scoped_release release;
            return s.step(c);
          },
          py::arg("callback") = py::none(),
          "Senses one view and plans the next; callback(ModelingEvent) reports progress.")
      .def(
          "set_start_executor",
          [](ModelingSession& s, std::shared_ptr<StartExecutor> executor) {
            s.setStartExecutor(std::move(executor));
          },
          py::arg("executor"), py::keep_alive<1, 2>(),
          "Where each NBV search's starts run (nbv.StartExecutor, e.g. "
          "humanoid_nbv.pool.PlanningPool; None: this process). Same results either way.")
      .def_property_readonly("start_executor", &ModelingSession::startExecutor)
      .def_property_readonly("finished", &ModelingSession::finished)
      .def_property_readonly("stop_reason", &ModelingSession::stopReason)
      .def_property_readonly(
          "state", [](const ModelingSession& s) -> SessionState { return s.state(); },
          "a copy of the SessionState")
      .def("restore", &ModelingSession::restore, py::arg("grid"), py::arg("state"),
           "Continue from a checkpoint (grid after the last completed view, its state).")
      .def(
          "set_observable_mask",
          [](ModelingSession& s, const py::object& mask) { s.setObservableMask(maskFrom(mask)); },
          py::arg("mask"), "(nx, ny, nz) 0/1 mask, or None for all surface voxels.")
      .def_property_readonly(
          "observable_mask",
          [](const ModelingSession& s) { return maskArray(s.observableMask(), s.grid().dims()); })
      .def_property_readonly("observable_count", &ModelingSession::observableCount)
      .def_property_readonly("grid", &ModelingSession::gridCopy, "a copy of the occupancy grid")
      .def_property_readonly(
          "grid_origin", [](const ModelingSession& s) { return s.grid().origin(); },
          "ROI min corner (3,), m")
      .def_property_readonly(
          "grid_resolution", [](const ModelingSession& s) { return s.grid().resolution(); }, "m")
      .def_property_readonly(
          "grid_dims", [](const ModelingSession& s) { return s.grid().dims(); }, "(nx, ny, nz)")
      .def("save_grid", &ModelingSession::saveGrid, py::arg("path"),
           "Writes the grid (.bt or .ot), quietly.")
      .def("restore_from_file", &ModelingSession::restoreFromFile, py::arg("grid_path"),
           py::arg("state"), "restore() from a .ot file written by save_grid.")
      .def("snapshot", [](const ModelingSession& s) { return s.grid().snapshot(); })
      // Live, read-only views (not copied: large, and nothing of theirs can be set from Python).
      .def_property_readonly("ground_truth", &ModelingSession::groundTruth,
                             py::return_value_policy::reference_internal,
                             "the session's SurfaceGroundTruth (a live, read-only view)")
      .def_property_readonly("scene", &ModelingSession::scene,
                             py::return_value_policy::reference_internal,
                             "the session's Scene (a live, read-only view)")
      .def_property_readonly("robot", &ModelingSession::robot,
                             py::return_value_policy::reference_internal,
                             "the session's RobotModel (a live, read-only view)")
      .def_property_readonly("camera", &ModelingSession::camera, py::return_value_policy::copy)
      .def_property_readonly("nbv_parameters", &ModelingSession::nbvParameters,
                             py::return_value_policy::copy)
      .def_property_readonly("options", &ModelingSession::options, py::return_value_policy::copy)
      .def_property_readonly("registration_options", &ModelingSession::registrationOptions,
                             py::return_value_policy::copy)
      .def("view_parameters", &ModelingSession::viewParameters, py::arg("current"), py::arg("view"),
           "NbvParameters of one view (ring starts appended).")
      .def_property_readonly("backend_used", &ModelingSession::backendUsed)
      .def_property_readonly("backend_fallback", &ModelingSession::backendFallback,
                             "Why backend 'auto' fell back from GL to the ray cast, and to what; "
                             "'' when it did not.");
}

}  // namespace hnbv::python
