#pragma once
// Triangle meshes of the scene object: vertices (world frame, m) and faces (vertex indices).
//
// Winding: a face (a, b, c) has the normal (b − a) × (c − a) / |…|; the built-in shapes are
// wound counter-clockwise seen from outside, so their normals point outwards. User meshes may
// not be consistent: the sensor turns each normal towards the camera that saw it (a visible
// surface always faces the camera), so nothing downstream relies on the winding.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace hnbv {

using VerticesMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;  ///< N×3, m
using FacesMatrix = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;        ///< M×3

struct TriangleMesh {
  VerticesMatrix vertices;  ///< N×3, world frame, m
  FacesMatrix faces;        ///< M×3 indices into vertices

  TriangleMesh() = default;
  /// Takes the arrays and validates them (see validate()).
  TriangleMesh(VerticesMatrix vertices, FacesMatrix faces);

  int numVertices() const { return static_cast<int>(vertices.rows()); }
  int numFaces() const { return static_cast<int>(faces.rows()); }
  bool empty() const { return faces.rows() == 0; }

  /// Throws std::invalid_argument on NaN or infinite coordinates, an index outside
  /// [0, numVertices), or a degenerate face (repeated index, or area below
  /// 1e-12·(bounding-box diagonal)²). An empty mesh is valid (but an empty scene object is not).
  void validate() const;

  /// Unit normals (M×3) by the winding rule above.
  VerticesMatrix faceNormals() const;
  Eigen::Vector3d faceNormal(int face) const;
  /// Corner `corner` (0..2) of face `face`.
  Eigen::Vector3d corner(int face, int corner) const {
    return vertices.row(faces(face, corner)).transpose();
  }
  /// Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
  /// Total area, m².
  double area() const;

  /// The mesh with every vertex mapped by `transform` (faces unchanged).
  TriangleMesh transformed(const Eigen::Isometry3d& transform) const;
  TriangleMesh translated(const Eigen::Vector3d& offset) const;
  /// Appends `other`'s vertices and faces (indices shifted).
  void append(const TriangleMesh& other);
  static TriangleMesh merge(const std::vector<TriangleMesh>& meshes);

  /// Closed box, outward normals, 8 vertices and 12 faces.
  static TriangleMesh box(const Eigen::AlignedBox3d& box);
  /// Icosphere: `subdivisions` (0..6) loop subdivisions of an icosahedron (20·4^s faces).
  static TriangleMesh sphere(const Eigen::Vector3d& center, double radius, int subdivisions = 2);
  /// Closed cylinder along z from z0 to z1, `segments` (≥ 3) around.
  static TriangleMesh cylinder(const Eigen::Vector3d& baseCenter, double radius, double height,
                               int segments = 24);
};

}  // namespace hnbv
