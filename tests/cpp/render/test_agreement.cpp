#include <gtest/gtest.h>

#include "humanoid_nbv/render/gl_visibility_counter.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"
#include "test_support.h"

namespace hnbv {
namespace {

std::unique_ptr<GLVisibilityCounter> tryGL(GLBackend b, const GridSnapshot& s,
                                           const std::vector<Landmark>& l, RenderOptions o = {}) {
  try {
    return std::make_unique<GLVisibilityCounter>(s, l, test::testIntrinsics(), o, b);
  } catch (const std::runtime_error& e) {
    return nullptr;
  }
}

TEST(RenderAgreement, GLMatchesRaycastOnHouseLikeGrid) {
  const GridSnapshot s = test::houseLikeSnapshot(0.1);
  const auto landmarks = test::houseLandmarks(s);
  RaycastVisibilityCounter ray(s, landmarks, test::testIntrinsics());
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    auto gl = tryGL(b, s, landmarks);
    if (!gl) {
      std::cout << "[ skipped ] " << toString(b) << " does not start here\n";
      continue;
    }
    std::cout << toString(b) << ": " << gl->renderer() << ", mesh " << gl->mesh().faceCount()
              << " faces, " << gl->mesh().byteSize() << " bytes\n";
    int same = 0, total = 0;
    for (const CameraPose& pose : test::randomPoses(s, 100, 7)) {
      const auto a = gl->visibleUnknownIds(pose), r = ray.visibleUnknownIds(pose);
      ++total;
      if (a == r) {
        ++same;
      } else {
        std::cout << "  differ at " << pose.toString() << ": gl " << a.size() << " ray " << r.size()
                  << "\n";
      }
      const auto cg = gl->count(pose), cr = ray.count(pose);
      EXPECT_NEAR(double(cg.unknownPixels), double(cr.unknownPixels),
                  0.01 * double(cr.unknownPixels) + 3);
    }
    EXPECT_GE(same, 90) << toString(b) << ": " << same << " of " << total;
  }
}

}  // namespace
}  // namespace hnbv
