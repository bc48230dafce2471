// The procedural reference scenes of docs/design.md §7 (dimensions documented in scene.h).
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/scene/scene.h"

namespace hnbv {

namespace {

TriangleMesh box(double x0, double y0, double z0, double x1, double y1, double z1) {
  return TriangleMesh::box(
      Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1)));
}

/// Hexahedron from 8 corners indexed like TriangleMesh::box (bit 0, 1, 2 = the three local
/// axes, which must form a right-handed frame), so the faces keep outward normals.
TriangleMesh hexahedron(const Eigen::Vector3d (&c)[8]) {
  TriangleMesh m =
      TriangleMesh::box(Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()));
  for (int i = 0; i < 8; ++i) m.vertices.row(i) = c[i].transpose();
  return m;
}

struct Opening {
  double a0, a1, z0, z1;  // along the wall, and height
};

/// A wall along `axis` (0: x, 1: y) spanning [a0, a1] along it, [t0, t1] across it and
/// [0, height] in z, with rectangular openings (sorted, disjoint), as a set of boxes.
TriangleMesh wall(int axis, double a0, double a1, double t0, double t1, double height,
                  std::vector<Opening> openings) {
  std::sort(openings.begin(), openings.end(),
            [](const Opening& p, const Opening& q) { return p.a0 < q.a0; });
  std::vector<TriangleMesh> parts;
  auto add = [&](double u0, double u1, double z0, double z1) {
    if (u1 - u0 <= 1e-9 || z1 - z0 <= 1e-9) return;
    parts.push_back(axis == 0 ? box(u0, t0, z0, u1, t1, z1) : box(t0, u0, z0, t1, u1, z1));
  };
  double cursor = a0;
  for (const auto& o : openings) {
    add(cursor, o.a0, 0.0, height);
    add(o.a0, o.a1, 0.0, o.z0);
    add(o.a0, o.a1, o.z1, height);
    cursor = o.a1;
  }
  add(cursor, a1, 0.0, height);
  return TriangleMesh::merge(parts);
}

/// Closed triangular prism roof over x ∈ [x0, x1], y ∈ [y0, y1], eaves at z0, ridge (along x,
/// at the middle of y) at z1.
TriangleMesh roof(double x0, double x1, double y0, double y1, double z0, double z1) {
  TriangleMesh m;
  const double ym = 0.5 * (y0 + y1);
  m.vertices.resize(6, 3);
  m.vertices << x0, y0, z0, x0, y1, z0, x0, ym, z1, x1, y0, z0, x1, y1, z0, x1, ym, z1;
  m.faces.resize(8, 3);
  m.faces << 0, 2, 1,    // x−
      3, 4, 5,           // x+
      0, 1, 4, 0, 4, 3,  // underside (ceiling)
      0, 3, 5, 0, 5, 2,  // front slope
      1, 2, 5, 1, 5, 4;  // back slope
  return m;
}

/// Semicircular arch in the xz plane centred at (cx, cy, cz), radius to the middle of the
/// ring, radial thickness `thick`, depth `depth` along y, from angle 0 to π.
TriangleMesh arch(double cx, double cy, double cz, double radius, double thick, double depth,
                  int segments) {
  std::vector<TriangleMesh> parts;
  const double r0 = radius - 0.5 * thick, r1 = radius + 0.5 * thick;
  const double y0 = cy - 0.5 * depth, y1 = cy + 0.5 * depth;
  for (int s = 0; s < segments; ++s) {
    const double a[2] = {kPi * s / segments, kPi * (s + 1) / segments};
    Eigen::Vector3d c[8];
    // bit 0: radial (inner → outer), bit 1: y, bit 2: angle — right-handed (r̂ × ŷ = â).
    for (int i = 0; i < 8; ++i) {
      const double r = (i & 1) ? r1 : r0;
      const double y = (i & 2) ? y1 : y0;
      const double t = (i & 4) ? a[1] : a[0];
      c[i] = Eigen::Vector3d(cx + r * std::cos(t), y, cz + r * std::sin(t));
    }
    parts.push_back(hexahedron(c));
  }
  return TriangleMesh::merge(parts);
}

Scene house() {
  // Outer faces at ±4.03 / ±3.03 and the ceiling at 4.03 m: 3 cm off the 0.1 m and 0.05 m voxel
  // lattices, so no face lies on a voxel boundary (where the occupied voxel would be a coin toss).
  const double X = 4.03, Y = 3.03, h = 4.03, t = 0.2;
  std::vector<TriangleMesh> parts;
  // Front wall (y = −Y): door at the centre, two windows.
  parts.push_back(wall(0, -X, X, -Y, -Y + t, h,
                       {{-3.0, -2.0, 1.2, 2.2}, {-0.6, 0.6, 0.0, 2.2}, {2.0, 3.0, 1.2, 2.2}}));
  // Back wall (y = +Y): two windows.
  parts.push_back(wall(0, -X, X, Y - t, Y, h, {{-2.5, -1.5, 1.2, 2.2}, {1.5, 2.5, 1.2, 2.2}}));
  // Side walls between the front and back walls, one window each.
  parts.push_back(wall(1, -Y + t, Y - t, -X, -X + t, h, {{-0.5, 0.5, 1.2, 2.2}}));
  parts.push_back(wall(1, -Y + t, Y - t, X - t, X, h, {{-0.5, 0.5, 1.2, 2.2}}));
  // Interior wall from the front wall to y = 1 (passage of 1.8 m at the back).
  parts.push_back(box(0.93, -Y + t, 0.0, 1.13, 1.0, h));
  parts.push_back(roof(-X, X, -Y, Y, h, 6.03));
  Scene s;
  s.name = "house";
  s.object = TriangleMesh::merge(parts);
  return s;
}

Scene sculpture() {
  // Dimensions 3 cm off the 0.1 m lattice (see house()).
  std::vector<TriangleMesh> parts;
  parts.push_back(box(-1.23, -1.23, 0.0, 1.23, 1.23, 0.23));
  const double c = 0.83;  // pillar centres at (±c, ±c)
  for (double x : {-c, c})
    for (double y : {-c, c})
      parts.push_back(box(x - 0.15, y - 0.15, 0.23, x + 0.15, y + 0.15, 2.03));
  TriangleMesh pair = TriangleMesh::merge(
      {arch(0.0, -c, 2.03, c, 0.3, 0.3, 12), arch(0.0, c, 2.03, c, 0.3, 0.3, 12)});
  parts.push_back(pair);
  Eigen::Isometry3d quarter = Eigen::Isometry3d::Identity();
  quarter.rotate(Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitZ()));
  parts.push_back(pair.transformed(quarter));
  parts.push_back(TriangleMesh::cylinder(Eigen::Vector3d(0, 0, 0.23), 0.15, 2.0, 16));
  parts.push_back(TriangleMesh::sphere(Eigen::Vector3d(0, 0, 2.6), 0.4, 2));
  Scene s;
  s.name = "sculpture";
  s.object = TriangleMesh::merge(parts);
  return s;
}

Scene small() {
  Scene s;
  s.name = "small";
  s.object = TriangleMesh::merge(
      {box(-0.43, -0.33, 0.0, 0.37, 0.27, 0.63), box(-0.43, -0.33, 0.63, -0.03, 0.27, 1.03)});
  return s;
}

/// Cylinder of `radius` from `a` to `b` (any direction), `segments` around.
TriangleMesh limb(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius,
                  int segments = 12) {
  const Eigen::Vector3d axis = b - a;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translate(a);
  t.rotate(Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis));
  return TriangleMesh::cylinder(Eigen::Vector3d::Zero(), radius, axis.norm(), segments)
      .transformed(t);
}

Scene figure() {
  // A standing stick figure whose limbs (5–8 cm across) are thinner than a 0.1 m voxel: the
  // carving case where rays crossing the empty part of a voxel could clear its surface.
  std::vector<TriangleMesh> parts;
  for (double x : {-0.11, 0.11})  // legs
    parts.push_back(limb(Eigen::Vector3d(x, 0.0, 0.0), Eigen::Vector3d(x, 0.0, 0.9), 0.035));
  parts.push_back(box(-0.16, -0.05, 0.85, 0.16, 0.05, 0.95));                            // hips
  parts.push_back(limb(Eigen::Vector3d(0, 0, 0.9), Eigen::Vector3d(0, 0, 1.42), 0.04));  // spine
  parts.push_back(box(-0.25, -0.03, 1.37, 0.25, 0.03, 1.43));  // shoulders
  for (double side : {-1.0, 1.0})                              // arms, hanging 17° outwards
    parts.push_back(limb(Eigen::Vector3d(side * 0.23, 0.0, 1.4),
                         Eigen::Vector3d(side * 0.41, 0.0, 0.83), 0.03));
  parts.push_back(limb(Eigen::Vector3d(0, 0, 1.42), Eigen::Vector3d(0, 0, 1.55), 0.025));  // neck
  parts.push_back(TriangleMesh::sphere(Eigen::Vector3d(0, 0, 1.63), 0.1, 2));              // head
  Scene s;
  s.name = "figure";
  s.object = TriangleMesh::merge(parts);
  return s;
}

Scene bust() {
  // A compact statue: a pedestal, shoulders and chest, neck, head and nose (1.73 m high).
  // Dimensions 3 cm off the 0.1 m lattice (see house()).
  std::vector<TriangleMesh> parts;
  parts.push_back(box(-0.27, -0.27, 0.0, 0.27, 0.27, 1.03));   // pedestal
  parts.push_back(box(-0.33, -0.17, 1.03, 0.33, 0.13, 1.33));  // chest and shoulders
  parts.push_back(TriangleMesh::sphere(Eigen::Vector3d(-0.2, -0.02, 1.3), 0.12, 2));
  parts.push_back(TriangleMesh::sphere(Eigen::Vector3d(0.2, -0.02, 1.3), 0.12, 2));
  parts.push_back(limb(Eigen::Vector3d(0, 0, 1.3), Eigen::Vector3d(0, 0, 1.47), 0.07, 16));
  parts.push_back(TriangleMesh::sphere(Eigen::Vector3d(0, 0.0, 1.58), 0.14, 2));  // head
  parts.push_back(box(-0.02, -0.17, 1.54, 0.02, -0.11, 1.6));                     // nose (−y)
  Scene s;
  s.name = "bust";
  s.object = TriangleMesh::merge(parts);
  return s;
}

}  // namespace

std::vector<std::string> builtinSceneNames() {
  return {"bust", "figure", "house", "house_obstacle", "sculpture", "small"};
}

Scene builtinScene(const std::string& name) {
  Scene s;
  if (name == "house") {
    s = house();
  } else if (name == "house_obstacle") {
    s = house();
    s.name = "house_obstacle";
    ObstacleBox o;
    o.box = Eigen::AlignedBox3d(Eigen::Vector3d(4.6, -3.5, 0.0), Eigen::Vector3d(6.2, 3.5, 0.7));
    o.occludesView = false;
    o.name = "east_low_wall";
    s.obstacles.push_back(o);
  } else if (name == "sculpture") {
    s = sculpture();
  } else if (name == "small") {
    s = small();
  } else if (name == "figure") {
    s = figure();
  } else if (name == "bust") {
    s = bust();
  } else {
    std::string names;
    for (const auto& n : builtinSceneNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        concat("unknown built-in scene '", name, "'; valid names: ", names));
  }
  s.validate();
  return s;
}

}  // namespace hnbv
