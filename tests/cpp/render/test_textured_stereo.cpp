// The textured stereo renders of the registration stage's feature path (issue 17) against the
// ray caster: the object's silhouette is where the ray caster hits the object, the texture is
// deterministic for a seed and differs between seeds, the right image is the left one shifted by
// the disparity f·b/Z, and OSMesa and EGL paint the same picture.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "humanoid_nbv/render/textured_stereo.h"
#include "humanoid_nbv/sensor/ray_caster.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {
namespace {

/// The sculpture from 5 m in front, looking at its middle (yaw +90°: along +y, pitch 0).
CameraPose sculptureView() {
  return CameraPose(Eigen::Vector3d(0.2, -5.0, 1.6), {0.0, 0.0, kPi / 2});
}

std::unique_ptr<TexturedStereoRenderer> tryRenderer(const Scene& scene, const CameraIntrinsics& k,
                                                    const SurfaceTexture& t, GLBackend b) {
  try {
    return std::make_unique<TexturedStereoRenderer>(scene, k, t, b);
  } catch (const std::runtime_error& e) {
    std::cout << "[ skipped ] " << toString(b) << " does not start here: " << e.what() << "\n";
    return nullptr;
  }
}

bool isObject(std::uint8_t g) { return g != kSkyGray && g != kFlatGray; }

TEST(TexturedStereo, SilhouetteIsTheRayCastersAndTextureFollowsTheSeed) {
  const Scene scene = builtinScene("sculpture");
  const StereoCamera camera = StereoCamera::hrp2Default();
  const CameraIntrinsics& k = camera.intrinsics;
  const RayCaster caster(scene);
  const CameraPose pose = sculptureView();
  const DepthImage depth = caster.render(pose, k);
  int started = 0;
  GrayImage first;
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    auto r = tryRenderer(scene, k, SurfaceTexture{}, b);
    if (!r) continue;
    ++started;
    const GrayImage image = r->render(pose);
    ASSERT_EQ(image.width, k.width);
    ASSERT_EQ(image.height, k.height);
    // Object pixels where the ray caster's centre ray hits an object triangle; the 2×2
    // supersampling blends the silhouette's pixels, so a few disagree there.
    int agree = 0, object = 0;
    double sum = 0, sum2 = 0;
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const bool hit = depth.triangleIds[std::size_t(v) * k.width + u] >= 0;
        const std::uint8_t g = image.at(u, v);
        agree += hit == isObject(g) ? 1 : 0;
        if (hit) {
          ++object;
          sum += g;
          sum2 += double(g) * g;
        }
      }
    const int n = k.width * k.height;
    EXPECT_GT(object, n / 10) << toString(b);  // the sculpture fills a good part of the view
    EXPECT_GT(agree, int(0.97 * n)) << toString(b) << ": " << agree << " of " << n;
    const double mean = sum / object, sd = std::sqrt(sum2 / object - mean * mean);
    EXPECT_GT(sd, 25.0) << toString(b) << ": a textured surface, not a flat one";
    // The same seed paints the same picture; another seed another one.
    EXPECT_EQ(r->render(pose).pixels, image.pixels) << toString(b);
    SurfaceTexture other;
    other.seed = 2;
    auto r2 = tryRenderer(scene, k, other, b);
    ASSERT_TRUE(r2);
    const GrayImage image2 = r2->render(pose);
    int differ = 0;
    for (std::size_t i = 0; i < image.pixels.size(); ++i)
      differ += isObject(image.pixels[i]) && image.pixels[i] != image2.pixels[i] ? 1 : 0;
    EXPECT_GT(differ, object / 2) << toString(b);
    if (first.pixels.empty()) {
      first = image;
    } else {
      // OSMesa and EGL (both llvmpipe here): the same texture, within a grey level or two where
      // rasterisation rounds differently.
      int close = 0;
      for (std::size_t i = 0; i < image.pixels.size(); ++i)
        close += std::abs(int(image.pixels[i]) - int(first.pixels[i])) <= 2 ? 1 : 0;
      EXPECT_GT(close, int(0.99 * n)) << "OSMesa and EGL differ: " << close << " of " << n;
    }
  }
  if (started == 0) GTEST_SKIP() << "no GL backend starts here";
}

TEST(TexturedStereo, RightImageIsShiftedByTheDisparity) {
  const Scene scene = builtinScene("sculpture");
  const StereoCamera camera = StereoCamera::hrp2Default();
  const CameraIntrinsics& k = camera.intrinsics;
  auto r = tryRenderer(scene, k, SurfaceTexture{}, defaultGLBackend());
  if (!r) GTEST_SKIP() << "no GL";
  const CameraPose pose = sculptureView();
  const StereoImages pair = r->renderStereo(pose, camera.baseline);
  const DepthImage depth = RayCaster(scene).render(pose, k);
  // At object pixels away from depth edges, the left pixel's grey is the right image's at the
  // same surface point: pixel centre u + 0.5 − f·b/Z (+ offset px), linearly interpolated
  // between the two nearest pixel centres. The fine cubes are about 2 px wide at 4–5 m, so the
  // agreement peaks sharply at the true disparity (offset 0).
  int tested = 0;
  auto agreeing = [&](double offset) {
    int n = 0, agree = 0;
    for (int v = 10; v < k.height - 10; v += 3)
      for (int u = 40; u < k.width - 10; u += 3) {
        const std::size_t i = std::size_t(v) * k.width + u;
        if (depth.triangleIds[i] < 0) continue;
        const double Z = depth.depth[i];
        bool flat = true;  // depth continuous around: not a silhouette
        for (int d = -2; d <= 2; ++d) flat = flat && std::abs(depth.depth[i + d] - Z) < 0.05;
        if (!flat) continue;
        const double x = u - camera.focalBaseline() / Z + offset;
        const int u0 = int(std::floor(x));
        if (u0 < 0) continue;
        const double w = x - u0;
        const double right = (1 - w) * pair.right.at(u0, v) + w * pair.right.at(u0 + 1, v);
        ++n;
        agree += std::abs(pair.left.at(u, v) - right) <= 12 ? 1 : 0;
      }
    tested = n;
    return agree;
  };
  const int atTruth = agreeing(0.0);
  ASSERT_GT(tested, 200);
  EXPECT_GT(atTruth, int(0.7 * tested)) << atTruth << " of " << tested;
  for (double offset : {-0.5, 0.5, -1.0, 1.0})
    EXPECT_GT(atTruth, agreeing(offset) + tested / 20) << "offset " << offset << " px";
  EXPECT_THROW(r->renderStereo(pose, 0.0), std::invalid_argument);
}

TEST(TexturedStereo, BadTextureIsRejected) {
  const Scene scene = builtinScene("small");
  SurfaceTexture t;
  t.cell = 0.0;
  EXPECT_THROW(
      TexturedStereoRenderer(scene, StereoCamera::hrp2Default().intrinsics, t, GLBackend::OSMesa),
      std::invalid_argument);
}

}  // namespace
}  // namespace hnbv
