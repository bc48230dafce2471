#include "humanoid_nbv/robot/mesh_bounds.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

namespace fs = std::filesystem;

bool exists(const std::string& path) { return std::ifstream(path).good(); }

/// Vertices of `node` and its children with the accumulated node transform (Collada's scene
/// graph, unit and up axis live there).
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             MeshSurface& out) {
  const aiMatrix4x4 t = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    std::vector<int> index(mesh.mNumVertices, -1);  // mesh vertex → out.vertices, -1: dropped
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = t * mesh.mVertices[v];
      const Eigen::Vector3d e(p.x, p.y, p.z);
      if (!e.allFinite()) continue;
      index[v] = static_cast<int>(out.vertices.size());
      out.vertices.push_back(e);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      std::vector<int> face;
      for (unsigned k = 0; k < mesh.mFaces[f].mNumIndices; ++k) {
        const unsigned v = mesh.mFaces[f].mIndices[k];
        if (v < mesh.mNumVertices && index[v] >= 0) face.push_back(index[v]);
      }
      if (!face.empty()) out.faces.push_back(std::move(face));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], t, out);
}

}  // namespace

std::vector<Eigen::Vector3d> meshVertices(const std::string& path) {
  return meshSurface(path).vertices;
}

MeshSurface meshSurface(const std::string& path) {
  if (!std::ifstream(path, std::ios::binary))
    throw std::runtime_error(concat("cannot read collision mesh '", path, "'"));
  // One importer per call: Assimp importers are independent (thread-safe across instances).
  Assimp::Importer importer;
  // Keep Collada's authored axes: Assimp would turn a Z_UP file into Y_UP, but URDF tools (RViz,
  // Pinocchio/hpp-fcl) take the vertices as written, in the link frame. <unit> is applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  // Positions and faces only: no normals, no triangulation; duplicate vertices merged.
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices);
  requireArg(scene != nullptr && scene->mRootNode != nullptr, "collision mesh '", path,
             "' cannot be read: ", importer.GetErrorString());
  MeshSurface out;
  collect(*scene, *scene->mRootNode, aiMatrix4x4(), out);
  requireArg(!out.vertices.empty(), "collision mesh '", path, "' holds no finite vertex");
  return out;
}

Eigen::AlignedBox3d meshVertexBounds(const std::string& path) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& p : meshVertices(path)) box.extend(p);
  return box;
}

std::string resolveMeshFilename(const std::string& filename, const std::string& baseDirectory,
                                const std::vector<std::string>& packageDirectories) {
  const std::string base = baseDirectory.empty() ? "." : baseDirectory;
  std::vector<std::string> candidates;
  const std::string packagePrefix = "package://", filePrefix = "file://";
  if (filename.rfind(packagePrefix, 0) == 0) {
    std::string rest = filename.substr(packagePrefix.size());  // pkg/sub/path
    rest.erase(0, rest.find_first_not_of('/'));  // "package:///pkg/..." is seen in the wild
    const auto slash = rest.find('/');
    const std::string inPackage = slash == std::string::npos ? rest : rest.substr(slash + 1);
    if (const char* rosPath = std::getenv("ROS_PACKAGE_PATH")) {
      std::istringstream dirs(rosPath);
      std::string dir;
      while (std::getline(dirs, dir, ':'))
        if (!dir.empty()) candidates.push_back(dir + "/" + rest);
    }
    for (const std::string& dir : packageDirectories)
      if (!dir.empty()) candidates.push_back(dir + "/" + rest);
    // A folder named <pkg> above the URDF (a description package laid out on disk, such as
    // .../share/example-robot-data/robots/talos_data/robots/talos.urdf).
    const std::string pkg = slash == std::string::npos ? rest : rest.substr(0, slash);
    for (fs::path dir = fs::absolute(base); !dir.empty(); dir = dir.parent_path()) {
      if (dir.filename() == pkg) candidates.push_back((dir / inPackage).string());
      if (dir == dir.root_path()) break;
    }
    candidates.push_back(base + "/../" + inPackage);  // URDF in <pkg>/urdf/, meshes in <pkg>/
    candidates.push_back(base + "/" + inPackage);
  } else if (filename.rfind(filePrefix, 0) == 0) {
    candidates.push_back(filename.substr(filePrefix.size()));
  } else if (!filename.empty() && filename[0] == '/') {
    candidates.push_back(filename);
  } else {
    candidates.push_back(base + "/" + filename);
  }
  for (const auto& c : candidates)
    if (exists(c)) return c;
  return "";
}

}  // namespace hnbv
