#include "humanoid_nbv/sensor/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {
constexpr int kLeafSize = 4;
constexpr int kMaxDepth = 48;

/// Slab test; returns the entry distance or +inf.
inline double hitBox(const Eigen::AlignedBox3d& b, const Eigen::Vector3d& o,
                     const Eigen::Vector3d& inv, double tMin, double tMax) {
  double t0 = tMin, t1 = tMax;
  for (int a = 0; a < 3; ++a) {
    double n = (b.min()[a] - o[a]) * inv[a];
    double f = (b.max()[a] - o[a]) * inv[a];
    if (n > f) std::swap(n, f);
    // NaN (0·inf on a slab plane) is ignored by these comparisons, which keeps the ray.
    t0 = n > t0 ? n : t0;
    t1 = f < t1 ? f : t1;
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}
}  // namespace

RayCaster::RayCaster(const Scene& scene, bool includeGround) : includeGround_(includeGround) {
  scene.validate();
  const TriangleMesh& m = scene.object;
  numObject_ = m.numFaces();
  auto addMesh = [&](const TriangleMesh& mesh, int idOverride) {
    for (int f = 0; f < mesh.numFaces(); ++f) {
      const Eigen::Vector3d a = mesh.corner(f, 0), b = mesh.corner(f, 1), c = mesh.corner(f, 2);
      triangles_.push_back({a, b - a, c - a, idOverride == kNoHit ? f : idOverride});
    }
  };
  addMesh(m, kNoHit);
  for (const auto& o : scene.obstacles)
    if (o.occludesView) addMesh(TriangleMesh::box(o.box), kObstacleHit);
  std::vector<Eigen::Vector3d> centroids(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const auto& t = triangles_[i];
    centroids[i] = t.a + (t.e1 + t.e2) / 3.0;
  }
  nodes_.reserve(2 * triangles_.size() / kLeafSize + 2);
  build(0, static_cast<int>(triangles_.size()), centroids, 0);
}

int RayCaster::build(int first, int count, std::vector<Eigen::Vector3d>& centroids, int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box, cbox;
  for (int i = first; i < first + count; ++i) {
    const auto& t = triangles_[i];
    box.extend(t.a);
    box.extend(Eigen::Vector3d(t.a + t.e1));
    box.extend(Eigen::Vector3d(t.a + t.e2));
    cbox.extend(centroids[i]);
  }
  nodes_[index].box = box;
  nodes_[index].first = first;
  nodes_[index].count = count;
  if (count <= kLeafSize || depth >= kMaxDepth) return index;
  // Binned surface-area heuristic over the widest centroid axis (the scenes mix a few large
  // wall triangles with many small ones, where a median split makes deep overlapping boxes).
  int axis;
  const double extent = cbox.sizes().maxCoeff(&axis);
  if (extent <= 0.0) return index;  // all centroids coincide: keep as a leaf
  constexpr int kBins = 16;
  Eigen::AlignedBox3d binBox[kBins];
  int binCount[kBins] = {0};
  auto binOf = [&](int i) {
    const int b = int(kBins * (centroids[i][axis] - cbox.min()[axis]) / extent);
    return std::clamp(b, 0, kBins - 1);
  };
  for (int i = first; i < first + count; ++i) {
    const int b = binOf(i);
    const auto& t = triangles_[i];
    binBox[b].extend(t.a);
    binBox[b].extend(Eigen::Vector3d(t.a + t.e1));
    binBox[b].extend(Eigen::Vector3d(t.a + t.e2));
    ++binCount[b];
  }
  auto area = [](const Eigen::AlignedBox3d& b) {
    if (b.isEmpty()) return 0.0;
    const Eigen::Vector3d d = b.sizes();
    return d.x() * d.y() + d.y() * d.z() + d.z() * d.x();
  };
  double rightArea[kBins];
  int rightCount[kBins];
  Eigen::AlignedBox3d acc;
  int n = 0;
  for (int b = kBins - 1; b > 0; --b) {
    acc.extend(binBox[b]);
    n += binCount[b];
    rightArea[b] = area(acc);
    rightCount[b] = n;
  }
  double bestCost = std::numeric_limits<double>::infinity();
  int bestSplit = -1;
  acc.setEmpty();
  n = 0;
  for (int b = 0; b < kBins - 1; ++b) {
    acc.extend(binBox[b]);
    n += binCount[b];
    if (n == 0 || rightCount[b + 1] == 0) continue;
    const double cost = area(acc) * n + rightArea[b + 1] * rightCount[b + 1];
    if (cost < bestCost) {
      bestCost = cost;
      bestSplit = b;
    }
  }
  std::vector<int> order(count);
  for (int i = 0; i < count; ++i) order[i] = first + i;
  int mid;
  if (bestSplit >= 0) {
    auto split =
        std::partition(order.begin(), order.end(), [&](int i) { return binOf(i) <= bestSplit; });
    mid = first + int(split - order.begin());
  } else {  // every centroid in one bin: median split
    mid = first + count / 2;
    std::nth_element(order.begin(), order.begin() + (mid - first), order.end(),
                     [&](int p, int q) { return centroids[p][axis] < centroids[q][axis]; });
  }
  std::vector<Triangle> tris(count);
  std::vector<Eigen::Vector3d> cens(count);
  for (int i = 0; i < count; ++i) {
    tris[i] = triangles_[order[i]];
    cens[i] = centroids[order[i]];
  }
  std::copy(tris.begin(), tris.end(), triangles_.begin() + first);
  std::copy(cens.begin(), cens.end(), centroids.begin() + first);
  const int left = build(first, mid - first, centroids, depth + 1);
  const int right = build(mid, first + count - mid, centroids, depth + 1);
  nodes_[index].left = left;
  nodes_[index].right = right;
  nodes_[index].count = 0;
  return index;
}

RayHit RayCaster::cast(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double tMin,
                       double tMax) const {
  requireArg(o.allFinite() && d.allFinite(), "ray origin and direction must be finite");
  requireArg(d.squaredNorm() > 0.0, "ray direction must be non-zero");
  RayHit best;
  best.distance = tMax;
  if (includeGround_ && o.z() > 0.0 && d.z() < 0.0) {
    const double t = -o.z() / d.z();
    if (t > tMin && t <= best.distance) {
      best.distance = t;
      best.triangleId = kGroundHit;
    }
  }
  if (!nodes_.empty()) {
    const Eigen::Vector3d inv = d.cwiseInverse();
    int stack[2 * kMaxDepth + 8];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      if (hitBox(n.box, o, inv, tMin, best.distance) == std::numeric_limits<double>::infinity())
        continue;
      if (n.left < 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const Triangle& t = triangles_[i];
          // Möller–Trumbore.
          const Eigen::Vector3d p = d.cross(t.e2);
          const double det = t.e1.dot(p);
          if (std::abs(det) < 1e-300) continue;
          const double invDet = 1.0 / det;
          const Eigen::Vector3d s = o - t.a;
          const double u = s.dot(p) * invDet;
          if (u < 0.0 || u > 1.0) continue;
          const Eigen::Vector3d q = s.cross(t.e1);
          const double v = d.dot(q) * invDet;
          if (v < 0.0 || u + v > 1.0) continue;
          const double dist = t.e2.dot(q) * invDet;
          if (dist > tMin && dist < best.distance) {
            best.distance = dist;
            best.triangleId = t.id;
          }
        }
      } else {
        // Visit the nearer child first (pushed last).
        const double tl = hitBox(nodes_[n.left].box, o, inv, tMin, best.distance);
        const double tr = hitBox(nodes_[n.right].box, o, inv, tMin, best.distance);
        if (tl < tr) {
          if (tr < std::numeric_limits<double>::infinity()) stack[top++] = n.right;
          stack[top++] = n.left;
        } else {
          if (tl < std::numeric_limits<double>::infinity()) stack[top++] = n.left;
          if (tr < std::numeric_limits<double>::infinity()) stack[top++] = n.right;
        }
      }
    }
  }
  if (best.triangleId == kNoHit) best.distance = std::numeric_limits<double>::infinity();
  return best;
}

DepthImage RayCaster::render(const CameraPose& pose, const CameraIntrinsics& k, int threads) const {
  k.validate();
  requireArg(pose.position().allFinite() && pose.angles().allFinite(),
             "camera pose holds NaN or infinity");
  requireArg(threads == 1 || threads == 2, "render threads must be 1 or 2, got ", threads);
  DepthImage img;
  img.width = k.width;
  img.height = k.height;
  img.depth.assign(std::size_t(k.width) * k.height, std::numeric_limits<double>::infinity());
  img.triangleIds.assign(img.depth.size(), kNoHit);
  const Eigen::Matrix3d R = pose.rotation();
  const Eigen::Vector3d C = pose.position();
  auto rows = [&](int v0, int v1) {
    for (int v = v0; v < v1; ++v)
      for (int u = 0; u < k.width; ++u) {
        // Head-frame direction with x = 1: the ray parameter is the depth Z itself.
        const Eigen::Vector3d dir = R * k.rayDirection(u + 0.5, v + 0.5);
        const RayHit h = cast(C, dir);
        const std::size_t i = std::size_t(v) * k.width + u;
        img.depth[i] = h.distance;
        img.triangleIds[i] = h.triangleId;
      }
  };
  if (threads == 2 && k.height >= 2) {
    std::thread other(rows, k.height / 2, k.height);
    rows(0, k.height / 2);
    other.join();
  } else {
    rows(0, k.height);
  }
  return img;
}

}  // namespace hnbv
