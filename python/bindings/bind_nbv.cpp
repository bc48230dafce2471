// humanoid_nbv._core.nbv: the evaluation function f_e (eq. 1-13), the NEWUOA next-best-view
// search (§II-E) with its comparison methods, and landscapes (Fig. 2-3).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <memory>

#include "gl_probe.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/nbv/evaluation.h"
#include "humanoid_nbv/nbv/landscape.h"
#include "humanoid_nbv/nbv/parallel_starts.h"
#include "humanoid_nbv/nbv/parameters.h"
#include "humanoid_nbv/nbv/planner.h"
#include "humanoid_nbv/nbv/search.h"
#include "numpy_convert.h"
#include "options_binding.h"

namespace hnbv::python {

namespace {

/// A visibility counter implemented by a Python callable pose → (unknown_voxels,
/// unknown_pixels, landmark_pixels): for tests, prototypes and counters written in Python.
class CallbackCounter : public VisibilityCounter {
 public:
  explicit CallbackCounter(py::function fn) : fn_(std::move(fn)) {}
  ~CallbackCounter() override {
    py::gil_scoped_acquire gil;
    fn_ = py::function();
  }
  VisibilityCounts count(const CameraPose& pose) override {
    py::gil_scoped_acquire gil;
    py::object r = fn_(pose);
    auto t = r.cast<py::tuple>();
    requireArg(t.size() == 3,
               "a callback counter must return (unknown_voxels, unknown_pixels, "
               "landmark_pixels), got a tuple of ",
               t.size());
    VisibilityCounts c;
    c.unknownVoxels = t[0].cast<std::int64_t>();
    c.unknownPixels = t[1].cast<std::int64_t>();
    c.landmarkPixels = t[2].cast<std::vector<std::int32_t>>();
    return c;
  }
  const char* backendName() const override { return "python-callback"; }

 private:
  py::function fn_;
};

std::vector<Landmark> landmarksFrom(const py::handle& items) {
  std::vector<Landmark> out;
  if (items.is_none()) return out;
  const bool registered = py::detail::get_type_info(typeid(Landmark)) != nullptr;
  int index = 0;
  for (py::handle item : py::iter(items)) {
    if (registered) {
      try {
        out.push_back(item.cast<Landmark>());
        ++index;
        continue;
      } catch (const py::cast_error&) {
      }
    }
    // Duck typing: any object with position (3,), normal (3,) and min_pixels.
    requireArg(py::hasattr(item, "position") && py::hasattr(item, "normal") &&
                   py::hasattr(item, "min_pixels"),
               "landmark ", index, " must have attributes position, normal and min_pixels");
    Landmark l;
    l.id = py::hasattr(item, "id") ? item.attr("id").cast<int>() : index;
    l.position = toFixed<3, 1>(item.attr("position"), "landmark position");
    l.normal = toFixed<3, 1>(item.attr("normal"), "landmark normal");
    l.minPixels = item.attr("min_pixels").cast<double>();
    if (py::hasattr(item, "voxel")) {
      const Eigen::Vector3d v = toFixed<3, 1>(item.attr("voxel"), "landmark voxel");
      l.voxel = v.cast<int>();
    } else {
      l.voxel.setZero();
    }
    out.push_back(l);
    ++index;
  }
  return out;
}

std::vector<CameraPose> posesFrom(const py::handle& items) {
  std::vector<CameraPose> out;
  if (items.is_none()) return out;
  for (py::handle item : py::iter(items)) {
    try {
      out.push_back(item.cast<CameraPose>());
    } catch (const py::cast_error&) {
      out.push_back(CameraPose::fromVector(toFixed<6, 1>(item, "forbidden pose")));
    }
  }
  return out;
}

/// (ny, nx) float64 array copied from a flattened landscape array.
py::array grid2d(const Landscape& l, const std::vector<double>& values) {
  py::array_t<double> out({static_cast<py::ssize_t>(l.ny()), static_cast<py::ssize_t>(l.nx())});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::dict breakdownToDict(const TermBreakdown& b) {
  py::dict d;
  d["f_e"] = b.fE;
  d["k_cz"] = b.kCz;
  d["k_theta_x"] = b.kThetaX;
  d["k_theta_y"] = b.kThetaY;
  d["k_d"] = b.kD;
  d["k_l"] = b.kL;
  d["k_f"] = b.kF;
  d["distance"] = b.distance;
  d["landmark_sum"] = b.landmarkSum;
  d["landmark_visibility"] = b.landmarkVisibility;
  d["unknown_voxels"] = b.unknownVoxels;
  d["unknown_pixels"] = b.unknownPixels;
  d["unknown"] = b.unknown;
  d["weighted_cz"] = b.weightedCz;
  d["weighted_theta_x"] = b.weightedThetaX;
  d["weighted_theta_y"] = b.weightedThetaY;
  d["weighted_d"] = b.weightedD;
  d["weighted_l"] = b.weightedL;
  d["weighted_f"] = b.weightedF;
  d["weighted_unknown"] = b.weightedUnknown;
  d["weighted_pixels"] = b.weightedPixels;
  return d;
}

SearchProgressCallback wrapProgress(const py::object& progress) {
  if (progress.is_none()) return {};
  auto fn = progress.cast<py::function>();
  return [fn](const SearchProgress& s) {
    py::gil_scoped_acquire gil;
    fn(s);
  };
}

std::vector<WorldStart> worldStartsFrom(const py::handle& items) {
  std::vector<WorldStart> out;
  if (items.is_none()) return out;
  for (py::handle item : py::iter(items)) {
    const auto v = item.cast<std::vector<double>>();
    requireArg(v.size() == 3 || v.size() == 5,
               "a start is (x, y, yaw) or (x, y, yaw, z, pitch) in m and rad, got ", v.size(),
               " values");
    WorldStart w;
    w.xy = Eigen::Vector2d(v[0], v[1]);
    w.yaw = v[2];
    requireArg(w.xy.allFinite() && std::isfinite(w.yaw), "a start holds NaN or infinity");
    if (v.size() == 5) {
      requireArg(std::isfinite(v[3]) && std::isfinite(v[4]), "a start holds NaN or infinity");
      w.z = v[3];
      w.pitch = v[4];
    }
    out.push_back(w);
  }
  return out;
}

/// (x, y, yaw) for a start at the current height with a level gaze, else (x, y, yaw, z, pitch).
py::tuple worldStartTuple(const WorldStart& w) {
  if (w.planar()) return py::make_tuple(w.xy.x(), w.xy.y(), w.yaw);
  return py::make_tuple(w.xy.x(), w.xy.y(), w.yaw, w.z, w.pitch);
}

py::tuple landmarkTuple(const Landmark& l) {
  return py::make_tuple(l.id, std::vector<int>{l.voxel.x(), l.voxel.y(), l.voxel.z()},
                        std::vector<double>{l.position.x(), l.position.y(), l.position.z()},
                        std::vector<double>{l.normal.x(), l.normal.y(), l.normal.z()}, l.minPixels,
                        l.viewIndex);
}

Landmark landmarkFromTuple(const py::handle& h) {
  const auto t = h.cast<py::tuple>();
  Landmark l;
  l.id = t[0].cast<int>();
  const auto v = t[1].cast<std::vector<int>>();
  const auto p = t[2].cast<std::vector<double>>();
  const auto n = t[3].cast<std::vector<double>>();
  l.voxel = Eigen::Vector3i(v.at(0), v.at(1), v.at(2));
  l.position = Eigen::Vector3d(p.at(0), p.at(1), p.at(2));
  l.normal = Eigen::Vector3d(n.at(0), n.at(1), n.at(2));
  l.minPixels = t[4].cast<double>();
  l.viewIndex = t[5].cast<int>();
  return l;
}

/// StartExecutor implemented in Python (humanoid_nbv.pool.PlanningPool): run_starts(planner,
/// parameters, starts, done) -> list of StartOutcome. The planner is passed by reference (it is
/// the caller's; do not keep it beyond the call).
class PyStartExecutor : public StartExecutor {
 public:
  std::vector<StartOutcome> runStarts(const NbvPlanner& planner, const NbvParameters& parameters,
                                      const std::vector<CameraPose>& starts,
                                      const StartDone& done) override {
    const NbvPlanner* p = &planner;  // a pointer: passed to Python by reference, not copied
    PYBIND11_OVERRIDE_PURE_NAME(std::vector<StartOutcome>, StartExecutor, "run_starts", runStarts,
                                p, parameters, starts, done);
  }
};

py::tuple startResultState(const StartResult& s) {
  return py::make_tuple(s.start.vector(), s.best.vector(), s.bestWrapped.vector(), s.value, s.runs,
                        s.evaluations, s.converged, s.stopReason, s.seconds);
}

StartResult startResultFromState(const py::tuple& t) {
  requireArg(t.size() == 9, "StartResult state must have 9 entries, got ", t.size());
  StartResult s;
  s.start = CameraPose::fromVector(t[0].cast<Vector6d>());
  s.best = CameraPose::fromVector(t[1].cast<Vector6d>());
  s.bestWrapped = CameraPose::fromVector(t[2].cast<Vector6d>());
  s.value = t[3].cast<double>();
  s.runs = t[4].cast<int>();
  s.evaluations = t[5].cast<std::int64_t>();
  s.converged = t[6].cast<bool>();
  s.stopReason = t[7].cast<std::string>();
  s.seconds = t[8].cast<double>();
  return s;
}

}  // namespace

void bind_nbv(py::module_ m) {
  m.doc() =
      "Next-best-view step: the evaluation function f_e (eq. 1-13), the NEWUOA multi-start "
      "search (§II-E), comparison methods and landscapes (Fig. 2-3).";

  // The counter interface belongs to the render stage; register it here only when no earlier
  // stage did, so that EvaluationFunction accepts any counter either way.
  if (!py::detail::get_type_info(typeid(VisibilityCounter))) {
    py::class_<VisibilityCounter>(m, "VisibilityCounter",
                                  "Interface of the visibility backends (render stage).")
        .def_property_readonly("backend_name", &VisibilityCounter::backendName);
  }
  py::class_<CallbackCounter, VisibilityCounter>(m, "CallbackCounter", R"doc(
Visibility counter implemented in Python: `fn(pose: CameraPose)` returns
(unknown_voxels, unknown_pixels, landmark_pixels) with landmark_pixels a sequence of ints
indexed like the landmarks. Slow (the GIL is taken per pose): for tests and prototypes.
)doc")
      .def(py::init<py::function>(), py::arg("fn"))
      .def(
          "count",
          [](CallbackCounter& c, const CameraPose& pose) {
            VisibilityCounts v = c.count(pose);
            return py::make_tuple(v.unknownVoxels, v.unknownPixels, v.landmarkPixels);
          },
          py::arg("pose"), "Calls fn(pose) through the C++ interface (checks its result).");

  py::enum_<NbvCriterion>(m, "Criterion", "What 'unknown visible' counts in −λn·N_uv.")
      .value("UNKNOWN_VOXELS", NbvCriterion::UnknownVoxels)
      .value("UNKNOWN_PIXELS", NbvCriterion::UnknownPixels)
      .value("OCCLUSION_AWARE", NbvCriterion::OcclusionAware)
      .value("UNOBSERVED_VOXEL", NbvCriterion::UnobservedVoxel)
      .value("REAR_SIDE_VOXEL", NbvCriterion::RearSideVoxel)
      .value("REAR_SIDE_ENTROPY", NbvCriterion::RearSideEntropy)
      .value("PROXIMITY_COUNT", NbvCriterion::ProximityCount)
      .value("AVERAGE_ENTROPY", NbvCriterion::AverageEntropy)
      .value("VASQUEZ_GOMEZ", NbvCriterion::VasquezGomez)
      .value("KRIEGEL", NbvCriterion::Kriegel);
  py::enum_<NbvMethod>(m, "Method", "Local method of each search run (or random sampling).")
      .value("NEWUOA", NbvMethod::NEWUOA)
      .value("BOBYQA", NbvMethod::BOBYQA)
      .value("COBYLA", NbvMethod::COBYLA)
      .value("NELDER_MEAD", NbvMethod::NelderMead)
      .value("SBPLX", NbvMethod::Sbplx)
      .value("RANDOM_SAMPLING", NbvMethod::RandomSampling);

  bindOptions<NbvParameters>(m, "NbvParameters");

  py::class_<TermBreakdown>(m, "TermBreakdown",
                            "Every term of f_e (eq. 13) at one pose: raw K and weighted λ·K.")
      .def_readonly("pose", &TermBreakdown::pose)
      .def_readonly("f_e", &TermBreakdown::fE, "f_e as computed (may be inf far off).")
      .def_readonly("k_cz", &TermBreakdown::kCz, "K_Cz (eq. 1).")
      .def_readonly("k_theta_x", &TermBreakdown::kThetaX, "K_Θx (eq. 3).")
      .def_readonly("k_theta_y", &TermBreakdown::kThetaY, "K_Θy (eq. 4).")
      .def_readonly("k_d", &TermBreakdown::kD, "K_d (eq. 2).")
      .def_readonly("k_l", &TermBreakdown::kL, "K_l (eq. 10-11).")
      .def_readonly("k_f", &TermBreakdown::kF, "K_f (eq. 12).")
      .def_readonly("distance", &TermBreakdown::distance, "d to the nearest non-free voxel, m.")
      .def_readonly("landmark_sum", &TermBreakdown::landmarkSum, "Σ ls_i·ln_i (eq. 9).")
      .def_readonly("landmark_visibility", &TermBreakdown::landmarkVisibility, "lv (eq. 9).")
      .def_readonly("unknown_voxels", &TermBreakdown::unknownVoxels, "N_uv.")
      .def_readonly("unknown_pixels", &TermBreakdown::unknownPixels, "Pixels of unknown voxels.")
      .def_readonly("unknown", &TermBreakdown::unknown, "The count the criterion uses.")
      .def_readonly("landmark_pixels", &TermBreakdown::landmarkPixels, "pv_i per landmark.")
      .def_readonly("weighted_cz", &TermBreakdown::weightedCz, "λz·K_Cz.")
      .def_readonly("weighted_theta_x", &TermBreakdown::weightedThetaX, "λx·K_Θx.")
      .def_readonly("weighted_theta_y", &TermBreakdown::weightedThetaY, "λy·K_Θy.")
      .def_readonly("weighted_d", &TermBreakdown::weightedD, "λd·K_d.")
      .def_readonly("weighted_l", &TermBreakdown::weightedL, "λl·K_l.")
      .def_readonly("weighted_f", &TermBreakdown::weightedF, "λf·K_f.")
      .def_readonly("weighted_unknown", &TermBreakdown::weightedUnknown, "−λn·unknown.")
      .def_readonly("weighted_pixels", &TermBreakdown::weightedPixels,
                    "−λp·unknown_pixels (smoothing, voxel mode only).")
      .def_property_readonly("finite", &TermBreakdown::finite)
      .def("to_dict", &breakdownToDict, "Every scalar term by name.")
      .def("__repr__", &TermBreakdown::toString);

  py::class_<EvaluationFunction>(m, "EvaluationFunction", R"doc(
f_e of eq. 13 over one planning snapshot: one counter call per pose gives N_uv and every pv_i.
The counter and the distance field are kept alive by this object. The value given to optimisers
(and by __call__) is finite: NaN/inf or anything above MAX_VALUE becomes MAX_VALUE.
)doc")
      .def(py::init([](VisibilityCounter& counter, const DistanceField& field,
                       const py::object& landmarks, const py::object& forbidden,
                       const NbvParameters& parameters) {
             return std::make_unique<EvaluationFunction>(counter, field, landmarksFrom(landmarks),
                                                         posesFrom(forbidden), parameters);
           }),
           py::arg("counter"), py::arg("distance_field"), py::arg("landmarks") = py::none(),
           py::arg("forbidden") = py::none(), py::arg("parameters") = NbvParameters{},
           py::keep_alive<1, 2>(), py::keep_alive<1, 3>(),
           "landmarks: sequence of objects with position (3,), normal (3,), min_pixels; "
           "forbidden: sequence of CameraPose or (6,) vectors.")
      .def_readonly_static("MAX_VALUE", &EvaluationFunction::kMaxValue)
      .def(
          "evaluate",
          [](EvaluationFunction& f, const CameraPose& pose) {
            py::gil_scoped_release release;
            return f.evaluate(pose);
          },
          py::arg("pose"), "Every term at `pose`.")
      .def(
          "__call__",
          [](EvaluationFunction& f, const CameraPose& pose) {
            py::gil_scoped_release release;
            return f(pose);
          },
          py::arg("pose"), "Guarded f_e at `pose`.")
      .def(
          "evaluate_many",
          [](EvaluationFunction& f, const ArrayLike& poses) {
            const auto rows = toRows(poses, 6, "poses");
            std::vector<TermBreakdown> out(static_cast<std::size_t>(rows.rows()));
            {
              py::gil_scoped_release release;
              for (Eigen::Index i = 0; i < rows.rows(); ++i)
                out[i] = f.evaluate(CameraPose::fromVector(rows.row(i).transpose()));
            }
            py::dict d;
            if (out.empty()) return d;
            for (auto item : breakdownToDict(out[0])) {
              py::array_t<double> a(static_cast<py::ssize_t>(out.size()));
              d[item.first] = a;
            }
            for (std::size_t i = 0; i < out.size(); ++i) {
              py::dict one = breakdownToDict(out[i]);
              for (auto item : one)
                d[item.first].cast<py::array_t<double>>().mutable_at(i) =
                    item.second.cast<double>();
            }
            return d;
          },
          py::arg("poses"), "Every term for poses (K, 6): dict of (K,) float64 arrays.")
      .def_property_readonly("evaluations", &EvaluationFunction::evaluations)
      .def_property_readonly("non_finite_evaluations", &EvaluationFunction::nonFiniteEvaluations)
      .def_property("parameters", &EvaluationFunction::parameters,
                    &EvaluationFunction::setParameters, py::return_value_policy::copy,
                    "Term and search parameters (copy).")
      .def_property(
          "forbidden", &EvaluationFunction::forbidden,
          [](EvaluationFunction& f, const py::object& poses) { f.setForbidden(posesFrom(poses)); },
          py::return_value_policy::copy, "Forbidden poses of eq. 12 (list of CameraPose).")
      .def("add_forbidden", &EvaluationFunction::addForbidden, py::arg("pose"))
      .def_property_readonly("landmark_count",
                             [](const EvaluationFunction& f) { return f.landmarks().size(); })
      .def("reset_counters", &EvaluationFunction::resetCounters);

  py::class_<StartResult>(m, "StartResult", "One start of the multi-start search.")
      .def_readonly("start", &StartResult::start)
      .def_readonly("best", &StartResult::best,
                    "Best pose exactly as found (angles not wrapped): f_e there is `value`, and "
                    "it is the pose the C++ restart loop restarted from, so restarting from it "
                    "(one zero start offset, max_restarts = 0) continues that loop exactly.")
      .def_readonly("best_wrapped", &StartResult::bestWrapped,
                    "`best` with angles wrapped to [-π, π) (a few ULPs from `best`: f_e there "
                    "may differ from `value` on a step-like f_e).")
      .def_readonly("value", &StartResult::value, "Guarded f_e at best (not best_wrapped).")
      .def_readonly("runs", &StartResult::runs, "1 + restarts.")
      .def_readonly("evaluations", &StartResult::evaluations)
      .def_readonly("converged", &StartResult::converged, "Two successive runs agreed.")
      .def_readonly("stop_reason", &StartResult::stopReason, "NLopt result of the last run.")
      .def_readonly("seconds", &StartResult::seconds)
      .def("__repr__",
           [](const StartResult& s) {
             return concat("StartResult(value=", s.value, ", runs=", s.runs,
                           ", evaluations=", s.evaluations,
                           ", converged=", s.converged ? "True" : "False", ", stop_reason='",
                           s.stopReason, "', best=", s.bestWrapped.toString(), ")");
           })
      .def(py::pickle([](const StartResult& s) { return startResultState(s); },
                      [](const py::tuple& t) { return startResultFromState(t); }));

  py::class_<SearchProgress>(m, "SearchProgress", "Given to the progress callback.")
      .def_readonly("start", &SearchProgress::start)
      .def_readonly("starts", &SearchProgress::starts)
      .def_readonly("run", &SearchProgress::run)
      .def_readonly("evaluations", &SearchProgress::evaluations)
      .def_readonly("best_value", &SearchProgress::bestValue)
      .def_readonly("best", &SearchProgress::best)
      .def_readonly("seconds", &SearchProgress::seconds);

  py::class_<NbvSearchResult>(m, "NbvSearchResult", "Result of search_next_best_view.")
      .def_readonly("best", &NbvSearchResult::best, "The next best view (angles wrapped).")
      .def_readonly("breakdown", &NbvSearchResult::breakdown)
      .def_readonly("starts", &NbvSearchResult::starts)
      .def_readonly("evaluations", &NbvSearchResult::evaluations)
      .def_readonly("non_finite_evaluations", &NbvSearchResult::nonFiniteEvaluations)
      .def_readonly("seconds", &NbvSearchResult::seconds)
      .def_readonly("stop_reason", &NbvSearchResult::stopReason)
      .def_property_readonly(
          "history",
          [](const NbvSearchResult& r) {
            return py::array_t<double>(static_cast<py::ssize_t>(r.history.size()),
                                       r.history.data());
          },
          "(E,) best guarded f_e after each optimiser evaluation.")
      .def("__repr__", [](const NbvSearchResult& r) {
        return concat("NbvSearchResult(best=", r.best.toString(), ", f_e=", r.breakdown.fE,
                      ", unknown_voxels=", r.breakdown.unknownVoxels,
                      ", evaluations=", r.evaluations, ", seconds=", r.seconds, ")");
      });

  m.def("starting_poses", &startingPoses, py::arg("current"), py::arg("parameters"),
        "The multi-start pattern's poses around `current`.");
  m.def("poses_agree", &posesAgree, py::arg("a"), py::arg("b"), py::arg("parameters"),
        "Whether two poses agree within the search's tolerances (position_agreement per axis, "
        "m; angle_agreement per wrapped angle, rad): the restart loop's stopping test.");
  m.def(
      "search_next_best_view",
      [](EvaluationFunction& f, const CameraPose& current, const py::object& parameters,
         const py::object& progress) {
        const NbvParameters p =
            parameters.is_none() ? f.parameters() : parameters.cast<NbvParameters>();
        SearchProgressCallback cb = wrapProgress(progress);
        py::gil_scoped_release release;
        return searchNextBestView(f, current, p, cb);
      },
      py::arg("f"), py::arg("current"), py::arg("parameters") = py::none(),
      py::arg("progress") = py::none(),
      "Minimise f_e from the pattern of starts around `current` (§II-E). `parameters` (default: "
      "f.parameters) is the whole parameter set of the step: f is evaluated with it during the "
      "call (its own are restored after) and it gives the search settings. "
      "progress(SearchProgress) is called after every local run. Releases the GIL.");

  bindOptions<LandscapeOptions>(m, "LandscapeOptions");

  py::class_<Landscape>(m, "Landscape", R"doc(
f_e and its terms over xs × ys at one height, with the best orientation at each position.
Every array has shape (ny, nx) (row iy, column ix); positions not computed hold NaN.
)doc")
      .def_property_readonly("xs", [](const Landscape& l) { return l.xs; })
      .def_property_readonly("ys", [](const Landscape& l) { return l.ys; })
      .def_readonly("height", &Landscape::height)
      .def_readonly("begin", &Landscape::begin)
      .def_readonly("end", &Landscape::end)
      .def_readonly("total_evaluations", &Landscape::totalEvaluations)
      .def_readonly("seconds", &Landscape::seconds)
#define HNBV_GRID(py_name, member) \
  .def_property_readonly(py_name, [](const Landscape& l) { return grid2d(l, l.member); })
          HNBV_GRID("f_e", fE) HNBV_GRID("k_cz", kCz) HNBV_GRID("k_theta_x", kThetaX)
              HNBV_GRID("k_theta_y", kThetaY) HNBV_GRID("k_d", kD) HNBV_GRID("k_l", kL)
                  HNBV_GRID("k_f", kF) HNBV_GRID("weighted_l", weightedL)
                      HNBV_GRID("weighted_d", weightedD) HNBV_GRID("weighted_f", weightedF)
                          HNBV_GRID("unknown_voxels", unknownVoxels)
                              HNBV_GRID("unknown_pixels", unknownPixels)
                                  HNBV_GRID("landmark_visibility", landmarkVisibility)
                                      HNBV_GRID("distance", distance) HNBV_GRID("roll", roll)
                                          HNBV_GRID("pitch", pitch) HNBV_GRID("yaw", yaw)
#undef HNBV_GRID
      .def_property_readonly(
          "evaluations",
          [](const Landscape& l) {
            py::array_t<std::int64_t> out(
                {static_cast<py::ssize_t>(l.ny()), static_cast<py::ssize_t>(l.nx())});
            std::copy(l.evaluations.begin(), l.evaluations.end(), out.mutable_data());
            return out;
          })
      .def(
          "merge", [](Landscape& l, const Landscape& part) { mergeLandscape(l, part); },
          py::arg("part"), "Copy the computed range of `part` (same axes) into this one.")
      .def(py::pickle(
          [](const Landscape& l) {
            py::list arrays;
            for (const std::vector<double>* v : l.perPositionArrays()) arrays.append(py::cast(*v));
            return py::make_tuple(l.xs, l.ys, l.height, l.begin, l.end, arrays, l.evaluations,
                                  l.totalEvaluations, l.seconds);
          },
          [](const py::tuple& t) {
            Landscape l;
            l.allocate(t[0].cast<std::vector<double>>(), t[1].cast<std::vector<double>>(),
                       t[2].cast<double>());
            l.begin = t[3].cast<std::int64_t>();
            l.end = t[4].cast<std::int64_t>();
            auto arrays = t[5].cast<py::list>();
            const auto targets = l.perPositionArrays();
            for (std::size_t i = 0; i < arrays.size() && i < targets.size(); ++i)
              *targets[i] = arrays[i].cast<std::vector<double>>();
            l.evaluations = t[6].cast<std::vector<std::int64_t>>();
            l.totalEvaluations = t[7].cast<std::int64_t>();
            l.seconds = t[8].cast<double>();
            return l;
          }));

  py::class_<NbvPlanner>(m, "NbvPlanner", R"doc(
The NBV planning problem of one view (nbv/planner.h): the grid snapshot, its distance field
(K_d), the visibility counter of `backend` bound to the snapshot and the landmarks, the
landmarks, the forbidden poses (eq. 12), the world starts (x, y, yaw[, z, pitch]) added to the local start
pattern, and the multi-start NEWUOA search of f_e (eq. 13). plan(current) -> NbvSearchResult;
add_forbidden(pose) after a posture failure. Picklable: the state is the snapshot (its states
and, when it has them, its occupancy probabilities, which the gain criteria read), landmarks,
parameters, backend, intrinsics, render options, forbidden poses and starts; the counter is
rebuilt on unpickling (GL contexts do not cross processes). Not thread-safe: one planner per
thread (per process for GL backends).
)doc")
      .def(py::init([](const GridSnapshot& snapshot, const CameraIntrinsics& intrinsics,
                       const py::object& landmarks, const NbvParameters& parameters,
                       const std::string& backend, const RenderOptions& render,
                       const py::object& forbidden, const py::object& starts) {
             auto lms = landmarksFrom(landmarks);
             auto fb = posesFrom(forbidden);
             auto st = worldStartsFrom(starts);
             guardGL(backend);  // a crashing GL driver found in a child process first
             py::gil_scoped_release release;
             return std::make_unique<NbvPlanner>(snapshot, std::move(lms), parameters, backend,
                                                 intrinsics, render, std::move(fb), std::move(st));
           }),
           py::arg("snapshot"), py::kw_only(), py::arg("intrinsics"),
           py::arg("landmarks") = py::none(), py::arg("parameters") = NbvParameters{},
           py::arg("backend") = "auto", py::arg("render") = RenderOptions{},
           py::arg("forbidden") = py::none(), py::arg("starts") = py::none(),
           "snapshot: GridSnapshot; intrinsics: the SENSOR's CameraIntrinsics (rescaled by "
           "`render` for the counter); landmarks picked in render_intrinsics' pixels; backend: "
           "render.visibility_backend_names() or 'auto' (GL, else raycast); forbidden: "
           "CameraPose or (6,) each; starts: (x, y, yaw) or (x, y, yaw, z, pitch) world starts, m "
           "and rad (no z: the current height, pitch 0).")
      .def_static(
          "from_view",
          [](OccupancyGrid& grid, const PointCloud& cloud, const CameraPose& pose,
             const CameraIntrinsics& intrinsics, int landmarks, std::uint64_t seed,
             double minPixelsFraction, const NbvParameters& parameters, const std::string& backend,
             const RenderOptions& render, const py::object& forbidden, const py::object& starts) {
            auto fb = posesFrom(forbidden);
            auto st = worldStartsFrom(starts);
            guardGL(backend);
            py::gil_scoped_release release;
            const CameraIntrinsics k = NbvPlanner::renderIntrinsics(intrinsics, render);
            LandmarkRequest request;
            request.count = landmarks;
            request.seed = seed;
            request.pminFraction = minPixelsFraction;
            pickLandmarks(grid, cloud, pose, k, request);
            return std::make_unique<NbvPlanner>(grid.snapshot(), grid.landmarks(), parameters,
                                                backend, intrinsics, render, std::move(fb),
                                                std::move(st));
          },
          py::arg("grid"), py::arg("cloud"), py::arg("pose"), py::kw_only(), py::arg("intrinsics"),
          py::arg("landmarks") = 10, py::arg("seed") = 0, py::arg("min_pixels_fraction") = 0.5,
          py::arg("parameters") = NbvParameters{}, py::arg("backend") = "auto",
          py::arg("render") = RenderOptions{}, py::arg("forbidden") = py::none(),
          py::arg("starts") = py::none(),
          "After grid.carve(cloud): picks `landmarks` landmarks of the view (cloud taken at "
          "pose) in the render's pixels (grid.pick_landmarks with render_intrinsics), then "
          "plans on grid.snapshot() with every landmark of the grid.")
      .def(
          "plan",
          [](NbvPlanner& p, const CameraPose& current, const py::object& progress) {
            SearchProgressCallback cb = wrapProgress(progress);
            py::gil_scoped_release release;
            return p.plan(current, cb);
          },
          py::arg("current"), py::kw_only(), py::arg("progress") = py::none(),
          "The multi-start search of f_e from `current` (local pattern + world starts). "
          "Releases the GIL.")
      .def("parameters_at", &NbvPlanner::parametersAt, py::arg("current"),
           "The search's parameters from `current`: parameters with the starts' offsets.")
      .def("evaluate", &NbvPlanner::evaluate, py::arg("pose"), "Every term of f_e at pose.")
      .def("add_forbidden", &NbvPlanner::addForbidden, py::arg("pose"),
           "A pose the posture generator could not reach: later plans avoid it (eq. 12).")
      .def_property_readonly("snapshot", &NbvPlanner::snapshot, py::return_value_policy::copy,
                             "The planning snapshot (a copy).")
      .def_property_readonly("distance_field", &NbvPlanner::distanceField)
      .def_property_readonly("evaluation_function", &NbvPlanner::evaluationFunction,
                             py::return_value_policy::reference_internal,
                             "The planner's own f_e (a live view: what it counts, the planner "
                             "counted).")
      .def_property_readonly("counter", &NbvPlanner::counter,
                             py::return_value_policy::reference_internal,
                             "The planner's own visibility counter (a live view).")
      .def_property_readonly("landmarks", &NbvPlanner::landmarks, py::return_value_policy::copy)
      .def_property_readonly("forbidden", &NbvPlanner::forbidden, py::return_value_policy::copy)
      .def_property_readonly("parameters", &NbvPlanner::parameters, py::return_value_policy::copy)
      .def_property_readonly("backend", &NbvPlanner::backend)
      .def_property_readonly("backend_used", &NbvPlanner::backendUsed)
      .def_property_readonly("intrinsics", &NbvPlanner::sensorIntrinsics,
                             py::return_value_policy::copy)
      .def_property_readonly("render", &NbvPlanner::renderOptions, py::return_value_policy::copy)
      .def_property_readonly("render_intrinsics",
                             [](const NbvPlanner& p) {
                               return NbvPlanner::renderIntrinsics(p.sensorIntrinsics(),
                                                                   p.renderOptions());
                             })
      .def_property_readonly("starts",
                             [](const NbvPlanner& p) {
                               std::vector<py::tuple> out;
                               for (const WorldStart& w : p.worldStarts())
                                 out.push_back(worldStartTuple(w));
                               return out;
                             })
      .def(py::pickle(
          [](const NbvPlanner& p) {
            const GridSnapshot& s = p.snapshot();
            std::vector<std::uint8_t> states(s.states().size());
            for (std::size_t i = 0; i < states.size(); ++i)
              states[i] = static_cast<std::uint8_t>(s.states()[i]);
            py::list lms, fb, st;
            for (const Landmark& l : p.landmarks()) lms.append(landmarkTuple(l));
            for (const CameraPose& f : p.forbidden()) fb.append(f.vector());
            for (const WorldStart& w : p.worldStarts()) st.append(worldStartTuple(w));
            const CameraIntrinsics& k = p.sensorIntrinsics();
            // The occupancy probabilities travel too (float32 bytes, C-order; None when the
            // snapshot has none): the gain criteria read them (issue 16).
            py::object probabilities = py::none();
            if (s.hasProbabilities()) {
              const std::vector<float> values = s.probabilities();
              probabilities = py::bytes(reinterpret_cast<const char*>(values.data()),
                                        values.size() * sizeof(float));
            }
            return py::make_tuple(
                py::make_tuple(
                    s.origin(), s.resolution(), s.dims(),
                    py::bytes(reinterpret_cast<const char*>(states.data()), states.size()),
                    probabilities),
                lms, p.parameters(), p.backend(),
                py::make_tuple(k.width, k.height, k.fx, k.fy, k.cx, k.cy), p.renderOptions(), fb,
                st);
          },
          [](const py::tuple& t) {
            requireArg(t.size() == 8, "NbvPlanner state must have 8 entries, got ", t.size());
            const auto snap = t[0].cast<py::tuple>();
            const std::string raw = snap[3].cast<std::string>();
            std::vector<VoxelState> states(raw.size());
            for (std::size_t i = 0; i < raw.size(); ++i)
              states[i] = static_cast<VoxelState>(static_cast<std::uint8_t>(raw[i]));
            GridSnapshot snapshot(snap[0].cast<Eigen::Vector3d>(), snap[1].cast<double>(),
                                  snap[2].cast<Eigen::Vector3i>(), std::move(states));
            requireArg(snap.size() == 4 || snap.size() == 5,
                       "NbvPlanner state: the snapshot entry must have 4 or 5 entries, got ",
                       snap.size());
            if (snap.size() == 5 && !snap[4].is_none()) {
              const std::string bytes = snap[4].cast<std::string>();
              requireArg(bytes.size() == raw.size() * sizeof(float),
                         "NbvPlanner state: ", bytes.size(), " bytes of probabilities for ",
                         raw.size(), " voxels (4 bytes each expected)");
              std::vector<float> values(raw.size());
              std::memcpy(values.data(), bytes.data(), bytes.size());
              snapshot.setProbabilities(std::move(values));
            }
            std::vector<Landmark> lms;
            for (py::handle h : t[1]) lms.push_back(landmarkFromTuple(h));
            const auto k = t[4].cast<py::tuple>();
            CameraIntrinsics intr;
            intr.width = k[0].cast<int>();
            intr.height = k[1].cast<int>();
            intr.fx = k[2].cast<double>();
            intr.fy = k[3].cast<double>();
            intr.cx = k[4].cast<double>();
            intr.cy = k[5].cast<double>();
            // Unpickled in a worker process: probed there too, unless its parent's probe of the
            // same GL environment was passed down (render.GL_PROBED_ENV).
            guardGL(t[3].cast<std::string>());
            return std::make_unique<NbvPlanner>(
                std::move(snapshot), std::move(lms), t[2].cast<NbvParameters>(),
                t[3].cast<std::string>(), intr, t[5].cast<RenderOptions>(), posesFrom(t[6]),
                worldStartsFrom(t[7]));
          }));

  m.def(
      "compute_landscape",
      [](EvaluationFunction& f, const std::vector<double>& xs, const std::vector<double>& ys,
         double height, const py::object& parameters, const LandscapeOptions& options,
         std::int64_t begin, std::int64_t end) {
        const NbvParameters p =
            parameters.is_none() ? f.parameters() : parameters.cast<NbvParameters>();
        py::gil_scoped_release release;
        return computeLandscape(f, xs, ys, height, p, options, begin, end);
      },
      py::arg("f"), py::arg("xs"), py::arg("ys"), py::arg("height"),
      py::arg("parameters") = py::none(), py::arg("options") = LandscapeOptions{},
      py::arg("begin") = 0, py::arg("end") = -1,
      "Landscape over xs (nx,) × ys (ny,) at `height` (m), for flattened positions "
      "[begin, end) (iy·nx + ix; end = -1: all): best orientation by NEWUOA over (θx, θy, θz) "
      "at each; f is evaluated with `parameters` (default f.parameters) during the call. Split "
      "a landscape across processes with begin/end and Landscape.merge "
      "(compute_landscape_parallel does it). Releases the GIL.");

  m.def(
      "refine_landscape",
      [](EvaluationFunction& f, const Landscape& landscape, const Landscape& seeds,
         const py::object& parameters, std::int64_t begin, std::int64_t end) {
        const NbvParameters p =
            parameters.is_none() ? f.parameters() : parameters.cast<NbvParameters>();
        py::gil_scoped_release release;
        return refineLandscape(f, landscape, seeds, p, begin, end);
      },
      py::arg("f"), py::arg("landscape"), py::arg("seeds"), py::arg("parameters") = py::none(),
      py::arg("begin") = 0, py::arg("end") = -1,
      "One more start per position [begin, end) of `landscape`: the orientation `seeds` (same "
      "axes) holds there, with the same restart loop; a position keeps the lower f_e, so "
      "afterwards f_e <= f(seed pose) exactly at every refined position. `f` must be the "
      "function `landscape` was computed with. Returns the refined range as a Landscape part "
      "(merge it). Fig. 3's pair refined both ways is monotone: before <= after everywhere. "
      "Releases the GIL.");

  // --- Starts run elsewhere (nbv/parallel_starts.h; issue 20) -----------------------------------
  py::class_<StartOutcome>(m, "StartOutcome",
                           "What one start contributes to a search (nbv/parallel_starts.h): its "
                           "StartResult, its best-so-far f_e after each evaluation (from +inf) and "
                           "its non-finite evaluations. Picklable (worker processes send it).")
      .def_readonly("result", &StartOutcome::result)
      .def_property_readonly(
          "history",
          [](const StartOutcome& o) {
            return py::array_t<double>(static_cast<py::ssize_t>(o.history.size()),
                                       o.history.data());
          },
          "(E,) best guarded f_e after each of the start's evaluations.")
      .def_readonly("non_finite_evaluations", &StartOutcome::nonFiniteEvaluations)
      .def(py::pickle(
          [](const StartOutcome& o) {
            return py::make_tuple(startResultState(o.result), o.history, o.nonFiniteEvaluations);
          },
          [](const py::tuple& t) {
            requireArg(t.size() == 3, "StartOutcome state must have 3 entries, got ", t.size());
            StartOutcome o;
            o.result = startResultFromState(t[0].cast<py::tuple>());
            o.history = t[1].cast<std::vector<double>>();
            o.nonFiniteEvaluations = t[2].cast<std::int64_t>();
            return o;
          }));

  py::class_<StartExecutor, PyStartExecutor, std::shared_ptr<StartExecutor>>(m, "StartExecutor",
                                                                             R"doc(
Runs the starts of one NBV search (nbv/parallel_starts.h). Subclass it in Python and override
run_starts(planner, parameters, starts, done) -> list of StartOutcome (one per start, in start
order: run_start(planner', parameters, start) on a planner' equal to `planner`); call
done(index, outcome) as each start finishes (done may be None). Raise on any error: the
search raises it. humanoid_nbv.pool.PlanningPool is the worker-process implementation.
)doc")
      .def(py::init<>())
      .def("run_starts", &StartExecutor::runStarts, py::arg("planner"), py::arg("parameters"),
           py::arg("starts"), py::arg("done"));

  py::class_<SerialStartExecutor, StartExecutor, std::shared_ptr<SerialStartExecutor>>(
      m, "SerialStartExecutor", "Every start in this process, in order (the reference executor).")
      .def(py::init<>());

  m.def(
      "run_start",
      [](NbvPlanner& planner, const NbvParameters& parameters, const CameraPose& start) {
        py::gil_scoped_release release;
        return runStart(planner, parameters, start);
      },
      py::arg("planner"), py::arg("parameters"), py::arg("start"),
      "One start of a search: the restart loop from `start` on the planner's evaluation "
      "function, with `parameters` (planner.parameters_at(current)) installed for the call; "
      "depends on nothing else. Releases the GIL.");
  m.def(
      "combine_starts",
      [](EvaluationFunction& f, const NbvParameters& parameters, std::vector<StartOutcome> outcomes,
         double seconds) {
        py::gil_scoped_release release;
        return combineStarts(f, parameters, std::move(outcomes), seconds);
      },
      py::arg("f"), py::arg("parameters"), py::arg("outcomes"), py::arg("seconds") = 0.0,
      "The search's NbvSearchResult from its starts' outcomes in start order (first start of "
      "the lowest value wins; its breakdown is one evaluation of f).");
  m.def(
      "plan_with_executor",
      [](NbvPlanner& planner, StartExecutor& executor, const CameraPose& current,
         const py::object& progress) {
        SearchProgressCallback cb = wrapProgress(progress);
        py::gil_scoped_release release;
        return planWithExecutor(planner, executor, current, cb);
      },
      py::arg("planner"), py::arg("executor"), py::arg("current"), py::kw_only(),
      py::arg("progress") = py::none(),
      "planner.plan(current) with the starts run by `executor`: the same result for every "
      "executor; progress(SearchProgress) after each finished start. Releases the GIL.");
}

}  // namespace hnbv::python
