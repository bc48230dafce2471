#pragma once
// The starts of one NBV search run elsewhere — in worker processes, each with its own GL
// context (issue 20; docs/thread_model.md) — and combined here exactly as the one-process search
// combines them. Each start's restart loop (searchFromStart) depends only on the planning
// problem and its own starting pose, so an executor may run the starts in any order, on any
// number of workers; combineStarts takes them in start order with the one-process tie rule
// (first start of the lowest value wins). Hence planWithExecutor gives the same best pose, bit
// for bit, as NbvPlanner::plan, for every worker count (tests/python/test_pool.py).
//
//   class MyExecutor : public StartExecutor { ... };     // e.g. humanoid_nbv.pool.PlanningPool
//   NbvSearchResult r = planWithExecutor(planner, executor, currentPose);
#include <cstdint>
#include <functional>
#include <vector>

#include "humanoid_nbv/nbv/planner.h"
#include "humanoid_nbv/nbv/search.h"

namespace hnbv {

/// What one start contributes to a search: its result, the best-so-far f_e after each of its
/// evaluations (starting from +inf: combineStarts continues it from the previous starts'
/// best), and how many of its evaluations were non-finite (replaced by kMaxValue).
struct StartOutcome {
  StartResult result;
  std::vector<double> history;
  std::int64_t nonFiniteEvaluations = 0;
};

/// Runs one start of `planner`'s problem: searchFromStart on the planner's evaluation function
/// with `parameters` installed for the call (the parameters of the whole search:
/// planner.parametersAt(current)). What a worker computes; a NLopt method only.
StartOutcome runStart(NbvPlanner& planner, const NbvParameters& parameters,
                      const CameraPose& start);

/// Runs the starts of one search. Implementations: SerialStartExecutor (this process, in
/// order) and the Python worker pool (humanoid_nbv.pool.PlanningPool).
class StartExecutor {
 public:
  /// Called once per finished start, in completion order (for progress reports).
  using StartDone = std::function<void(int index, const StartOutcome& outcome)>;
  virtual ~StartExecutor() = default;
  /// runStart(planner', parameters, starts[i]) for every i, on a planner' equal to `planner`
  /// (same snapshot, landmarks, forbidden poses, parameters, backend, intrinsics, render); the
  /// outcomes in start order (one per start). Errors are exceptions, never a partial result.
  virtual std::vector<StartOutcome> runStarts(const NbvPlanner& planner,
                                              const NbvParameters& parameters,
                                              const std::vector<CameraPose>& starts,
                                              const StartDone& done) = 0;
};

/// The reference executor: every start in this process, in order, on the planner itself.
class SerialStartExecutor : public StartExecutor {
 public:
  std::vector<StartOutcome> runStarts(const NbvPlanner& planner, const NbvParameters& parameters,
                                      const std::vector<CameraPose>& starts,
                                      const StartDone& done) override;
};

/// The search's result from its starts' outcomes (in start order): history continued across
/// the starts, evaluations and non-finite counts summed, the winner and its breakdown as
/// finishSearch (one evaluation of f with `parameters` installed). `seconds`: the search's wall
/// time so far (the breakdown's is added).
NbvSearchResult combineStarts(EvaluationFunction& f, const NbvParameters& parameters,
                              std::vector<StartOutcome> outcomes, double seconds = 0.0);

/// NbvPlanner::plan(current) with its starts run by `executor`: the same result (best pose,
/// breakdown, starts, evaluations, history) for every executor; the progress callback is called
/// once per finished start. Random sampling is not split into starts: it runs in this process.
NbvSearchResult planWithExecutor(NbvPlanner& planner, StartExecutor& executor,
                                 const CameraPose& current,
                                 const SearchProgressCallback& progress = {});

}  // namespace hnbv
