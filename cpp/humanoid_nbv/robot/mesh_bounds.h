#pragma once
// Collision meshes of a URDF: their vertices (any format Assimp reads — Collada .dae, STL,
// OBJ, PLY, ...), their bounds, and where a URDF mesh filename points to. RobotModel fits one
// tight capsule per mesh (capsule_fit.h).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace hnbv {

/// Every vertex (mesh frame, m as the file means it: Collada's <unit> and node transforms are
/// applied and its <up_axis> is not, as RViz and Pinocchio/hpp-fcl do) of every mesh in the
/// file, read with Assimp. Non-finite vertices
/// are dropped. Throws std::runtime_error if the file cannot be opened and
/// std::invalid_argument (naming the file and Assimp's reason) if it cannot be parsed or holds
/// no finite vertex.
std::vector<Eigen::Vector3d> meshVertices(const std::string& path);

/// A mesh file's surface: the vertices of meshVertices(path) (same frame, order and errors)
/// and its faces, as indices into them (Assimp's faces: triangles, polygons, lines or points;
/// faces through a dropped non-finite vertex keep their other vertices).
struct MeshSurface {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;
};
MeshSurface meshSurface(const std::string& path);

/// Axis-aligned bounds of meshVertices(path) (same errors).
Eigen::AlignedBox3d meshVertexBounds(const std::string& path);

/// The file a URDF mesh filename refers to: "file://" prefixes are dropped; "package://pkg/rest"
/// is looked up as <dir>/pkg/rest for every dir of the ROS_PACKAGE_PATH environment variable
/// (':'-separated) and of `packageDirectories`, as <dir>/rest for every folder <dir> named pkg
/// above baseDirectory, and as <baseDirectory>/../rest and <baseDirectory>/rest; a relative
/// path is taken relative to baseDirectory (the URDF's folder). Returns "" when no candidate
/// exists.
std::string resolveMeshFilename(const std::string& filename, const std::string& baseDirectory,
                                const std::vector<std::string>& packageDirectories = {});

}  // namespace hnbv
