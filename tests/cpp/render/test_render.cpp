// The visibility counter (issue 4): exact counts on a hand-built grid, GL vs exact ray cast on
// the carved house, the "no GL" error path, memory over a long loop, the id numbering.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <random>
#include <set>
#include <string>

#include "baselines/octomap_visibility_counter.h"
#include "humanoid_nbv/render/gl_visibility_counter.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"
#include "resident_memory.h"
#include "test_support.h"

namespace hnbv {
namespace {

std::unique_ptr<GLVisibilityCounter> tryGL(GLBackend b, const GridSnapshot& s,
                                           const std::vector<Landmark>& l,
                                           const CameraIntrinsics& k, RenderOptions o = {}) {
  try {
    return std::make_unique<GLVisibilityCounter>(s, l, k, o, b);
  } catch (const std::runtime_error& e) {
    std::cout << "[ skipped ] " << toString(b) << " does not start here: " << e.what() << "\n";
    return nullptr;
  }
}

/// Scoped environment variable.
struct EnvVar {
  std::string name;
  std::string old;
  bool had;
  EnvVar(const char* n, const char* value) : name(n) {
    const char* o = std::getenv(n);
    had = o != nullptr;
    if (had) old = o;
    setenv(n, value, 1);
  }
  ~EnvVar() {
    if (had)
      setenv(name.c_str(), old.c_str(), 1);
    else
      unsetenv(name.c_str());
  }
};

// --- hand-built grid ---------------------------------------------------------------------------
//
// 1 m voxels, lattice origin (0, −10, −10): voxel (i, j, k) spans x ∈ [i, i+1], y ∈ [j−10, j−9],
// z ∈ [k−10, k−9] (all inside the box: no ground). Camera at the world origin looking along +x,
// 100 × 100 pixels, fx = fy = 50, principal point (50, 50), so u = 50 − 50·y/x and
// v = 50 − 50·z/x, pixel centres at n + 0.5:
//  - W, occupied wall: x ∈ [10, 11], y ∈ [−4, 0], z ∈ [−3, 3] (image u ∈ [50, 70], v ∈ [35, 65]).
//  - A, unknown, behind W: x ∈ [12, 13], y ∈ [−2, −1], z ∈ [0, 1]. Its front face (u ∈ [54.2,
//    58.3], v ∈ [45.8, 50]) and its +y face (u ∈ [53.8, 54.2]) project inside W's image: hidden.
//  - B, unknown, in plain view: x ∈ [10, 11], y ∈ [1, 2], z ∈ [1, 2]. Front face u, v ∈ [40, 45]
//    → 5 × 5 = 25 pixels; its −y and −z faces project to u (or v) ∈ [45, 45.45]: no centre.
//  - C, unknown, partly hidden: x ∈ [12, 13], y ∈ [4, 5], z ∈ [1, 2], behind the occupied O:
//    x ∈ [10, 11], y ∈ [4, 5], z ∈ [1, 2].
//    C's front face: u ∈ [29.17, 33.33] (columns 29–32), v ∈ [41.67, 45.83] (rows 42–45): 16
//    centres, of which O hides 9: O's front face (u ∈ [25, 30], v ∈ [40, 45]) covers column 29,
//    rows 42–44; O's −y face (y = 4, x ∈ [10, 11], u ∈ [30, 31.82]) covers columns 30 and 31 at
//    rows 42–44 (column 30: v ∈ [40.25, 45.12]; column 31: v ∈ [40.75, 45.37]) → 7 visible.
//    C's −y face (y = 4, x ∈ [12, 13]): u ∈ [33.33, 34.62] → columns 33, 34; column 33 (x =
//    12.12): v ∈ [41.75, 45.87] → rows 42–45; column 34 (x = 12.90): v ∈ [42.25, 46.12] → rows
//    42–45 → 8 pixels. Its −z face (z = 1): v ∈ [45.83, 46.15]: no centre. C: 15 pixels.
//  - The landmark: W's voxel x ∈ [10, 11], y ∈ [−1, 0], z ∈ [0, 1]: front face u ∈ [50, 55],
//    v ∈ [45, 50] → 25 pixels (its +y face is edge-on: the camera lies in its plane).
// Expected: N_uv = 2 (B, C), unknown pixels 25 + 15 = 40, landmark pixels 25.
GridSnapshot handBuiltGrid() {
  GridSnapshot s = GridSnapshot::filled({0.0, -10.0, -10.0}, 1.0, {20, 20, 20}, VoxelState::Free);
  auto set = [&](int x, int y, int z, VoxelState st) { s.set(x, y + 10, z + 10, st); };
  for (int y = -4; y < 0; ++y)
    for (int z = -3; z < 3; ++z) set(10, y, z, VoxelState::Occupied);  // W
  set(12, -2, 0, VoxelState::Unknown);                                 // A
  set(10, 1, 1, VoxelState::Unknown);                                  // B
  set(12, 4, 1, VoxelState::Unknown);                                  // C
  set(10, 4, 1, VoxelState::Occupied);                                 // O
  return s;
}

CameraIntrinsics handIntrinsics() {
  CameraIntrinsics k;
  k.width = k.height = 100;
  k.fx = k.fy = 50.0;
  k.cx = k.cy = 50.0;
  return k;
}

std::vector<std::unique_ptr<VisibilityCounter>> allCounters(const GridSnapshot& s,
                                                            const std::vector<Landmark>& l,
                                                            const CameraIntrinsics& k,
                                                            const RenderOptions& o) {
  std::vector<std::unique_ptr<VisibilityCounter>> counters;
  counters.push_back(std::make_unique<RaycastVisibilityCounter>(s, l, k, o));
  counters.push_back(std::make_unique<OctomapVisibilityCounter>(s, l, k, o));
  counters.push_back(
      std::make_unique<OctomapVisibilityCounter>(s, l, k, o, OctomapRays::FromCamera));
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL})
    if (auto gl = tryGL(b, s, l, k, o)) counters.push_back(std::move(gl));
  return counters;
}

TEST(RenderHandBuilt, ExactCounts) {
  const GridSnapshot s = handBuiltGrid();
  Landmark lm;
  lm.id = 0;
  lm.voxel = Eigen::Vector3i(10, -1 + 10, 0 + 10);
  RenderOptions o;
  o.width = o.height = 100;
  const CameraPose pose({0.0, 0.0, 0.0}, {0.0, 0.0, 0.0});
  for (auto& c : allCounters(s, {lm}, handIntrinsics(), o)) {
    SCOPED_TRACE(c->backendName());
    const VisibilityCounts n = c->count(pose);
    EXPECT_EQ(n.unknownVoxels, 2);
    EXPECT_EQ(n.unknownPixels, 40);
    ASSERT_EQ(n.landmarkPixels.size(), 1u);
    EXPECT_EQ(n.landmarkPixels[0], 25);
    const VoxelIds& ids = c->voxelIds();
    std::set<std::int64_t> visible;
    for (std::int64_t id : c->visibleUnknownIds(pose))
      visible.insert(ids.voxelOfId(static_cast<std::uint32_t>(id)));
    EXPECT_EQ(visible, (std::set<std::int64_t>{s.index(10, 11, 11), s.index(12, 14, 11)}));
    const IdImage image = c->renderIds(pose);
    ASSERT_EQ(image.width, 100);
    ASSERT_EQ(image.height, 100);
    EXPECT_EQ(ids.voxelOfId(image.at(42, 42)), s.index(10, 11, 11));  // B's front face
    EXPECT_EQ(ids.voxelOfId(image.at(32, 45)), s.index(12, 14, 11));  // C, below O
    EXPECT_EQ(image.at(29, 43), 0u);                                  // O hides C here
    EXPECT_EQ(image.at(52, 47), ids.idOfLandmark(0));
    EXPECT_EQ(image.at(60, 60), 0u);  // the wall: known occupied, black
    EXPECT_EQ(image.at(5, 5), 0u);    // nothing
  }
}

TEST(RenderHandBuilt, BackFacesAndClipping) {
  const GridSnapshot s = handBuiltGrid();
  RenderOptions o;
  o.width = o.height = 100;
  const std::int64_t b = s.index(10, 11, 11);
  // Inside B: its own faces are back faces.
  const CameraPose inside({10.5, 1.5, 1.5}, {0.0, 0.0, 0.0});
  // Beyond B looking back at it (−x): its +x face at 3.5 m of depth.
  const CameraPose behind({14.5, 1.5, 1.5}, {0.0, 0.0, 3.14159265358979});
  RenderOptions shortRange = o;
  shortRange.farPlane = 3.0;
  RenderOptions farNear = o;
  farNear.nearPlane = 4.0;
  auto sees = [&](VisibilityCounter& c, const CameraPose& p) {
    for (std::int64_t id : c.visibleUnknownIds(p))
      if (c.voxelIds().voxelOfId(static_cast<std::uint32_t>(id)) == b) return true;
    return false;
  };
  for (const RenderOptions* opt : {&o, &shortRange, &farNear}) {
    for (auto& c : allCounters(s, {}, handIntrinsics(), *opt)) {
      SCOPED_TRACE(c->backendName());
      // castRay reports the cell holding its start point, and checks its range after stepping
      // into the next cell (documented in raycast_visibility_counter.h): not this test's rule.
      if (std::string(c->backendName()).rfind("octomap", 0) == 0) continue;
      if (opt == &o) {
        EXPECT_FALSE(sees(*c, inside));
        EXPECT_TRUE(sees(*c, behind));
      } else {
        EXPECT_FALSE(sees(*c, behind));  // beyond the far plane / before the near plane
      }
    }
  }
}

// --- the carved house ---------------------------------------------------------------------------

TEST(RenderHouse, GLAndOctomapAgreeWithRaycast) {
  const test::CarvedHouse h = test::carvedHouse(0.1);
  ASSERT_GT(h.snapshot.counts()[1], 0);
  RaycastVisibilityCounter ray(h.snapshot, h.landmarks, h.intrinsics);
  OctomapVisibilityCounter octomap(h.snapshot, h.landmarks, h.intrinsics);
  const auto poses = test::posesAroundBox(h.snapshot, 100, 11);
  std::vector<std::vector<std::int64_t>> reference;
  std::int64_t seen = 0, landmarkPixels = 0;
  for (const CameraPose& p : poses) {
    reference.push_back(ray.visibleUnknownIds(p));
    seen += static_cast<std::int64_t>(reference.back().size());
    for (int px : ray.count(p).landmarkPixels) landmarkPixels += px;
  }
  EXPECT_GT(seen, 100 * 50) << "the poses should see the house";
  EXPECT_GT(landmarkPixels, 0) << "some poses should see landmarks";
  int octomapSame = 0;
  for (std::size_t n = 0; n < poses.size(); n += 4)  // castRay is slow: every 4th pose
    octomapSame += octomap.visibleUnknownIds(poses[n]) == reference[n];
  EXPECT_GE(octomapSame, 23) << "of 25";
  // castRay from the camera centre through the snapshot and its free surroundings: the same
  // sets but at ties (its float DDA runs from the camera, not from the box entry).
  OctomapVisibilityCounter camera(h.snapshot, h.landmarks, h.intrinsics, {},
                                  OctomapRays::FromCamera);
  EXPECT_STREQ(camera.backendName(), "octomap_camera");
  EXPECT_LT(camera.treeBytes(), 4u << 20) << "the surroundings should be coarse nodes";
  int cameraSame = 0;
  for (std::size_t n = 2; n < poses.size(); n += 5) {  // 20 poses
    const auto ids = camera.visibleUnknownIds(poses[n]);
    cameraSame += ids == reference[n];
    EXPECT_NEAR(double(ids.size()), double(reference[n].size()), 2.0 + 0.01 * reference[n].size());
  }
  std::cout << "[ info ] octomap_camera: identical sets in " << cameraSame << " of 20 poses; tree "
            << camera.treeBytes() << " bytes, built in " << camera.buildSeconds() << " s\n";
  EXPECT_GE(cameraSame, 18) << "of 20";
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    auto gl = tryGL(b, h.snapshot, h.landmarks, h.intrinsics);
    if (!gl) continue;
    int same = 0;
    for (std::size_t n = 0; n < poses.size(); ++n) {
      const auto ids = gl->visibleUnknownIds(poses[n]);
      same += ids == reference[n];
      const VisibilityCounts g = gl->count(poses[n]), r = ray.count(poses[n]);
      EXPECT_EQ(g.unknownVoxels, static_cast<std::int64_t>(ids.size()));
      EXPECT_NEAR(double(g.unknownPixels), double(r.unknownPixels), 0.002 * r.unknownPixels + 2);
      for (std::size_t l = 0; l < r.landmarkPixels.size(); ++l)
        EXPECT_NEAR(g.landmarkPixels[l], r.landmarkPixels[l], 1);
    }
    EXPECT_GE(same, 99) << toString(b) << ": identical visible-id sets in " << same << " of 100";
  }
}

TEST(RenderHouse, HandMadeHouseAgreement) {
  // The hand-made house of test_support.h (an interior corridor, a window, an inner wall).
  const GridSnapshot s = test::houseLikeSnapshot(0.1);
  const auto landmarks = test::houseLandmarks(s);
  const CameraIntrinsics k = test::testIntrinsics();
  RaycastVisibilityCounter ray(s, landmarks, k);
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    auto gl = tryGL(b, s, landmarks, k);
    if (!gl) continue;
    int same = 0;
    for (const CameraPose& p : test::randomPoses(s, 100, 7))
      same += gl->visibleUnknownIds(p) == ray.visibleUnknownIds(p);
    EXPECT_GE(same, 99) << toString(b);
  }
}

// --- errors, memory, ids -------------------------------------------------------------------------

TEST(RenderErrors, OctomapBaselinesAreNotUserBackends) {
  const GridSnapshot s = handBuiltGrid();
  for (const std::string& name : octomapBaselineNames()) {
    EXPECT_THROW(makeVisibilityCounter(name, s, {}, handIntrinsics(), {}), std::invalid_argument);
    EXPECT_EQ(makeCounterOrBaseline(name, s, {}, handIntrinsics(), {})->backendName(), name);
  }
  const auto names = visibilityBackendNames();
  EXPECT_EQ(std::count(names.begin(), names.end(), "octomap"), 0);
}

TEST(RenderErrors, UnknownBackendNamesTheValidOnes) {
  const GridSnapshot s = handBuiltGrid();
  try {
    makeVisibilityCounter("vulkan", s, {}, handIntrinsics(), {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* name : {"'gl'", "'osmesa'", "'egl'", "'raycast'"})
      EXPECT_NE(what.find(name), std::string::npos) << what;
    // The OctoMap baselines are for the tests and benchmarks, not user backends.
    EXPECT_EQ(what.find("octomap"), std::string::npos) << what;
  }
  EnvVar env("HNBV_GL", "directx");
  EXPECT_THROW(defaultGLBackend(), std::invalid_argument);
}

TEST(RenderErrors, NoGLSaysWhatWasTried) {
  const GridSnapshot s = handBuiltGrid();
  // As on a machine without GL (what the Python package does after a failed probe).
  struct Off {
    Off() {
      for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) disableGLBackend(b, "test: no GL");
    }
    ~Off() {
      for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) enableGLBackend(b);
    }
  };
  {
    const Off off;
    EXPECT_EQ(glBackendDisabledReason(GLBackend::EGL), "test: no GL");
    try {
      makeVisibilityCounter("gl", s, {}, handIntrinsics(), {});
      FAIL() << "expected std::runtime_error";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("osmesa"), std::string::npos) << what;
      EXPECT_NE(what.find("egl"), std::string::npos) << what;
      EXPECT_NE(what.find("disabled: test: no GL"), std::string::npos) << what;
    }
    EXPECT_THROW(GLContext(GLBackend::OSMesa, 4, 4), std::runtime_error);
    EXPECT_THROW(GLContext(GLBackend::EGL, 4, 4), std::runtime_error);
    // The CPU backends do not need GL.
    EXPECT_NO_THROW(makeVisibilityCounter("raycast", s, {}, handIntrinsics(), {}));
  }
  EXPECT_EQ(glBackendDisabledReason(GLBackend::OSMesa), "");
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL})
    if (isGLBackendCompiled(b)) {
      try {
        GLContext again(b, 4, 4);  // enabled again (where the driver works)
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string(e.what()).find("disabled"), std::string::npos) << e.what();
      }
    }
}

TEST(RenderErrors, BadArguments) {
  const GridSnapshot s = handBuiltGrid();
  RenderOptions o;
  o.nearPlane = 0.0;
  EXPECT_THROW(RaycastVisibilityCounter(s, {}, handIntrinsics(), o), std::invalid_argument);
  o = {};
  o.farPlane = 0.01;
  EXPECT_THROW(RaycastVisibilityCounter(s, {}, handIntrinsics(), o), std::invalid_argument);
  Landmark outside;
  outside.voxel = Eigen::Vector3i(99, 0, 0);
  EXPECT_THROW(RaycastVisibilityCounter(s, {outside}, handIntrinsics()), std::invalid_argument);
  EXPECT_THROW(parseGLBackend("gl2"), std::invalid_argument);
}

TEST(RenderContextCache, AReusedContextCountsLikeAFreshOne) {
  // A planner is rebuilt for every view: its counter takes the GL context (and compiled
  // program) that the previous counter of this thread left. Another snapshot, of other
  // dimensions (the shader's id strides) and other landmarks, must count exactly as on a
  // fresh context.
  const GridSnapshot first = test::houseLikeSnapshot(0.2);
  const test::CarvedHouse h = test::carvedHouse(0.1);
  ASSERT_NE(first.dims(), h.snapshot.dims());
  const RenderOptions o = RenderOptions::ofSize(80, 60);
  const auto poses = test::posesAroundBox(h.snapshot, 30, 7);
  for (GLBackend b : {GLBackend::OSMesa, GLBackend::EGL}) {
    std::vector<std::vector<std::int64_t>> ids;
    std::vector<VisibilityCounts> counts;
    {
      const EnvVar fresh("HNBV_GL_REUSE", "0");
      auto reference = tryGL(b, h.snapshot, h.landmarks, h.intrinsics, o);
      if (!reference) continue;
      for (const CameraPose& p : poses) {
        ids.push_back(reference->visibleUnknownIds(p));
        counts.push_back(reference->count(p));
      }
    }
    const std::size_t before = GLVisibilityCounter::cachedContextsOnThisThread();
    {
      auto earlier = tryGL(b, first, test::houseLandmarks(first), test::testIntrinsics(), o);
      ASSERT_TRUE(earlier);
      EXPECT_GT(earlier->count(test::randomPoses(first, 1, 3)[0]).unknownPixels, -1);
    }
    EXPECT_EQ(GLVisibilityCounter::cachedContextsOnThisThread(),
              std::min<std::size_t>(before + 1, 2))
        << toString(b) << ": the destroyed counter's context should be kept";
    const std::size_t kept = GLVisibilityCounter::cachedContextsOnThisThread();
    {
      auto reused = tryGL(b, h.snapshot, h.landmarks, h.intrinsics, o);
      ASSERT_TRUE(reused);
      EXPECT_EQ(GLVisibilityCounter::cachedContextsOnThisThread(), kept - 1)
          << toString(b) << ": the new counter should take the kept context";
      std::int64_t seen = 0;
      for (std::size_t n = 0; n < poses.size(); ++n) {
        EXPECT_EQ(reused->visibleUnknownIds(poses[n]), ids[n]) << toString(b) << " pose " << n;
        const VisibilityCounts c = reused->count(poses[n]);
        EXPECT_EQ(c.unknownVoxels, counts[n].unknownVoxels);
        EXPECT_EQ(c.unknownPixels, counts[n].unknownPixels);
        EXPECT_EQ(c.landmarkPixels, counts[n].landmarkPixels);
        seen += c.unknownVoxels;
      }
      EXPECT_GT(seen, 30 * 20) << "the poses should see the house";
    }
    // A backend switched off meanwhile: no kept context of it is handed out.
    ASSERT_GT(GLVisibilityCounter::cachedContextsOnThisThread(), 0u);
    disableGLBackend(b, "switched off by the test");
    EXPECT_THROW(GLVisibilityCounter(h.snapshot, h.landmarks, h.intrinsics, o, b),
                 std::runtime_error);
    enableGLBackend(b);
  }
}

TEST(RenderIds, TallyOfRunsEqualsPixelByPixel) {
  // The GL counter tallies runs of equal ids (IdTally::addRun): the same counts as add() per
  // pixel, for landmark, unknown, zero and out-of-range ids.
  const GridSnapshot s = test::houseLikeSnapshot(0.2);
  const VoxelIds ids(s, test::houseLandmarks(s));
  ASSERT_GT(ids.landmarkIdCount(), 0u);
  std::mt19937 rng(7);
  std::vector<std::uint32_t> pixels;
  const std::uint32_t some[] = {
      0u, 1u, ids.landmarkIdCount(), ids.unknownIdBase(), ids.idCount() - 1, ids.idCount() + 5};
  while (pixels.size() < 5000) {
    const std::uint32_t id = rng() % 3 == 0 ? some[rng() % 6] : rng() % ids.idCount();
    pixels.insert(pixels.end(), 1 + rng() % 12, id);
  }
  IdTally single(&ids), runs(&ids);
  for (int view = 0; view < 2; ++view) {  // a second view: the stamps' generation advances
    single.begin();
    runs.begin();
    for (std::uint32_t id : pixels) single.add(id);
    for (std::size_t i = 0, j; i < pixels.size(); i = j) {
      for (j = i; j < pixels.size() && pixels[j] == pixels[i]; ++j) {
      }
      runs.addRun(pixels[i], static_cast<std::int64_t>(j - i));
    }
    const VisibilityCounts a = single.result(), b = runs.result();
    EXPECT_GT(a.unknownVoxels, 100);
    EXPECT_EQ(a.unknownVoxels, b.unknownVoxels);
    EXPECT_EQ(a.unknownPixels, b.unknownPixels);
    EXPECT_EQ(a.landmarkPixels, b.landmarkPixels);
    EXPECT_EQ(single.visibleUnknownIds(), runs.visibleUnknownIds());
    std::reverse(pixels.begin(), pixels.end());
  }
}

TEST(RenderMemory, LongLoopDoesNotGrow) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's quarantine holds freed memory: RSS says nothing here";
#endif
  // 100 000 evaluations (the benchmark runs a million) at 16 × 12 on the hand-made house.
  const GridSnapshot s = test::houseLikeSnapshot(0.2);
  const RenderOptions o = RenderOptions::ofSize(16, 12);
  auto gl = tryGL(defaultGLBackend(), s, test::houseLandmarks(s), test::testIntrinsics(), o);
  if (!gl) GTEST_SKIP() << "no GL";
  const auto poses = test::randomPoses(s, 1000, 5);
  std::int64_t sum = 0;
  for (int rep = 0; rep < 5; ++rep)
    for (const CameraPose& p : poses) sum += gl->count(p).unknownVoxels;  // warm-up
  const long before = bench::rssKiB();
  ASSERT_GT(before, 0) << "cannot read VmRSS from /proc/self/status";
  for (int rep = 0; rep < 100; ++rep)
    for (const CameraPose& p : poses) sum += gl->count(p).unknownVoxels;
  const long after = bench::rssKiB();
  ASSERT_GT(after, 0) << "cannot read VmRSS from /proc/self/status";
  EXPECT_GT(sum, 0);
  EXPECT_LT(after - before, 2048) << "RSS grew from " << before << " to " << after << " KiB";
}

TEST(RenderIds, NumberingAndMesh) {
  const GridSnapshot s = test::houseLikeSnapshot(0.1);
  const auto landmarks = test::houseLandmarks(s);
  const VoxelFaceMesh mesh(s, landmarks);
  const VoxelIds& ids = mesh.ids;
  EXPECT_EQ(ids.landmarkCount(), landmarks.size());
  EXPECT_EQ(ids.idCount(), 1 + ids.landmarkIdCount() + s.size());
  for (const Eigen::Vector3i& v : s.borderVoxels(VoxelState::Unknown)) {
    const std::int64_t index = s.index(v.x(), v.y(), v.z());
    const std::uint32_t id = ids.idOfVoxel(index, VoxelState::Unknown);
    ASSERT_TRUE(ids.isUnknownId(id));
    ASSERT_EQ(ids.voxelOfId(id), index);
    ASSERT_EQ(ids.voxelCoordsOfId(id), v);
  }
  for (std::size_t n = 0; n < landmarks.size(); ++n)
    EXPECT_EQ(ids.voxelCoordsOfId(ids.idOfLandmark(n)), landmarks[n].voxel);
  EXPECT_EQ(ids.voxelOfId(0), -1);
  EXPECT_EQ(ids.idOfVoxel(0, VoxelState::Occupied), 0u);
  // Faces: one per (non-free voxel, free 6-neighbour) pair, merged into fewer quads.
  std::size_t faces = 0;
  const int off[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int i = 0; i < s.dims().x(); ++i)
    for (int j = 0; j < s.dims().y(); ++j)
      for (int k = 0; k < s.dims().z(); ++k)
        if (s.state(i, j, k) != VoxelState::Free)
          for (const auto& o : off)
            faces += s.state(i + o[0], j + o[1], k + o[2]) == VoxelState::Free;
  EXPECT_EQ(mesh.voxelFaces, faces);
  EXPECT_LT(mesh.faceCount(), faces / 4);
  // Memory follows the border: a solid unknown block 8× the volume has 4× the faces, in 8 × 8
  // rectangles per block side.
  const GridSnapshot small =
      GridSnapshot::filled({0, 0, 1}, 0.1, {16, 16, 16}, VoxelState::Unknown);
  const GridSnapshot large =
      GridSnapshot::filled({0, 0, 1}, 0.1, {32, 32, 32}, VoxelState::Unknown);
  const VoxelFaceMesh a(small, {}), b(large, {});
  EXPECT_EQ(a.voxelFaces, 6u * 16 * 16);
  EXPECT_EQ(b.voxelFaces, 6u * 32 * 32);
  EXPECT_EQ(a.faceCount(), 6u * 4);
  EXPECT_EQ(b.faceCount(), 6u * 16);
  EXPECT_LT(double(b.byteSize()) / double(a.byteSize()), 4.5);
}

TEST(RenderBatch, MatchesSingleCounts) {
  const GridSnapshot s = test::houseLikeSnapshot(0.1);
  const auto landmarks = test::houseLandmarks(s);
  auto counter = makeVisibilityCounter("raycast", s, landmarks, test::testIntrinsics(), {});
  const auto poses = test::randomPoses(s, 5, 9);
  const auto batch = countBatch(*counter, poses);
  ASSERT_EQ(batch.size(), poses.size());
  for (std::size_t n = 0; n < poses.size(); ++n) {
    const VisibilityCounts one = counter->count(poses[n]);
    EXPECT_EQ(batch[n].unknownVoxels, one.unknownVoxels);
    EXPECT_EQ(batch[n].landmarkPixels, one.landmarkPixels);
  }
}

}  // namespace
}  // namespace hnbv
