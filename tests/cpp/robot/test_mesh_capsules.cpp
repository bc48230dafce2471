// Collision meshes of every format a description package uses (Collada, OBJ, binary and ASCII
// STL, PLY) are read through Assimp; the tight capsule fitted to a mesh encloses its vertices
// and is much smaller than the bounding-box capsule; a missing mesh or an explicit capsule that
// does not enclose is an error naming the link.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include "humanoid_nbv/robot/capsule_fit.h"
#include "humanoid_nbv/robot/geometry.h"
#include "humanoid_nbv/robot/mesh_bounds.h"
#include "humanoid_nbv/robot/robot_model.h"

namespace hnbv {
namespace {

namespace fs = std::filesystem;

// A box [-0.05, 0.05] × [-0.02, 0.06] × [0, 0.4] (m) given as 8 corners.
const double kCorners[8][3] = {{-0.05, -0.02, 0.0}, {0.05, -0.02, 0.0},  {-0.05, 0.06, 0.0},
                               {0.05, 0.06, 0.0},   {-0.05, -0.02, 0.4}, {0.05, -0.02, 0.4},
                               {-0.05, 0.06, 0.4},  {0.05, 0.06, 0.4}};

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("hnbv_mesh_test_" + std::to_string(::getpid()));
  fs::create_directories(dir / "meshes");
  return dir;
}

void writeObj(const fs::path& path) {
  std::ofstream out(path);
  out << "# box\n";
  for (const auto& c : kCorners) out << "v " << c[0] << " " << c[1] << " " << c[2] << "\n";
  out << "vn 0 0 1\nf 1 2 3\nf 5 6 7\n";
}

void writeBinaryStl(const fs::path& path) {
  std::ofstream out(path, std::ios::binary);
  char header[80] = "solid but binary";  // binary despite the "solid" header
  out.write(header, 80);
  const std::uint32_t count = 4;  // two triangles per z layer: all 8 corners used
  out.write(reinterpret_cast<const char*>(&count), 4);
  const int tris[4][3] = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}, {5, 7, 6}};
  for (const auto& t : tris) {
    float normal[3] = {0, 0, 1};
    out.write(reinterpret_cast<const char*>(normal), 12);
    for (int v : t) {
      float xyz[3] = {float(kCorners[v][0]), float(kCorners[v][1]), float(kCorners[v][2])};
      out.write(reinterpret_cast<const char*>(xyz), 12);
    }
    std::uint16_t attribute = 0;
    out.write(reinterpret_cast<const char*>(&attribute), 2);
  }
}

std::string urdfWithMesh(const std::string& filename, const std::string& scale) {
  return "<robot name='m'><link name='base'><inertial><mass value='2'/><inertia ixx='0.1' "
         "ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/></inertial><collision><origin "
         "xyz='0 0 0.1'/><geometry><mesh filename='" +
         filename + "' scale='" + scale +
         "'/></geometry></collision></link>"
         "<link name='camera'/><joint name='cam' type='fixed'><parent link='base'/><child "
         "link='camera'/><origin xyz='0 0 0.5'/></joint>"
         "<link name='l_sole'/><joint name='ls' type='fixed'><parent link='base'/><child "
         "link='l_sole'/></joint>"
         "<link name='r_sole'/><joint name='rs' type='fixed'><parent link='base'/><child "
         "link='r_sole'/></joint></robot>";
}

bool capsuleEncloses(const Capsule& c, const Eigen::Vector3d& p) {
  const Eigen::Vector3d ab = c.b - c.a;
  const double t =
      ab.squaredNorm() > 0 ? std::clamp((p - c.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - (c.a + t * ab)).norm() <= c.radius + 1e-9;
}

TEST(MeshBounds, ObjStlAndPly) {
  const fs::path dir = tempDir();
  writeObj(dir / "meshes/box.obj");
  writeBinaryStl(dir / "meshes/box.stl");
  {
    std::ofstream ascii(dir / "meshes/ascii.stl");
    ascii << "solid a\nfacet normal 0 0 1\nouter loop\nvertex -0.05 -0.02 0\nvertex 0.05 0.06 "
             "0.4\nvertex 0 0 0.1\nendloop\nendfacet\nendsolid a\n";
    std::ofstream ply(dir / "meshes/box.ply");
    ply << "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
           "property float z\nelement face 0\nproperty list uchar int vertex_indices\n"
           "end_header\n";
    for (const auto& c : kCorners) ply << c[0] << " " << c[1] << " " << c[2] << "\n";
  }
  for (const char* name : {"box.obj", "box.stl", "ascii.stl", "box.ply"}) {
    const Eigen::AlignedBox3d box = meshVertexBounds((dir / "meshes" / name).string());
    EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-0.05, -0.02, 0.0), 1e-6)) << name;
    EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(0.05, 0.06, 0.4), 1e-6)) << name;
  }
  // Collada: centimetres (<unit meter='0.01'>) and a node translation of (10, 0, 0) cm, both
  // applied; Z_UP kept as written (as RViz and Pinocchio/hpp-fcl read it).
  {
    std::ofstream dae(dir / "meshes/box.dae");
    dae << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="24">)";
    for (const auto& c : kCorners)
      dae << 100 * c[0] << " " << 100 * c[1] << " " << 100 * c[2] << " ";
    dae << R"(</float_array>
      <technique_common><accessor source="#pa" count="8" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="4"><input semantic="VERTEX" source="#v" offset="0"/>
      <p>0 1 2 1 3 2 4 5 6 5 7 6</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><translate>10 0 0</translate>
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
  }
  const Eigen::AlignedBox3d dae = meshVertexBounds((dir / "meshes/box.dae").string());
  EXPECT_TRUE(dae.min().isApprox(Eigen::Vector3d(0.05, -0.02, 0.0), 1e-6)) << dae.min().transpose();
  EXPECT_TRUE(dae.max().isApprox(Eigen::Vector3d(0.15, 0.06, 0.4), 1e-6)) << dae.max().transpose();
  EXPECT_EQ(meshVertices((dir / "meshes/box.dae").string()).size(), 8u);
  std::ofstream(dir / "meshes/bad.dae") << "<COLLADA/>";
  try {
    meshVertices((dir / "meshes/bad.dae").string());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bad.dae"), std::string::npos) << e.what();
  }
  EXPECT_THROW(meshVertexBounds((dir / "meshes/none.obj").string()), std::runtime_error);
  fs::remove_all(dir);
}

TEST(MeshBounds, UrdfMeshCapsuleEnclosesTheScaledMesh) {
  const fs::path dir = tempDir();
  writeBinaryStl(dir / "meshes/box.stl");
  fs::create_directories(dir / "urdf");
  // package://pkg/meshes/box.stl from <pkg>/urdf/robot.urdf resolves to <pkg>/meshes/box.stl.
  {
    std::ofstream urdf(dir / "urdf/robot.urdf");
    urdf << urdfWithMesh("package://pkg/meshes/box.stl", "2 1 1");
  }
  RobotFrames one;
  one.maxCapsulesPerMesh = 1;  // one fitCapsule per mesh
  RobotModel model = RobotModel::fromUrdfFile((dir / "urdf/robot.urdf").string(), one);
  ASSERT_EQ(model.capsules().size(), 1u);
  const Capsule& c = model.capsules()[0];
  for (const auto& corner : kCorners) {
    // Scaled by (2, 1, 1), then moved by the collision origin (0, 0, 0.1).
    const Eigen::Vector3d p(2 * corner[0], corner[1], corner[2] + 0.1);
    EXPECT_TRUE(capsuleEncloses(c, p)) << p.transpose();
  }
  // The capsule runs along the longest (z) edge through the box's axis, with the radius of the
  // cross-section's half-diagonal and the shortest segment for it.
  EXPECT_NEAR(c.a.x(), 0.0, 1e-6);
  EXPECT_NEAR(c.a.y(), 0.02, 1e-6);
  EXPECT_NEAR(c.radius, std::hypot(0.1, 0.04), 1e-6);
  EXPECT_NEAR(std::abs(c.b.z() - c.a.z()), 0.4, 1e-4);  // the corners lie on the radius
  // By default the mesh gets several capsules; together they enclose it.
  const RobotModel split = RobotModel::fromUrdfFile((dir / "urdf/robot.urdf").string());
  EXPECT_GT(split.capsules().size(), 1u);
  EXPECT_LE(split.capsules().size(), 8u);
  for (const auto& corner : kCorners) {
    const Eigen::Vector3d p(2 * corner[0], corner[1], corner[2] + 0.1);
    EXPECT_LE(capsuleSetExcess(split.capsules(), {p}), 1e-9) << p.transpose();
  }

  // Relative filenames resolve against the URDF's folder.
  {
    std::ofstream urdf(dir / "relative.urdf");
    urdf << urdfWithMesh("meshes/box.stl", "1 1 1");
  }
  EXPECT_EQ(RobotModel::fromUrdfFile((dir / "relative.urdf").string(), one).capsules().size(), 1u);

  // A missing mesh names the link and the file; explicit capsules make the file unnecessary.
  {
    std::ofstream urdf(dir / "missing.urdf");
    urdf << urdfWithMesh("package://pkg/meshes/gone.stl", "1 1 1");
  }
  try {
    RobotModel::fromUrdfFile((dir / "missing.urdf").string());
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("link 'base'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gone.stl"), std::string::npos) << e.what();
  }
  RobotFrames frames;
  Capsule explicitCapsule;
  explicitCapsule.link = "base";
  explicitCapsule.a = Eigen::Vector3d(0, 0, 0);
  explicitCapsule.b = Eigen::Vector3d(0, 0, 0.3);
  explicitCapsule.radius = 0.1;
  frames.capsules = {explicitCapsule};
  EXPECT_EQ(RobotModel::fromUrdfFile((dir / "missing.urdf").string(), frames).capsules().size(),
            1u);
  // An explicit capsule that does not enclose a readable mesh is refused, naming the link.
  try {
    RobotModel::fromUrdfFile((dir / "relative.urdf").string(), frames);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("do not enclose"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("link 'base'"), std::string::npos) << e.what();
  }
  explicitCapsule.a = Eigen::Vector3d(0, 0.02, 0);
  explicitCapsule.b = Eigen::Vector3d(0, 0.02, 0.5);
  frames.capsules = {explicitCapsule};
  EXPECT_EQ(RobotModel::fromUrdfFile((dir / "relative.urdf").string(), frames).capsules().size(),
            1u);
  fs::remove_all(dir);
}

// Points in a rotated, elongated, irregular blob: the fit encloses every point, its radius is
// the smallest for its axis (a point lies on the surface), and it is far tighter than the
// capsule of the bounding box in the points' own frame.
TEST(CapsuleFit, EnclosesAndIsTight) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Matrix3d rot =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 3000; ++i) {
    Eigen::Vector3d p(0.03 * n(rng), 0.02 * n(rng), 0.15 * n(rng));
    pts.push_back(rot * p + Eigen::Vector3d(0.1, -0.2, 0.3));
  }
  const Capsule fit = fitCapsule(pts);
  const Capsule box = boundingBoxCapsule(pts);
  EXPECT_LE(capsuleExcess(fit, pts), 1e-12);
  EXPECT_LE(capsuleExcess(box, pts), 1e-12);
  EXPECT_GT(capsuleExcess(fit, pts), -1e-6);  // tight: some point on the surface
  // The fit's axis is the blob's long axis (rot·z).
  const Eigen::Vector3d axis = (fit.b - fit.a).normalized();
  EXPECT_GT(std::abs(axis.dot(rot.col(2))), 0.99);
  EXPECT_LT(capsuleVolume(fit), 0.5 * capsuleVolume(box));

  // Points on a circle of radius 0.05 about z with z in [0, 0.3]: radius 0.05, length 0.3.
  std::vector<Eigen::Vector3d> ring;
  for (int i = 0; i < 64; ++i)
    for (double z : {0.0, 0.3})
      ring.emplace_back(0.05 * std::cos(i * kPi / 32), 0.05 * std::sin(i * kPi / 32), z);
  const Capsule r = fitCapsule(ring);
  EXPECT_NEAR(r.radius, 0.05, 1e-8);
  EXPECT_NEAR((r.b - r.a).norm(), 0.3, 1e-4);
  EXPECT_LE(capsuleExcess(r, ring), 1e-12);

  // A single point: a sphere of (almost) zero radius; no point or NaN: an error.
  const Capsule one = fitCapsule({Eigen::Vector3d(1, 2, 3)});
  EXPECT_LT(one.radius, 1e-8);
  EXPECT_THROW(fitCapsule({}), std::invalid_argument);
  EXPECT_THROW(fitCapsule({Eigen::Vector3d(NAN, 0, 0)}), std::invalid_argument);
}

// A closed box mesh (12 triangles): the capsule set's union encloses points on every face and
// inside the solid; a plate one capsule fits badly is split and reaches far less beyond the
// box than the single capsule; a long round bar stays one capsule; bad input is refused.
std::vector<Eigen::Vector3d> boxVertices(const Eigen::Vector3d& half) {
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 8; ++k)
    v.emplace_back(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                   k & 4 ? half.z() : -half.z());
  return v;
}
const std::vector<std::vector<int>> kBoxFaces = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5},
                                                 {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},
                                                 {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};

double reachBeyondBox(const std::vector<Capsule>& caps, const Eigen::Vector3d& half) {
  double worst = 0.0;
  for (const Capsule& c : caps)
    for (int k = 0; k < 3; ++k)
      worst = std::max({worst, std::max(std::abs(c.a[k]), std::abs(c.b[k])) + c.radius - half[k]});
  return worst;
}

TEST(CapsuleFit, SetEnclosesTheSolidAndFitsTighter) {
  const Eigen::Vector3d half(0.15, 0.15, 0.01);  // a 0.3 × 0.3 × 0.02 m plate
  const std::vector<Eigen::Vector3d> v = boxVertices(half);
  const std::vector<Capsule> one = fitCapsules(v, kBoxFaces, 1, 0.01);
  ASSERT_EQ(one.size(), 1u);
  const std::vector<Capsule> set = fitCapsules(v, kBoxFaces, 16, 0.01);
  EXPECT_GT(set.size(), 4u);
  EXPECT_LE(set.size(), 16u);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.0, 1.0);
  std::vector<Eigen::Vector3d> inside, onFaces;
  for (int i = 0; i < 4000; ++i)
    inside.push_back(half.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng))));
  for (const auto& f : kBoxFaces)
    for (int i = 0; i < 200; ++i) {
      double a = w(rng), b = w(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      onFaces.push_back(v[f[0]] + a * (v[f[1]] - v[f[0]]) + b * (v[f[2]] - v[f[0]]));
    }
  EXPECT_LE(capsuleSetExcess(set, v), 1e-9);
  EXPECT_LE(capsuleSetExcess(set, onFaces), 1e-9);
  EXPECT_LE(capsuleSetExcess(set, inside), 1e-9);
  EXPECT_LT(reachBeyondBox(set, half), 0.5 * reachBeyondBox(one, half));
  // Same result twice (deterministic).
  const std::vector<Capsule> again = fitCapsules(v, kBoxFaces, 16, 0.01);
  ASSERT_EQ(again.size(), set.size());
  for (std::size_t i = 0; i < set.size(); ++i) EXPECT_EQ(again[i].a, set[i].a);

  // A thin round bar (a 32-gon prism, radius 0.005, length 0.6): its capsule reaches one
  // radius past each flat end, within the tolerance: one piece.
  std::vector<Eigen::Vector3d> bar;
  std::vector<std::vector<int>> barFaces;
  for (int i = 0; i < 32; ++i)
    for (double z : {0.0, 0.6})
      bar.emplace_back(0.005 * std::cos(i * kPi / 16), 0.005 * std::sin(i * kPi / 16), z);
  for (int i = 0; i < 32; ++i) {
    const int j = (i + 1) % 32;
    barFaces.push_back({2 * i, 2 * j, 2 * j + 1, 2 * i + 1});
  }
  EXPECT_EQ(fitCapsules(bar, barFaces, 16, 0.01).size(), 1u);
  // Vertices no face uses still count.
  std::vector<Eigen::Vector3d> extra = v;
  extra.emplace_back(0.0, 0.0, 0.5);
  EXPECT_LE(capsuleSetExcess(fitCapsules(extra, kBoxFaces, 16, 0.01), extra), 1e-9);

  EXPECT_THROW(fitCapsules({}, {}, 4, 0.01), std::invalid_argument);
  EXPECT_THROW(fitCapsules(v, {{0, 1, 8}}, 4, 0.01), std::invalid_argument);
  EXPECT_THROW(fitCapsules(v, kBoxFaces, 0, 0.01), std::invalid_argument);
  EXPECT_THROW(fitCapsules(v, kBoxFaces, 4, 0.0), std::invalid_argument);
  EXPECT_THROW(capsuleSetExcess({}, v), std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
