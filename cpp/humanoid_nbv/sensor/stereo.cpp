#include "humanoid_nbv/sensor/stereo.h"

#include <cmath>
#include <limits>
#include <random>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

StereoCamera StereoCamera::hrp2Default() { return StereoCamera{}; }

const OptionTable<StereoCamera>& StereoCamera::table() {
  using C = StereoCamera;
  using R = OptionRange;
  static const OptionTable<C> t = [] {
    OptionTable<C> t("StereoCamera", "camera",
                     "The virtual stereo camera (paper §III-B, the HRP-2 head's pair): image "
                     "size and field of view of the reference camera, baseline, disparity "
                     "quantisation and noise, measuring range.");
    OptionField<C> width{"width",
                         OptionKind::Int,
                         "px",
                         "Image width; setting it rescales the "
                         "intrinsics (same field of view).",
                         R::closed(1, 16384),
                         {},
                         nullptr,
                         nullptr};
    width.get = [](const C& c) { return OptionValue(std::int64_t{c.intrinsics.width}); };
    width.set = [](C& c, const OptionValue& v) {
      const auto w = std::get<std::int64_t>(v);
      requireArg(w >= 1 && w <= 16384, "camera.width must be in [1, 16384], got ", w);
      c.intrinsics = c.intrinsics.scaled(static_cast<int>(w), c.intrinsics.height);
    };
    OptionField<C> height{"height",
                          OptionKind::Int,
                          "px",
                          "Image height; setting it rescales "
                          "the intrinsics.",
                          R::closed(1, 16384),
                          {},
                          nullptr,
                          nullptr};
    height.get = [](const C& c) { return OptionValue(std::int64_t{c.intrinsics.height}); };
    height.set = [](C& c, const OptionValue& v) {
      const auto h = std::get<std::int64_t>(v);
      requireArg(h >= 1 && h <= 16384, "camera.height must be in [1, 16384], got ", h);
      c.intrinsics = c.intrinsics.scaled(c.intrinsics.width, static_cast<int>(h));
    };
    OptionField<C> fov{"fov_deg",
                       OptionKind::Real,
                       "deg",
                       "Horizontal field of view; setting "
                       "it rebuilds the intrinsics (square pixels, centred principal point).",
                       R::open(0, 180),
                       {},
                       nullptr,
                       nullptr};
    // Rounded to 1e-9 degree, so that writing and reading back gives the same camera (the
    // atan/tan pair is exact only to a few ulps).
    auto roundedFov = [](const C& c) {
      return std::round(c.intrinsics.horizontalFovDeg() * 1e9) / 1e9;
    };
    fov.get = [roundedFov](const C& c) { return OptionValue(roundedFov(c)); };
    fov.set = [roundedFov](C& c, const OptionValue& v) {
      const double f = std::get<double>(v);
      requireArg(std::isfinite(f) && f > 0 && f < 180, "camera.fov_deg must be in (0, 180), got ",
                 f);
      // Unchanged field of view: keep the intrinsics as they are (bit for bit).
      if (f == roundedFov(c)) return;
      c.intrinsics =
          CameraIntrinsics::fromHorizontalFov(f, c.intrinsics.width, c.intrinsics.height);
    };
    t.custom(width)
        .custom(height)
        .custom(fov)
        .real("baseline", &C::baseline, "m", R::above(0), "Between the two optical centres.")
        .real("disparity_step", &C::disparityStep, "px", R::atLeast(0),
              "Disparities are rounded to multiples of this (0: no quantisation).")
        .real("noise_sigma", &C::noiseSigma, "px", R::atLeast(0),
              "Gaussian noise on the disparity before rounding (0: off).")
        .real("min_range", &C::minRange, "m", R::above(0),
              "Along the optical axis: closer surfaces give no match.")
        .real("max_range", &C::maxRange, "m", R::above(0),
              "Along the optical axis: farther surfaces are not seen.")
        .check([](const C& c) {
          c.intrinsics.validate();
          requireArg(c.maxRange > c.minRange, "camera.max_range (", c.maxRange,
                     " m) must be greater than camera.min_range (", c.minRange, " m)");
        });
    return t;
  }();
  return t;
}

void StereoCamera::validate() const { table().validate(*this); }

int DisparityMap::validCount() const {
  int n = 0;
  for (double d : disparity) n += d > 0.0;
  return n;
}

DisparityMap toDisparity(const DepthImage& depth, const StereoCamera& cam, std::uint64_t seed) {
  cam.validate();
  requireArg(depth.width == cam.intrinsics.width && depth.height == cam.intrinsics.height,
             "depth image is ", depth.width, "×", depth.height, " but the camera is ",
             cam.intrinsics.width, "×", cam.intrinsics.height);
  const std::size_t n = std::size_t(depth.width) * depth.height;
  requireArg(depth.depth.size() == n && depth.triangleIds.size() == n,
             "depth image arrays must hold width·height = ", n, " values");
  DisparityMap out;
  out.width = depth.width;
  out.height = depth.height;
  out.disparity.assign(n, 0.0);
  out.triangleIds.assign(n, kNoHit);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, cam.noiseSigma > 0.0 ? cam.noiseSigma : 1.0);
  const double fb = cam.focalBaseline(), dMin = cam.minDisparity(), dMax = cam.maxDisparity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 0; i < n; ++i) {
    const double z = depth.depth[i];
    requireArg(!std::isnan(z), "depth image holds NaN at pixel ", i);
    if (!(z > 0.0) || z > cam.maxRange) continue;  // free up to maxRange
    if (z < cam.minRange) {
      out.disparity[i] = nan;
      continue;
    }
    double d = fb / z;
    if (cam.noiseSigma > 0.0) d += noise(rng);
    if (cam.disparityStep > 0.0) d = std::round(d / cam.disparityStep) * cam.disparityStep;
    // Rounding may push a value just past a limit that the true depth respects: allow half a step.
    const double slack = 0.5 * cam.disparityStep + 1e-12;
    if (d < dMin - slack || d > dMax + slack || !(d > 0.0)) {
      out.disparity[i] = nan;
      continue;
    }
    out.disparity[i] = d;
    out.triangleIds[i] = depth.triangleIds[i];
  }
  return out;
}

PointCloud toPointCloud(const DisparityMap& map, const CameraPose& pose, const StereoCamera& cam,
                        const TriangleMesh* mesh) {
  cam.validate();
  const CameraIntrinsics& k = cam.intrinsics;
  requireArg(map.width == k.width && map.height == k.height, "disparity map is ", map.width, "×",
             map.height, " but the camera is ", k.width, "×", k.height);
  const std::size_t n = std::size_t(map.width) * map.height;
  requireArg(map.disparity.size() == n && map.triangleIds.size() == n,
             "disparity map arrays must hold width·height = ", n, " values");
  requireArg(pose.position().allFinite() && pose.angles().allFinite(),
             "camera pose holds NaN or infinity");
  int hits = 0, free = 0;
  for (double d : map.disparity) {
    requireArg(std::isnan(d) || (std::isfinite(d) && d >= 0.0),
               "disparities must be ≥ 0 or NaN, got ", d);
    hits += d > 0.0;
    free += d == 0.0;
  }
  const Eigen::Matrix3d R = pose.rotation();
  const Eigen::Vector3d C = pose.position();
  PointCloud pc;
  pc.origin = C;
  pc.maxRange = cam.maxRange;
  pc.hasView = true;
  pc.rotation = R;
  pc.intrinsics = cam.intrinsics;
  pc.points.resize(hits, 3);
  pc.normals.resize(hits, 3);
  pc.pixels.resize(hits, 2);
  pc.triangleIds.resize(hits);
  pc.freeRayEnds.resize(free, 3);
  const double fb = cam.focalBaseline();
  int h = 0, f = 0;
  for (int v = 0; v < map.height; ++v)
    for (int u = 0; u < map.width; ++u) {
      const std::size_t i = std::size_t(v) * map.width + u;
      const double d = map.disparity[i];
      if (std::isnan(d)) continue;
      const Eigen::Vector3d ray = R * k.rayDirection(u + 0.5, v + 0.5);  // head x = 1
      if (d == 0.0) {
        pc.freeRayEnds.row(f++) = (C + cam.maxRange * ray).transpose();
        continue;
      }
      pc.points.row(h) = (C + (fb / d) * ray).transpose();
      const int id = map.triangleIds[i];
      Eigen::Vector3d normal = -ray.normalized();
      if (id == kGroundHit) {
        normal = Eigen::Vector3d::UnitZ();
      } else if (mesh && id >= 0) {
        requireArg(id < mesh->numFaces(), "triangle id ", id, " at pixel (", u, ", ", v,
                   ") is outside the mesh's ", mesh->numFaces(), " faces");
        normal = mesh->faceNormal(id);
        if (normal.dot(ray) > 0.0) normal = -normal;  // face the camera
      }
      pc.normals.row(h) = normal.transpose();
      pc.pixels.row(h) << u, v;
      pc.triangleIds[h] = id;
      ++h;
    }
  return pc;
}

StereoSensor::StereoSensor(const Scene& scene, const StereoCamera& camera)
    : camera_(camera), object_(scene.object), caster_(scene) {
  camera_.validate();
}

DepthImage StereoSensor::depth(const CameraPose& pose, int threads) const {
  return caster_.render(pose, camera_.intrinsics, threads);
}

DisparityMap StereoSensor::disparity(const CameraPose& pose, std::uint64_t seed,
                                     int threads) const {
  return toDisparity(depth(pose, threads), camera_, seed);
}

PointCloud StereoSensor::capture(const CameraPose& pose, std::uint64_t seed, int threads) const {
  return toPointCloud(disparity(pose, seed, threads), pose, camera_, &object_);
}

}  // namespace hnbv
