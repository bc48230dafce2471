#include "humanoid_nbv/posture/posture_problem.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/robot/geometry.h"

namespace hnbv {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

std::vector<int> unite(const std::vector<int>& a, const std::vector<int>& b) {
  std::vector<int> out;
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

/// Whether a link moves rigidly with a sole: the set of coordinates that move a frame (its
/// support) identifies its rigid body.
bool onSoleBody(const RobotModel& m, int link) {
  const auto& s = m.frameSupport(link);
  return s == m.frameSupport(m.leftSoleFrame()) || s == m.frameSupport(m.rightSoleFrame());
}

double distanceToBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return box.exteriorDistance(p);  // 0 inside
}

}  // namespace

const OptionTable<PostureOptions>& PostureOptions::table() {
  using O = PostureOptions;
  using R = OptionRange;
  static const OptionTable<O> t = [] {
    OptionTable<O> t("PostureOptions", "posture",
                     "Settings of the whole-body posture generator (Ipopt): tolerances, "
                     "stance limits, margins and solver budget.");
    t.real("position_tolerance", &O::positionTolerance, "m", R::above(0),
           "Camera position success threshold.")
        .real("orientation_tolerance", &O::orientationTolerance, "rad", R::above(0),
              "Camera orientation success threshold.")
        .real("support_margin", &O::supportMargin, "m", R::atLeast(0),
              "CoM inside the support polygon by this.")
        .real("min_foot_separation", &O::minFootSeparation, "m", R::atLeast(0),
              "Lateral distance between the sole centres, lower bound.")
        .real("max_foot_separation", &O::maxFootSeparation, "m", R::above(0),
              "Lateral distance between the sole centres, upper bound.")
        .real("max_foot_stride", &O::maxFootStride, "m", R::atLeast(0),
              "Fore-aft offset of the right sole, bound.")
        .real("max_foot_yaw", &O::maxFootYaw, "rad", R::closed(0, kPi),
              "Relative yaw of the soles, bound.")
        .real("self_collision_margin", &O::selfCollisionMargin, "m", R::atLeast(0),
              "Clearance between the robot's own capsules.")
        .real("environment_margin", &O::environmentMargin, "m", R::atLeast(0),
              "Clearance to obstacles and non-free voxels.")
        .real("max_base_tilt", &O::maxBaseTilt, "rad", R::open(0, kPi / 2),
              "Bound on the base roll and pitch.")
        .real("tilt_weight", &O::tiltWeight, "", R::atLeast(0),
              "Objective weight of the base roll and pitch.")
        .integer("max_iterations", &O::maxIterations, "", R::atLeast(1), "Ipopt max_iter.")
        .real("time_limit", &O::timeLimit, "s", R::above(0),
              "Wall clock of one solve, from when it holds the process-wide Ipopt lock (not "
              "Ipopt's max_cpu_time, which counts every thread of the process); keep it well "
              "above a typical solve so that a run does not depend on the machine's speed "
              "(max_iterations bounds the solve).")
        .real("solver_tolerance", &O::solverTolerance, "", R::above(0),
              "Ipopt tol (optimality, scaled).")
        .choice(
            "hessian", &O::hessian,
            {{O::Hessian::LimitedMemory, "limited_memory"}, {O::Hessian::Objective, "objective"}},
            "Ipopt's Hessian of the Lagrangian: limited-memory BFGS, or the objective's own "
            "diagonal Hessian given as exact (fewer linear solves, 4-5 % failures on the "
            "200-target benchmark).")
        .real("constraint_tolerance", &O::constraintTolerance, "m, rad", R::above(0),
              "Ipopt constr_viol_tol.")
        .real("active_set_distance", &O::activeSetDistance, "m", R::above(0),
              "Collision rows enter the problem only for items closer than this.")
        .integer("max_active_set_passes", &O::maxActiveSetPasses, "", R::atLeast(1),
                 "Passes of the active-set loop.")
        .integer("active_pairs_per_link_pair", &O::activePairsPerLinkPair, "", R::atLeast(0),
                 "At most this many capsule pairs (the closest) of one pair of links in the "
                 "active set; 0: no limit.")
        .check([](const O& o) {
          requireArg(o.maxFootSeparation >= o.minFootSeparation, "posture.max_foot_separation (",
                     o.maxFootSeparation, ") must be ≥ posture.min_foot_separation (",
                     o.minFootSeparation, ")");
        });
    return t;
  }();
  return t;
}

void PostureOptions::validate() const { table().validate(*this); }

Eigen::Vector3d orientationError(const Eigen::Matrix3d& rc, const Eigen::Matrix3d& rt,
                                 Eigen::Matrix3d* dOmega) {
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ds = Eigen::Matrix3d::Zero();  // ∂s/∂ω
  double c = 1.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d r = rc.col(i), t = rt.col(i);
    s += r.cross(t);
    c += r.dot(t);
    if (dOmega) ds += skew(t) * skew(r);  // ∂(r × t)/∂ω with ṙ = ω × r
  }
  // ∂c/∂ω = sᵀ: d(r·t) = (ω × r)·t = ω·(r × t).
  const bool clamped = c < 1e-9;
  if (clamped) c = 1e-9;
  const Eigen::Vector3d e = 2.0 * s / c;
  if (dOmega)
    *dOmega = 2.0 * ds / c - (clamped ? Eigen::Matrix3d::Zero()
                                      : Eigen::Matrix3d(2.0 * s * s.transpose() / (c * c)));
  return e;
}

std::vector<double> capsuleSampleParameters(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            double radius) {
  const double length = (b - a).norm();
  if (length <= 1e-12) return {0.0};
  const int intervals = std::max(1, static_cast<int>(std::ceil(length / std::max(radius, 1e-3))));
  std::vector<double> t;
  for (int i = 0; i <= intervals; ++i) t.push_back(double(i) / intervals);
  return t;
}

PostureProblem::PostureProblem(const RobotModel& model, const PostureOptions& options,
                               const CameraPose& target, const std::vector<ObstacleBox>& obstacles,
                               std::shared_ptr<const DistanceField> field,
                               const std::vector<Eigen::VectorXd>& activeAt)
    : model_(&model), options_(options), target_(target) {
  options_.validate();
  requireArg(model.nq() > 6, "the robot has no movable joint");
  targetRotation_ = target_.rotation();
  const int nq = model.nq();
  const int n = numVariables();
  const auto& caps = model.capsules();

  // Reach: the robot's extent around its camera in the reference posture, plus 0.5 m.
  const RobotState ref = model.state(model.halfSitting());
  const Eigen::Vector3d cam0 = ref.linkPoses[model.cameraFrame()].translation();
  double reach = 0.0;
  for (int c = 0; c < static_cast<int>(caps.size()); ++c) {
    const auto [a, b] = model.capsuleSegment(ref, c);
    reach =
        std::max({reach, (a - cam0).norm() + caps[c].radius, (b - cam0).norm() + caps[c].radius});
  }
  for (int f : {model.leftSoleFrame(), model.rightSoleFrame()})
    reach = std::max(reach, (ref.linkPoses[f].translation() - cam0).norm());
  reach += 0.5;
  for (const ObstacleBox& o : obstacles) {
    requireArg(o.box.min().allFinite() && o.box.max().allFinite() &&
                   (o.box.max().array() >= o.box.min().array()).all(),
               "obstacle box '", o.name, "' is empty or not finite");
    if (distanceToBox(o.box, target_.position()) <= reach) obstacles_.push_back(o);
  }
  if (field && !field->empty()) {
    const GridSnapshot& s = field->snapshot();
    const Eigen::AlignedBox3d bounds(s.origin(), s.upperCorner());
    if (distanceToBox(bounds, target_.position()) <= reach) field_ = std::move(field);
  }

  // Collision items, filtered by the active set.
  std::vector<RobotState> states;
  for (const Eigen::VectorXd& q : activeAt) states.push_back(model.state(q));
  const double near = options_.activeSetDistance;
  auto active = [&](auto clearance) {
    if (states.empty()) return true;
    for (const RobotState& st : states)
      if (clearance(st) < near) return true;
    return false;
  };
  auto sampleAt = [&](const RobotState& st, const Sample& smp) {
    const auto [a, b] = model.capsuleSegment(st, smp.capsule);
    return Eigen::Vector3d(a + smp.t * (b - a));
  };
  if (states.empty()) {
    pairs_ = model.selfCollisionPairs();
  } else {
    // Pairs within reach, at most activePairsPerLinkPair per pair of links (their closest):
    // a link with several capsules then adds a few rows, not all its near pieces.
    // Broad phase: the capsules' bounding spheres (RobotModel::boundingSpheres), compared
    // squared — TALOS has 23 018 capsule pairs, of which a few dozen are within reach.
    std::map<std::pair<int, int>, std::vector<std::pair<double, std::pair<int, int>>>> near;
    std::vector<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> segs;
    std::vector<Eigen::Matrix4Xd> spheres;
    for (const RobotState& st : states) {
      segs.push_back(model.capsuleSegments(st));
      spheres.push_back(model.boundingSpheres(segs.back()));
    }
    for (const auto& [i, j] : model.selfCollisionPairs()) {
      double clearance = std::numeric_limits<double>::infinity();
      for (std::size_t k = 0; k < segs.size(); ++k) {
        const Eigen::Matrix4Xd& sp = spheres[k];
        const double reachIJ = options_.activeSetDistance + sp(3, i) + sp(3, j);
        if ((sp.col(i).head<3>() - sp.col(j).head<3>()).squaredNorm() >= reachIJ * reachIJ)
          continue;  // clearance lower bound >= activeSetDistance
        const auto& seg = segs[k];
        clearance = std::min(
            clearance, segmentDistance(seg[i].first, seg[i].second, seg[j].first, seg[j].second) -
                           caps[i].radius - caps[j].radius);
      }
      if (clearance < options_.activeSetDistance)
        near[{caps[i].linkIndex, caps[j].linkIndex}].push_back({clearance, {i, j}});
    }
    const std::size_t keep = options_.activePairsPerLinkPair > 0
                                 ? static_cast<std::size_t>(options_.activePairsPerLinkPair)
                                 : std::numeric_limits<std::size_t>::max();
    for (auto& [links, list] : near) {
      std::sort(list.begin(), list.end());
      for (std::size_t k = 0; k < list.size() && k < keep; ++k) pairs_.push_back(list[k].second);
    }
    std::sort(pairs_.begin(), pairs_.end());
  }
  for (int c = 0; c < static_cast<int>(caps.size()); ++c) {
    const bool sole = onSoleBody(model, caps[c].linkIndex);
    if (!sole) {
      for (double t : {0.0, 1.0}) {
        const Sample smp{c, t};
        if (active([&](const RobotState& st) { return sampleAt(st, smp).z() - caps[c].radius; }))
          groundPoints_.push_back(smp);
      }
    }
    for (double t : capsuleSampleParameters(caps[c].a, caps[c].b, caps[c].radius)) {
      const Sample smp{c, t};
      for (int o = 0; o < static_cast<int>(obstacles_.size()); ++o) {
        if (active([&](const RobotState& st) {
              return boxSignedDistance(obstacles_[o].box, sampleAt(st, smp)) - caps[c].radius;
            }))
          envItems_.emplace_back(o, smp);
      }
      if (field_ && !sole && active([&](const RobotState& st) {
            return field_->distance(sampleAt(st, smp)) - caps[c].radius;
          }))
        fieldSamples_.push_back(smp);
    }
  }

  // Variable bounds.
  xLower_ = Eigen::VectorXd::Constant(n, -kInf);
  xUpper_ = Eigen::VectorXd::Constant(n, kInf);
  xLower_.head(nq) = model.lowerLimits();
  xUpper_.head(nq) = model.upperLimits();
  xLower_[2] = 0.0;
  xLower_.segment<2>(3).setConstant(-options_.maxBaseTilt);
  xUpper_.segment<2>(3).setConstant(options_.maxBaseTilt);
  xLower_.tail<8>().setZero();
  xUpper_.tail<8>().setOnes();

  // Rows.
  std::vector<int> all(n), lambdas(8);
  for (int i = 0; i < n; ++i) all[i] = i;
  for (int i = 0; i < 8; ++i) lambdas[i] = nq + i;
  std::vector<double> lo, hi;
  auto addBlock = [&](const std::string& name, int size) {
    blocks_.push_back({name, numRows_, size});
    numRows_ += size;
  };
  auto addRow = [&](double l, double h, std::vector<int> support) {
    lo.push_back(l);
    hi.push_back(h);
    rowSupport_.push_back(std::move(support));
  };
  const auto& camSupport = model.frameSupport(model.cameraFrame());
  const auto& lSupport = model.frameSupport(model.leftSoleFrame());
  const auto& rSupport = model.frameSupport(model.rightSoleFrame());
  addBlock("camera_position", 3);
  for (int k = 0; k < 3; ++k) addRow(0, 0, camSupport);
  addBlock("camera_orientation", 3);
  for (int k = 0; k < 3; ++k) addRow(0, 0, camSupport);
  addBlock("left_sole", 3);
  for (int k = 0; k < 3; ++k) addRow(0, 0, lSupport);
  addBlock("right_sole", 3);
  for (int k = 0; k < 3; ++k) addRow(0, 0, rSupport);
  addBlock("feet", 3);
  const auto feetSupport = unite(lSupport, rSupport);
  addRow(options_.minFootSeparation, options_.maxFootSeparation, feetSupport);
  addRow(-options_.maxFootStride, options_.maxFootStride, feetSupport);
  addRow(std::cos(options_.maxFootYaw), 1.0, feetSupport);
  addBlock("support", 3);
  addRow(0, 0, all);
  addRow(0, 0, all);
  addRow(1, 1, lambdas);
  addBlock("self_collision", static_cast<int>(pairs_.size()));
  for (const auto& [i, j] : pairs_) {
    const double d = caps[i].radius + caps[j].radius + options_.selfCollisionMargin;
    addRow(d * d, kInf,
           unite(model.frameSupport(caps[i].linkIndex), model.frameSupport(caps[j].linkIndex)));
  }
  addBlock("ground", static_cast<int>(groundPoints_.size()));
  for (const Sample& s : groundPoints_)
    addRow(0, kInf, model.frameSupport(caps[s.capsule].linkIndex));
  addBlock("obstacles", static_cast<int>(envItems_.size()));
  for (const auto& [o, s] : envItems_)
    addRow(options_.environmentMargin, kInf, model.frameSupport(caps[s.capsule].linkIndex));
  addBlock("distance_field", static_cast<int>(fieldSamples_.size()));
  for (const Sample& s : fieldSamples_)
    addRow(options_.environmentMargin, kInf, model.frameSupport(caps[s.capsule].linkIndex));
  gLower_ = Eigen::Map<Eigen::VectorXd>(lo.data(), lo.size());
  gUpper_ = Eigen::Map<Eigen::VectorXd>(hi.data(), hi.size());
}

Eigen::VectorXd PostureProblem::pointFromConfiguration(const Eigen::VectorXd& q) const {
  model_->checkConfiguration(q);
  Eigen::VectorXd x(numVariables());
  x.head(model_->nq()) = q;
  x.tail<8>().setConstant(1.0 / 8.0);
  return x;
}

Eigen::VectorXd PostureProblem::startPoint() const {
  return pointFromConfiguration(startConfiguration(*model_, target_));
}

Eigen::VectorXd PostureProblem::startConfiguration(const RobotModel& model,
                                                   const CameraPose& target) {
  Eigen::VectorXd q = model.halfSitting();
  const RobotState s = model.state(q);
  const Eigen::Isometry3d cam = s.linkPoses[model.cameraFrame()];
  const double yaw0 = std::atan2(cam.linear()(1, 0), cam.linear()(0, 0));
  const double dyaw = wrapAngle(target.yaw() - yaw0);
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(dyaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  q.head<3>() = target.position() + rz * (q.head<3>() - cam.translation());
  // The reference base is upright (roll = pitch = 0), so a yaw about world z just adds.
  Eigen::Matrix3d base = rz * rotationFromEuler(q.segment<3>(3));
  q.segment<3>(3) = eulerFromRotation(base);
  return q;
}

void PostureProblem::checkPoint(const Eigen::VectorXd& x) const {
  requireArg(x.size() == numVariables(), "posture problem point x must have ", numVariables(),
             " entries (nq + 8), got ", x.size());
  requireArg(x.allFinite(), "posture problem point x must be finite");
}

double PostureProblem::objective(const Eigen::VectorXd& x) const {
  checkPoint(x);
  const Eigen::VectorXd& ref = model_->halfSitting();
  const int nq = model_->nq();
  const double joints = 0.5 * (x.segment(6, nq - 6) - ref.segment(6, nq - 6)).squaredNorm();
  return joints + 0.5 * options_.tiltWeight * (x[3] * x[3] + x[4] * x[4]);
}

Eigen::VectorXd PostureProblem::objectiveGradient(const Eigen::VectorXd& x) const {
  checkPoint(x);
  const int nq = model_->nq();
  Eigen::VectorXd g = Eigen::VectorXd::Zero(numVariables());
  g.segment(6, nq - 6) = x.segment(6, nq - 6) - model_->halfSitting().segment(6, nq - 6);
  g[3] = options_.tiltWeight * x[3];
  g[4] = options_.tiltWeight * x[4];
  return g;
}

void PostureProblem::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& g,
                              Eigen::MatrixXd* jac) const {
  checkPoint(x);
  const RobotModel& m = *model_;
  const int nq = m.nq();
  const Eigen::VectorXd q = x.head(nq);
  const Eigen::VectorXd lambda = x.tail<8>();
  const RobotState s = m.state(q);
  const auto& caps = m.capsules();
  g.setZero(numRows_);
  if (jac) jac->setZero(numRows_, numVariables());
  int row = 0;
  const Eigen::Vector3d ez = Eigen::Vector3d::UnitZ();

  // Camera.
  const Eigen::Isometry3d& cam = s.linkPoses[m.cameraFrame()];
  g.segment<3>(row) = cam.translation() - target_.position();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jc;
  if (jac) {
    jc = m.pointJacobian(s, m.cameraFrame(), cam.translation());
    jac->block(row, 0, 3, nq) = jc.topRows<3>();
  }
  row += 3;
  {
    Eigen::Matrix3d de;  // ∂e/∂ω
    g.segment<3>(row) = orientationError(cam.linear(), targetRotation_, jac ? &de : nullptr);
    if (jac) jac->block(row, 0, 3, nq) = de * jc.bottomRows<3>();
    row += 3;
  }

  // Soles.
  Eigen::Matrix<double, 6, Eigen::Dynamic> jl, jr;
  const Eigen::Isometry3d& tl = s.linkPoses[m.leftSoleFrame()];
  const Eigen::Isometry3d& tr = s.linkPoses[m.rightSoleFrame()];
  jl = m.pointJacobian(s, m.leftSoleFrame(), tl.translation());
  jr = m.pointJacobian(s, m.rightSoleFrame(), tr.translation());
  for (int side = 0; side < 2; ++side) {
    const Eigen::Isometry3d& t = side == 0 ? tl : tr;
    const auto& js = side == 0 ? jl : jr;
    g[row] = t.translation().z();
    g[row + 1] = t.linear()(2, 0);
    g[row + 2] = t.linear()(2, 1);
    if (jac) {
      jac->block(row, 0, 1, nq) = js.row(2);
      for (int k = 0; k < 2; ++k)
        jac->block(row + 1 + k, 0, 1, nq) =
            t.linear().col(k).cross(ez).transpose() * js.bottomRows<3>();
    }
    row += 3;
  }

  // Feet placement.
  {
    const Eigen::Vector3d d = tr.translation() - tl.translation();
    const Eigen::Vector3d xl = tl.linear().col(0), yl = tl.linear().col(1);
    const Eigen::Vector3d xr = tr.linear().col(0);
    g[row] = -yl.dot(d);
    g[row + 1] = xl.dot(d);
    g[row + 2] = xl.dot(xr);
    if (jac) {
      const Eigen::MatrixXd dd = jr.topRows<3>() - jl.topRows<3>();
      jac->block(row, 0, 1, nq) =
          -(yl.cross(d).transpose() * jl.bottomRows<3>() + yl.transpose() * dd);
      jac->block(row + 1, 0, 1, nq) =
          xl.cross(d).transpose() * jl.bottomRows<3>() + xl.transpose() * dd;
      jac->block(row + 2, 0, 1, nq) = xl.cross(xr).transpose() * jl.bottomRows<3>() +
                                      xr.cross(xl).transpose() * jr.bottomRows<3>();
    }
    row += 3;
  }

  // Support polygon.
  {
    const std::vector<Eigen::Vector3d> corners = m.soleCorners(s, options_.supportMargin);
    const Eigen::Vector3d com = m.centerOfMass(s);
    Eigen::Vector2d mix = Eigen::Vector2d::Zero();
    for (int k = 0; k < 8; ++k) mix += lambda[k] * corners[k].head<2>();
    g.segment<2>(row) = com.head<2>() - mix;
    g[row + 2] = lambda.sum();
    if (jac) {
      Eigen::MatrixXd block = m.centerOfMassJacobian(s).topRows<2>();
      for (int k = 0; k < 8; ++k) {
        const int frame = k < 4 ? m.leftSoleFrame() : m.rightSoleFrame();
        block -= lambda[k] * m.pointJacobian(s, frame, corners[k]).topRows<2>();
        jac->block<2, 1>(row, nq + k) = -corners[k].head<2>();
      }
      jac->block(row, 0, 2, nq) = block;
      jac->block<1, 8>(row + 2, nq).setOnes();
    }
    row += 3;
  }

  // Self-collision.
  for (const auto& [i, j] : pairs_) {
    const auto [a0, a1] = m.capsuleSegment(s, i);
    const auto [b0, b1] = m.capsuleSegment(s, j);
    Eigen::Vector3d pa, pb;
    segmentDistance(a0, a1, b0, b1, &pa, &pb);
    const Eigen::Vector3d d = pa - pb;
    g[row] = d.squaredNorm();
    if (jac) {
      const Eigen::MatrixXd dj = m.pointJacobian(s, caps[i].linkIndex, pa).topRows<3>() -
                                 m.pointJacobian(s, caps[j].linkIndex, pb).topRows<3>();
      jac->block(row, 0, 1, nq) = 2.0 * d.transpose() * dj;
    }
    ++row;
  }

  auto samplePoint = [&](const Sample& smp) {
    const auto [a, b] = m.capsuleSegment(s, smp.capsule);
    return Eigen::Vector3d(a + smp.t * (b - a));
  };
  // Ground.
  for (const Sample& smp : groundPoints_) {
    const Eigen::Vector3d p = samplePoint(smp);
    g[row] = p.z() - caps[smp.capsule].radius;
    if (jac) jac->block(row, 0, 1, nq) = m.pointJacobian(s, caps[smp.capsule].linkIndex, p).row(2);
    ++row;
  }

  // Environment.
  for (const auto& [o, smp] : envItems_) {
    const Eigen::Vector3d p = samplePoint(smp);
    Eigen::Vector3d grad;
    g[row] = boxSignedDistance(obstacles_[o].box, p, &grad) - caps[smp.capsule].radius;
    if (jac)
      jac->block(row, 0, 1, nq) =
          grad.transpose() * m.pointJacobian(s, caps[smp.capsule].linkIndex, p).topRows<3>();
    ++row;
  }
  for (const Sample& smp : fieldSamples_) {
    const Eigen::Vector3d p = samplePoint(smp);
    Eigen::Vector3d grad;
    g[row] = field_->distance(p, &grad) - caps[smp.capsule].radius;
    if (jac)
      jac->block(row, 0, 1, nq) =
          grad.transpose() * m.pointJacobian(s, caps[smp.capsule].linkIndex, p).topRows<3>();
    ++row;
  }
}

Eigen::VectorXd PostureProblem::constraints(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g;
  evaluate(x, g, nullptr);
  return g;
}

Eigen::MatrixXd PostureProblem::constraintJacobian(const Eigen::VectorXd& x) const {
  Eigen::VectorXd g;
  Eigen::MatrixXd j;
  evaluate(x, g, &j);
  return j;
}

}  // namespace hnbv
