#pragma once
// Exact CPU ray casting of a scene (Möller–Trumbore ray–triangle tests over a bounding volume
// hierarchy). This is the virtual stereo sensor's depth source; there is no GL depth path.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/scene/scene.h"

namespace hnbv {

/// Special triangle ids (object faces are ≥ 0 and index Scene::object.faces).
constexpr int kNoHit = -1;        ///< the ray hits nothing
constexpr int kObstacleHit = -2;  ///< an occluding obstacle box (ObstacleBox::occludesView)
constexpr int kGroundHit = -3;    ///< the ground plane z = 0

struct RayHit {
  double distance = std::numeric_limits<double>::infinity();  ///< along the unit ray, m
  int triangleId = kNoHit;
};

/// Depth image of one camera pose. Pixel (u, v) (u right, v down, see camera_intrinsics.h) is
/// stored at index v·width + u (row-major h×w). depth is Z, the distance along the optical axis
/// (head-frame x) of the first surface hit through the pixel centre (m), +inf where nothing is
/// hit; triangleId is the object face id, or kObstacleHit / kGroundHit / kNoHit.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<double> depth;     ///< h·w, m (+inf: no hit)
  std::vector<int> triangleIds;  ///< h·w
  double at(int u, int v) const { return depth[std::size_t(v) * width + u]; }
  int idAt(int u, int v) const { return triangleIds[std::size_t(v) * width + u]; }
};

class RayCaster {
 public:
  /// Casts against the scene's object, its occluding obstacles (occludesView = true; the others
  /// are invisible to cameras) and, when includeGround, the infinite ground plane z = 0 (seen
  /// from above only). Validates the scene. Build cost O(M log M) for M triangles.
  explicit RayCaster(const Scene& scene, bool includeGround = true);

  /// First hit along origin + t·direction for t in (tMin, tMax] (direction need not be unit;
  /// distance is then in units of |direction|). Throws std::invalid_argument on NaN input.
  RayHit cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double tMin = 0.0,
              double tMax = std::numeric_limits<double>::infinity()) const;

  /// Depth through every pixel centre. `threads` = 1 or 2 (2 splits the rows; see BENCHMARKS.md).
  DepthImage render(const CameraPose& pose, const CameraIntrinsics& intrinsics,
                    int threads = 1) const;

  int numObjectTriangles() const { return numObject_; }
  int numTriangles() const { return static_cast<int>(triangles_.size()); }
  int numNodes() const { return static_cast<int>(nodes_.size()); }

 private:
  struct Triangle {
    Eigen::Vector3d a, e1, e2;  // corner and the two edges from it
    int id;
  };
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children (internal) or -1
    int first = 0, count = 0;   // triangle range (leaf)
  };
  int build(int first, int count, std::vector<Eigen::Vector3d>& centroids, int depth);

  std::vector<Triangle> triangles_;
  std::vector<Node> nodes_;
  int numObject_ = 0;
  bool includeGround_ = true;
};

}  // namespace hnbv
