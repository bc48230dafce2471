#pragma once
// The whole-body posture problem of the paper's second step (§II-F, docs/design.md §5) as a smooth
// nonlinear program, independent of the solver: variables, bounds, objective, constraints and
// their analytic Jacobian, evaluable at any x (tests compare it with finite differences).
//
// Variables x = (q, λ): q the robot configuration (RobotModel, nq), λ (8,) convex weights of
// the 8 support corners (4 per sole, inset by the support margin).
//
// Constraint blocks (rows, in this order; bounds in brackets):
//   camera_position     3  p_cam(q) − C_target                                     [0, 0]
//   camera_orientation  3  orientationError(R_cam, R_target) = −2 tan(θ/2) n           [0, 0]
//                          (θ, n the angle and world axis of R_cam R_targetᵀ): zero only at
//                          R_cam = R_target — no 180° twin, unlike ½ Σ r_i × t_i = −sin θ n,
//                          which it equals to first order; exact Jacobian
//   left_sole           3  (z, R(2,0), R(2,1)) of the sole frame: on z = 0 and flat   [0, 0]
//   right_sole          3  same for the right sole                                   [0, 0]
//   feet                3  separation −y_L·(p_R − p_L)  [minFootSeparation, maxFootSeparation],
//                          stride x_L·(p_R − p_L)        [−maxFootStride, maxFootStride],
//                          x_L·x_R = cos(relative yaw)   [cos(maxFootYaw), 1]
//   support             3  CoM_xy − Σ λ_k c_k,xy (2) and Σ λ_k (1): the CoM ground projection
//                          is a convex combination of the inset sole corners c_k, i.e. inside
//                          the convex hull of the two soles shrunk by supportMargin. The hull of
//                          rectangles inset by m lies at least m inside the hull of the
//                          rectangles, so the margin is guaranteed. λ ∈ [0, 1] are variables.
//   self_collision      P  |a − b|², a, b the closest points of a capsule pair's segments
//                          [(r_a + r_b + selfCollisionMargin)², ∞). Its gradient treats a and b
//                          as material points (envelope theorem: exact where the closest points
//                          are unique).
//   ground              G  z of each capsule endpoint − radius [0, ∞) (exact for a convex
//                          capsule above a plane), every capsule except those of the sole links
//   obstacles           O  signed distance from capsule sample points to each obstacle box
//                          − radius [environmentMargin, ∞)
//   distance_field      D  distance-field value at capsule sample points − radius
//                          [environmentMargin, ∞), capsules of the sole links excluded (they
//                          stand on the ground, which the field may include)
// Sample points: both endpoints and points in between at most one radius apart, so the spheres
// cover the capsule up to 13% of its radius (the environment margin should cover that).
// Obstacles and the field only produce rows when they lie within reach of the target (the
// robot's extent around its camera in the reference posture plus 0.5 m).
//
// Objective: ½ Σ_joints w (q − q_ref)² + ½ w_tilt (roll² + pitch²) of the base — the distance
// to the half-sitting posture.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "humanoid_nbv/core/obstacle.h"
#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/robot/robot_model.h"

namespace hnbv {

struct PostureOptions {
  double positionTolerance = 1e-3;                 ///< m, camera position success threshold
  double orientationTolerance = 0.1 * M_PI / 180;  ///< rad, camera orientation threshold
  double supportMargin = 0.02;                     ///< m, CoM inside the support polygon by it
  double minFootSeparation = 0.16;                 ///< m, lateral distance between sole centres
  double maxFootSeparation = 0.40;                 ///< m
  double maxFootStride = 0.30;                     ///< m, fore-aft offset of the right sole
  double maxFootYaw = 30.0 * M_PI / 180;           ///< rad, relative yaw of the soles
  double selfCollisionMargin = 0.01;               ///< m
  double environmentMargin = 0.02;                 ///< m, to obstacles and non-free voxels
  double maxBaseTilt = 1.0;                        ///< rad, bound on base roll and pitch
  double tiltWeight = 1.0;                         ///< objective weight of base roll/pitch
  int maxIterations = 300;                         ///< Ipopt max_iter
  /// s, wall clock of one solve from when it holds the Ipopt lock (not Ipopt's max_cpu_time,
  /// which counts the CPU time of every thread of the process): well above a typical solve (a
  /// few tenths of a second), so that a modeling run does not depend on the machine's speed.
  double timeLimit = 10.0;
  double solverTolerance = 1e-2;  ///< Ipopt tol (optimality, scaled)
  /// Ipopt's Hessian of the Lagrangian: limited-memory BFGS (default), or the objective's own
  /// diagonal Hessian given as exact (constraint curvature ignored: fewer linear solves per
  /// iteration and a lower median time, but 4-5% failures on the 200-target benchmark against
  /// none, see BENCHMARKS.md).
  enum class Hessian { LimitedMemory, Objective };
  Hessian hessian = Hessian::LimitedMemory;
  double constraintTolerance = 1e-6;  ///< Ipopt constr_viol_tol (m, rad)
  /// Active set: collision rows enter the problem only for items closer than this (m) in the
  /// start or an earlier pass's solution; a pass whose solution violates a left-out item is
  /// repeated with it, up to maxActiveSetPasses times. Keeps Ipopt's KKT system small.
  double activeSetDistance = 0.10;
  int maxActiveSetPasses = 4;
  /// Of one pair of links (a link may carry several capsules, one per piece of its mesh), at
  /// most this many capsule pairs enter the active set: the closest ones; a violated one left
  /// out joins in the next pass. 0: no limit.
  int activePairsPerLinkPair = 1;

  /// The field table (core/options.h); defaults are the member initialisers above.
  static const OptionTable<PostureOptions>& table();
  /// Throws std::invalid_argument naming a bad field ("posture.time_limit must be > 0, ...").
  void validate() const;
};

struct ConstraintBlock {
  std::string name;
  int start = 0;  ///< first row
  int size = 0;   ///< rows
};

class PostureProblem {
 public:
  /// The model must outlive the problem. Throws std::invalid_argument on bad options.
  /// `activeAt`: when not empty, the self-collision, ground, obstacle and distance-field rows
  /// are kept only for the items whose clearance (distance − radii) is below
  /// options.activeSetDistance in at least one of these configurations (nq,) — the generator's
  /// active-set passes; empty keeps every row.
  PostureProblem(const RobotModel& model, const PostureOptions& options, const CameraPose& target,
                 const std::vector<ObstacleBox>& obstacles = {},
                 std::shared_ptr<const DistanceField> field = nullptr,
                 const std::vector<Eigen::VectorXd>& activeAt = {});

  int numVariables() const { return model_->nq() + 8; }
  int numConstraints() const { return numRows_; }
  const std::vector<ConstraintBlock>& blocks() const { return blocks_; }
  const Eigen::VectorXd& variableLower() const { return xLower_; }
  const Eigen::VectorXd& variableUpper() const { return xUpper_; }
  const Eigen::VectorXd& constraintLower() const { return gLower_; }
  const Eigen::VectorXd& constraintUpper() const { return gUpper_; }
  /// Columns that may be nonzero in each constraint row (increasing).
  const std::vector<std::vector<int>>& rowSupport() const { return rowSupport_; }

  /// The paper's start: the reference posture moved so that its camera is at the target
  /// position with the target yaw; λ uniform.
  Eigen::VectorXd startPoint() const;
  /// The configuration (nq,) of startPoint(), without building a problem (which for a robot
  /// with thousands of capsule pairs costs more than the answer).
  static Eigen::VectorXd startConfiguration(const RobotModel& model, const CameraPose& target);
  /// x from a configuration q (nq,) with λ uniform.
  Eigen::VectorXd pointFromConfiguration(const Eigen::VectorXd& q) const;

  double objective(const Eigen::VectorXd& x) const;
  Eigen::VectorXd objectiveGradient(const Eigen::VectorXd& x) const;
  /// g(x) (m,) and, if `jacobian` is given, ∂g/∂x (m × n, dense).
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& g,
                Eigen::MatrixXd* jacobian = nullptr) const;
  Eigen::VectorXd constraints(const Eigen::VectorXd& x) const;
  Eigen::MatrixXd constraintJacobian(const Eigen::VectorXd& x) const;

  const CameraPose& target() const { return target_; }
  const RobotModel& model() const { return *model_; }
  const PostureOptions& options() const { return options_; }

 private:
  struct Sample {
    int capsule;
    double t;  // position along the segment, 0..1
  };
  void checkPoint(const Eigen::VectorXd& x) const;

  const RobotModel* model_;
  PostureOptions options_;
  CameraPose target_;
  Eigen::Matrix3d targetRotation_;
  std::vector<ObstacleBox> obstacles_;            // the ones within reach
  std::shared_ptr<const DistanceField> field_;    // null when out of reach
  std::vector<std::pair<int, int>> pairs_;        // capsule pairs
  std::vector<Sample> groundPoints_;              // capsule endpoints (t = 0 or 1)
  std::vector<std::pair<int, Sample>> envItems_;  // (obstacle, sample)
  std::vector<Sample> fieldSamples_;
  std::vector<ConstraintBlock> blocks_;
  int numRows_ = 0;
  Eigen::VectorXd xLower_, xUpper_, gLower_, gUpper_;
  std::vector<std::vector<int>> rowSupport_;
};

/// Camera orientation error e (3,) = 2 Σ_i r_i × t_i / (1 + Σ_i r_i · t_i) = −2 tan(θ/2) n,
/// r_i / t_i the columns of `rc` / `rt`, θ and n the angle and world axis of rc·rtᵀ (the Gibbs
/// vector, doubled so that e ≈ −θ n near the target). Zero only when rc = rt; it grows without
/// bound towards θ = π (the denominator is clamped at 1e-9 there). If `dOmega` is given it
/// receives ∂e/∂ω (3, 3) for a world angular velocity ω of rc.
Eigen::Vector3d orientationError(const Eigen::Matrix3d& rc, const Eigen::Matrix3d& rt,
                                 Eigen::Matrix3d* dOmega = nullptr);

/// Capsule sample points (t along the segment in [0, 1]): both ends, at most one radius apart.
std::vector<double> capsuleSampleParameters(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            double radius);

}  // namespace hnbv
