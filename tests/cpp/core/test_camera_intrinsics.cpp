#include <gtest/gtest.h>

#include <stdexcept>

#include "humanoid_nbv/core/camera_intrinsics.h"

using hnbv::CameraIntrinsics;

TEST(CameraIntrinsics, FovRoundTrip) {
  for (double fov : {10.0, 25.0, 60.0, 120.0}) {
    const auto k = CameraIntrinsics::fromHorizontalFov(fov, 320, 240);
    EXPECT_NEAR(k.horizontalFovDeg(), fov, 1e-9);
    EXPECT_DOUBLE_EQ(k.fx, k.fy);
    EXPECT_DOUBLE_EQ(k.cx, 160.0);
    EXPECT_DOUBLE_EQ(k.cy, 120.0);
    // Square pixels: tan(v/2) / tan(h/2) = height / width.
    const double r = std::tan(0.5 * k.verticalFovDeg() * M_PI / 180) /
                     std::tan(0.5 * k.horizontalFovDeg() * M_PI / 180);
    EXPECT_NEAR(r, 240.0 / 320.0, 1e-12);
  }
}

TEST(CameraIntrinsics, ScaledKeepsTheFieldOfView) {
  const auto k = CameraIntrinsics::fromHorizontalFov(25.0, 320, 240);
  const auto h = k.scaled(160, 120);
  EXPECT_EQ(h.width, 160);
  EXPECT_EQ(h.height, 120);
  EXPECT_NEAR(h.horizontalFovDeg(), 25.0, 1e-9);
  EXPECT_NEAR(h.fx, k.fx / 2, 1e-12);
  EXPECT_NEAR(h.cx, 80.0, 1e-12);
  // The same head-frame point lands on the same relative image position.
  const Eigen::Vector3d p(3.0, 0.4, -0.2);
  const Eigen::Vector2d a = k.project(p), b = h.project(p);
  EXPECT_NEAR(a.x() / 320, b.x() / 160, 1e-12);
  EXPECT_NEAR(a.y() / 240, b.y() / 120, 1e-12);
  EXPECT_THROW(k.scaled(0, 10), std::invalid_argument);
}

TEST(CameraIntrinsics, RayDirectionAndProjectAreInverse) {
  const auto k = CameraIntrinsics::fromHorizontalFov(25.0, 320, 240);
  for (double u : {0.0, 0.5, 100.25, 319.5})
    for (double v : {0.0, 60.5, 239.5}) {
      const Eigen::Vector3d ray = k.rayDirection(u, v);
      EXPECT_DOUBLE_EQ(ray.x(), 1.0);
      const Eigen::Vector2d back = k.project(2.7 * ray);
      EXPECT_NEAR(back.x(), u, 1e-9);
      EXPECT_NEAR(back.y(), v, 1e-9);
    }
  // Convention: u right = head −y, v down = head −z.
  EXPECT_LT(k.rayDirection(319.5, 120).y(), 0.0);
  EXPECT_LT(k.rayDirection(160, 239.5).z(), 0.0);
  // Image edge ray is at half the field of view.
  const Eigen::Vector3d edge = k.rayDirection(0.0, 120.0);
  EXPECT_NEAR(std::atan2(edge.y(), edge.x()) * 180 / M_PI, 12.5, 1e-9);
}

TEST(CameraIntrinsics, RejectsBadInput) {
  EXPECT_THROW(CameraIntrinsics::fromHorizontalFov(0.0, 320, 240), std::invalid_argument);
  EXPECT_THROW(CameraIntrinsics::fromHorizontalFov(180.0, 320, 240), std::invalid_argument);
  EXPECT_THROW(CameraIntrinsics::fromHorizontalFov(25.0, 0, 240), std::invalid_argument);
  CameraIntrinsics k;
  EXPECT_THROW(k.validate(), std::invalid_argument);  // fx = 0
  // Focal lengths so small that the field of view is 180° (issue 18: 2.2e-308 was accepted).
  CameraIntrinsics tiny = CameraIntrinsics::fromHorizontalFov(25.0, 320, 240);
  tiny.validate();
  tiny.fx = 2.2e-308;
  EXPECT_THROW(tiny.validate(), std::invalid_argument);
  tiny.fx = 1e-300;  // 160 / fx is finite, its arctangent rounds to 90°
  EXPECT_THROW(tiny.validate(), std::invalid_argument);
  tiny.fx = 1e-3;  // 179.9986°: wide, but finite rays
  tiny.validate();
  tiny.fy = 1e-310;
  EXPECT_THROW(tiny.validate(), std::invalid_argument);
}
