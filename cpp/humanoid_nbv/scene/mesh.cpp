#include "humanoid_nbv/scene/mesh.h"

#include <cmath>
#include <map>
#include <utility>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/pose.h"

namespace hnbv {

TriangleMesh::TriangleMesh(VerticesMatrix v, FacesMatrix f)
    : vertices(std::move(v)), faces(std::move(f)) {
  validate();
}

void TriangleMesh::validate() const {
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
    requireArg(vertices.row(i).allFinite(), "mesh vertex ", i, " holds NaN or infinity: (",
               vertices(i, 0), ", ", vertices(i, 1), ", ", vertices(i, 2), ")");
  const int n = numVertices();
  if (faces.rows() == 0) return;
  const double diag = bounds().diagonal().norm();
  const double minArea = 1e-12 * diag * diag;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    for (int c = 0; c < 3; ++c)
      requireArg(faces(f, c) >= 0 && faces(f, c) < n, "mesh face ", f, " has vertex index ",
                 faces(f, c), " outside [0, ", n, ")");
    requireArg(
        faces(f, 0) != faces(f, 1) && faces(f, 1) != faces(f, 2) && faces(f, 0) != faces(f, 2),
        "mesh face ", f, " is degenerate: repeated vertex index (", faces(f, 0), ", ", faces(f, 1),
        ", ", faces(f, 2), ")");
    const Eigen::Vector3d a = corner(int(f), 0), b = corner(int(f), 1), c = corner(int(f), 2);
    const double area = 0.5 * (b - a).cross(c - a).norm();
    requireArg(area > minArea, "mesh face ", f, " is degenerate: area ", area,
               " m² (zero-area or collinear corners)");
  }
}

Eigen::Vector3d TriangleMesh::faceNormal(int f) const {
  const Eigen::Vector3d a = corner(f, 0), b = corner(f, 1), c = corner(f, 2);
  return (b - a).cross(c - a).normalized();
}

VerticesMatrix TriangleMesh::faceNormals() const {
  VerticesMatrix n(faces.rows(), 3);
  for (Eigen::Index f = 0; f < faces.rows(); ++f) n.row(f) = faceNormal(int(f)).transpose();
  return n;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;  // empty
  for (Eigen::Index i = 0; i < vertices.rows(); ++i) box.extend(vertices.row(i).transpose());
  return box;
}

double TriangleMesh::area() const {
  double total = 0.0;
  for (Eigen::Index f = 0; f < faces.rows(); ++f) {
    const Eigen::Vector3d a = corner(int(f), 0), b = corner(int(f), 1), c = corner(int(f), 2);
    total += 0.5 * (b - a).cross(c - a).norm();
  }
  return total;
}

TriangleMesh TriangleMesh::transformed(const Eigen::Isometry3d& t) const {
  TriangleMesh out = *this;
  for (Eigen::Index i = 0; i < vertices.rows(); ++i)
    out.vertices.row(i) = (t * vertices.row(i).transpose()).transpose();
  return out;
}

TriangleMesh TriangleMesh::translated(const Eigen::Vector3d& offset) const {
  TriangleMesh out = *this;
  out.vertices.rowwise() += offset.transpose();
  return out;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const Eigen::Index nv = vertices.rows(), nf = faces.rows();
  vertices.conservativeResize(nv + other.vertices.rows(), 3);
  faces.conservativeResize(nf + other.faces.rows(), 3);
  if (other.vertices.rows()) vertices.bottomRows(other.vertices.rows()) = other.vertices;
  if (other.faces.rows())
    faces.bottomRows(other.faces.rows()) = other.faces.array() + static_cast<int>(nv);
}

TriangleMesh TriangleMesh::merge(const std::vector<TriangleMesh>& meshes) {
  TriangleMesh out;
  for (const auto& m : meshes) out.append(m);
  return out;
}

TriangleMesh TriangleMesh::box(const Eigen::AlignedBox3d& b) {
  requireArg(!b.isEmpty() && b.min().allFinite() && b.max().allFinite() &&
                 (b.max() - b.min()).minCoeff() > 0.0,
             "box must be finite with positive extent");
  TriangleMesh m;
  m.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    m.vertices.row(i) << ((i & 1) ? b.max().x() : b.min().x()),
        ((i & 2) ? b.max().y() : b.min().y()), ((i & 4) ? b.max().z() : b.min().z());
  // Counter-clockwise seen from outside.
  m.faces.resize(12, 3);
  m.faces << 0, 2, 1, 1, 2, 3,  // z-
      4, 5, 6, 5, 7, 6,         // z+
      0, 1, 4, 1, 5, 4,         // y-
      2, 6, 3, 3, 6, 7,         // y+
      0, 4, 2, 2, 4, 6,         // x-
      1, 3, 5, 3, 7, 5;         // x+
  return m;
}

TriangleMesh TriangleMesh::sphere(const Eigen::Vector3d& center, double radius, int subdivisions) {
  requireArg(center.allFinite() && std::isfinite(radius) && radius > 0.0,
             "sphere needs a finite centre and a positive radius, got ", radius);
  requireArg(subdivisions >= 0 && subdivisions <= 6, "sphere subdivisions must be in [0, 6]");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v) p.normalize();
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      mid[key] = int(v.size()) - 1;
      return int(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> g;
    for (const auto& tri : f) {
      int a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]), c = midpoint(tri[2], tri[0]);
      g.push_back({tri[0], a, c});
      g.push_back({tri[1], b, a});
      g.push_back({tri[2], c, b});
      g.push_back({a, b, c});
    }
    f.swap(g);
  }
  TriangleMesh m;
  m.vertices.resize(Eigen::Index(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i)
    m.vertices.row(Eigen::Index(i)) = (center + radius * v[i]).transpose();
  m.faces.resize(Eigen::Index(f.size()), 3);
  for (std::size_t i = 0; i < f.size(); ++i) m.faces.row(Eigen::Index(i)) = f[i].transpose();
  return m;
}

TriangleMesh TriangleMesh::cylinder(const Eigen::Vector3d& base, double radius, double height,
                                    int segments) {
  requireArg(base.allFinite() && std::isfinite(radius) && radius > 0.0 && std::isfinite(height) &&
                 height > 0.0,
             "cylinder needs a finite base, positive radius and height");
  requireArg(segments >= 3, "cylinder needs at least 3 segments, got ", segments);
  TriangleMesh m;
  m.vertices.resize(2 * segments + 2, 3);
  for (int s = 0; s < segments; ++s) {
    const double a = 2.0 * kPi * s / segments;
    const Eigen::Vector3d p = base + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), 0);
    m.vertices.row(s) = p.transpose();
    m.vertices.row(segments + s) = (p + Eigen::Vector3d(0, 0, height)).transpose();
  }
  const int bottom = 2 * segments, top = 2 * segments + 1;
  m.vertices.row(bottom) = base.transpose();
  m.vertices.row(top) = (base + Eigen::Vector3d(0, 0, height)).transpose();
  m.faces.resize(4 * segments, 3);
  for (int s = 0; s < segments; ++s) {
    const int n = (s + 1) % segments;
    m.faces.row(4 * s + 0) << s, n, segments + n;
    m.faces.row(4 * s + 1) << s, segments + n, segments + s;
    m.faces.row(4 * s + 2) << bottom, n, s;
    m.faces.row(4 * s + 3) << top, segments + s, segments + n;
  }
  return m;
}

}  // namespace hnbv
