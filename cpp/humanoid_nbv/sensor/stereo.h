#pragma once
// Virtual stereo camera (paper §III-B: the HRP-2 head's stereo pair): depth from the exact ray
// caster becomes a quantised, optionally noisy disparity map d = f·b/Z, then a world-frame point
// cloud that keeps, per point, the id of the triangle it came from.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "humanoid_nbv/core/camera_intrinsics.h"
#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/sensor/ray_caster.h"

namespace hnbv {

struct StereoCamera {
  /// Left (reference) camera; its pose is the CameraPose. Default: the HRP-2-like head's.
  CameraIntrinsics intrinsics = CameraIntrinsics::fromHorizontalFov(25.0, 320, 240);
  double baseline = 0.12;             ///< m, between the two optical centres
  double disparityStep = 1.0 / 16.0;  ///< px: disparities are rounded to multiples of this
  double noiseSigma = 0.0;  ///< px, Gaussian noise on the disparity before rounding; 0 = off
  double minRange = 0.3;    ///< m along the optical axis: closer surfaces give no match
  double maxRange = 10.0;   ///< m along the optical axis: farther surfaces are not seen

  /// HRP-2-like head: 25° horizontal field of view at 320×240 (fx = fy ≈ 721.7 px, square pixels,
  /// principal point at the centre), 0.12 m baseline, 1/16 px disparity step (a semi-global
  /// matcher's sub-pixel resolution), no noise, range 0.3–10 m. Depth resolution at Z:
  /// Z²·step/(f·b) ≈ 0.072 m at 10 m, 0.018 m at 5 m.
  static StereoCamera hrp2Default();

  /// f·b in px·m (f = fx).
  double focalBaseline() const { return intrinsics.fx * baseline; }
  /// Valid disparity range [f·b/maxRange, f·b/minRange], px.
  double minDisparity() const { return focalBaseline() / maxRange; }
  double maxDisparity() const { return focalBaseline() / minRange; }
  /// The field table of the "camera" section (core/options.h): width, height and fov_deg
  /// describe the intrinsics as square pixels with the principal point at the image centre
  /// (setting width or height rescales the intrinsics, keeping the field of view; setting
  /// fov_deg rebuilds them), then the stereo settings. Defaults: the member initialisers.
  static const OptionTable<StereoCamera>& table();
  /// Throws std::invalid_argument naming the bad field ("camera.max_range ...").
  void validate() const;
};

/// Disparity map (h×w, row-major like DepthImage). Per pixel:
///   d > 0  a measured disparity (px) in the valid range;
///   d = 0  nothing within maxRange along this pixel's ray (free space up to maxRange);
///   d NaN  no measurement (closer than minRange, or noise pushed it out of range).
struct DisparityMap {
  int width = 0;
  int height = 0;
  std::vector<double> disparity;  ///< h·w, px
  std::vector<int> triangleIds;   ///< h·w, as DepthImage (kNoHit where d is 0 or NaN)
  int validCount() const;         ///< pixels with d > 0
};

/// Converts ray-cast depth to disparity: Z outside (0, maxRange] → 0 (seen free up to maxRange),
/// Z < minRange → NaN, else d = f·b/Z, plus N(0, noiseSigma²) noise (std::mt19937_64 seeded with
/// `seed`, one draw per valid pixel in row-major order), rounded to disparityStep; a noisy value
/// outside the valid range becomes NaN. The depth image must match the camera's resolution.
DisparityMap toDisparity(const DepthImage& depth, const StereoCamera& camera,
                         std::uint64_t seed = 0);

/// World-frame point cloud of one view.
struct PointCloud {
  using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< camera centre C (world, m)
  Points points;                 ///< N×3 surface points, world, m (Z = f·b/d along each ray)
  std::vector<int> triangleIds;  ///< N: object face id (≥ 0), kObstacleHit or kGroundHit
  Points normals;                ///< N×3 unit normals of the source surface, turned to
                                 ///< face the camera (zero rows never occur)
  Eigen::Matrix<int, Eigen::Dynamic, 2, Eigen::RowMajor> pixels;  ///< N×2 (u, v)
  /// M×3 ends of the rays that saw nothing within maxRange: the point at Z = maxRange along the
  /// pixel's ray (world, m). Carving clears space from the origin to each of them.
  Points freeRayEnds;
  double maxRange = 0.0;  ///< m, the camera's maxRange when the cloud was made
  /// The view that made the cloud (toPointCloud sets them; false for a hand-made cloud): the
  /// head-to-world rotation and the intrinsics of its pixel rays. Carving frees only the voxels
  /// wholly inside the pyramid of those rays (OccupancyGrid::carve).
  bool hasView = false;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  CameraIntrinsics intrinsics;
  int size() const { return static_cast<int>(points.rows()); }
};

/// Back-projects a disparity map taken at `pose`: pixel centre (u + 0.5, v + 0.5), Z = f·b/d,
/// head point Z·(1, −(u+0.5−cx)/fx, −(v+0.5−cy)/fy), world point C + R·p. Normals come from
/// `mesh` (the scene object) when given and the triangle id is ≥ 0, +z for the ground, and the
/// reversed ray direction otherwise.
PointCloud toPointCloud(const DisparityMap& disparity, const CameraPose& pose,
                        const StereoCamera& camera, const TriangleMesh* mesh = nullptr);

/// The camera and a ray caster of one scene: capture() renders, converts and back-projects.
/// `threads` (1 or 2, else std::invalid_argument): the ray cast's threads (RayCaster::render;
/// the same image on either).
class StereoSensor {
 public:
  StereoSensor(const Scene& scene, const StereoCamera& camera = StereoCamera::hrp2Default());
  const StereoCamera& camera() const { return camera_; }
  const RayCaster& rayCaster() const { return caster_; }
  DepthImage depth(const CameraPose& pose, int threads = 1) const;
  DisparityMap disparity(const CameraPose& pose, std::uint64_t seed = 0, int threads = 1) const;
  PointCloud capture(const CameraPose& pose, std::uint64_t seed = 0, int threads = 1) const;

 private:
  StereoCamera camera_;
  TriangleMesh object_;
  RayCaster caster_;
};

}  // namespace hnbv
