#include "humanoid_nbv/nbv/search.h"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <random>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"

namespace hnbv {

namespace {

using Clock = SteadyClock;

nlopt_algorithm algorithmOf(NbvMethod method) {
  switch (method) {
    case NbvMethod::NEWUOA:
      return NLOPT_LN_NEWUOA;
    case NbvMethod::BOBYQA:
      return NLOPT_LN_BOBYQA;
    case NbvMethod::COBYLA:
      return NLOPT_LN_COBYLA;
    case NbvMethod::NelderMead:
      return NLOPT_LN_NELDERMEAD;
    case NbvMethod::Sbplx:
      return NLOPT_LN_SBPLX;
    case NbvMethod::RandomSampling:
      break;
  }
  throw std::invalid_argument("random sampling is not a local NLopt method");
}

std::string resultName(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS:
      return "success";
    case NLOPT_STOPVAL_REACHED:
      return "stopval_reached";
    case NLOPT_FTOL_REACHED:
      return "ftol_reached";
    case NLOPT_XTOL_REACHED:
      return "xtol_reached";
    case NLOPT_MAXEVAL_REACHED:
      return "maxeval_reached";
    case NLOPT_MAXTIME_REACHED:
      return "maxtime_reached";
    case NLOPT_FAILURE:
      return "failure";
    case NLOPT_INVALID_ARGS:
      return "invalid_args";
    case NLOPT_OUT_OF_MEMORY:
      return "out_of_memory";
    case NLOPT_ROUNDOFF_LIMITED:
      return "roundoff_limited";
    case NLOPT_FORCED_STOP:
      return "forced_stop";
    default:
      return concat("nlopt_result ", static_cast<int>(r));
  }
}

/// The objective NLopt sees: scaled free variables → guarded f_e. Tracks the best point seen
/// (what the run returns, whatever NLopt's own return code), never lets an exception cross
/// NLopt's C code (it is stored, NLopt is force-stopped, and the exception rethrown after).
struct Objective {
  EvaluationFunction* f = nullptr;
  Vector6d origin;             // pose vector at u = 0
  Vector6d scale;              // per variable: m or rad per scaled unit
  std::vector<int> freeIndex;  // which of the 6 pose variables u[k] drives
  nlopt_opt opt = nullptr;
  std::vector<double>* history = nullptr;
  double historyBest = std::numeric_limits<double>::infinity();
  Vector6d bestPose;
  double bestValue = std::numeric_limits<double>::infinity();
  std::int64_t evaluations = 0;
  std::exception_ptr error;

  Vector6d poseOf(const double* u) const {
    Vector6d v = origin;
    for (std::size_t k = 0; k < freeIndex.size(); ++k)
      v[freeIndex[k]] += scale[freeIndex[k]] * u[k];
    return v;
  }

  double operator()(const double* u) {
    if (error) return EvaluationFunction::kMaxValue;
    double value = EvaluationFunction::kMaxValue;
    try {
      const Vector6d v = poseOf(u);
      value = f->value(v);  // guarded: finite, ≤ kMaxValue, NaN-proof
      ++evaluations;
      if (value < bestValue || !std::isfinite(bestValue)) {
        bestValue = value;
        bestPose = v;
      }
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(opt);
    }
    if (history) {
      historyBest = std::min(historyBest, value);
      history->push_back(historyBest);
    }
    return value;
  }

  static double call(unsigned n, const double* u, double* grad, void* data) {
    (void)n;
    (void)grad;  // derivative-free methods only: grad is always null
    return (*static_cast<Objective*>(data))(u);
  }
};

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

Vector6d scalesOf(const NbvParameters& p) {
  Vector6d s;
  s << p.positionScale, p.positionScale, p.positionScale, p.angleScale, p.angleScale, p.angleScale;
  return s;
}

}  // namespace

bool posesAgree(const CameraPose& a, const CameraPose& b, const NbvParameters& p) {
  const Eigen::Vector3d dp = (a.position() - b.position()).cwiseAbs();
  if (dp.maxCoeff() > p.positionAgreement) return false;
  for (int i = 0; i < 3; ++i)
    if (std::abs(wrapAngle(a.angles()[i] - b.angles()[i])) > p.angleAgreement) return false;
  return true;
}

std::vector<CameraPose> startingPoses(const CameraPose& current, const NbvParameters& p) {
  p.validate();
  const double c = std::cos(current.yaw()), s = std::sin(current.yaw());
  std::vector<CameraPose> out;
  for (const Vector6d& o : p.startOffsets) {
    const Eigen::Vector3d position =
        current.position() + Eigen::Vector3d(c * o[0] - s * o[1], s * o[0] + c * o[1], o[2]);
    out.emplace_back(position, current.angles() + o.tail<3>());
  }
  return out;
}

LocalRunResult runLocalSearch(EvaluationFunction& f, const CameraPose& start,
                              const NbvParameters& p, const std::array<bool, 6>& freeVariables,
                              std::vector<double>* history) {
  p.validate();
  const UseGuard::Exclusive busy(f.useGuard());  // one local run at a time on f
  Objective obj;
  obj.f = &f;
  obj.origin = start.vector();
  obj.scale = scalesOf(p);
  obj.history = history;
  if (history && !history->empty()) obj.historyBest = history->back();
  for (int i = 0; i < 6; ++i)
    if (freeVariables[i]) obj.freeIndex.push_back(i);
  const unsigned n = static_cast<unsigned>(obj.freeIndex.size());
  requireArg(n >= 2, "a local search needs at least 2 free variables (NEWUOA's n ≥ 2), got ", n);

  std::unique_ptr<nlopt_opt_s, OptDeleter> opt(nlopt_create(algorithmOf(p.method), n));
  if (!opt) throw std::runtime_error("nlopt_create failed");
  obj.opt = opt.get();
  nlopt_set_min_objective(opt.get(), &Objective::call, &obj);
  if (p.method == NbvMethod::BOBYQA && !p.bobyqaBounds) {
    // BOBYQA is a bound-constrained method: give it bounds far outside any useful pose
    // (±1e4 scaled units) so that it behaves as the unconstrained trust-region method.
    nlopt_set_lower_bounds1(opt.get(), -1e4);
    nlopt_set_upper_bounds1(opt.get(), 1e4);
    nlopt_set_initial_step1(opt.get(), p.initialRadius);
  } else if (p.method == NbvMethod::BOBYQA) {
    // bobyqa_bounds (issue 20, opt-in): the box of eq. 1, 3 and 4 on the height,
    // roll and pitch ([z_min, z_max], [roll_min, roll_max], [pitch_min, pitch_max]), x, y and
    // yaw free (±1e4 scaled units). The run starts at the start clamped into the box, and each
    // bounded variable's initial step is at most half its box (BOBYQA needs 2·step ≤ width).
    const double inf = std::numeric_limits<double>::infinity();
    const double lo[6] = {-inf, -inf, p.zMin, p.rollMin, p.pitchMin, -inf};
    const double hi[6] = {inf, inf, p.zMax, p.rollMax, p.pitchMax, inf};
    std::vector<double> lower(n, -1e4), upper(n, 1e4), step(n, p.initialRadius);
    for (unsigned k = 0; k < n; ++k) {
      const int i = obj.freeIndex[k];
      if (!std::isfinite(lo[i])) continue;
      obj.origin[i] = std::clamp(obj.origin[i], lo[i], hi[i]);
      lower[k] = (lo[i] - obj.origin[i]) / obj.scale[i];
      upper[k] = (hi[i] - obj.origin[i]) / obj.scale[i];
      if (upper[k] - lower[k] < 2e-6) {  // a range of one value (z_min = z_max): pinned there
        lower[k] -= 1e-6;
        upper[k] += 1e-6;
      }
      step[k] = std::min(p.initialRadius, 0.5 * (upper[k] - lower[k]));
    }
    nlopt_set_lower_bounds(opt.get(), lower.data());
    nlopt_set_upper_bounds(opt.get(), upper.data());
    nlopt_set_initial_step(opt.get(), step.data());
  } else {
    nlopt_set_initial_step1(opt.get(), p.initialRadius);
  }
  nlopt_set_xtol_abs1(opt.get(), p.finalRadius);  // absolute: the start is often near 0
  nlopt_set_xtol_rel(opt.get(), 0.0);
  nlopt_set_ftol_rel(opt.get(), 0.0);
  nlopt_set_ftol_abs(opt.get(), p.functionTolerance);
  nlopt_set_maxeval(opt.get(), p.maxEvaluationsPerRun);

  std::vector<double> u(n, 0.0);
  double fu = 0.0;
  const nlopt_result r = nlopt_optimize(opt.get(), u.data(), &fu);
  if (obj.error) std::rethrow_exception(obj.error);

  LocalRunResult out;
  out.evaluations = obj.evaluations;
  out.nloptResult = static_cast<int>(r);
  out.stopReason = resultName(r);
  if (obj.evaluations == 0) {  // NLopt refused to start (invalid args): report the start
    out.best = start;
    out.value = f(start);
    out.evaluations = 1;
  } else {
    // The best point seen, not NLopt's (u, fu): identical on success, and still right after
    // roundoff_limited, maxeval_reached or a forced stop.
    out.best = CameraPose::fromVector(obj.bestPose);
    out.value = obj.bestValue;
  }
  return out;
}

namespace {

NbvSearchResult randomSearch(EvaluationFunction& f, const CameraPose& current,
                             const NbvParameters& p, const SearchProgressCallback& progress,
                             Clock::time_point t0) {
  NbvSearchResult result;
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double r = p.randomPositionRadius;
  StartResult sr;
  sr.start = current;
  sr.value = std::numeric_limits<double>::infinity();
  CameraPose best = current;
  double bestValue = std::numeric_limits<double>::infinity();
  for (int k = 0; k < p.randomSamples; ++k) {
    CameraPose pose = current;
    if (k > 0) {  // sample 0 is the current pose itself
      const Eigen::Vector3d position(current.position().x() + r * (2 * unit(rng) - 1),
                                     current.position().y() + r * (2 * unit(rng) - 1),
                                     p.zMin + (p.zMax - p.zMin) * unit(rng));
      const Eigen::Vector3d angles(p.rollMin + (p.rollMax - p.rollMin) * unit(rng),
                                   p.pitchMin + (p.pitchMax - p.pitchMin) * unit(rng),
                                   -kPi + 2 * kPi * unit(rng));
      pose = CameraPose(position, angles);
    }
    const double v = f(pose);
    if (v < bestValue) {
      bestValue = v;
      best = pose;
    }
    result.history.push_back(bestValue);
    if (progress && (k + 1) % 256 == 0)
      progress({0, 1, 0, k + 1, bestValue, best, secondsSince(t0)});
  }
  sr.best = best;
  sr.bestWrapped = best.wrapped();
  sr.value = bestValue;
  sr.runs = 1;
  sr.evaluations = p.randomSamples;
  sr.converged = false;
  sr.stopReason = "budget_spent";
  sr.seconds = secondsSince(t0);
  result.starts.push_back(sr);
  result.stopReason = concat("random sampling: ", p.randomSamples, " samples (seed ", p.seed, ")");
  return result;
}

}  // namespace

NbvSearchResult searchNextBestView(EvaluationFunction& f, const CameraPose& current,
                                   const SearchProgressCallback& progress) {
  const NbvParameters p = f.parameters();
  return searchNextBestView(f, current, p, progress);
}

StartResult searchFromStart(EvaluationFunction& f, const CameraPose& start, const NbvParameters& p,
                            std::vector<double>* history, const StartRunCallback& afterRun) {
  const auto ts = Clock::now();
  StartResult sr;
  sr.start = start;
  sr.value = std::numeric_limits<double>::infinity();
  CameraPose from = start;
  for (int run = 0; run <= p.maxRestarts; ++run) {
    const LocalRunResult lr =
        runLocalSearch(f, from, p, {true, true, true, true, true, true}, history);
    sr.runs = run + 1;
    sr.evaluations += lr.evaluations;
    sr.stopReason = lr.stopReason;
    const bool agree = run > 0 && posesAgree(lr.best, from, p);
    if (lr.value <= sr.value) {
      sr.value = lr.value;
      sr.best = lr.best;
    }
    if (afterRun) afterRun(run, sr);
    if (agree) {
      sr.converged = true;
      break;
    }
    from = lr.best;  // restart from the optimum just found (§II-E)
  }
  sr.bestWrapped = sr.best.wrapped();  // sr.best stays the pose the loop restarted from
  sr.seconds = secondsSince(ts);
  return sr;
}

void finishSearch(EvaluationFunction& f, const NbvParameters& p, NbvSearchResult& result) {
  // The winner: the first start of the lowest value (start order decides ties), so the result
  // depends only on the starts' own results, however they were computed (nbv/parallel_starts.h).
  std::size_t winner = 0;
  for (std::size_t s = 1; s < result.starts.size(); ++s)
    if (result.starts[s].value < result.starts[winner].value) winner = s;
  if (p.method != NbvMethod::RandomSampling) {
    const StartResult& w = result.starts[winner];
    result.stopReason =
        concat(toString(p.method), ": best of ", result.starts.size(), " starts is start ", winner,
               w.converged ? concat(", two successive runs agreed after ", w.runs, " runs")
                           : concat(", max_restarts reached (", w.runs, " runs)"),
               "; its last run stopped on ", w.stopReason);
  }
  // The winner's breakdown (one more evaluation, so that every term is reported exactly).
  result.best = result.starts[winner].bestWrapped;
  result.breakdown = f.evaluate(result.best);
}

NbvSearchResult searchNextBestView(EvaluationFunction& f, const CameraPose& current,
                                   const NbvParameters& p, const SearchProgressCallback& progress) {
  p.validate();
  const ScopedParameters scoped(f, p);
  const auto t0 = Clock::now();
  const std::int64_t evaluations0 = f.evaluations();
  const std::int64_t nonFinite0 = f.nonFiniteEvaluations();
  NbvSearchResult result;
  if (p.method == NbvMethod::RandomSampling) {
    result = randomSearch(f, current, p, progress, t0);
  } else {
    const std::vector<CameraPose> starts = startingPoses(current, p);
    double bestValue = std::numeric_limits<double>::infinity();
    CameraPose best = current;
    for (std::size_t s = 0; s < starts.size(); ++s) {
      result.starts.push_back(
          searchFromStart(f, starts[s], p, &result.history, [&](int run, const StartResult& sr) {
            if (sr.value < bestValue) {
              bestValue = sr.value;
              best = sr.best;
            }
            if (progress)
              progress({static_cast<int>(s), static_cast<int>(starts.size()), run,
                        f.evaluations() - evaluations0, bestValue, best.wrapped(),
                        secondsSince(t0)});
          }));
    }
  }
  finishSearch(f, p, result);
  result.evaluations = f.evaluations() - evaluations0;
  result.nonFiniteEvaluations = f.nonFiniteEvaluations() - nonFinite0;
  result.seconds = secondsSince(t0);
  return result;
}

}  // namespace hnbv
