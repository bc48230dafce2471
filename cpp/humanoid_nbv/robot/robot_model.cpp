#include "humanoid_nbv/robot/robot_model.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/robot/capsule_fit.h"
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

/// Points of one URDF collision element in the link frame whose enclosing capsule stands for
/// it: a mesh's (scaled) vertices, a box's corners, a cylinder's rim circles (sampled every
/// 5°), a sphere's centre and axis extremes. Meshes are found with resolveMeshFilename; a
/// missing one returns false with `missing` set, an unreadable one throws naming the link.
bool collisionPoints(const urdf::Collision& collision, const std::string& linkName,
                     const std::string& sourceName, const std::string& baseDirectory,
                     const std::vector<std::string>& packageDirectories,
                     std::vector<Eigen::Vector3d>& points, std::vector<std::vector<int>>& faces,
                     std::string& missing) {
  points.clear();
  faces.clear();
  if (!collision.geometry) return false;
  const Eigen::Isometry3d t = toIsometry(collision.origin);
  switch (collision.geometry->type) {
    case urdf::Geometry::SPHERE: {
      const double r = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      for (int k = 0; k < 3; ++k)
        for (double s : {-r, r}) points.push_back(t * (s * Eigen::Vector3d::Unit(k)));
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(*collision.geometry);
      for (int k = 0; k < 72; ++k) {
        const double a = k * 5.0 * kDeg;
        for (double z : {-0.5 * c.length, 0.5 * c.length})
          points.push_back(t * Eigen::Vector3d(c.radius * std::cos(a), c.radius * std::sin(a), z));
      }
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*collision.geometry);
      for (int k = 0; k < 8; ++k)
        points.push_back(t * Eigen::Vector3d((k & 1 ? 0.5 : -0.5) * b.dim.x,
                                             (k & 2 ? 0.5 : -0.5) * b.dim.y,
                                             (k & 4 ? 0.5 : -0.5) * b.dim.z));
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*collision.geometry);
      const std::string path =
          resolveMeshFilename(mesh.filename, baseDirectory, packageDirectories);
      if (path.empty()) {
        missing = mesh.filename;
        return false;
      }
      MeshSurface surface;
      try {
        surface = meshSurface(path);
      } catch (const std::exception& e) {
        throw std::invalid_argument(concat(sourceName, ": link '", linkName, "': ", e.what()));
      }
      const Eigen::Vector3d scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      points.reserve(surface.vertices.size());
      for (const Eigen::Vector3d& v : surface.vertices) points.push_back(t * v.cwiseProduct(scale));
      faces = std::move(surface.faces);
      break;
    }
    default:
      return false;
  }
  return !points.empty();
}

/// The capsules standing for one collision element: exact for a cylinder and a sphere, around
/// a box's longest edge; for a mesh the tight fit of its vertices (fitCapsule) or, with
/// frames.maxCapsulesPerMesh > 1, the pieces of fitCapsules (their union encloses the mesh).
std::vector<Capsule> capsulesFor(const urdf::Collision& collision,
                                 const std::vector<Eigen::Vector3d>& points,
                                 const std::vector<std::vector<int>>& faces,
                                 const RobotFrames& frames) {
  if (collision.geometry->type == urdf::Geometry::MESH && frames.maxCapsulesPerMesh > 1)
    return fitCapsules(points, faces, frames.maxCapsulesPerMesh, frames.capsuleTolerance);
  const Eigen::Isometry3d t = toIsometry(collision.origin);
  Capsule c;
  switch (collision.geometry->type) {
    case urdf::Geometry::SPHERE:
      c.a = c.b = t.translation();
      c.radius = static_cast<const urdf::Sphere&>(*collision.geometry).radius;
      break;
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*collision.geometry);
      c.a = t * Eigen::Vector3d(0, 0, -0.5 * cyl.length);
      c.b = t * Eigen::Vector3d(0, 0, 0.5 * cyl.length);
      c.radius = cyl.radius;
      break;
    }
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*collision.geometry);
      std::vector<Eigen::Vector3d> local;
      for (const auto& p : points) local.push_back(t.inverse() * p);
      c = boundingBoxCapsule(local);
      c.a = t * c.a;
      c.b = t * c.b;
      (void)b;
      break;
    }
    default:
      c = fitCapsule(points);
  }
  return {c};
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

  requireArg(frames.maxCapsulesPerMesh >= 1, sourceName, ": maxCapsulesPerMesh must be >= 1, got ",
             frames.maxCapsulesPerMesh);
  requireArg(frames.capsuleTolerance > 0.0 && std::isfinite(frames.capsuleTolerance), sourceName,
             ": capsuleTolerance must be > 0 m, got ", frames.capsuleTolerance);
  RobotModel m;
  m.name_ = urdf->getName();
  m.frames_ = frames;
  // Depth-first from the root, children in the parser's order.
  std::vector<std::pair<urdf::LinkConstSharedPtr, int>> stack{{urdf->getRoot(), -1}};
  std::vector<double> lower, upper;  // per kinematic joint
  std::map<std::string, urdf::JointMimicSharedPtr> mimicTags;
  std::map<std::string, std::vector<std::vector<Eigen::Vector3d>>> geometry;  // link → elements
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
          if (joint->mimic) {
            mimicTags[j.name] = joint->mimic;
          } else {
            j.q = 6 + static_cast<int>(m.jointNames_.size());
            m.jointNames_.push_back(j.name);
          }
          l.joint = static_cast<int>(m.joints_.size());
          m.joints_.push_back(j);
          lower.push_back(lo);
          upper.push_back(hi);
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
    // Collision geometry → capsules. Explicit capsules replace it; its files then need not
    // exist on this machine, but those that do are read to check that the capsules enclose.
    std::vector<urdf::CollisionSharedPtr> elements = link->collision_array;
    if (elements.empty() && link->collision) elements.push_back(link->collision);
    for (const auto& collision : elements) {
      if (!collision) continue;
      std::vector<Eigen::Vector3d> points;
      std::vector<std::vector<int>> faces;
      std::string missing;
      const bool have = collisionPoints(*collision, link->name, sourceName, baseDirectory,
                                        frames.packageDirectories, points, faces, missing);
      requireArg(have || missing.empty() || !frames.capsules.empty(), sourceName, ": link '",
                 link->name, "': collision mesh '", missing,
                 "' not found (set ROS_PACKAGE_PATH or the robot file's package_dirs for "
                 "package:// names, or give the capsules explicitly)");
      if (!have) continue;
      if (frames.capsules.empty()) {
        for (Capsule& c : capsulesFor(*collision, points, faces, frames)) {
          c.link = link->name;
          m.capsules_.push_back(c);
        }
      }
      geometry[link->name].push_back(std::move(points));
    }
    const int index = static_cast<int>(m.links_.size());
    m.linkIndex_[l.name] = index;
    m.linkNames_.push_back(l.name);
    m.links_.push_back(l);
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.emplace_back(*it, index);
  }

  // Mimic joints: q index of the independent joint at the end of the chain, composed
  // multiplier and offset (v = multiplier · v_master + offset).
  std::map<std::string, int> kinematic;
  for (int j = 0; j < static_cast<int>(m.joints_.size()); ++j) kinematic[m.joints_[j].name] = j;
  for (Joint& j : m.joints_) {
    if (j.q >= 0) continue;
    double mult = 1.0, off = 0.0;
    std::string current = j.name;
    for (int depth = 0;; ++depth) {
      requireArg(depth <= static_cast<int>(m.joints_.size()), sourceName, ": the mimic joints of '",
                 j.name, "' form a cycle");
      const auto tag = mimicTags.find(current);
      if (tag == mimicTags.end()) break;
      const std::string& master = tag->second->joint_name;
      requireArg(kinematic.count(master) > 0, sourceName, ": joint '", current, "' mimics '",
                 master, "', which is not a movable joint of the URDF");
      requireArg(std::isfinite(tag->second->multiplier) && std::isfinite(tag->second->offset),
                 sourceName, ": joint '", current, "' has a non-finite <mimic> multiplier/offset");
      off = off + mult * tag->second->offset;
      mult *= tag->second->multiplier;
      current = master;
    }
    const Joint& master = m.joints_[kinematic[current]];
    j.q = master.q;
    j.multiplier = mult;
    j.offset = off;
    m.mimics_[j.name] = {current, mult, off};
  }
  m.lower_ = Eigen::VectorXd::Constant(m.nq(), -kInf);
  m.upper_ = Eigen::VectorXd::Constant(m.nq(), kInf);
  for (int j = 0; j < static_cast<int>(m.joints_.size()); ++j) {
    const Joint& jt = m.joints_[j];
    if (jt.multiplier == 0.0) continue;
    // lower ≤ mult · q + offset ≤ upper, solved for q.
    double lo = (lower[j] - jt.offset) / jt.multiplier, hi = (upper[j] - jt.offset) / jt.multiplier;
    if (lo > hi) std::swap(lo, hi);
    m.lower_[jt.q] = std::max(m.lower_[jt.q], lo);
    m.upper_[jt.q] = std::min(m.upper_[jt.q], hi);
  }
  for (int i = 6; i < m.nq(); ++i)
    requireArg(m.lower_[i] <= m.upper_[i], sourceName, ": joint '", m.jointNames_[i - 6],
               "' has no value that keeps its mimic joints within their limits");

  // Optical camera convention: a fixed child link in the body convention (x forward = optical
  // z, y left = −optical x, z up = −optical y).
  requireArg(frames.cameraConvention == "body" || frames.cameraConvention == "optical", sourceName,
             ": camera convention must be 'body' or 'optical', got '", frames.cameraConvention,
             "'");
  if (frames.cameraConvention == "optical") {
    auto it = m.linkIndex_.find(frames.camera);
    requireArg(it != m.linkIndex_.end(), sourceName, ": the camera frame '", frames.camera,
               "' is not a link of the URDF");
    Link l;
    l.name = frames.camera + "/hnbv_body";
    l.parent = it->second;
    Eigen::Matrix3d r;
    r.col(0) = Eigen::Vector3d::UnitZ();
    r.col(1) = -Eigen::Vector3d::UnitX();
    r.col(2) = -Eigen::Vector3d::UnitY();
    l.origin.linear() = r;
    m.linkIndex_[l.name] = static_cast<int>(m.links_.size());
    m.linkNames_.push_back(l.name);
    m.links_.push_back(l);
  }

  // Sole size from the feet's collision geometry.
  if (frames.soleLength == 0.0 && frames.soleWidth == 0.0) {
    double length = kInf, width = kInf;
    for (const std::string& soleName : {frames.leftSole, frames.rightSole}) {
      auto sole = m.linkIndex_.find(soleName);
      requireArg(sole != m.linkIndex_.end(), sourceName, ": the sole frame '", soleName,
                 "' is not a link of the URDF");
      auto bodyOf = [&](int link) {
        while (m.links_[link].joint < 0 && m.links_[link].parent >= 0) link = m.links_[link].parent;
        return link;
      };
      const int body = bodyOf(sole->second);
      auto inBody = [&](int link) {  // pose of `link` in the body frame
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        for (int k = link; k != body; k = m.links_[k].parent) t = m.links_[k].origin * t;
        return t;
      };
      const Eigen::Isometry3d soleInBody = inBody(sole->second);
      std::vector<Eigen::Vector3d> pts;
      for (const auto& [linkName, elements] : geometry) {
        const int li = m.linkIndex_.at(linkName);
        if (bodyOf(li) != body) continue;
        const Eigen::Isometry3d t = soleInBody.inverse() * inBody(li);
        for (const auto& e : elements)
          for (const auto& p : e) pts.push_back(t * p);
      }
      requireArg(!pts.empty(), sourceName, ": the sole size cannot be derived: the body of '",
                 soleName, "' has no readable collision geometry (give sole_size)");
      double zmin = kInf;
      for (const auto& p : pts) zmin = std::min(zmin, p.z());
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
      for (const auto& p : pts) {
        if (p.z() > zmin + 0.005) continue;
        lo = lo.cwiseMin(p.head<2>());
        hi = hi.cwiseMax(p.head<2>());
      }
      requireArg(std::abs(zmin) < 0.01, sourceName,
                 ": the sole size cannot be derived: the "
                 "collision geometry of '",
                 soleName, "' reaches ", zmin,
                 " m along its z, not its plane z = 0 (give sole_size)");
      length = std::min(length, 2.0 * std::min(hi.x(), -lo.x()));
      width = std::min(width, 2.0 * std::min(hi.y(), -lo.y()));
    }
    requireArg(length > 0 && width > 0, sourceName,
               ": the sole size cannot be derived: the "
               "sole frames are not inside their foot's contact area (give sole_size)");
    m.frames_.soleLength = length;
    m.frames_.soleWidth = width;
  }

  if (!frames.capsules.empty()) {
    m.capsules_ = frames.capsules;
    // Each explicit capsule set must enclose its link's readable collision geometry.
    for (const auto& [link, elements] : geometry) {
      std::vector<Capsule> own;
      for (const Capsule& c : frames.capsules)
        if (c.link == link) own.push_back(c);
      for (const auto& points : elements) {
        double worst = 0.0;
        for (const Eigen::Vector3d& p : points) {
          double best = kInf;
          for (const Capsule& c : own) best = std::min(best, capsuleExcess(c, {p}));
          worst = std::max(worst, best);
        }
        requireArg(worst <= 1e-6, sourceName, ": the explicit capsules of link '", link,
                   "' do not enclose its collision geometry (a vertex lies ",
                   std::isfinite(worst) ? concat(worst, " m outside")
                                        : std::string("outside: "
                                                      "the link has none"),
                   ")");
      }
    }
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
  cameraFrame_ =
      lookup(frames_.cameraConvention == "optical" ? frames_.camera + "/hnbv_body" : frames_.camera,
             "camera");
  leftSoleFrame_ = lookup(frames_.leftSole, "left sole");
  rightSoleFrame_ = lookup(frames_.rightSole, "right sole");
  requireArg(leftSoleFrame_ != rightSoleFrame_, sourceName,
             ": the left and right sole frames are the same link '", frames_.leftSole, "'");
  requireArg(frames_.soleLength > 0 && frames_.soleWidth > 0, sourceName,
             ": the sole size must be positive, got ", frames_.soleLength, " x ",
             frames_.soleWidth);
  requireArg(frames_.selfCollisionSamples >= 0, sourceName,
             ": selfCollisionSamples must be >= 0, got ", frames_.selfCollisionSamples);

  totalMass_ = 0.0;
  for (const Link& l : links_) totalMass_ += l.mass;
  requireArg(totalMass_ > 0.0, sourceName,
             ": the robot has no mass (no link has an <inertial> mass > 0), so its centre of "
             "mass is undefined");

  support_.assign(links_.size(), {});
  for (std::size_t i = 0; i < links_.size(); ++i) {
    std::vector<int> s{0, 1, 2, 3, 4, 5};
    for (int k = static_cast<int>(i); k >= 0; k = links_[k].parent)
      if (links_[k].joint >= 0 && joints_[links_[k].joint].multiplier != 0.0)
        s.push_back(joints_[links_[k].joint].q);
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    support_[i] = s;
  }

  for (auto& [joint, value] : frames_.referencePosture) {
    requireArg(mimics_.count(joint) == 0, sourceName, ": reference posture: joint '", joint,
               "' is a mimic joint of '", mimics_.count(joint) ? mimics_.at(joint).master : "",
               "' (give its master instead)");
    requireArg(std::isfinite(value), sourceName, ": reference posture: joint '", joint,
               "' has a non-finite value");
    if (std::find(jointNames_.begin(), jointNames_.end(), joint) == jointNames_.end())
      throw std::invalid_argument(concat(sourceName,
                                         ": reference posture: the robot has no "
                                         "movable joint '",
                                         joint, "'"));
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
    requireArg(c.radius >= 0.0 && std::isfinite(c.radius) && c.a.allFinite() && c.b.allFinite(),
               sourceName, ": capsule on link '", c.link, "' has an invalid radius or endpoints");
  }
  for (const auto& [a, b] : frames_.excludedPairs) {
    lookup(a, "excluded pair");
    lookup(b, "excluded pair");
  }
  choosePairs(sourceName);
}

void RobotModel::choosePairs(const std::string& sourceName) {
  (void)sourceName;
  // Rigid bodies: a link belongs to the nearest link at or above it that carries a movable
  // joint (or the root).
  auto body = [&](int link) { return bodyFrame(link); };
  std::map<int, std::vector<int>> capsulesOf;  // body → capsule indices
  for (int c = 0; c < static_cast<int>(capsules_.size()); ++c)
    capsulesOf[body(capsules_[c].linkIndex)].push_back(c);
  // Adjacent as in MoveIt: a body and the nearest body above it that has geometry.
  auto geometricParent = [&](int b) {
    for (int p = links_[b].parent; p >= 0; p = links_[p].parent) {
      const int pb = body(p);
      if (capsulesOf.count(pb)) return pb;
      p = pb;
    }
    return -1;
  };
  std::set<std::pair<int, int>> disabled;
  for (const auto& [a, b] : frames_.excludedPairs) {
    const int ia = body(linkIndex_.at(a)), ib = body(linkIndex_.at(b));
    disabled.insert({std::min(ia, ib), std::max(ia, ib)});
  }
  std::vector<int> bodies;
  for (const auto& [b, caps] : capsulesOf) bodies.push_back(b);
  struct Candidate {
    int a, b;
    std::size_t report;
    int contacts = 0;
  };
  std::vector<Candidate> candidates;
  pairReport_.clear();
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    for (std::size_t k = i + 1; k < bodies.size(); ++k) {
      const int a = bodies[i], b = bodies[k];
      CollisionPairReason r{links_[a].name, links_[b].name, "checked", -1.0};
      if (geometricParent(a) == b || geometricParent(b) == a)
        r.reason = "adjacent";
      else if (disabled.count({std::min(a, b), std::max(a, b)}))
        r.reason = "disabled";
      else
        candidates.push_back({a, b, pairReport_.size()});
      pairReport_.push_back(r);
    }
  }
  // Contact between two bodies' capsules in one state (world segments `seg`), after a test
  // of their bounding boxes.
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> seg(capsules_.size());
  std::map<int, Eigen::AlignedBox3d> boxes;
  auto prepare = [&](const RobotState& s) {
    for (int c = 0; c < static_cast<int>(capsules_.size()); ++c) seg[c] = capsuleSegment(s, c);
    for (const auto& [b, caps] : capsulesOf) {
      Eigen::AlignedBox3d box;
      for (int c : caps) {
        const Eigen::Vector3d r = Eigen::Vector3d::Constant(capsules_[c].radius);
        box.extend(seg[c].first - r).extend(seg[c].first + r);
        box.extend(seg[c].second - r).extend(seg[c].second + r);
      }
      boxes[b] = box;
    }
  };
  auto inContact = [&](int a, int b) {
    if (!boxes[a].intersects(boxes[b])) return false;
    for (int ca : capsulesOf[a])
      for (int cb : capsulesOf[b])
        if (segmentDistance(seg[ca].first, seg[ca].second, seg[cb].first, seg[cb].second) <
            capsules_[ca].radius + capsules_[cb].radius)
          return true;
    return false;
  };
  // MoveIt's "default": in contact in the reference posture, which the robot's description
  // holds collision-free — the capsules, which enclose the meshes, are too coarse there.
  prepare(state(reference_));
  std::vector<Candidate> rest;
  for (const Candidate& c : candidates) {
    if (inContact(c.a, c.b))
      pairReport_[c.report].reason = "default";
    else
      rest.push_back(c);
  }
  candidates = std::move(rest);
  // Random configurations: joints uniform in their limits (continuous ones in [-π, π]), the
  // base fixed (self-collision does not depend on it). Fixed seed: deterministic.
  const int samples = frames_.selfCollisionSamples;
  if (samples > 0 && !candidates.empty()) {
    std::mt19937_64 rng(20090101);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(nq());
    RobotState s;
    for (int n = 0; n < samples; ++n) {
      for (int i = 6; i < nq(); ++i) {
        const double lo = std::isfinite(lower_[i]) ? lower_[i] : -kPi;
        const double hi = std::isfinite(upper_[i]) ? upper_[i] : kPi;
        q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
      }
      computeState(q, s);
      prepare(s);
      for (Candidate& c : candidates) c.contacts += inContact(c.a, c.b);
    }
    for (Candidate& c : candidates) {
      CollisionPairReason& r = pairReport_[c.report];
      r.contactFraction = static_cast<double>(c.contacts) / samples;
      if (c.contacts == 0) r.reason = "never";
      if (c.contacts == samples) r.reason = "always";
    }
  }
  pairs_.clear();
  for (const Candidate& c : candidates) {
    if (pairReport_[c.report].reason != "checked") continue;
    for (int ca : capsulesOf[c.a])
      for (int cb : capsulesOf[c.b]) pairs_.emplace_back(std::min(ca, cb), std::max(ca, cb));
  }
  std::sort(pairs_.begin(), pairs_.end());
}

int RobotModel::jointIndex(const std::string& joint) const {
  auto it = std::find(jointNames_.begin(), jointNames_.end(), joint);
  requireArg(it != jointNames_.end(), "robot '", name_, "' has no movable joint '", joint, "'",
             mimics_.count(joint)
                 ? concat(" (it is a mimic joint of '", mimics_.at(joint).master, "')")
                 : std::string());
  return 6 + static_cast<int>(it - jointNames_.begin());
}

int RobotModel::bodyFrame(int frame) const {
  requireArg(frame >= 0 && frame < static_cast<int>(links_.size()), "frame index ", frame,
             " out of range");
  while (links_[frame].joint < 0 && links_[frame].parent >= 0) frame = links_[frame].parent;
  return frame;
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
      const double v = j.multiplier * q[j.q] + j.offset;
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
    const Eigen::Vector3d a = joints_[j].multiplier * s.jointAxes[j];
    const int col = joints_[j].q;  // mimic joints add to their master's column
    if (joints_[j].type == JointType::Prismatic) {
      jac.block<3, 1>(0, col) += a;
    } else {
      jac.block<3, 1>(0, col) += a.cross(p - s.jointOrigins[j]);
      jac.block<3, 1>(3, col) += a;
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
    const Eigen::Vector3d a = joints_[j].multiplier * s.jointAxes[j];
    const int col = joints_[j].q;
    if (joints_[j].type == JointType::Prismatic)
      jac.col(col) += a * (subMass[i] / totalMass_);
    else
      jac.col(col) += a.cross(subMoment[i] - subMass[i] * s.jointOrigins[j]) / totalMass_;
  }
  return jac;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> RobotModel::capsuleSegment(const RobotState& s,
                                                                       int capsule) const {
  const Capsule& c = capsules_[capsule];
  const Eigen::Isometry3d& t = s.linkPoses[c.linkIndex];
  return {t * c.a, t * c.b};
}

std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> RobotModel::capsuleSegments(
    const RobotState& s) const {
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> out;
  out.reserve(capsules_.size());
  for (int c = 0; c < static_cast<int>(capsules_.size()); ++c) out.push_back(capsuleSegment(s, c));
  return out;
}

double RobotModel::clearanceLowerBound(
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& seg, int i, int j) const {
  const Eigen::Vector3d mi = 0.5 * (seg[i].first + seg[i].second);
  const Eigen::Vector3d mj = 0.5 * (seg[j].first + seg[j].second);
  return (mi - mj).norm() - 0.5 * (seg[i].second - seg[i].first).norm() -
         0.5 * (seg[j].second - seg[j].first).norm() - capsules_[i].radius - capsules_[j].radius;
}

Eigen::Matrix4Xd RobotModel::boundingSpheres(
    const std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>& seg) const {
  Eigen::Matrix4Xd out(4, static_cast<Eigen::Index>(seg.size()));
  for (std::size_t c = 0; c < seg.size(); ++c) {
    out.col(c).head<3>() = 0.5 * (seg[c].first + seg[c].second);
    out(3, c) = 0.5 * (seg[c].second - seg[c].first).norm() + capsules_[c].radius;
  }
  return out;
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
