#pragma once
// Whole-body posture generator (paper §II-F, docs/design.md §5): makes the head camera of a
// humanoid reach a desired camera pose with both soles flat on the ground, the centre of mass
// inside the support polygon, joint limits, no self-collision and no collision with obstacle boxes
// or the grid's non-free voxels, minimising the distance to the half-sitting posture. Ipopt (TNLP,
// limited-memory Hessian, analytic first derivatives) solves the PostureProblem.
//
// Failure is a result (success = false and a reason), never an exception; only bad input (a
// start of the wrong size or with NaN, bad options) throws std::invalid_argument. A NaN target
// cannot be built: CameraPose's constructor throws std::invalid_argument.
#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_nbv/core/obstacle.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/core/use_guard.h"
#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/posture/posture_problem.h"
#include "humanoid_nbv/robot/robot_model.h"

namespace Ipopt {
class IpoptApplication;
}

namespace hnbv {

class PostureTnlp;

struct PostureResult {
  /// True when the returned q satisfies every constraint within tolerance (checked by
  /// PostureGenerator::check, independently of Ipopt's own report).
  bool success = false;
  /// "converged"; or why not: "out of reach" (pre-check: the camera is higher than the chain
  /// from a sole to the camera can stretch), "camera inside an obstacle" (pre-check),
  /// "infeasible", "iteration limit", "time limit", "restoration failed",
  /// "converged outside tolerance", "solver error: <Ipopt status>".
  std::string reason;
  Eigen::VectorXd q;          ///< (nq,) final configuration (the start when not solved)
  CameraPose achievedCamera;  ///< CameraPose::fromMatrix(framePose(q, camera))
  /// Worst violation of every constraint block (≥ 0; 0 = satisfied), metres or radians:
  /// camera_position, camera_orientation (angle), sole_height, sole_tilt (angle),
  /// feet_separation, feet_stride, feet_yaw, support (margin − CoM distance inside the hull),
  /// self_collision, joint_limits, ground, obstacles, distance_field.
  std::map<std::string, double> residuals;
  int iterations = 0;
  double seconds = 0.0;  ///< wall-clock time of solve()
  double objective = 0.0;
  std::string toString() const;
};

/// Thread model: solve() may be called from several threads at once on one generator or on
/// several (every Ipopt solve of the process is serialised by one lock, MUMPS being
/// process-wide state); changing obstacles, distance field or options while another thread
/// solves throws std::logic_error (UseGuard) instead of racing.
class PostureGenerator {
 public:
  /// The model is copied. Throws std::invalid_argument on bad options.
  explicit PostureGenerator(const RobotModel& model, const PostureOptions& options = {});

  void setObstacles(std::vector<ObstacleBox> obstacles);
  /// Distance field over the grid's non-free voxels (grid/distance_field.h); nullptr removes it.
  /// Capsules of the sole links are not checked against it (they stand on the ground).
  void setDistanceField(std::shared_ptr<const DistanceField> field);
  const std::vector<ObstacleBox>& obstacles() const { return obstacles_; }
  const RobotModel& model() const { return model_; }
  const PostureOptions& options() const { return options_; }
  void setOptions(const PostureOptions& options);

  /// Solve from the paper's start (half-sitting moved to the target position and yaw).
  PostureResult solve(const CameraPose& target) const;
  /// Solve from a given configuration (nq,); throws std::invalid_argument if it is malformed.
  PostureResult solve(const CameraPose& target, const Eigen::VectorXd& start) const;

  /// The NLP for one target (for inspection and derivative tests).
  PostureProblem problem(const CameraPose& target) const;

  /// Residuals of q for the target (see PostureResult::residuals), computed from the model
  /// directly (exact capsule–box distances, fine sampling against the distance field, the exact
  /// convex hull of the soles), and whether all are within tolerance.
  std::map<std::string, double> residuals(const CameraPose& target, const Eigen::VectorXd& q) const;
  bool feasible(const std::map<std::string, double>& residuals) const;

  /// The start refined by damped least squares (Levenberg–Marquardt, projected on the joint
  /// limits) on the equality part of the problem: the camera pose, both soles flat on z = 0 and
  /// the CoM over the middle of the soles, regularised towards the reference posture. Cheap
  /// (tens of microseconds per step); Ipopt then starts near the feasible set.
  Eigen::VectorXd presolve(const CameraPose& target, const Eigen::VectorXd& q0,
                           int maxSteps = 40) const;

  /// Highest camera z (m) that any posture with a sole on z = 0 could reach: the summed link
  /// offsets along the chain from a sole to the camera (an upper bound used as a pre-check).
  double maxCameraHeight() const { return maxCameraHeight_; }

  /// Highest camera height z in [zLow, zHigh] (m) at which a posture exists in free space (no
  /// obstacles, no distance field) for EVERY pitch of `pitches` (rad; roll 0, any yaw: the feet
  /// are free), by bisection to `tolerance` (m) — the top of the box of heights × pitches the
  /// robot really reaches, which the next-best-view ranges of eq. 1 and 4 should not exceed.
  /// Returns zHigh when every pitch solves there; throws std::invalid_argument when some pitch
  /// fails already at zLow (naming it). About 5–10 solves per pitch.
  double reachableCameraHeight(const std::vector<double>& pitches, double zLow, double zHigh,
                               double tolerance = 0.01) const;

  /// The sub-range [lo, hi] of [zLow, zHigh] (m) of camera heights at which a posture exists
  /// in free space for every pitch of `pitches` (as reachableCameraHeight, both ends fitted by
  /// bisection to `tolerance`; reachability is taken to be one interval of heights). When every
  /// pitch solves at zLow it is reachableCameraHeight's answer with lo = zLow. Otherwise an
  /// anchor height that solves is looked for (the half-sitting camera height, then 9 heights
  /// across the range) and lo is bisected between zLow and it. Throws std::invalid_argument when
  /// no height of [zLow, zHigh] solves every pitch, saying where the robot does reach (scanned
  /// over its own kinematic range, 0 to maxCameraHeight()) and which way to move the range.
  std::pair<double, double> reachableCameraRange(const std::vector<double>& pitches, double zLow,
                                                 double zHigh, double tolerance = 0.01) const;

 private:
  PostureResult run(const CameraPose& target, const Eigen::VectorXd* start) const;
  void configure(Ipopt::IpoptApplication& app, PostureTnlp& tnlp) const;

  RobotModel model_;
  PostureOptions options_;
  std::vector<ObstacleBox> obstacles_;
  std::shared_ptr<const DistanceField> field_;
  double maxCameraHeight_ = 0.0;
  /// solve() and the other const queries share it; the setters take it exclusively.
  UseGuard use_{"PostureGenerator"};
};

}  // namespace hnbv
