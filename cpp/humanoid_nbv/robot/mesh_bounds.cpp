#include "humanoid_nbv/robot/mesh_bounds.h"

#include <cctype>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

std::string lowerExtension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

void extend(Eigen::AlignedBox3d& box, double x, double y, double z) {
  const Eigen::Vector3d p(x, y, z);
  if (p.allFinite()) box.extend(p);
}

void readObj(std::istream& in, Eigen::AlignedBox3d& box) {
  std::string line;
  while (std::getline(in, line)) {
    if (line.size() < 2 || line[0] != 'v' || !std::isspace(static_cast<unsigned char>(line[1])))
      continue;  // only geometric vertices ("v x y z"), not vt/vn
    std::istringstream fields(line.substr(2));
    double x, y, z;
    if (fields >> x >> y >> z) extend(box, x, y, z);
  }
}

void readStl(const std::string& bytes, Eigen::AlignedBox3d& box) {
  // Binary STL: 80-byte header, uint32 count, 50 bytes per triangle. A file whose size matches
  // that layout is binary even if its header starts with "solid" (many exporters do this).
  if (bytes.size() >= 84) {
    std::uint32_t count;
    std::memcpy(&count, bytes.data() + 80, 4);
    if (bytes.size() == 84 + 50ull * count) {
      for (std::uint32_t t = 0; t < count; ++t) {
        const char* tri = bytes.data() + 84 + 50ull * t + 12;  // skip the normal
        for (int v = 0; v < 3; ++v) {
          float xyz[3];
          std::memcpy(xyz, tri + 12 * v, 12);
          extend(box, xyz[0], xyz[1], xyz[2]);
        }
      }
      return;
    }
  }
  std::istringstream in(bytes);
  std::string word;
  while (in >> word) {
    if (word != "vertex") continue;
    double x, y, z;
    if (in >> x >> y >> z) extend(box, x, y, z);
  }
}

void readAsciiPly(std::istream& in, const std::string& path, Eigen::AlignedBox3d& box) {
  std::string line;
  long vertices = -1;
  bool ascii = false;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    if (key == "format") {
      std::string format;
      fields >> format;
      ascii = format == "ascii";
    } else if (key == "element") {
      std::string what;
      long n = 0;
      fields >> what >> n;
      if (what == "vertex") vertices = n;
    } else if (key == "end_header") {
      break;
    }
  }
  requireArg(ascii, "collision mesh '", path,
             "': only ASCII PLY is read here (convert it, or give the capsules explicitly)");
  for (long v = 0; v < vertices && std::getline(in, line); ++v) {
    std::istringstream fields(line);
    double x, y, z;
    if (fields >> x >> y >> z) extend(box, x, y, z);
  }
}

}  // namespace

Eigen::AlignedBox3d meshVertexBounds(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(concat("cannot read collision mesh '", path, "'"));
  const std::string ext = lowerExtension(path);
  Eigen::AlignedBox3d box;  // empty
  if (ext == "obj") {
    readObj(in, box);
  } else if (ext == "stl") {
    std::stringstream buffer;
    buffer << in.rdbuf();
    readStl(buffer.str(), box);
  } else if (ext == "ply") {
    readAsciiPly(in, path, box);
  } else {
    throw std::invalid_argument(concat("collision mesh '", path, "': format '.", ext,
                                       "' is not read (OBJ, STL or ASCII PLY; or give the "
                                       "capsules explicitly)"));
  }
  requireArg(!box.isEmpty(), "collision mesh '", path, "' holds no finite vertex");
  return box;
}

std::string resolveMeshFilename(const std::string& filename, const std::string& baseDirectory) {
  const std::string base = baseDirectory.empty() ? "." : baseDirectory;
  std::vector<std::string> candidates;
  const std::string packagePrefix = "package://", filePrefix = "file://";
  if (filename.rfind(packagePrefix, 0) == 0) {
    const std::string rest = filename.substr(packagePrefix.size());  // pkg/sub/path
    const auto slash = rest.find('/');
    const std::string inPackage = slash == std::string::npos ? rest : rest.substr(slash + 1);
    if (const char* rosPath = std::getenv("ROS_PACKAGE_PATH")) {
      std::istringstream dirs(rosPath);
      std::string dir;
      while (std::getline(dirs, dir, ':'))
        if (!dir.empty()) candidates.push_back(dir + "/" + rest);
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
