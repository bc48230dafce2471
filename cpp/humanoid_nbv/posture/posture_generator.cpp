#include "humanoid_nbv/posture/posture_generator.h"

#include <IpIpoptApplication.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"
#include "humanoid_nbv/robot/geometry.h"

namespace hnbv {

namespace {

/// Ipopt's linear solver here is sequential MUMPS (libdmumps_seq), whose Fortran module state
/// is shared by the whole process: two solves at once in two threads crash (seen in
/// dmumps_load_mem_update). The whole life of an IpoptApplication — creation, options,
/// Initialize, OptimizeTNLP and destruction, which frees MUMPS' instance (DMUMPS job −2) —
/// happens under this lock: holding it for the solve alone let one thread's destruction run
/// during another's solve (MUMPS "Instance Error 1 in DMUMPS_F77" and MPI_ABORT, or a heap
/// abort, in 15 of 38 four-thread runs; issue 18 C1). run() holds it for the whole solve, so
/// concurrent callers are serialised and each gets the answer it would get alone.
std::mutex& ipoptSolveMutex() {
  static std::mutex m;
  return m;
}

using Clock = SteadyClock;
constexpr double kIpoptInf = 1e20;

double toIpopt(double v) { return std::isfinite(v) ? v : (v > 0 ? kIpoptInf : -kIpoptInf); }

}  // namespace

/// Adapter from PostureProblem to Ipopt's TNLP (API common to Ipopt 3.11 and 3.14).
class PostureTnlp : public Ipopt::TNLP {
 public:
  PostureTnlp(const PostureProblem& problem, Eigen::VectorXd start, double timeLimit)
      : problem_(problem),
        start_(std::move(start)),
        deadline_(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(timeLimit))) {
    for (const auto& row : problem_.rowSupport()) nnz_ += static_cast<int>(row.size());
    x_ = start_;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnzJac, Ipopt::Index& nnzHess,
                    IndexStyleEnum& style) override {
    n = problem_.numVariables();
    m = problem_.numConstraints();
    nnzJac = nnz_;
    nnzHess = useObjectiveHessian_ ? n : 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* xl, Ipopt::Number* xu, Ipopt::Index m,
                       Ipopt::Number* gl, Ipopt::Number* gu) override {
    for (int i = 0; i < n; ++i) {
      xl[i] = toIpopt(problem_.variableLower()[i]);
      xu[i] = toIpopt(problem_.variableUpper()[i]);
    }
    for (int i = 0; i < m; ++i) {
      gl[i] = toIpopt(problem_.constraintLower()[i]);
      gu[i] = toIpopt(problem_.constraintUpper()[i]);
    }
    return true;
  }

  bool get_starting_point(Ipopt::Index n, bool initX, Ipopt::Number* x, bool initZ, Ipopt::Number*,
                          Ipopt::Number*, Ipopt::Index, bool initLambda, Ipopt::Number*) override {
    if (initZ || initLambda) return false;
    // Start inside the variable bounds (Ipopt pushes it further in anyway).
    for (int i = 0; i < n; ++i)
      x[i] = std::clamp(start_[i], problem_.variableLower()[i], problem_.variableUpper()[i]);
    return initX;
  }

  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = problem_.objective(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(f);
  }

  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* grad) override {
    Eigen::Map<Eigen::VectorXd>(grad, n) =
        problem_.objectiveGradient(Eigen::Map<const Eigen::VectorXd>(x, n));
    return true;
  }

  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index m,
              Ipopt::Number* g) override {
    if (!update(n, x, false)) return false;
    Eigen::Map<Eigen::VectorXd>(g, m) = g_;
    return true;
  }

  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index,
                  Ipopt::Index* rows, Ipopt::Index* cols, Ipopt::Number* values) override {
    const auto& support = problem_.rowSupport();
    if (values == nullptr) {
      int k = 0;
      for (std::size_t r = 0; r < support.size(); ++r)
        for (int c : support[r]) rows[k] = static_cast<int>(r), cols[k] = c, ++k;
      return true;
    }
    if (!update(n, x, true)) return false;
    int k = 0;
    for (std::size_t r = 0; r < support.size(); ++r)
      for (int c : support[r]) values[k++] = jac_(static_cast<Eigen::Index>(r), c);
    return true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index iter, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (Clock::now() > deadline_) {
      wallTimeout_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index,
                         const Ipopt::Number*, const Ipopt::Number*, Ipopt::Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    Eigen::Map<const Eigen::VectorXd> xs(x, n);
    if (xs.allFinite()) x_ = xs;
    objective_ = obj;
  }

  /// Diagonal Hessian of the objective alone (constraint curvature ignored), with a small
  /// regularisation on the variables the objective does not touch.
  bool eval_h(Ipopt::Index n, const Ipopt::Number*, bool, Ipopt::Number objFactor, Ipopt::Index,
              const Ipopt::Number*, bool, Ipopt::Index, Ipopt::Index* rows, Ipopt::Index* cols,
              Ipopt::Number* values) override {
    if (!useObjectiveHessian_) return false;
    if (values == nullptr) {
      for (int i = 0; i < n; ++i) rows[i] = cols[i] = i;
      return true;
    }
    const int nq = problem_.model().nq();
    for (int i = 0; i < n; ++i) {
      double h = i >= 6 && i < nq ? 1.0 : (i == 3 || i == 4 ? problem_.options().tiltWeight : 0.0);
      values[i] = objFactor * h + hessianRegularisation_;
    }
    return true;
  }
  bool useObjectiveHessian_ = false;
  double hessianRegularisation_ = 0.1;

  const Eigen::VectorXd& solution() const { return x_; }
  int iterations() const { return iterations_; }
  bool wallTimeout() const { return wallTimeout_; }
  double objectiveValue() const { return objective_; }

 private:
  /// g (and, when `withJacobian`, its Jacobian) at x, cached for the last x. Ipopt asks for
  /// g at every line-search trial point (about 3 per iteration) and for the Jacobian only at
  /// accepted ones, so g alone is evaluated first (g does not depend on whether the Jacobian
  /// is computed beside it).
  bool update(int n, const Ipopt::Number* x, bool withJacobian) {
    Eigen::Map<const Eigen::VectorXd> xv(x, n);
    if (haveCache_ && cachedX_.size() == n && cachedX_ == xv && (haveJac_ || !withJacobian))
      return cacheOk_;
    cachedX_ = xv;
    haveCache_ = true;
    haveJac_ = withJacobian;
    cacheOk_ = xv.allFinite();
    if (cacheOk_) {
      problem_.evaluate(cachedX_, g_, withJacobian ? &jac_ : nullptr);
      cacheOk_ = g_.allFinite() && (!withJacobian || jac_.allFinite());
    }
    return cacheOk_;
  }

  const PostureProblem& problem_;
  Eigen::VectorXd start_, x_, cachedX_, g_;
  Eigen::MatrixXd jac_;
  bool haveCache_ = false, haveJac_ = false, cacheOk_ = false, wallTimeout_ = false;
  int nnz_ = 0, iterations_ = 0;
  double objective_ = 0.0;
  Clock::time_point deadline_;
};

namespace {

/// Distance from a segment to a box: the point-to-box distance is convex along the segment, so
/// a golden-section search finds its minimum (to ~1e-9 of the parameter).
double segmentBoxDistance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& a,
                          const Eigen::Vector3d& b) {
  auto f = [&](double t) { return boxSignedDistance(box, a + t * (b - a)); };
  double lo = 0.0, hi = 1.0;
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 60; ++it) {
    if (f1 < f2) {
      hi = x2, x2 = x1, f2 = f1, x1 = hi - phi * (hi - lo), f1 = f(x1);
    } else {
      lo = x1, x1 = x2, f1 = f2, x2 = lo + phi * (hi - lo), f2 = f(x2);
    }
  }
  return std::min({f(0.0), f(1.0), f1, f2});
}

/// Signed distance of a 2-D point inside the convex hull of `points` (positive inside).
double insideHullDistance(std::vector<Eigen::Vector2d> pts, const Eigen::Vector2d& p) {
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // Andrew's monotone chain, counter-clockwise
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  double inside = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    inside = std::min(inside, e.x() * (p.y() - a.y()) - e.y() * (p.x() - a.x()));
  }
  return inside;
}

std::string ipoptReason(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded:
    case Ipopt::Solved_To_Acceptable_Level:
    case Ipopt::Feasible_Point_Found:
      return "converged";
    case Ipopt::Infeasible_Problem_Detected:
      return "infeasible";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "iteration limit";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "time limit";
    case Ipopt::Restoration_Failed:
      return "restoration failed";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "search direction too small";
    case Ipopt::Diverging_Iterates:
      return "diverging iterates";
    default:
      return concat("solver error: Ipopt status ", static_cast<int>(status));
  }
}

}  // namespace

std::string PostureResult::toString() const {
  std::string worst;
  double w = -1;
  for (const auto& [k, v] : residuals)
    if (v > w) w = v, worst = k;
  return concat("PostureResult(success=", success ? "True" : "False", ", reason='", reason,
                "', iterations=", iterations, ", seconds=", seconds,
                ", camera=", achievedCamera.toString(),
                worst.empty() ? "" : concat(", worst_residual=", worst, ":", w), ")");
}

PostureGenerator::PostureGenerator(const RobotModel& model, const PostureOptions& options)
    : model_(model), options_(options) {
  options_.validate();
  requireArg(model_.nq() > 6, "PostureGenerator: the robot has no movable joint");
  // Upper bound of the camera height over a sole on z = 0: sum of the offsets along the tree
  // path sole → common ancestor → camera (the sole frame's own height included).
  const RobotState ref = model_.state(model_.halfSitting());
  auto chain = [&](int frame) {
    std::vector<int> c;
    for (int f = frame; f >= 0; f = model_.parentFrame(f)) c.push_back(f);
    return c;
  };
  maxCameraHeight_ = std::numeric_limits<double>::infinity();
  for (int sole : {model_.leftSoleFrame(), model_.rightSoleFrame()}) {
    const auto a = chain(sole), b = chain(model_.cameraFrame());
    double sum = 0.0;
    auto add = [&](const std::vector<int>& c, const std::vector<int>& other) {
      for (int f : c) {
        if (std::find(other.begin(), other.end(), f) != other.end()) break;
        const int p = model_.parentFrame(f);
        if (p >= 0) sum += (ref.linkPoses[p].inverse() * ref.linkPoses[f]).translation().norm();
      }
    };
    add(a, b);
    add(b, a);
    maxCameraHeight_ = std::min(maxCameraHeight_, sum);
  }
}

void PostureGenerator::setObstacles(std::vector<ObstacleBox> obstacles) {
  const UseGuard::Exclusive busy(use_);
  for (const ObstacleBox& o : obstacles)
    requireArg(o.box.min().allFinite() && o.box.max().allFinite() &&
                   (o.box.max().array() >= o.box.min().array()).all(),
               "obstacle box '", o.name, "' is empty or not finite");
  obstacles_ = std::move(obstacles);
}

void PostureGenerator::setDistanceField(std::shared_ptr<const DistanceField> field) {
  const UseGuard::Exclusive busy(use_);
  field_ = std::move(field);
}

void PostureGenerator::setOptions(const PostureOptions& options) {
  options.validate();
  const UseGuard::Exclusive busy(use_);
  options_ = options;
}

PostureProblem PostureGenerator::problem(const CameraPose& target) const {
  return PostureProblem(model_, options_, target, obstacles_, field_);
}

PostureResult PostureGenerator::solve(const CameraPose& target) const {
  return run(target, nullptr);
}

PostureResult PostureGenerator::solve(const CameraPose& target,
                                      const Eigen::VectorXd& start) const {
  model_.checkConfiguration(start);
  return run(target, &start);
}

void PostureGenerator::configure(Ipopt::IpoptApplication& app, PostureTnlp& tnlp) const {
  auto opts = app.Options();
  opts->SetIntegerValue("print_level", 0);
  opts->SetStringValue("sb", "yes");
  if (options_.hessian == PostureOptions::Hessian::Objective) {
    tnlp.useObjectiveHessian_ = true;
    opts->SetStringValue("hessian_approximation", "exact");
  } else {
    opts->SetStringValue("hessian_approximation", "limited-memory");
    opts->SetIntegerValue("limited_memory_max_history", 3);
  }
  // The presolved start is close to feasible: a small, monotone barrier parameter keeps Ipopt
  // near it. Optimality (the distance to the reference) is only a preference, so its
  // tolerances are loose; feasibility is held to constraintTolerance.
  opts->SetStringValue("mu_strategy", "monotone");
  opts->SetNumericValue("mu_init", 1e-4);
  opts->SetIntegerValue("max_iter", options_.maxIterations);
  // No max_cpu_time: Ipopt 3.11 measures it as the CPU time of the whole process, so other
  // threads' work (a search, another solve's presolve) ends a solve early and makes its answer
  // depend on what else runs. The time limit is the TNLP's wall clock (intermediate_callback),
  // counted from when the solve holds the Ipopt lock.
  opts->SetNumericValue("tol", options_.solverTolerance);
  opts->SetNumericValue("compl_inf_tol", 1e-3);
  opts->SetNumericValue("constr_viol_tol", options_.constraintTolerance);
  opts->SetNumericValue("acceptable_tol", 1e-1);
  opts->SetNumericValue("acceptable_constr_viol_tol", options_.constraintTolerance);
  opts->SetIntegerValue("acceptable_iter", 5);
  if (const char* debugFile = std::getenv("HNBV_IPOPT_OUTPUT_FILE")) {
    // Debugging aid: Ipopt's full log and timing statistics into a file (never stdout).
    opts->SetStringValue("output_file", debugFile);
    opts->SetIntegerValue("file_print_level", 5);
    opts->SetStringValue("print_timing_statistics", "yes");
  }
}

PostureResult PostureGenerator::run(const CameraPose& target, const Eigen::VectorXd* start) const {
  const UseGuard::Shared reading(use_);  // no setter meanwhile
  // The whole solve is serialised, and its time budget starts once it holds the lock: a solve
  // that waited for another thread's would otherwise spend its 0.4 s waiting and fail on the
  // time limit (4 threads: 16 of 144 answers differed from the sequential ones). Ipopt's
  // max_cpu_time, the process's CPU time, is not used at all (configure()).
  std::lock_guard<std::mutex> lock(ipoptSolveMutex());
  const auto t0 = Clock::now();
  requireArg(target.vector().allFinite(), "target camera pose must be finite");
  PostureResult result;
  // x = (q, λ), λ uniform (PostureProblem::pointFromConfiguration).
  Eigen::VectorXd x0(model_.nq() + 8);
  x0.head(model_.nq()) = start ? *start : PostureProblem::startConfiguration(model_, target);
  x0.tail<8>().setConstant(1.0 / 8.0);
  result.q = x0.head(model_.nq());
  auto finish = [&](PostureResult& r) {
    r.achievedCamera = CameraPose::fromMatrix(model_.framePose(r.q, model_.cameraFrame()).matrix());
    r.residuals = residuals(target, r.q);
    r.seconds = secondsSince(t0);
    return r;
  };

  // Pre-checks: targets that no posture can reach fail at once.
  if (target.position().z() > maxCameraHeight_) {
    result.reason = "out of reach";
    return finish(result);
  }
  for (const ObstacleBox& o : obstacles_) {
    if (boxSignedDistance(o.box, target.position()) < 0.0) {
      result.reason = "camera inside an obstacle";
      return finish(result);
    }
  }
  if (field_ && !field_->empty() && field_->distance(target.position()) <= 0.0) {
    result.reason = "camera inside an obstacle";
    return finish(result);
  }

  x0.head(model_.nq()) = presolve(target, x0.head(model_.nq()));

  // Active-set passes: collision rows for the items near the start (and near each earlier
  // pass's solution); repeat while a converged pass violates an item left out.
  std::vector<Eigen::VectorXd> activeAt{x0.head(model_.nq())};
  std::string reason;
  for (int pass = 0; pass < options_.maxActiveSetPasses; ++pass) {
    const double left = options_.timeLimit - secondsSince(t0);
    if (left <= 0) {
      reason = "time limit";
      break;
    }
    const PostureProblem problem(model_, options_, target, obstacles_, field_, activeAt);
    if (pass > 0) {  // keep the support weights of the previous solution
      const Eigen::VectorXd lambda = x0.tail<8>();
      x0 = problem.pointFromConfiguration(result.q);
      x0.tail<8>() = lambda;
    }
    Ipopt::SmartPtr<PostureTnlp> tnlp = new PostureTnlp(problem, x0, left);
    Ipopt::ApplicationReturnStatus status;
    {
      // (Under ipoptSolveMutex, taken by run().) No console journal: nothing reaches stdout (not
      // even the banner).
      Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(false);
      configure(*app, *tnlp);
      status = app->Initialize();
      if (status == Ipopt::Solve_Succeeded)
        status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
      // The application (and its MUMPS instance, and its references to the TNLP) is destroyed
      // here, still under the lock; tnlp stays alive below through our own SmartPtr.
      app = nullptr;
    }
    result.iterations += tnlp->iterations();
    result.objective = tnlp->objectiveValue();
    result.q = tnlp->solution().head(model_.nq());
    x0 = tnlp->solution();
    reason = tnlp->wallTimeout() ? "time limit" : ipoptReason(status);
    if (reason != "converged") break;
    const auto r = residuals(target, result.q);
    if (feasible(r)) break;
    const bool collision = r.at("self_collision") > 1e-5 || r.at("ground") > 1e-5 ||
                           r.at("obstacles") > 1e-5 || r.at("distance_field") > 1e-5;
    if (!collision) break;
    activeAt.push_back(result.q);
  }
  finish(result);
  result.success = feasible(result.residuals);
  if (reason == "converged" && !result.success) reason = "converged outside tolerance";
  result.reason = reason;
  if (result.success && reason != "converged") result.reason = concat("converged (", reason, ")");
  return result;
}

Eigen::VectorXd PostureGenerator::presolve(const CameraPose& target, const Eigen::VectorXd& q0,
                                           int maxSteps) const {
  const RobotModel& m = model_;
  const int nq = m.nq();
  const Eigen::Matrix3d rt = target.rotation();
  const Eigen::VectorXd& ref = m.halfSitting();
  Eigen::VectorXd lo = m.lowerLimits(), hi = m.upperLimits();
  lo[2] = 0.0;
  lo.segment<2>(3).setConstant(-options_.maxBaseTilt);
  hi.segment<2>(3).setConstant(options_.maxBaseTilt);
  // Regularisation towards the reference on the joints and the base tilt (the objective).
  Eigen::VectorXd w = Eigen::VectorXd::Zero(nq);
  w.tail(nq - 6).setOnes();
  w[3] = w[4] = options_.tiltWeight;
  const bool withCom = true;  // the CoM over the middle of the soles
  auto residual = [&](const Eigen::VectorXd& q, Eigen::VectorXd& r, Eigen::MatrixXd* jac) {
    const RobotState s = m.state(q);
    r.resize(withCom ? 14 : 12);
    if (jac) jac->setZero(r.size(), nq);
    const Eigen::Isometry3d& cam = s.linkPoses[m.cameraFrame()];
    r.segment<3>(0) = cam.translation() - target.position();
    Eigen::Matrix3d de;
    r.segment<3>(3) = orientationError(cam.linear(), rt, jac ? &de : nullptr);
    if (jac) {
      const auto jc = m.pointJacobian(s, m.cameraFrame(), cam.translation());
      jac->block(0, 0, 3, nq) = jc.topRows<3>();
      jac->block(3, 0, 3, nq) = de * jc.bottomRows<3>();
    }
    Eigen::Vector2d mid = Eigen::Vector2d::Zero();
    int row = 6;
    Eigen::MatrixXd midJac = Eigen::MatrixXd::Zero(2, nq);
    for (int frame : {m.leftSoleFrame(), m.rightSoleFrame()}) {
      const Eigen::Isometry3d& t = s.linkPoses[frame];
      r[row] = t.translation().z();
      r[row + 1] = t.linear()(2, 0);
      r[row + 2] = t.linear()(2, 1);
      mid += 0.5 * t.translation().head<2>();
      if (jac) {
        const auto js = m.pointJacobian(s, frame, t.translation());
        jac->row(row) = js.row(2);
        for (int k = 0; k < 2; ++k)
          jac->row(row + 1 + k) =
              t.linear().col(k).cross(Eigen::Vector3d::UnitZ()).transpose() * js.bottomRows<3>();
        midJac += 0.5 * js.topRows<2>();
      }
      row += 3;
    }
    if (withCom) {
      r.segment<2>(12) = m.centerOfMass(s).head<2>() - mid;
      if (jac) jac->block(12, 0, 2, nq) = m.centerOfMassJacobian(s).topRows<2>() - midJac;
    }
  };
  // Damped Gauss–Newton SQP on  min ½|x − q_ref|²_W  s.t.  r(x) = 0: each step minimises
  // ½|x − q_ref|²_W + ½μ|x − q|² subject to the linearised constraints r + J(x − q) = 0, a
  // 14 × 14 solve because W + μI is diagonal; μ adapts like Levenberg–Marquardt on the merit
  // ½|x − q_ref|²_W + ρ|r|. The result is projected on the bounds.
  Eigen::VectorXd wd = w.array() + 1e-3;
  auto objective = [&](const Eigen::VectorXd& x) {
    return 0.5 * (wd.array() * (x - ref).array().square()).sum();
  };
  const double rho = 100.0;
  Eigen::VectorXd q = q0.cwiseMax(lo).cwiseMin(hi), r, rNew;
  Eigen::MatrixXd jac;
  residual(q, r, &jac);
  double merit = objective(q) + rho * r.norm(), mu = 1.0;
  for (int step = 0; step < maxSteps; ++step) {
    const Eigen::VectorXd ainv = (wd.array() + mu).inverse();
    const Eigen::VectorXd base = ainv.cwiseProduct(wd.cwiseProduct(ref) + mu * q);
    const Eigen::MatrixXd s = jac * ainv.asDiagonal() * jac.transpose();
    const Eigen::VectorXd nu = s.ldlt().solve(r + jac * (base - q));
    const Eigen::VectorXd qNew =
        (base - ainv.cwiseProduct(jac.transpose() * nu)).cwiseMax(lo).cwiseMin(hi);
    residual(qNew, rNew, nullptr);
    const double meritNew = objective(qNew) + rho * rNew.norm();
    if (meritNew < merit) {
      const bool done = (qNew - q).lpNorm<Eigen::Infinity>() < 1e-7 && rNew.norm() < 1e-9;
      q = qNew;
      residual(q, r, &jac);
      merit = meritNew;
      mu = std::max(0.3 * mu, 1e-6);
      if (done) break;
    } else {
      mu *= 10.0;
      if (mu > 1e8) break;
    }
  }
  return q;
}

std::map<std::string, double> PostureGenerator::residuals(const CameraPose& target,
                                                          const Eigen::VectorXd& q) const {
  const RobotModel& m = model_;
  const RobotState s = m.state(q);
  std::map<std::string, double> r;
  const Eigen::Isometry3d& cam = s.linkPoses[m.cameraFrame()];
  r["camera_position"] = (cam.translation() - target.position()).norm();
  r["camera_orientation"] = Eigen::AngleAxisd(target.rotation().transpose() * cam.linear()).angle();
  const Eigen::Isometry3d& tl = s.linkPoses[m.leftSoleFrame()];
  const Eigen::Isometry3d& tr = s.linkPoses[m.rightSoleFrame()];
  r["sole_height"] = std::max(std::abs(tl.translation().z()), std::abs(tr.translation().z()));
  auto tilt = [](const Eigen::Isometry3d& t) {
    return std::acos(std::clamp(t.linear()(2, 2), -1.0, 1.0));
  };
  r["sole_tilt"] = std::max(tilt(tl), tilt(tr));
  const Eigen::Vector3d d = tr.translation() - tl.translation();
  const double sep = -tl.linear().col(1).dot(d), stride = tl.linear().col(0).dot(d);
  r["feet_separation"] =
      std::max({0.0, options_.minFootSeparation - sep, sep - options_.maxFootSeparation});
  r["feet_stride"] = std::max(0.0, std::abs(stride) - options_.maxFootStride);
  const double relYaw =
      std::acos(std::clamp(tl.linear().col(0).dot(tr.linear().col(0)), -1.0, 1.0));
  r["feet_yaw"] = std::max(0.0, relYaw - options_.maxFootYaw);
  {
    std::vector<Eigen::Vector2d> corners;
    for (const auto& c : m.soleCorners(s, 0.0)) corners.push_back(c.head<2>());
    const double inside = insideHullDistance(corners, m.centerOfMass(s).head<2>());
    r["support"] = std::max(0.0, options_.supportMargin - inside);
  }
  const auto& caps = m.capsules();
  double self = 0.0;
  const auto seg = m.capsuleSegments(s);
  const Eigen::Matrix4Xd spheres = m.boundingSpheres(seg);  // broad phase, squared distances
  for (const auto& [i, j] : m.selfCollisionPairs()) {
    const double reach = options_.selfCollisionMargin + spheres(3, i) + spheres(3, j);
    if ((spheres.col(i).head<3>() - spheres.col(j).head<3>()).squaredNorm() > reach * reach)
      continue;  // clearance lower bound > selfCollisionMargin
    const double dist = segmentDistance(seg[i].first, seg[i].second, seg[j].first, seg[j].second);
    self = std::max(self, caps[i].radius + caps[j].radius + options_.selfCollisionMargin - dist);
  }
  r["self_collision"] = self;
  double limits = 0.0;
  for (int i = 0; i < m.nq(); ++i)
    limits = std::max({limits, m.lowerLimits()[i] - q[i], q[i] - m.upperLimits()[i]});
  limits = std::max(
      {limits, std::abs(q[3]) - options_.maxBaseTilt, std::abs(q[4]) - options_.maxBaseTilt});
  r["joint_limits"] = limits;
  double ground = 0.0, obstacles = 0.0, fieldViolation = 0.0;
  const auto lsup = m.frameSupport(m.leftSoleFrame()), rsup = m.frameSupport(m.rightSoleFrame());
  for (int c = 0; c < static_cast<int>(caps.size()); ++c) {
    const auto [a, b] = m.capsuleSegment(s, c);
    const auto& sup = m.frameSupport(caps[c].linkIndex);
    const bool sole = sup == lsup || sup == rsup;
    if (!sole) ground = std::max(ground, caps[c].radius - std::min(a.z(), b.z()));
    // The solver keeps sample spheres environmentMargin away; the check asks for no
    // penetration of the capsule itself.
    for (const ObstacleBox& o : obstacles_)
      obstacles = std::max(obstacles, caps[c].radius - segmentBoxDistance(o.box, a, b));
    if (field_ && !field_->empty() && !sole) {
      for (int k = 0; k <= 20; ++k)
        fieldViolation =
            std::max(fieldViolation, caps[c].radius - field_->distance(a + (k / 20.0) * (b - a)));
    }
  }
  r["ground"] = ground;
  r["obstacles"] = obstacles;
  r["distance_field"] = fieldViolation;
  return r;
}

bool PostureGenerator::feasible(const std::map<std::string, double>& r) const {
  for (const auto& [name, v] : r) {
    double tol = 1e-5;  // m or rad for the inequality blocks
    if (name == "camera_position") tol = options_.positionTolerance;
    if (name == "camera_orientation") tol = options_.orientationTolerance;
    if (name == "sole_height") tol = 1e-4;
    if (name == "sole_tilt") tol = 1e-3;
    if (!(v <= tol)) return false;
  }
  return true;
}

double PostureGenerator::reachableCameraHeight(const std::vector<double>& pitches, double zLow,
                                               double zHigh, double tolerance) const {
  requireArg(!pitches.empty(), "reachableCameraHeight: no pitch given");
  requireArg(std::isfinite(zLow) && std::isfinite(zHigh) && zLow <= zHigh,
             "reachableCameraHeight: need finite z_low <= z_high, got [", zLow, ", ", zHigh, "]");
  requireArg(std::isfinite(tolerance) && tolerance > 0,
             "reachableCameraHeight: tolerance must be > 0 m, got ", tolerance);
  for (double pitch : pitches)
    requireArg(std::isfinite(pitch), "reachableCameraHeight: pitch must be finite");
  PostureGenerator free(model_, options_);  // no obstacles, no distance field
  // A pitch that fails at z (NaN when all solve). The pitch that failed last is tried first:
  // the same one usually bounds the reach, and a height above it is then refused in one solve.
  std::size_t lastFailed = 0;
  auto failingPitch = [&](double z) {
    for (std::size_t n = 0; n < pitches.size(); ++n) {
      const std::size_t i = (lastFailed + n) % pitches.size();
      if (!free.solve(CameraPose({0.0, 0.0, z}, {0.0, pitches[i], 0.0})).success) {
        lastFailed = i;
        return pitches[i];
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  const double atLow = failingPitch(zLow);
  requireArg(std::isnan(atLow), "the robot reaches no camera pose at z = ", zLow, " m with pitch ",
             atLow, " rad (posture generator, free space)");
  if (std::isnan(failingPitch(zHigh))) return zHigh;
  double lo = zLow, hi = zHigh;  // lo reachable at every pitch, hi not
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (std::isnan(failingPitch(mid)) ? lo : hi) = mid;
  }
  return lo;
}

std::pair<double, double> PostureGenerator::reachableCameraRange(const std::vector<double>& pitches,
                                                                 double zLow, double zHigh,
                                                                 double tolerance) const {
  requireArg(!pitches.empty(), "reachableCameraRange: no pitch given");
  requireArg(std::isfinite(zLow) && std::isfinite(zHigh) && zLow <= zHigh,
             "reachableCameraRange: need finite z_low <= z_high, got [", zLow, ", ", zHigh, "]");
  requireArg(std::isfinite(tolerance) && tolerance > 0,
             "reachableCameraRange: tolerance must be > 0 m, got ", tolerance);
  for (double pitch : pitches)
    requireArg(std::isfinite(pitch), "reachableCameraRange: pitch must be finite");
  PostureGenerator free(model_, options_);  // no obstacles, no distance field
  std::size_t lastFailed = 0;               // the pitch that failed last is tried first (see above)
  auto failingPitch = [&](double z) {
    for (std::size_t n = 0; n < pitches.size(); ++n) {
      const std::size_t i = (lastFailed + n) % pitches.size();
      if (!free.solve(CameraPose({0.0, 0.0, z}, {0.0, pitches[i], 0.0})).success) {
        lastFailed = i;
        return pitches[i];
      }
    }
    return std::numeric_limits<double>::quiet_NaN();
  };
  // Same first two probes and bisection as reachableCameraHeight when zLow solves.
  const double atLow = failingPitch(zLow);
  double anchor = zLow;
  if (!std::isnan(atLow)) {
    std::vector<double> candidates{model_.cameraPose(model_.halfSitting()).position().z()};
    for (int k = 1; k <= 9; ++k) candidates.push_back(zLow + 0.1 * k * (zHigh - zLow));
    bool found = false;
    for (double z : candidates) {
      if (z < zLow || z > zHigh || !std::isnan(failingPitch(z))) continue;
      anchor = z;
      found = true;
      break;
    }
    if (!found) {
      // Where does the robot reach every pitch? Scan its own kinematic range.
      const double top = std::min(maxCameraHeight_, 10.0);
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (int k = 1; k <= 24; ++k) {
        const double z = top * k / 25.0;
        if (std::isnan(failingPitch(z))) lo = std::min(lo, z), hi = std::max(hi, z);
      }
      if (!std::isfinite(lo)) {
        // Say why when even the reference posture's own camera pose fails (typically capsules
        // that overlap in every standing posture).
        const PostureResult ref = free.solve(model_.cameraPose(model_.halfSitting()));
        std::string worst;
        double w = 0.0;
        for (const auto& [name, v] : ref.residuals)
          if (v > w) w = v, worst = name;
        const std::string why =
            ref.success ? std::string(": narrow nbv.pitch_min/pitch_max")
                        : concat("; even the reference posture's own camera pose fails (",
                                 ref.reason, ", worst residual ", worst, " ", w,
                                 "): the collision capsules may be too coarse for this robot");
        throw std::invalid_argument(concat("the robot reaches no camera pose with pitch ", atLow,
                                           " rad at any height up to ", top,
                                           " m (posture generator, free space)", why));
      }
      const std::string where =
          concat("the robot's camera reaches every pitch between about ", lo, " and ", hi, " m");
      if (hi < zLow)
        throw std::invalid_argument(concat("the camera height range [", zLow, ", ", zHigh,
                                           "] m lies above the robot's reach (", where,
                                           "): lower nbv.z_min and nbv.z_max into that range"));
      if (lo > zHigh)
        throw std::invalid_argument(concat("the camera height range [", zLow, ", ", zHigh,
                                           "] m lies below the robot's reach (", where,
                                           "): raise nbv.z_min and nbv.z_max into that range"));
      throw std::invalid_argument(concat("no height of [", zLow, ", ", zHigh,
                                         "] m reaches every pitch (", where,
                                         "): move nbv.z_min/z_max there"));
    }
  }
  double zFit = zLow;
  if (anchor > zLow) {  // bisect the bottom: zLow fails, anchor solves
    double lo = zLow, hi = anchor;
    while (hi - lo > tolerance) {
      const double mid = 0.5 * (lo + hi);
      (std::isnan(failingPitch(mid)) ? hi : lo) = mid;
    }
    zFit = hi;
  }
  if (std::isnan(failingPitch(zHigh))) return {zFit, zHigh};
  double lo = anchor, hi = zHigh;  // lo reachable at every pitch, hi not
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    (std::isnan(failingPitch(mid)) ? lo : hi) = mid;
  }
  return {zFit, lo};
}

}  // namespace hnbv
