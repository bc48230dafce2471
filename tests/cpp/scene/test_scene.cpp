#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "humanoid_nbv/scene/scene.h"

using namespace hnbv;

namespace {
/// Signed volume by the divergence theorem: positive for a closed mesh with outward normals.
double signedVolume(const TriangleMesh& m) {
  double v = 0.0;
  for (int f = 0; f < m.numFaces(); ++f)
    v += m.corner(f, 0).dot(m.corner(f, 1).cross(m.corner(f, 2))) / 6.0;
  return v;
}
}  // namespace

TEST(TriangleMesh, PrimitivesAreClosedAndOutward) {
  const auto box =
      TriangleMesh::box(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3)));
  EXPECT_NEAR(signedVolume(box), 6.0, 1e-12);
  EXPECT_NEAR(box.area(), 2 * (2 + 3 + 6), 1e-12);
  const auto n = box.faceNormals();
  for (int f = 0; f < box.numFaces(); ++f) {
    const Eigen::Vector3d c = (box.corner(f, 0) + box.corner(f, 1) + box.corner(f, 2)) / 3;
    EXPECT_GT(n.row(f).dot(c - Eigen::Vector3d(0.5, 1, 1.5)), 0.0);
  }
  const auto s = TriangleMesh::sphere(Eigen::Vector3d(1, 2, 3), 0.5, 3);
  EXPECT_NEAR(signedVolume(s), 4.0 / 3 * M_PI * 0.125, 0.01);
  const auto c = TriangleMesh::cylinder(Eigen::Vector3d(0, 0, 0), 1.0, 2.0, 64);
  EXPECT_NEAR(signedVolume(c), 2 * M_PI, 0.02);
}

TEST(TriangleMesh, ValidationNamesTheProblem) {
  TriangleMesh m =
      TriangleMesh::box(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)));
  auto nan = m;
  nan.vertices(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(nan.validate(), std::invalid_argument);
  auto index = m;
  index.faces(2, 0) = 8;
  EXPECT_THROW(index.validate(), std::invalid_argument);
  auto repeated = m;
  repeated.faces(0, 1) = repeated.faces(0, 0);
  EXPECT_THROW(repeated.validate(), std::invalid_argument);
  VerticesMatrix v(3, 3);
  v << 0, 0, 0, 1, 1, 1, 2, 2, 2;  // collinear
  FacesMatrix f(1, 3);
  f << 0, 1, 2;
  try {
    TriangleMesh bad(v, f);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("degenerate"), std::string::npos);
  }
}

TEST(TriangleMesh, MergeAndTransform) {
  const auto a =
      TriangleMesh::box(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1)));
  const auto b = a.translated(Eigen::Vector3d(2, 0, 0));
  const auto m = TriangleMesh::merge({a, b});
  EXPECT_EQ(m.numFaces(), 24);
  EXPECT_EQ(m.numVertices(), 16);
  m.validate();
  EXPECT_NEAR(m.bounds().max().x(), 3.0, 1e-12);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(signedVolume(a.transformed(t)), 1.0, 1e-12);
}

TEST(BuiltinScenes, HouseDimensions) {
  const Scene s = builtinScene("house");
  const auto b = s.object.bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-12);
  EXPECT_NEAR(b.max().z(), 6.03, 1e-9);
  EXPECT_NEAR(b.sizes().x(), 8.06, 1e-9);
  EXPECT_NEAR(b.sizes().y(), 6.06, 1e-9);
  EXPECT_NEAR(b.center().x(), 0.0, 1e-9);
  EXPECT_NEAR(b.center().y(), 0.0, 1e-9);
  EXPECT_TRUE(s.obstacles.empty());
  EXPECT_GT(signedVolume(s.object), 0.0);
}

TEST(BuiltinScenes, AllNamesBuildAndUnknownNameListsThem) {
  for (const auto& name : builtinSceneNames()) {
    const Scene s = builtinScene(name);
    EXPECT_EQ(s.name, name);
    EXPECT_GT(s.object.numFaces(), 0);
    EXPECT_NEAR(s.object.bounds().min().z(), 0.0, 1e-9) << name;
  }
  EXPECT_NEAR(builtinScene("sculpture").object.bounds().max().z(), 3.01, 0.02);
  EXPECT_LT(builtinScene("small").object.bounds().sizes().maxCoeff(), 1.1);
  const Scene o = builtinScene("house_obstacle");
  ASSERT_EQ(o.obstacles.size(), 1u);
  EXPECT_FALSE(o.obstacles[0].occludesView);
  try {
    builtinScene("castle");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sculpture"), std::string::npos);
  }
}
