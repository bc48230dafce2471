#include "humanoid_nbv/nbv/parallel_starts.h"

#include <limits>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"

namespace hnbv {

StartOutcome runStart(NbvPlanner& planner, const NbvParameters& parameters,
                      const CameraPose& start) {
  parameters.validate();
  requireArg(parameters.method != NbvMethod::RandomSampling,
             "runStart: random sampling has no starts (it runs as one search)");
  EvaluationFunction& f = planner.evaluationFunction();
  const ScopedParameters scoped(f, parameters);
  const std::int64_t nonFinite0 = f.nonFiniteEvaluations();
  StartOutcome out;
  out.result = searchFromStart(f, start, parameters, &out.history);
  out.nonFiniteEvaluations = f.nonFiniteEvaluations() - nonFinite0;
  return out;
}

std::vector<StartOutcome> SerialStartExecutor::runStarts(const NbvPlanner& planner,
                                                         const NbvParameters& parameters,
                                                         const std::vector<CameraPose>& starts,
                                                         const StartDone& done) {
  // The planner is the caller's, const for the interface: its evaluation function is what runs.
  NbvPlanner& p = const_cast<NbvPlanner&>(planner);
  std::vector<StartOutcome> out;
  out.reserve(starts.size());
  for (std::size_t i = 0; i < starts.size(); ++i) {
    out.push_back(runStart(p, parameters, starts[i]));
    if (done) done(static_cast<int>(i), out.back());
  }
  return out;
}

NbvSearchResult combineStarts(EvaluationFunction& f, const NbvParameters& parameters,
                              std::vector<StartOutcome> outcomes, double seconds) {
  parameters.validate();
  requireArg(!outcomes.empty(), "combineStarts: no start outcomes");
  const auto t0 = SteadyClock::now();
  NbvSearchResult result;
  double best = std::numeric_limits<double>::infinity();
  for (StartOutcome& o : outcomes) {
    // Each start's history is its own best-so-far from +inf; the search's continues from the
    // previous starts' best: min(best, h) for each entry, exactly the one-process history.
    for (double h : o.history) result.history.push_back(std::min(best, h));
    if (!result.history.empty()) best = result.history.back();
    result.evaluations += o.result.evaluations;
    result.nonFiniteEvaluations += o.nonFiniteEvaluations;
    result.starts.push_back(std::move(o.result));
  }
  const ScopedParameters scoped(f, parameters);
  const std::int64_t evaluations0 = f.evaluations();
  const std::int64_t nonFinite0 = f.nonFiniteEvaluations();
  finishSearch(f, parameters, result);
  result.evaluations += f.evaluations() - evaluations0;
  result.nonFiniteEvaluations += f.nonFiniteEvaluations() - nonFinite0;
  result.seconds = seconds + secondsSince(t0);
  return result;
}

NbvSearchResult planWithExecutor(NbvPlanner& planner, StartExecutor& executor,
                                 const CameraPose& current,
                                 const SearchProgressCallback& progress) {
  const NbvParameters parameters = planner.parametersAt(current);
  parameters.validate();
  if (parameters.method == NbvMethod::RandomSampling) return planner.plan(current, progress);
  const auto t0 = SteadyClock::now();
  const std::vector<CameraPose> starts = startingPoses(current, parameters);
  const int n = static_cast<int>(starts.size());
  std::int64_t evaluations = 0;
  double bestValue = std::numeric_limits<double>::infinity();
  CameraPose best = current;
  StartExecutor::StartDone done;
  if (progress)
    done = [&](int index, const StartOutcome& o) {
      evaluations += o.result.evaluations;
      if (o.result.value < bestValue) {
        bestValue = o.result.value;
        best = o.result.bestWrapped;
      }
      progress({index, n, o.result.runs - 1, evaluations, bestValue, best, secondsSince(t0)});
    };
  std::vector<StartOutcome> outcomes = executor.runStarts(planner, parameters, starts, done);
  if (static_cast<int>(outcomes.size()) != n)
    throw std::runtime_error(
        concat("start executor returned ", outcomes.size(), " outcomes for ", n, " starts"));
  return combineStarts(planner.evaluationFunction(), parameters, std::move(outcomes),
                       secondsSince(t0));
}

}  // namespace hnbv
