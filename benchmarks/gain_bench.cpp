// Benchmark of the information-gain metrics (issue 16) on the built-in house after one view
// (benchmarks/carved_house.h) at 160×120, far plane at the stereo range: in one run,
//   - agreement: the fast engine against the exact reference on 100 seeded poses around the
//     house (render_bench's poses): the largest relative difference per metric, and whether the
//     counts (RSV, VG's ray classes, voxel visits) are identical;
//     and each metric through its own layout (FastGainEngine::value, what the planner's counter
//     calls: coarser signatures, fewer steps);
//   - speed: evaluations per second (wall and the thread's CPU time, one core) of the reference
//     (all eight metrics in one traversal), the fast engine's all-eight traversal, each metric
//     through its own layout, cycling through the poses — the fast engine as the library runs
//     it (vectorised where the CPU has AVX-512) and its scalar traversal, both checked against
//     the reference above; and of the whole counter that f_e
//     calls (InformationGainCounter: the GL visibility render for N_uv and the landmarks + the
//     fast OA) beside the plain GL counter.
//
//   build/<preset>/benchmarks/gain_bench [--out benchmarks/results/gain_bench.json]
//                                        [--resolution 0.1] [--seconds 2] [--poses 100]
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "carved_house.h"
#include "humanoid_nbv/render/information_gain.h"

using namespace hnbv;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double threadCpuNow() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
double loadAverage() {
  std::ifstream f("/proc/loadavg");
  double l = -1;
  f >> l;
  return l;
}

struct Rate {
  long evaluations = 0;
  double wall = 0, cpu = 0;
  double perWall() const { return wall > 0 ? evaluations / wall : 0; }
  double perCpu() const { return cpu > 0 ? evaluations / cpu : 0; }
};

/// Calls eval(pose) cycling through `poses` for at least `seconds` and 3 calls.
template <typename Eval>
Rate timeIt(const std::vector<CameraPose>& poses, double seconds, Eval eval) {
  eval(poses[0]);  // warm-up
  Rate r;
  const double w0 = now(), c0 = threadCpuNow();
  while (r.evaluations < 3 || now() - w0 < seconds) {
    eval(poses[r.evaluations % poses.size()]);
    ++r.evaluations;
  }
  r.wall = now() - w0;
  r.cpu = threadCpuNow() - c0;
  return r;
}

std::string rateJson(const Rate& r) {
  std::ostringstream o;
  o << "{\"evaluations\": " << r.evaluations << ", \"wall_s\": " << r.wall
    << ", \"cpu_s\": " << r.cpu << ", \"per_wall_s\": " << r.perWall()
    << ", \"per_cpu_s\": " << r.perCpu() << "}";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe renders on the calling thread (the per-core figures; Mesa reads it at driver load).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::string out;
  double resolution = 0.1, seconds = 2.0;
  std::size_t poseCount = 100;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--resolution" && i + 1 < argc)
      resolution = std::stod(argv[++i]);
    else if (a == "--seconds" && i + 1 < argc)
      seconds = std::stod(argv[++i]);
    else if (a == "--poses" && i + 1 < argc)
      poseCount = std::stoul(argv[++i]);
    else {
      std::fprintf(stderr,
                   "usage: gain_bench [--out FILE] [--resolution M] [--seconds S] [--poses N]\n");
      return 2;
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  const double load0 = loadAverage();
  const bench::CarvedHouse house(resolution);
  const std::vector<CameraPose> poses = bench::posesAroundBox(house.snapshot, poseCount, 11);
  const RenderOptions render = house.render;  // 160×120, far = stereo range
  const CameraIntrinsics& k = house.camera.intrinsics;

  double t0 = now();
  ReferenceGainEngine reference(house.snapshot, k, render);
  const double referenceBuild = now() - t0;
  FastGainEngine fast(house.snapshot, k, render), scalar(house.snapshot, k, render);
  scalar.setVectorised(false);
  const double fastBuild = fast.prepare(GainMetric::None);  // evaluate()'s full layout
  std::printf("fast engine: %s traversal\n",
              fast.vectorised() ? "vectorised (AVX-512, 8 rays per register)" : "scalar only");
  std::printf(
      "house %.2f m: %lld voxels; full layout: %zu signatures, mean forward-cube reach %.2f "
      "voxels (edge - 1, over the 8 octants), built in %.1f ms\n",
      resolution, static_cast<long long>(house.snapshot.size()), fast.signatureCount(),
      fast.meanReach(), 1e3 * fastBuild);

  // Agreement on every pose: the full layout (all eight in one traversal) and each metric's own
  // layout (FastGainEngine::value, what the planner's counter calls) against the reference.
  const double rays = double(*render.width) * *render.height;
  double maxRel[8] = {0, 0, 0, 0, 0, 0, 0, 0}, maxRelOwn[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  double mean[8] = {0, 0, 0, 0, 0, 0, 0, 0}, ownSteps[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  double ownBuild[8] = {0, 0, 0, 0, 0, 0, 0, 0}, maxRelScalar[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  bool countsIdentical = true;
  for (int m = 0; m < 8; ++m) ownBuild[m] = fast.prepare(static_cast<GainMetric>(m));
  for (int m = -1; m < 8; ++m) scalar.prepare(static_cast<GainMetric>(m));
  double referenceSteps = 0, fastSteps = 0;  // per ray, mean over the poses
  auto relative = [](double a, double b) {
    return a == b ? 0.0 : std::abs(a - b) / std::max(std::abs(a), 1e-300);
  };
  for (const CameraPose& pose : poses) {
    const GainValues a = reference.evaluate(pose), b = fast.evaluate(pose);
    referenceSteps += a.traversalSteps / rays / double(poses.size());
    fastSteps += b.traversalSteps / rays / double(poses.size());
    const GainValues c = scalar.evaluate(pose);
    countsIdentical = countsIdentical && c.vgOccupied == a.vgOccupied &&
                      c.vgOccplane == a.vgOccplane && c.vgUnobserved == a.vgUnobserved &&
                      c.voxelVisits == a.voxelVisits && c.traversalSteps == b.traversalSteps;
    for (int m = 0; m < 8; ++m) {
      const GainMetric metric = static_cast<GainMetric>(m);
      const double own = fast.value(pose, metric), ownScalar = scalar.value(pose, metric);
      maxRel[m] = std::max(maxRel[m], relative(a.value[m], b.value[m]));
      maxRelOwn[m] = std::max(maxRelOwn[m], relative(a.value[m], own));
      maxRelScalar[m] = std::max(
          {maxRelScalar[m], relative(a.value[m], c.value[m]), relative(a.value[m], ownScalar)});
      mean[m] += a.value[m] / double(poses.size());
      ownSteps[m] += fast.steps(pose, metric) / rays / double(poses.size());
      // Counts are identical: RSV (a count of rays) through its own layout too.
      if (metric == GainMetric::RearSideVoxel)
        countsIdentical = countsIdentical && own == a[metric] && ownScalar == a[metric];
    }
    countsIdentical = countsIdentical && a.vgOccupied == b.vgOccupied &&
                      a.vgOccplane == b.vgOccplane && a.vgUnobserved == b.vgUnobserved &&
                      a.voxelVisits == b.voxelVisits &&
                      a[GainMetric::RearSideVoxel] == b[GainMetric::RearSideVoxel];
  }
  std::printf("  %-18s %12s  %-22s %-22s %-22s %s\n", "metric", "mean", "max rel. diff (all 8)",
              "max rel. diff (own)", "scalar (all 8, own)",
              "own layout: signatures, steps/ray, build ms");
  for (int m = 0; m < 8; ++m) {
    const GainMetric metric = static_cast<GainMetric>(m);
    std::printf("  %-18s %12.4f  %-22.2e %-22.2e %-22.2e %zu, %.1f, %.1f\n", toString(metric),
                mean[m], maxRel[m], maxRelOwn[m], maxRelScalar[m], fast.signatureCount(metric),
                ownSteps[m], 1e3 * ownBuild[m]);
  }
  std::printf("  counts (RSV, VG classes, voxel visits) identical on %zu poses: %s\n", poses.size(),
              countsIdentical ? "yes" : "NO");
  std::printf(
      "  steps per ray: reference %.1f (one per voxel), fast all-eight %.1f (one per run)\n",
      referenceSteps, fastSteps);

  // Speed, all in this run.
  const Rate refRate = timeIt(poses, seconds, [&](const CameraPose& p) { reference.evaluate(p); });
  const Rate fastRate = timeIt(poses, seconds, [&](const CameraPose& p) { fast.evaluate(p); });
  std::printf("reference (all eight): %.1f evaluations/s wall, %.1f /s CPU\n", refRate.perWall(),
              refRate.perCpu());
  std::printf("fast, all eight in one traversal: %.1f /s wall, %.1f /s CPU (x%.1f the reference)\n",
              fastRate.perWall(), fastRate.perCpu(), fastRate.perCpu() / refRate.perCpu());
  Rate ownRate[8], scalarRate[8];
  for (int m = 0; m < 8; ++m) {
    const GainMetric metric = static_cast<GainMetric>(m);
    ownRate[m] = timeIt(poses, seconds, [&](const CameraPose& p) { fast.value(p, metric); });
    std::printf("fast, %-18s (own layout): %.1f /s wall, %.1f /s CPU (x%.1f the reference)\n",
                toString(metric), ownRate[m].perWall(), ownRate[m].perCpu(),
                ownRate[m].perCpu() / refRate.perCpu());
  }
  const Rate scalarAll = timeIt(poses, seconds, [&](const CameraPose& p) { scalar.evaluate(p); });
  std::printf("scalar traversal, all eight: %.1f /s CPU (x%.1f the reference)\n",
              scalarAll.perCpu(), scalarAll.perCpu() / refRate.perCpu());
  for (int m = 0; m < 8; ++m) {
    const GainMetric metric = static_cast<GainMetric>(m);
    scalarRate[m] = timeIt(poses, seconds, [&](const CameraPose& p) { scalar.value(p, metric); });
    std::printf("scalar traversal, %-18s (own layout): %.1f /s CPU (x%.1f the reference)\n",
                toString(metric), scalarRate[m].perCpu(),
                scalarRate[m].perCpu() / refRate.perCpu());
  }

  std::string glJson = "null", counterJson = "null", innerName = "none";
  try {
    auto gl = makeVisibilityCounter("gl", house.snapshot, house.landmarks, k, render);
    auto counter = makeGainCounter(GainMetric::OcclusionAware, "gl", house.snapshot,
                                   house.landmarks, k, render, GainImplementation::Fast);
    innerName = counter->backendName();
    counter->count(poses[0]);  // builds the layout
    const Rate glRate = timeIt(poses, seconds, [&](const CameraPose& p) { gl->count(p); });
    const Rate counterRate =
        timeIt(poses, seconds, [&](const CameraPose& p) { counter->count(p); });
    std::printf("GL counter alone: %.1f /s CPU; %s (what f_e calls): %.1f /s CPU\n",
                glRate.perCpu(), innerName.c_str(), counterRate.perCpu());
    glJson = rateJson(glRate);
    counterJson = rateJson(counterRate);
  } catch (const std::exception& e) {
    std::printf("no GL counter: %s\n", e.what());
  }
  const double load1 = loadAverage();

  if (!out.empty()) {
    std::ostringstream j;
    j << "{\n  \"benchmark\": \"gain_bench\",\n  \"resolution_m\": " << resolution
      << ",\n  \"image\": [" << *render.width << ", " << *render.height
      << "],\n  \"poses\": " << poses.size() << ",\n  \"voxels\": " << house.snapshot.size()
      << ",\n  \"signatures\": " << fast.signatureCount()
      << ",\n  \"mean_forward_cube_reach\": " << fast.meanReach()
      << ",\n  \"steps_per_ray\": {\"reference\": " << referenceSteps << ", \"fast\": " << fastSteps
      << "},\n  \"fast_build_s\": " << fastBuild << ",\n  \"reference_build_s\": " << referenceBuild
      << ",\n  \"load_average\": [" << load0 << ", " << load1 << "],\n  \"agreement\": {";
    for (int m = 0; m < 8; ++m)
      j << (m ? ", " : "") << "\"" << toString(static_cast<GainMetric>(m))
        << "\": {\"mean\": " << mean[m] << ", \"max_relative_difference\": " << maxRel[m]
        << ", \"max_relative_difference_own_layout\": " << maxRelOwn[m]
        << ", \"max_relative_difference_scalar\": " << maxRelScalar[m] << "}";
    j << "},\n  \"own_layout\": {";
    for (int m = 0; m < 8; ++m) {
      const GainMetric metric = static_cast<GainMetric>(m);
      j << (m ? ",\n    " : "\n    ") << "\"" << toString(metric)
        << "\": {\"signatures\": " << fast.signatureCount(metric)
        << ", \"mean_forward_cube_reach\": " << fast.meanReach(metric)
        << ", \"steps_per_ray\": " << ownSteps[m] << ", \"build_s\": " << ownBuild[m]
        << ", \"rate\": " << rateJson(ownRate[m])
        << ", \"over_reference_cpu\": " << ownRate[m].perCpu() / refRate.perCpu()
        << ", \"scalar_rate\": " << rateJson(scalarRate[m])
        << ", \"scalar_over_reference_cpu\": " << scalarRate[m].perCpu() / refRate.perCpu() << "}";
    }
    j << "},\n  \"counts_identical\": " << (countsIdentical ? "true" : "false")
      << ",\n  \"reference\": " << rateJson(refRate) << ",\n  \"fast\": " << rateJson(fastRate)
      << ",\n  \"fast_over_reference_cpu\": " << fastRate.perCpu() / refRate.perCpu()
      << ",\n  \"vectorised\": " << (fast.vectorised() ? "true" : "false")
      << ",\n  \"scalar\": " << rateJson(scalarAll) << ",\n  \"gl_counter\": " << glJson
      << ",\n  \"gain_counter\": {\"backend\": \"" << innerName << "\", \"rate\": " << counterJson
      << "}\n}\n";
    // Durable write: temporary file, write, fsync, rename.
    const std::string tmp = out + ".tmp", text = j.str();
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    bool ok = fd >= 0 && ::write(fd, text.data(), text.size()) == ssize_t(text.size()) &&
              ::fsync(fd) == 0;
    if (fd >= 0) ok = (::close(fd) == 0) && ok;
    if (!ok || std::rename(tmp.c_str(), out.c_str()) != 0) {
      std::fprintf(stderr, "cannot write %s: %s\n", out.c_str(), std::strerror(errno));
      return 1;
    }
    std::printf("wrote %s\n", out.c_str());
  }
  return countsIdentical ? 0 : 1;
}
