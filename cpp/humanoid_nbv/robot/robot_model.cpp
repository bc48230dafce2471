#include "humanoid_nbv/robot/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/robot/geometry.h"
#include "humanoid_nbv/robot/mesh_bounds.h"

namespace hnbv {

namespace detail {
extern const char* const kHrp2UrdfText;
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

/// Collects urdfdom's console_bridge messages so that a parse error can name the problem.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      if (!messages.empty()) messages += "; ";
      messages += text;
    }
  }
  std::string messages;
};

std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

/// Capsule around the longest edge of a box through its centre, with the radius of the
/// cross-section's half-diagonal: it encloses the box. `centre` and `dims` in the element frame.
void capsuleAroundBox(const Eigen::Vector3d& centre, const Eigen::Vector3d& dims,
                      Eigen::Vector3d& halfAxis, double& radius, Eigen::Vector3d& offset) {
  int longest = 0;
  dims.maxCoeff(&longest);
  double sq = 0.0;
  for (int k = 0; k < 3; ++k)
    if (k != longest) sq += 0.25 * dims[k] * dims[k];
  radius = std::sqrt(sq);
  halfAxis = Eigen::Vector3d::Zero();
  halfAxis[longest] = 0.5 * dims[longest];
  offset = centre;
}

/// Capsule enclosing one URDF collision element, in the link frame. Meshes get the capsule
/// around their (scaled) vertex bounding box; their files are found with resolveMeshFilename
/// from `baseDirectory`, and a missing or unreadable one is an error naming the link.
bool capsuleFromCollision(const urdf::Collision& collision, const std::string& linkName,
                          const std::string& sourceName, const std::string& baseDirectory,
                          Capsule& out) {
  if (!collision.geometry) return false;
  const Eigen::Isometry3d t = toIsometry(collision.origin);
  Eigen::Vector3d halfAxis = Eigen::Vector3d::Zero(), offset = Eigen::Vector3d::Zero();
  double radius = 0.0;
  switch (collision.geometry->type) {
    case urdf::Geometry::SPHERE:
      radius = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*collision.geometry);
      radius = c.radius;
      halfAxis = Eigen::Vector3d(0, 0, 0.5 * c.length);
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*collision.geometry);
      capsuleAroundBox(Eigen::Vector3d::Zero(), Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z),
                       halfAxis, radius, offset);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
      const std::string path = resolveMeshFilename(mesh.filename, baseDirectory);
      requireArg(!path.empty(), sourceName, ": link '", linkName, "': collision mesh '",
                 mesh.filename,
                 "' not found (set ROS_PACKAGE_PATH for package:// names, or give the capsules "
                 "explicitly)");
      Eigen::AlignedBox3d box;
      try {
        box = meshVertexBounds(path);
      } catch (const std::exception& e) {
        throw std::invalid_argument(concat(sourceName, ": link '", linkName, "': ", e.what()));
      }
      const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      const Eigen::Vector3d a = box.min().cwiseProduct(scale), b = box.max().cwiseProduct(scale);
      capsuleAroundBox(0.5 * (a + b), (b - a).cwiseAbs(), halfAxis, radius, offset);
      break;
    }
    default:
      return false;
  }
  out.a = t * (offset - halfAxis);
  out.b = t * (offset + halfAxis);
  out.radius = radius;
  return true;
}

Eigen::Matrix3d axisRotation(const Eigen::Vector3d& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis).toRotationMatrix();
}

}  // namespace

RobotFrames RobotFrames::hrp2() {
  RobotFrames f;
  f.camera = "camera";
  f.leftSole = "l_sole";
  f.rightSole = "r_sole";
  f.soleLength = 0.2172;
  f.soleWidth = 0.138;
  // The usual HRP-2 half-sitting (deg).
  auto& r = f.referencePosture;
  for (const char* side : {"l_", "r_"}) {
    const std::string p = side;
    const double s = p == "l_" ? 1.0 : -1.0;
    r[p + "hip_yaw"] = 0.0;
    r[p + "hip_roll"] = 0.0;
    r[p + "hip_pitch"] = -26.0 * kDeg;
    r[p + "knee"] = 50.0 * kDeg;
    r[p + "ankle_pitch"] = -24.0 * kDeg;
    r[p + "ankle_roll"] = 0.0;
    r[p + "shoulder_pitch"] = 15.0 * kDeg;
    r[p + "shoulder_roll"] = s * 10.0 * kDeg;
    r[p + "shoulder_yaw"] = 0.0;
    r[p + "elbow"] = -30.0 * kDeg;
    r[p + "wrist_yaw"] = 0.0;
    r[p + "wrist_pitch"] = 0.0;
    r[p + "gripper"] = s * 10.0 * kDeg;
  }
  return f;
}

RobotModel RobotModel::hrp2Default() {
  return fromUrdfString(detail::kHrp2UrdfText, RobotFrames::hrp2(), "hrp2_like.urdf (built in)");
}

std::string RobotModel::hrp2UrdfPath(const std::string& sourceDir) {
  return sourceDir + "/python/humanoid_nbv/data/hrp2_like.urdf";
}

RobotModel RobotModel::fromUrdfFile(const std::string& path, const RobotFrames& frames) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(concat("cannot read URDF file '", path, "'"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const auto slash = path.find_last_of('/');
  const std::string directory = slash == std::string::npos ? "." : path.substr(0, slash);
  return fromUrdfString(buffer.str(), frames, concat("URDF file '", path, "'"), directory);
}

RobotModel RobotModel::fromUrdfString(const std::string& xml, const RobotFrames& frames,
                                      const std::string& sourceName,
                                      const std::string& baseDirectory) {
  urdf::ModelInterfaceSharedPtr urdf;
  std::string parserMessages;
  {
    std::lock_guard<std::mutex> lock(parseMutex());
    CaptureHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      handler.messages += e.what();
      urdf.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    parserMessages = handler.messages;
  }
  requireArg(urdf != nullptr, sourceName, " is not a valid URDF: ",
             parserMessages.empty() ? "the parser rejected it" : parserMessages);
  requireArg(urdf->getRoot() != nullptr, sourceName, " has no root link");

  RobotModel m;
  m.name_ = urdf->getName();
  m.frames_ = frames;
  // Depth-first from the root, children in the parser's order.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{urdf->getRoot(), -1}};
  std::vector<std::pair<std::string, Capsule>> urdfCapsules;
  while (!stack.empty()) {
    auto [link, parent] = stack.back();
    stack.pop_back();
    Link l;
    l.name = link->name;
    l.parent = parent;
    if (const auto joint = link->parent_joint) {
      l.origin = toIsometry(joint->parent_to_joint_origin_transform);
      switch (joint->type) {
        case urdf::Joint::FIXED:
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          Joint j;
          j.name = joint->name;
          j.type = joint->type == urdf::Joint::REVOLUTE     ? JointType::Revolute
                   : joint->type == urdf::Joint::CONTINUOUS ? JointType::Continuous
                                                            : JointType::Prismatic;
          Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
          requireArg(axis.norm() > 1e-9, sourceName, ": joint '", joint->name, "' has a zero axis");
          j.axis = axis.normalized();
          j.link = static_cast<int>(m.links_.size());
          double lo = -kInf, hi = kInf;
          if (j.type != JointType::Continuous) {
            requireArg(joint->limits != nullptr, sourceName, ": joint '", joint->name,
                       "' has no <limit>");
            lo = joint->limits->lower;
            hi = joint->limits->upper;
            requireArg(std::isfinite(lo) && std::isfinite(hi) && lo <= hi, sourceName, ": joint '",
                       joint->name, "' has invalid limits [", lo, ", ", hi, "]");
          }
          l.joint = static_cast<int>(m.joints_.size());
          m.joints_.push_back(j);
          m.jointNames_.push_back(j.name);
          m.lower_.conservativeResize(6 + m.joints_.size());
          m.upper_.conservativeResize(6 + m.joints_.size());
          m.lower_[5 + m.joints_.size()] = lo;
          m.upper_[5 + m.joints_.size()] = hi;
          break;
        }
        default:
          throw std::invalid_argument(concat(
              sourceName, ": joint '", joint->name,
              "' is floating or planar, which is not supported (the root is the floating base)"));
      }
    }
    if (link->inertial) {
      l.mass = link->inertial->mass;
      requireArg(std::isfinite(l.mass) && l.mass >= 0.0, sourceName, ": link '", link->name,
                 "' has a negative or invalid mass");
      const Eigen::Isometry3d t = toIsometry(link->inertial->origin);
      l.com = t.translation();
      const auto& in = *link->inertial;
      Eigen::Matrix3d inertia;
      inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      l.inertia = t.linear() * inertia * t.linear().transpose();
    }
    // Explicit capsules replace the URDF's collision geometry, whose mesh files then need not
    // exist on this machine.
    if (frames.capsules.empty()) {
      for (const auto& collision : link->collision_array) {
        Capsule c;
        if (collision &&
            capsuleFromCollision(*collision, link->name, sourceName, baseDirectory, c)) {
          c.link = link->name;
          urdfCapsules.emplace_back(link->name, c);
        }
      }
      if (link->collision_array.empty() && link->collision) {
        Capsule c;
        if (capsuleFromCollision(*link->collision, link->name, sourceName, baseDirectory, c)) {
          c.link = link->name;
          urdfCapsules.emplace_back(link->name, c);
        }
      }
    }
    const int index = static_cast<int>(m.links_.size());
    m.linkIndex_[l.name] = index;
    m.linkNames_.push_back(l.name);
    m.links_.push_back(l);
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.emplace_back(*it, index);
  }
  m.lower_.conservativeResize(6 + m.joints_.size());
  m.upper_.conservativeResize(6 + m.joints_.size());
  m.lower_.head<6>().setConstant(-kInf);
  m.upper_.head<6>().setConstant(kInf);
  if (frames.capsules.empty()) {
    for (auto& [name, c] : urdfCapsules) m.capsules_.push_back(c);
  } else {
    m.capsules_ = frames.capsules;
  }
  m.finish(sourceName);
  return m;
}

void RobotModel::finish(const std::string& sourceName) {
  auto lookup = [&](const std::string& frame, const char* role) {
    auto it = linkIndex_.find(frame);
    if (it == linkIndex_.end()) {
      std::string names;
      for (std::size_t i = 0; i < linkNames_.size() && i < 60; ++i)
        names += (i ? ", " : "") + linkNames_[i];
      throw std::invalid_argument(concat(sourceName, ": the ", role, " frame '", frame,
                                         "' is not a link of the URDF (links: ", names, ")"));
    }
    return it->second;
  };
  cameraFrame_ = lookup(frames_.camera, "camera");
  leftSoleFrame_ = lookup(frames_.leftSole, "left sole");
  rightSoleFrame_ = lookup(frames_.rightSole, "right sole");
  requireArg(leftSoleFrame_ != rightSoleFrame_, sourceName,
             ": the left and right sole frames are the same link '", frames_.leftSole, "'");
  requireArg(frames_.soleLength > 0 && frames_.soleWidth > 0, sourceName,
             ": the sole size must be positive, got ", frames_.soleLength, " x ",
             frames_.soleWidth);

  totalMass_ = 0.0;
  for (const Link& l : links_) totalMass_ += l.mass;
  requireArg(totalMass_ > 0.0, sourceName,
             ": the robot has no mass (no link has an <inertial> mass > 0), so its centre of "
             "mass is undefined");

  support_.assign(links_.size(), {});
  for (std::size_t i = 0; i < links_.size(); ++i) {
    std::vector<int> s{0, 1, 2, 3, 4, 5};
    for (int k = static_cast<int>(i); k >= 0; k = links_[k].parent)
      if (links_[k].joint >= 0) s.push_back(6 + links_[k].joint);
    std::sort(s.begin(), s.end());
    support_[i] = s;
  }

  for (auto& [joint, value] : frames_.referencePosture) {
    (void)value;
    jointIndex(joint);  // throws naming an unknown joint
  }
  reference_ = Eigen::VectorXd::Zero(nq());
  for (int j = 0; j < numJoints(); ++j) {
    auto it = frames_.referencePosture.find(jointNames_[j]);
    double v = it == frames_.referencePosture.end() ? 0.0 : it->second;
    reference_[6 + j] = std::clamp(v, lower_[6 + j], upper_[6 + j]);
  }
  {
    const RobotState s = state(reference_);
    reference_[2] = -std::min(s.linkPoses[leftSoleFrame_].translation().z(),
                              s.linkPoses[rightSoleFrame_].translation().z());
  }

  for (Capsule& c : capsules_) {
    c.linkIndex = lookup(c.link, "capsule");
    requireArg(c.radius >= 0.0 && c.a.allFinite() && c.b.allFinite(), sourceName,
               ": capsule on link '", c.link, "' has an invalid radius or endpoints");
  }

  // Self-collision pairs: capsules on distinct rigid bodies, not joined by a single joint, not
  // excluded by name, and apart in the reference posture.
  auto body = [&](int link) {  // the link that carries the movable joint (rigid body id)
    while (links_[link].joint < 0 && links_[link].parent >= 0) link = links_[link].parent;
    return link;
  };
  std::set<std::pair<int, int>> excluded;
  for (const auto& [a, b] : frames_.excludedPairs) {
    const int ia = body(lookup(a, "excluded pair")), ib = body(lookup(b, "excluded pair"));
    excluded.insert({std::min(ia, ib), std::max(ia, ib)});
  }
  const RobotState ref = state(reference_);
  pairs_.clear();
  for (int i = 0; i < static_cast<int>(capsules_.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(capsules_.size()); ++j) {
      const int bi = body(capsules_[i].linkIndex), bj = body(capsules_[j].linkIndex);
      if (bi == bj) continue;
      const int pi = links_[bi].parent >= 0 ? body(links_[bi].parent) : -1;
      const int pj = links_[bj].parent >= 0 ? body(links_[bj].parent) : -1;
      if (pi == bj || pj == bi) continue;
      if (excluded.count({std::min(bi, bj), std::max(bi, bj)})) continue;
      const auto [a0, a1] = capsuleSegment(ref, i);
      const auto [b0, b1] = capsuleSegment(ref, j);
      if (segmentDistance(a0, a1, b0, b1) <
          capsules_[i].radius + capsules_[j].radius + frames_.pairExclusionSlack)
        continue;
      pairs_.emplace_back(i, j);
    }
  }
}

int RobotModel::jointIndex(const std::string& joint) const {
  auto it = std::find(jointNames_.begin(), jointNames_.end(), joint);
  requireArg(it != jointNames_.end(), "robot '", name_, "' has no movable joint '", joint, "'");
  return 6 + static_cast<int>(it - jointNames_.begin());
}

bool RobotModel::hasFrame(const std::string& frame) const { return linkIndex_.count(frame) > 0; }

int RobotModel::frameIndex(const std::string& frame) const {
  auto it = linkIndex_.find(frame);
  requireArg(it != linkIndex_.end(), "robot '", name_, "' has no frame (link) '", frame, "'");
  return it->second;
}

void RobotModel::checkConfiguration(const Eigen::VectorXd& q) const {
  requireArg(q.size() == nq(), "configuration q must have ", nq(), " entries (6 base + ",
             numJoints(), " joints), got ", q.size());
  requireArg(q.allFinite(), "configuration q must be finite (no NaN or infinity)");
}

void RobotModel::computeState(const Eigen::VectorXd& q, RobotState& s) const {
  checkConfiguration(q);
  s.q = q;
  s.linkPoses.resize(links_.size());
  s.jointAxes.resize(joints_.size());
  s.jointOrigins.resize(joints_.size());
  const Eigen::Vector3d rpy = q.segment<3>(3);
  const Eigen::Matrix3d rz = axisRotation(Eigen::Vector3d::UnitZ(), rpy.z());
  const Eigen::Matrix3d rzy = rz * axisRotation(Eigen::Vector3d::UnitY(), rpy.y());
  s.baseAngularColumns.col(0) = rzy.col(0);
  s.baseAngularColumns.col(1) = rz.col(1);
  s.baseAngularColumns.col(2) = Eigen::Vector3d::UnitZ();
  for (std::size_t i = 0; i < links_.size(); ++i) {
    const Link& l = links_[i];
    Eigen::Isometry3d t;
    if (l.parent < 0) {
      t.setIdentity();
      t.translation() = q.head<3>();
      t.linear() = rotationFromEuler(rpy);
    } else {
      t = s.linkPoses[l.parent] * l.origin;
    }
    if (l.joint >= 0) {
      const Joint& j = joints_[l.joint];
      const double v = q[6 + l.joint];
      s.jointOrigins[l.joint] = t.translation();
      s.jointAxes[l.joint] = t.linear() * j.axis;
      if (j.type == JointType::Prismatic) {
        t.translation() += t.linear() * (j.axis * v);
      } else {
        t.linear() = t.linear() * axisRotation(j.axis, v);
      }
    }
    s.linkPoses[i] = t;
  }
}

RobotState RobotModel::state(const Eigen::VectorXd& q) const {
  RobotState s;
  computeState(q, s);
  return s;
}

CameraPose RobotModel::cameraPose(const Eigen::VectorXd& q) const {
  return CameraPose::fromMatrix(framePose(q, cameraFrame_).matrix());
}

Eigen::Isometry3d RobotModel::framePose(const Eigen::VectorXd& q, const std::string& frame) const {
  return framePose(q, frameIndex(frame));
}

Eigen::Isometry3d RobotModel::framePose(const Eigen::VectorXd& q, int frame) const {
  requireArg(frame >= 0 && frame < static_cast<int>(links_.size()), "frame index ", frame,
             " out of range");
  return state(q).linkPoses[frame];
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::frameJacobian(const Eigen::VectorXd& q,
                                                                   const std::string& frame) const {
  return frameJacobian(q, frameIndex(frame));
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::frameJacobian(const Eigen::VectorXd& q,
                                                                   int frame) const {
  requireArg(frame >= 0 && frame < static_cast<int>(links_.size()), "frame index ", frame,
             " out of range");
  const RobotState s = state(q);
  return pointJacobian(s, frame, s.linkPoses[frame].translation());
}

Eigen::Matrix<double, 6, Eigen::Dynamic> RobotModel::pointJacobian(const RobotState& s, int frame,
                                                                   const Eigen::Vector3d& p) const {
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac =
      Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, nq());
  jac.block<3, 3>(0, 0).setIdentity();
  const Eigen::Vector3d fromBase = p - s.q.head<3>();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d w = s.baseAngularColumns.col(k);
    jac.block<3, 1>(0, 3 + k) = w.cross(fromBase);
    jac.block<3, 1>(3, 3 + k) = w;
  }
  for (int k = frame; k >= 0; k = links_[k].parent) {
    const int j = links_[k].joint;
    if (j < 0) continue;
    const Eigen::Vector3d& a = s.jointAxes[j];
    if (joints_[j].type == JointType::Prismatic) {
      jac.block<3, 1>(0, 6 + j) = a;
    } else {
      jac.block<3, 1>(0, 6 + j) = a.cross(p - s.jointOrigins[j]);
      jac.block<3, 1>(3, 6 + j) = a;
    }
  }
  return jac;
}

Eigen::Vector3d RobotModel::centerOfMass(const Eigen::VectorXd& q) const {
  return centerOfMass(state(q));
}

Eigen::Vector3d RobotModel::centerOfMass(const RobotState& s) const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].mass > 0) sum += links_[i].mass * (s.linkPoses[i] * links_[i].com);
  return sum / totalMass_;
}

Eigen::Matrix3Xd RobotModel::centerOfMassJacobian(const Eigen::VectorXd& q) const {
  return centerOfMassJacobian(state(q));
}

Eigen::Matrix3Xd RobotModel::centerOfMassJacobian(const RobotState& s) const {
  // Σ m_i ∂c_i/∂q / M, accumulated per joint from the mass-weighted sums of its subtree: the
  // subtree of joint j is every link whose chain passes through j.
  const int n = static_cast<int>(links_.size());
  std::vector<double> subMass(n, 0.0);
  std::vector<Eigen::Vector3d> subMoment(n, Eigen::Vector3d::Zero());  // Σ m_i c_i, world
  for (int i = n - 1; i >= 0; --i) {  // children come after their parents (depth-first order)
    if (links_[i].mass > 0) {
      subMass[i] += links_[i].mass;
      subMoment[i] += links_[i].mass * (s.linkPoses[i] * links_[i].com);
    }
    if (links_[i].parent >= 0) {
      subMass[links_[i].parent] += subMass[i];
      subMoment[links_[i].parent] += subMoment[i];
    }
  }
  Eigen::Matrix3Xd jac = Eigen::Matrix3Xd::Zero(3, nq());
  jac.block<3, 3>(0, 0).setIdentity();
  const Eigen::Vector3d com = subMoment[0] / totalMass_;
  for (int k = 0; k < 3; ++k)
    jac.col(3 + k) = s.baseAngularColumns.col(k).cross(com - s.q.head<3>());
  for (int i = 0; i < n; ++i) {
    const int j = links_[i].joint;
    if (j < 0 || subMass[i] <= 0) continue;
    const Eigen::Vector3d& a = s.jointAxes[j];
    if (joints_[j].type == JointType::Prismatic)
      jac.col(6 + j) = a * (subMass[i] / totalMass_);
    else
      jac.col(6 + j) = a.cross(subMoment[i] - subMass[i] * s.jointOrigins[j]) / totalMass_;
  }
  return jac;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> RobotModel::capsuleSegment(const RobotState& s,
                                                                       int capsule) const {
  const Capsule& c = capsules_[capsule];
  const Eigen::Isometry3d& t = s.linkPoses[c.linkIndex];
  return {t * c.a, t * c.b};
}

std::vector<Eigen::Vector3d> RobotModel::soleCorners(const RobotState& s, double inset) const {
  std::vector<Eigen::Vector3d> out;
  const double hx = 0.5 * frames_.soleLength - inset, hy = 0.5 * frames_.soleWidth - inset;
  for (int frame : {leftSoleFrame_, rightSoleFrame_}) {
    const Eigen::Isometry3d& t = s.linkPoses[frame];
    for (const auto& [sx, sy] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}})
      out.push_back(t * Eigen::Vector3d(sx * hx, sy * hy, 0.0));
  }
  return out;
}

}  // namespace hnbv
