#include "humanoid_nbv/core/camera_intrinsics.h"

#include <cmath>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

CameraIntrinsics CameraIntrinsics::fromHorizontalFov(double fovDeg, int width, int height) {
  requireArg(std::isfinite(fovDeg) && fovDeg > 0.0 && fovDeg < 180.0,
             "horizontal field of view must be in (0, 180) degrees, got ", fovDeg);
  requireArg(width > 0 && height > 0, "image size must be positive, got ", width, "×", height);
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * fovDeg * kDegToRad);
  k.fy = k.fx;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

double CameraIntrinsics::horizontalFovDeg() const {
  return 2.0 * std::atan(0.5 * width / fx) / kDegToRad;
}
double CameraIntrinsics::verticalFovDeg() const {
  return 2.0 * std::atan(0.5 * height / fy) / kDegToRad;
}

CameraIntrinsics CameraIntrinsics::scaled(int newWidth, int newHeight) const {
  requireArg(newWidth > 0 && newHeight > 0, "image size must be positive, got ", newWidth, "×",
             newHeight);
  CameraIntrinsics k = *this;
  const double sx = double(newWidth) / width, sy = double(newHeight) / height;
  k.width = newWidth;
  k.height = newHeight;
  k.fx *= sx;
  k.fy *= sy;
  k.cx *= sx;
  k.cy *= sy;
  return k;
}

void CameraIntrinsics::validate() const {
  requireArg(width > 0 && height > 0, "image size must be positive, got ", width, "×", height);
  requireArg(std::isfinite(fx) && fx > 0.0, "fx must be positive, got ", fx);
  requireArg(std::isfinite(fy) && fy > 0.0, "fy must be positive, got ", fy);
  requireArg(std::isfinite(cx) && std::isfinite(cy), "principal point must be finite");
  // A focal length so small that the field of view rounds to 180° (fx = 2.2e-308 px: width/fx
  // overflows to inf) makes every ray direction and frustum bound infinite downstream.
  requireArg(horizontalFovDeg() < 180.0, "fx = ", fx, " px is too small for a ", width,
             " px wide image: its horizontal field of view must be below 180 degrees");
  requireArg(verticalFovDeg() < 180.0, "fy = ", fy, " px is too small for a ", height,
             " px high image: its vertical field of view must be below 180 degrees");
}

std::string CameraIntrinsics::toString() const {
  return concat("CameraIntrinsics(width=", width, ", height=", height, ", fx=", fx, ", fy=", fy,
                ", cx=", cx, ", cy=", cy, ")");
}

}  // namespace hnbv
