#pragma once
// A humanoid (any URDF tree) with a floating base: forward kinematics, frame and centre-of-mass
// Jacobians, joint limits, collision capsules (docs/design.md §5).
//
// Configuration q (nq = 6 + number of movable joints):
//   q[0..2] = base (root link) position in the world frame, m;
//   q[3..5] = base orientation (roll, pitch, yaw), rad, R = Rz(yaw)·Ry(pitch)·Rx(roll) — the
//             same Euler convention as CameraPose (core/pose.h); singular at |pitch| = π/2, which
//             a standing humanoid never reaches (the posture generator bounds it);
//   q[6..]  = the revolute (rad), continuous (rad) and prismatic (m) joints, in the order of
//             jointNames(). Fixed joints are folded in (their child links are frames). A
//             <mimic> joint is no coordinate: its value is multiplier · q[master] + offset
//             (chains of mimics composed), and its motion enters the master's Jacobian column.
// Jacobians are with respect to these coordinates (not a body velocity): a 6 × nq matrix J with
// rows 0-2 = ∂p/∂q (world frame, m per unit of q) and rows 3-5 = the world-frame angular
// velocity ω per unit of q̇ (dR/dt = [ω]×·R). For the base angles, column k of the angular part
// is the world axis of that Euler rotation.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "humanoid_nbv/core/pose.h"

namespace hnbv {

/// A capsule: the points within `radius` of the segment [a, b], a and b in the frame of `link`.
struct Capsule {
  std::string link;
  Eigen::Vector3d a = Eigen::Vector3d::Zero();  ///< m, link frame
  Eigen::Vector3d b = Eigen::Vector3d::Zero();  ///< m, link frame
  double radius = 0.0;                          ///< m
  int linkIndex = -1;                           ///< filled in by RobotModel
};

/// Names and choices that a URDF does not carry (the robot file, python/humanoid_nbv/robot.py
/// load_robot, fills them from TOML and SRDF).
struct RobotFrames {
  /// Head camera link. With cameraConvention "body" its frame has x along the optical axis,
  /// y left, z up (CameraPose convention); with "optical" (ROS REP 103 *_optical_frame) z along
  /// the optical axis, x right, y down, and the model adds a fixed link "<camera>/hnbv_body"
  /// rotated into the body convention, which becomes cameraFrame().
  std::string camera = "camera";
  std::string cameraConvention = "body";
  /// Sole frames: origin at the centre of the sole rectangle on its contact plane, z normal to
  /// the sole (pointing up when standing), x forward.
  std::string leftSole = "l_sole";
  std::string rightSole = "r_sole";
  /// Sole rectangle, m (x extent × y extent), centred on the sole frame. 0 (both): derived
  /// from the collision geometry of each sole's rigid body — the largest rectangle centred on
  /// the sole frame inside the bounds of the geometry points within 5 mm of the sole plane
  /// (z = 0 of the sole frame), the smaller of the two feet.
  double soleLength = 0.2172;
  double soleWidth = 0.138;
  /// Explicit collision capsules; when empty they come from the URDF's collision geometry
  /// (cylinder → capsule of the same axis and radius, box → capsule along its longest edge
  /// enclosing it, sphere → capsule of zero length, mesh → the tight capsule of its vertices,
  /// fitCapsule in capsule_fit.h). Explicit capsules must enclose the collision geometry of
  /// their link where its files can be read (checked at load, to 1e-6 m).
  std::vector<Capsule> capsules;
  /// Mesh capsules: at most this many per collision mesh (fitCapsules in capsule_fit.h: the
  /// mesh is split while a capsule reaches more than capsuleTolerance (m) beyond its piece's
  /// extent; the union encloses the mesh); 1 gives one fitCapsule per mesh.
  int maxCapsulesPerMesh = 8;
  double capsuleTolerance = 0.01;
  /// Link pairs never checked for self-collision (an SRDF's disable_collisions), besides the
  /// automatic exclusions (see RobotModel::selfCollisionReport).
  std::vector<std::pair<std::string, std::string>> excludedPairs;
  /// Random joint configurations (uniform in the limits, fixed seed) over which a capsule pair
  /// never or always in contact is dropped, as MoveIt's setup assistant does (its default
  /// sampling density, 10000); 0 skips the test.
  int selfCollisionSamples = 10000;
  /// Reference (half-sitting) posture: joint name → value (rad or m); the other joints are 0
  /// clamped into their limits. The base is placed upright with both soles at z ≥ 0 touching 0.
  /// Mimic joints may not be given (they follow their master).
  std::map<std::string, double> referencePosture;
  /// Extra folders in which package://pkg/... mesh names are looked up as <dir>/pkg/...
  std::vector<std::string> packageDirectories;

  /// The frames, sole size and half-sitting posture of the shipped HRP-2-like URDF.
  static RobotFrames hrp2();
};

/// Why a pair of rigid bodies is or is not checked for self-collision (selfCollisionReport).
struct CollisionPairReason {
  std::string linkA, linkB;  ///< the bodies' links (the link carrying the movable joint)
  /// "checked", "adjacent" (joined by one joint, geometry-less bodies between them skipped),
  /// "disabled" (excludedPairs / SRDF), "default" (capsules in contact in the reference
  /// posture, MoveIt's "Default": the description holds that posture collision-free, so the
  /// enclosing capsules are too coarse there), "never" (no contact in any sample), "always"
  /// (contact in every sample).
  std::string reason;
  double contactFraction = 0.0;  ///< fraction of the random samples with contact (-1: not run)
};

/// Forward kinematics of every link for one q, reused by Jacobian queries.
struct RobotState {
  Eigen::VectorXd q;
  std::vector<Eigen::Isometry3d> linkPoses;  ///< link → world
  /// World-frame axis and origin of each kinematic joint (independent and mimic; internal
  /// order, not q's).
  std::vector<Eigen::Vector3d> jointAxes;
  std::vector<Eigen::Vector3d> jointOrigins;
  Eigen::Matrix3d baseAngularColumns;  ///< ω per unit (roll, pitch, yaw) rate
};

class RobotModel {
 public:
  enum class JointType { Revolute, Continuous, Prismatic };

  RobotModel() = default;
  /// Throws std::runtime_error if the file cannot be read, std::invalid_argument (naming the
  /// file and the problem) if it is not a valid URDF, a frame is missing or the robot has no
  /// mass.
  static RobotModel fromUrdfFile(const std::string& path, const RobotFrames& frames = {});
  /// `sourceName` names the text in error messages; relative collision-mesh filenames are
  /// resolved against `baseDirectory` (fromUrdfFile passes the URDF's folder; see
  /// resolveMeshFilename in mesh_bounds.h).
  static RobotModel fromUrdfString(const std::string& xml, const RobotFrames& frames = {},
                                   const std::string& sourceName = "<URDF string>",
                                   const std::string& baseDirectory = ".");
  /// The shipped HRP-2-like humanoid (embedded copy of python/humanoid_nbv/data/hrp2_like.urdf)
  /// with RobotFrames::hrp2().
  static RobotModel hrp2Default();
  /// Path of the shipped URDF inside a source tree (tests pass HNBV_SOURCE_DIR).
  static std::string hrp2UrdfPath(const std::string& sourceDir);

  const std::string& name() const { return name_; }
  int nq() const { return 6 + static_cast<int>(jointNames_.size()); }
  /// Independent joints (mimic joints excluded).
  int numJoints() const { return static_cast<int>(jointNames_.size()); }
  const std::vector<std::string>& jointNames() const { return jointNames_; }
  /// Index in q of a joint (6 + its rank); throws std::invalid_argument if unknown or mimic.
  int jointIndex(const std::string& joint) const;
  /// Mimic joints: name → (master joint name, multiplier, offset).
  struct Mimic {
    std::string master;
    double multiplier = 1.0, offset = 0.0;
  };
  const std::map<std::string, Mimic>& mimicJoints() const { return mimics_; }
  /// Lower and upper bounds of q (nq,): ±infinity for the base and continuous joints; a
  /// master's bounds are narrowed so that its mimic joints stay within theirs.
  const Eigen::VectorXd& lowerLimits() const { return lower_; }
  const Eigen::VectorXd& upperLimits() const { return upper_; }
  double totalMass() const { return totalMass_; }
  const RobotFrames& frames() const { return frames_; }

  /// Every link (frame) name, in topological order (index = frame index).
  const std::vector<std::string>& linkNames() const { return linkNames_; }
  bool hasFrame(const std::string& frame) const;
  /// Throws std::invalid_argument naming the frame if it does not exist.
  int frameIndex(const std::string& frame) const;
  int cameraFrame() const { return cameraFrame_; }
  int leftSoleFrame() const { return leftSoleFrame_; }
  int rightSoleFrame() const { return rightSoleFrame_; }
  /// Parent frame index (-1 for the root).
  int parentFrame(int frame) const { return links_[frame].parent; }
  /// The rigid body a frame belongs to: the nearest link at or above it whose parent joint is
  /// movable, or the root (the link named in selfCollisionReport). Throws std::invalid_argument
  /// for an index out of range.
  int bodyFrame(int frame) const;

  /// Half-sitting reference posture (nq,), base at x = y = 0, yaw 0, soles on z = 0.
  const Eigen::VectorXd& halfSitting() const { return reference_; }
  /// Throws std::invalid_argument unless q has nq finite entries.
  void checkConfiguration(const Eigen::VectorXd& q) const;

  void computeState(const Eigen::VectorXd& q, RobotState& state) const;
  RobotState state(const Eigen::VectorXd& q) const;

  /// The achieved camera pose: CameraPose::fromMatrix(framePose(q, cameraFrame())).
  CameraPose cameraPose(const Eigen::VectorXd& q) const;

  Eigen::Isometry3d framePose(const Eigen::VectorXd& q, const std::string& frame) const;
  Eigen::Isometry3d framePose(const Eigen::VectorXd& q, int frame) const;
  /// 6 × nq Jacobian of the frame's origin and orientation (see the file comment).
  Eigen::Matrix<double, 6, Eigen::Dynamic> frameJacobian(const Eigen::VectorXd& q,
                                                         const std::string& frame) const;
  Eigen::Matrix<double, 6, Eigen::Dynamic> frameJacobian(const Eigen::VectorXd& q, int frame) const;
  /// 6 × nq Jacobian of a world point `point` rigidly attached to `frame` (rows 0-2: ∂point/∂q,
  /// rows 3-5: ω of the frame).
  Eigen::Matrix<double, 6, Eigen::Dynamic> pointJacobian(const RobotState& state, int frame,
                                                         const Eigen::Vector3d& point) const;
  /// Indices of q that move `frame` (the base's 6 and the joints on its chain), increasing.
  const std::vector<int>& frameSupport(int frame) const { return support_[frame]; }

  /// Centre of mass (world, m) and its 3 × nq Jacobian.
  Eigen::Vector3d centerOfMass(const Eigen::VectorXd& q) const;
  Eigen::Vector3d centerOfMass(const RobotState& state) const;
  Eigen::Matrix3Xd centerOfMassJacobian(const Eigen::VectorXd& q) const;
  Eigen::Matrix3Xd centerOfMassJacobian(const RobotState& state) const;

  /// Collision capsules (link frames) and the capsule index pairs checked for self-collision.
  const std::vector<Capsule>& capsules() const { return capsules_; }
  const std::vector<std::pair<int, int>>& selfCollisionPairs() const { return pairs_; }
  /// Every pair of rigid bodies that carry capsules, and whether (and why not) it is checked.
  const std::vector<CollisionPairReason>& selfCollisionReport() const { return pairReport_; }
  /// Capsule endpoints in the world frame for one state.
  std::pair<Eigen::Vector3d, Eigen::Vector3d> capsuleSegment(const RobotState& state,
                                                             int capsule) const;
  /// Every capsule's world segment for one state (capsule order).
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> capsuleSegments(
      const RobotState& state) const;
  /// A lower bound (m) on the clearance (distance − radii) of capsules i and j given their
  /// world segments: from the spheres around the segments' midpoints; cheap broad phase.
  double clearanceLowerBound(const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& seg,
                             int i, int j) const;
  /// The same bounding spheres for every capsule at once, (4, capsules): rows 0-2 the world
  /// midpoint of the segment (m), row 3 half its length plus the radius (m). Then
  /// |c_i − c_j| − r_i − r_j is clearanceLowerBound(seg, i, j) without recomputing the
  /// spheres per pair (the broad phase over the thousands of pairs of a robot with several
  /// capsules per mesh).
  Eigen::Matrix4Xd boundingSpheres(
      const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& seg) const;

  /// Sole rectangle corners (world, m) for one state: 4 for the left sole then 4 for the right,
  /// each inset by `inset` (m) on every side.
  std::vector<Eigen::Vector3d> soleCorners(const RobotState& state, double inset = 0.0) const;

 private:
  struct Link {
    std::string name;
    int parent = -1;
    int joint = -1;  // movable joint between parent and this link, -1 when fixed (or root)
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // joint frame in parent frame
    double mass = 0.0;
    Eigen::Vector3d com = Eigen::Vector3d::Zero();  // link frame
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  };
  struct Joint {  // a kinematic joint: independent (multiplier 1, offset 0) or mimic
    std::string name;
    JointType type = JointType::Revolute;
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the child link frame
    int link = -1;
    int q = -1;  // index in q of the coordinate that drives it
    double multiplier = 1.0, offset = 0.0;
  };

  void finish(const std::string& sourceName);
  void choosePairs(const std::string& sourceName);

  std::string name_;
  RobotFrames frames_;
  std::vector<Link> links_;
  std::vector<std::string> linkNames_;
  std::map<std::string, int> linkIndex_;
  std::vector<Joint> joints_;            // kinematic joints (independent and mimic)
  std::vector<std::string> jointNames_;  // independent joints, q[6..] order
  std::map<std::string, Mimic> mimics_;
  std::vector<std::vector<int>> support_;
  Eigen::VectorXd lower_, upper_, reference_;
  double totalMass_ = 0.0;
  int cameraFrame_ = -1, leftSoleFrame_ = -1, rightSoleFrame_ = -1;
  std::vector<Capsule> capsules_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<CollisionPairReason> pairReport_;
};

}  // namespace hnbv
