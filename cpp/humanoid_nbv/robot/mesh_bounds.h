#pragma once
// Bounds of a URDF collision mesh, for the capsule that encloses it (RobotModel derives one
// capsule per collision element; a mesh gets the capsule around its bounding box).
#include <Eigen/Geometry>
#include <string>

namespace hnbv {

/// Axis-aligned bounds (mesh frame, mesh units) of the vertices of an OBJ, STL (ASCII or
/// binary) or ASCII PLY file. Throws std::runtime_error if the file cannot be read and
/// std::invalid_argument if its format is not one of those or it holds no finite vertex.
Eigen::AlignedBox3d meshVertexBounds(const std::string& path);

/// The file a URDF mesh filename refers to: "file://" prefixes are dropped; "package://pkg/rest"
/// is looked up as <dir>/pkg/rest for every dir of the ROS_PACKAGE_PATH environment variable
/// (':'-separated) and as <baseDirectory>/../rest and <baseDirectory>/rest; a relative path is
/// taken relative to baseDirectory (the URDF's folder). Returns "" when no candidate exists.
std::string resolveMeshFilename(const std::string& filename, const std::string& baseDirectory);

}  // namespace hnbv
