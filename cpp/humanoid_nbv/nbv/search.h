#pragma once
// The next-best-view search of §II-E (docs/design.md §4): a local derivative-free method (NLopt
// LN_NEWUOA by default) on scaled pose variables, restarted from its own optimum until two
// successive runs agree, from each pose of a pattern of starts around the current camera pose;
// the best over all starts wins. Other NLopt local methods and random sampling go through the
// same entry point for comparison.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "humanoid_nbv/nbv/evaluation.h"

namespace hnbv {

/// One start of the multi-start search.
struct StartResult {
  CameraPose start;  ///< the starting pose (current pose + pattern offset)
  /// Best pose of this start exactly as the last local run found it (angles not wrapped):
  /// `value` is f_e at this pose, and it is the pose the restart loop restarted from, so a
  /// restart loop written outside (search with one zero start offset and max_restarts = 0,
  /// from `best`) continues the C++ loop bit for bit. Wrapping changes angles by a few ULPs,
  /// and f_e is step-like: f_e at `bestWrapped` can differ from `value`.
  CameraPose best;
  CameraPose bestWrapped;  ///< `best` with angles wrapped to [-π, π) (for display and tables)
  double value = 0.0;      ///< guarded f_e at `best`
  int runs = 0;            ///< local runs: 1 + restarts
  std::int64_t evaluations = 0;
  bool converged = false;  ///< two successive runs agreed (else max_restarts was reached)
  std::string stopReason;  ///< NLopt's result of the last run ("xtol_reached", ...)
  double seconds = 0.0;
};

/// Reported after every local run (and every 256 random samples).
struct SearchProgress {
  int start = 0;                 ///< index of the current start
  int starts = 0;                ///< number of starts
  int run = 0;                   ///< run index within the start (0 = first)
  std::int64_t evaluations = 0;  ///< so far, whole search
  double bestValue = 0.0;        ///< best guarded f_e so far, whole search
  CameraPose best;               ///< pose of bestValue
  double seconds = 0.0;          ///< since the search began
};

struct NbvSearchResult {
  /// The next best view: the winning start's bestWrapped (angles wrapped to [-π, π)).
  CameraPose best;
  TermBreakdown breakdown;  ///< every term at `best`
  std::vector<StartResult> starts;
  std::int64_t evaluations = 0;  ///< f_e evaluations, whole search (the final breakdown included)
  std::int64_t nonFiniteEvaluations = 0;  ///< of which non-finite f_e, replaced by kMaxValue
  double seconds = 0.0;
  std::string stopReason;  ///< why the winning start stopped, in words
  /// Best guarded f_e so far after each evaluation made by the optimisers (the final breakdown
  /// is not part of it): history[k] is the best after k + 1 evaluations; for tables of f_e
  /// against evaluations.
  std::vector<double> history;
};

using SearchProgressCallback = std::function<void(const SearchProgress&)>;

/// The starting poses of the pattern: current pose + each offset, the position offset turned
/// by the current yaw (see NbvParameters::startOffsets).
std::vector<CameraPose> startingPoses(const CameraPose& current, const NbvParameters& parameters);

/// Minimises f_e from the pattern of starts around `current`. `parameters` is the whole
/// parameter set of the step: f is evaluated with it (the terms' weights and shapes) for the
/// duration of the call — f's own parameters are restored afterwards, also on an exception —
/// and it gives the search settings (method, scales, radii, restarts, starts, budget, seed).
/// Throws std::invalid_argument on invalid parameters; exceptions from the counter propagate
/// (after NLopt has been stopped cleanly).
NbvSearchResult searchNextBestView(EvaluationFunction& f, const CameraPose& current,
                                   const NbvParameters& parameters,
                                   const SearchProgressCallback& progress = {});
/// The same with f.parameters().
NbvSearchResult searchNextBestView(EvaluationFunction& f, const CameraPose& current,
                                   const SearchProgressCallback& progress = {});

/// Called after each local run of one start's restart loop: the run index (0 = first) and the
/// start's result so far (value and best over its runs).
using StartRunCallback = std::function<void(int run, const StartResult& soFar)>;

/// One start of the multi-start search: local runs from `start`, each restarted from the
/// previous optimum until two successive runs agree or `max_restarts` (a NLopt method, not
/// RandomSampling). f is evaluated with its own parameters: install the search's first
/// (ScopedParameters; searchNextBestView does). Each evaluation's best-so-far is appended to
/// `history` (when given), continuing from its last value. The result depends only on f, `start`
/// and `parameters` — not on other starts — which is what lets the starts of one search run in
/// any order or in other processes (nbv/parallel_starts.h).
StartResult searchFromStart(EvaluationFunction& f, const CameraPose& start,
                            const NbvParameters& parameters, std::vector<double>* history = nullptr,
                            const StartRunCallback& afterRun = {});

/// The end of a search whose `result.starts` are complete, in start order: the winner is the
/// first start of the lowest value; sets result.best (its bestWrapped), result.breakdown (one
/// evaluation of f, with the parameters installed in f) and, for the NLopt methods,
/// result.stopReason. Evaluations, seconds and history are the caller's.
void finishSearch(EvaluationFunction& f, const NbvParameters& parameters, NbvSearchResult& result);

/// One local run of a NLopt method (not RandomSampling) from `start`, over the variables
/// whose `freeVariables` flag is set (at least 2), scaled as in the search, with the search
/// settings of `parameters` and f's own term parameters (a building block: the search and the
/// landscapes install their parameters in f first). The result is the
/// best point the objective saw — so a run ending in NLopt's roundoff_limited (or maxeval,
/// or any other stop) keeps its x and f.
struct LocalRunResult {
  CameraPose best;
  double value = 0.0;  ///< guarded f_e at best
  std::int64_t evaluations = 0;
  int nloptResult = 0;     ///< nlopt_result code
  std::string stopReason;  ///< its name ("roundoff_limited", ...)
};
LocalRunResult runLocalSearch(EvaluationFunction& f, const CameraPose& start,
                              const NbvParameters& parameters,
                              const std::array<bool, 6>& freeVariables = {true, true, true, true,
                                                                          true, true},
                              std::vector<double>* history = nullptr);

/// Installs `parameters` in an evaluation function for a scope, restoring its own after, and
/// holds the function's UseGuard exclusively meanwhile: another thread calling it (or
/// searching with it) during the scope gets std::logic_error instead of mixing parameters.
class ScopedParameters {
 public:
  ScopedParameters(EvaluationFunction& f, const NbvParameters& parameters)
      : busy_(f.useGuard()), f_(f), saved_(f.parameters()) {
    f_.setParameters(parameters);
  }
  ~ScopedParameters() { f_.setParameters(saved_); }
  ScopedParameters(const ScopedParameters&) = delete;
  ScopedParameters& operator=(const ScopedParameters&) = delete;

 private:
  UseGuard::Exclusive busy_;
  EvaluationFunction& f_;
  NbvParameters saved_;
};

/// Whether two poses agree within the search's tolerances (positions per axis, wrapped angles).
bool posesAgree(const CameraPose& a, const CameraPose& b, const NbvParameters& parameters);

}  // namespace hnbv
