// Benchmark of the visibility counter (issue 4): evaluations per second on the built-in house
// after one carving, at 0.1 m and 0.05 m, at 64×48, 160×120 and 640×480, for every backend
// (osmesa, egl, raycast, octomap, octomap_camera) in the same run, one process and two processes
// (one context each), two threads of one process for comparison, the ratio of each to both
// OctoMap castRay baselines (x_castray_roi: rays clipped to the ROI box, backend "octomap";
// x_castray_camera: rays from the camera centre through the ROI and its free surroundings,
// backend "octomap_camera"), the face mesh's bytes and both OcTrees' bytes and build times.
// Optional: a million evaluations in one process with the RSS sampled.
//
//   build/dev/benchmarks/render_bench [--out benchmarks/results/render_bench.json] [--seconds 1]
//   build/dev/benchmarks/render_bench --million [--out benchmarks/results/render_million.json]
//   build/dev/benchmarks/render_bench --resolution 0.1 --size 160x120   (one configuration only)
//
// Wall-clock rates depend on what else runs on the machine; CPU-time rates (process CPU time;
// llvmpipe renders on the calling thread, LP_NUM_THREADS=0) are the per-core figure.
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "baselines/octomap_visibility_counter.h"
#include "carved_house.h"
#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/durable_file.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/render/gl_visibility_counter.h"
#include "humanoid_nbv/render/raycast_visibility_counter.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"
#include "resident_memory.h"

using namespace hnbv;

namespace {

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
double cpuNow() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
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

struct House {
  double resolution;
  GridSnapshot snapshot;
  std::vector<Landmark> landmarks;
  CameraIntrinsics intrinsics;
  std::vector<CameraPose> poses;
};

/// The house after one view from 6 m in front of the door (benchmarks/carved_house.h), and 500
/// seeded poses 1–7 m around the ROI at head height looking at the house.
House carvedHouse(double r) {
  const bench::CarvedHouse carved(r);
  House h{r, carved.snapshot, carved.landmarks, carved.camera.intrinsics, {}};
  h.poses = bench::posesAroundBox(h.snapshot, 500, 11);
  return h;
}

struct Rate {
  long evaluations = 0;
  double wall = 0, cpu = 0;
  double nuv = 0;  // mean N_uv (sanity: every backend sees the same)
  double perWall() const { return wall > 0 ? evaluations / wall : 0; }
  double perCpu() const { return cpu > 0 ? evaluations / cpu : 0; }
};

/// Runs `counter` over the poses, cycling, for at least `seconds` (and 3 evaluations).
Rate run(VisibilityCounter& counter, const std::vector<CameraPose>& poses, double seconds,
         bool threadCpu = false) {
  for (int n = 0; n < 3; ++n) counter.count(poses[n]);  // warm-up (JIT, caches)
  Rate r;
  const double w0 = now(), c0 = threadCpu ? threadCpuNow() : cpuNow();
  double sum = 0;
  while (r.evaluations < 3 || now() - w0 < seconds) {
    for (int k = 0; k < 10; ++k) {
      sum += double(counter.count(poses[r.evaluations % poses.size()]).unknownVoxels);
      ++r.evaluations;
    }
  }
  r.wall = now() - w0;
  r.cpu = (threadCpu ? threadCpuNow() : cpuNow()) - c0;
  r.nuv = sum / r.evaluations;
  return r;
}

/// `processes` forked workers, each with its own counter of `backend`, started together;
/// returns the total evaluations per second of wall time (and the summed CPU time).
Rate runProcesses(const House& h, const std::string& backend, const RenderOptions& o, int processes,
                  double seconds) {
  int ready[2], go[2], results[2];
  if (pipe(ready) || pipe(go) || pipe(results)) return {};
  std::vector<pid_t> pids;
  for (int p = 0; p < processes; ++p) {
    const pid_t pid = fork();
    if (pid == 0) {
      auto counter = makeCounterOrBaseline(backend, h.snapshot, h.landmarks, h.intrinsics, o);
      for (int n = 0; n < 3; ++n) counter->count(h.poses[n]);
      char c = 1;
      if (write(ready[1], &c, 1) != 1) _exit(1);
      if (read(go[0], &c, 1) != 1) _exit(1);
      Rate r = run(*counter, h.poses, seconds);
      double msg[3] = {double(r.evaluations), r.wall, r.cpu};
      if (write(results[1], msg, sizeof(msg)) != sizeof(msg)) _exit(1);
      _exit(0);
    }
    pids.push_back(pid);
  }
  char c;
  for (int p = 0; p < processes; ++p)
    if (read(ready[0], &c, 1) != 1) return {};
  const char start[8] = {1, 1, 1, 1, 1, 1, 1, 1};
  if (write(go[1], start, processes) != processes) return {};
  Rate total;
  for (int p = 0; p < processes; ++p) {
    double msg[3];
    if (read(results[0], msg, sizeof(msg)) != sizeof(msg)) return {};
    total.evaluations += long(msg[0]);
    total.wall = std::max(total.wall, msg[1]);
    total.cpu += msg[2];
  }
  for (pid_t pid : pids) waitpid(pid, nullptr, 0);
  for (int fd : {ready[0], ready[1], go[0], go[1], results[0], results[1]}) close(fd);
  return total;
}

/// Two threads of this process, each with its own counter (own context).
Rate runThreads(const House& h, const std::string& backend, const RenderOptions& o,
                double seconds) {
  Rate rates[2];
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      auto counter = makeCounterOrBaseline(backend, h.snapshot, h.landmarks, h.intrinsics, o);
      rates[t] = run(*counter, h.poses, seconds, /*threadCpu=*/true);
    });
  for (auto& t : threads) t.join();
  Rate total;
  total.evaluations = rates[0].evaluations + rates[1].evaluations;
  total.wall = std::max(rates[0].wall, rates[1].wall);
  total.cpu = rates[0].cpu + rates[1].cpu;
  return total;
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << (std::isfinite(v) ? v : 0.0);
  return s.str();
}

int million(const std::string& out) {
  const House h = carvedHouse(0.1);
  auto counter = makeVisibilityCounter("gl", h.snapshot, h.landmarks, h.intrinsics,
                                       RenderOptions::ofSize(64, 48));
  std::ostringstream json;  // written durably at the end (core/durable_file)
  json << "{\n  \"backend\": \"" << counter->backendName()
       << "\",\n  \"resolution_m\": 0.1,\n  \"image\": [64, 48],\n  \"rss_kib\": [";
  const double w0 = now();
  long first = 0;
  for (long n = 0; n <= 1000000; ++n) {
    if (n % 100000 == 0) {
      const long rss = bench::rssKiB();
      if (n == 0) first = rss;
      json << (n ? ", " : "") << "[" << n << ", " << rss << "]";
      std::printf("%8ld evaluations  RSS %ld KiB  (%.0f s)\n", n, rss, now() - w0);
      std::fflush(stdout);
    }
    if (n < 1000000) counter->count(h.poses[n % h.poses.size()]);
  }
  const long last = bench::rssKiB();
  json << "],\n  \"rss_growth_kib\": " << last - first << ",\n  \"wall_s\": " << num(now() - w0)
       << ",\n  \"load_average\": " << num(loadAverage()) << "\n}\n";
  writeFileDurably(out, json.str());
  std::printf("RSS %ld -> %ld KiB over a million evaluations\n", first, last);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe renders on the calling thread (the per-core figures; Mesa reads it at driver load).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::string out = "benchmarks/results/render_bench.json";
  double seconds = 1.0;
  bool doMillion = false;
  double onlyResolution = 0;          // 0: both
  int onlyWidth = 0, onlyHeight = 0;  // 0: every size
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc)
      out = argv[++i];
    else if (!std::strcmp(argv[i], "--seconds") && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--million"))
      doMillion = true;
    else if (!std::strcmp(argv[i], "--resolution") && i + 1 < argc)
      onlyResolution = std::atof(argv[++i]);
    else if (!std::strcmp(argv[i], "--size") && i + 1 < argc &&
             std::sscanf(argv[i + 1], "%dx%d", &onlyWidth, &onlyHeight) == 2)
      ++i;
    else {
      std::fprintf(stderr, "render_bench: unknown or incomplete argument '%s'\n", argv[i]);
      return 2;
    }
  }
  if (doMillion)
    return million(out == "benchmarks/results/render_bench.json"
                       ? "benchmarks/results/render_million.json"
                       : out);

  const double load0 = loadAverage();
  const int sizes[3][2] = {{64, 48}, {160, 120}, {640, 480}};
  std::vector<std::string> backends = {"osmesa", "egl", "raycast", "octomap", "octomap_camera"};
  std::ostringstream json;
  json << "{\n  \"machine\": \"" << std::thread::hardware_concurrency()
       << " cores\",\n  \"load_average_start\": " << num(load0) << ",\n  \"configs\": [\n";
  bool firstConfig = true;
  for (double r : {0.1, 0.05}) {
    if (onlyResolution > 0 && std::abs(r - onlyResolution) > 1e-9) continue;
    const House h = carvedHouse(r);
    const auto c = h.snapshot.counts();
    VoxelFaceMesh mesh(h.snapshot, h.landmarks);
    std::printf("house at %.2f m: %d×%d×%d voxels (%lld unknown), %zu faces, mesh %zu bytes\n", r,
                h.snapshot.dims().x(), h.snapshot.dims().y(), h.snapshot.dims().z(),
                static_cast<long long>(c[1]), mesh.faceCount(), mesh.byteSize());
    // Both castRay baselines' trees (independent of the image size).
    std::ostringstream trees;
    for (OctomapRays rays : {OctomapRays::ClippedToBox, OctomapRays::FromCamera}) {
      const OctomapVisibilityCounter t(h.snapshot, h.landmarks, h.intrinsics, {}, rays);
      trees << (rays == OctomapRays::ClippedToBox ? "" : ", ") << "\"" << t.backendName()
            << "\": {\"tree_bytes\": " << t.treeBytes() << ", \"tree_nodes\": " << t.treeNodes()
            << ", \"build_s\": " << num(t.buildSeconds()) << "}";
      std::printf("  %-14s OcTree %zu nodes, %zu bytes, built in %.3f s\n", t.backendName(),
                  t.treeNodes(), t.treeBytes(), t.buildSeconds());
    }
    for (const auto& s : sizes) {
      if (onlyWidth > 0 && (s[0] != onlyWidth || s[1] != onlyHeight)) continue;
      const RenderOptions o = RenderOptions::ofSize(s[0], s[1]);
      // Processes first: the parent holds no GL context when it forks.
      const Rate two = runProcesses(h, "osmesa", o, 2, seconds);
      const Rate twoEgl = runProcesses(h, "egl", o, 2, seconds);
      Rate threads;
      if (s[0] == 160) threads = runThreads(h, "osmesa", o, seconds);
      json << (firstConfig ? "" : ",\n") << "    {\"resolution_m\": " << r << ", \"image\": ["
           << s[0] << ", " << s[1] << "], \"voxels\": " << h.snapshot.size()
           << ", \"unknown_voxels\": " << c[1] << ", \"faces\": " << mesh.faceCount()
           << ", \"mesh_bytes\": " << mesh.byteSize() << ",\n     \"octrees\": {" << trees.str()
           << "},\n     \"backends\": {";
      firstConfig = false;
      double roiRate = 0, cameraRate = 0;  // the two castRay baselines, evaluations per s
      std::vector<std::pair<std::string, Rate>> rates;
      for (const std::string& b : backends) {
        auto counter = makeCounterOrBaseline(b, h.snapshot, h.landmarks, h.intrinsics, o);
        const Rate rate = run(*counter, h.poses, seconds);
        if (b == "octomap") roiRate = rate.perWall();
        if (b == "octomap_camera") cameraRate = rate.perWall();
        rates.emplace_back(b, rate);
      }
      auto ratios = [&](double perS) {
        return concat(", \"x_castray_roi\": ", num(perS / roiRate),
                      ", \"x_castray_camera\": ", num(perS / cameraRate));
      };
      bool firstBackend = true;
      for (const auto& [b, rate] : rates) {
        json << (firstBackend ? "" : ",") << "\n       \"" << b
             << "\": {\"evaluations\": " << rate.evaluations
             << ", \"per_s_wall\": " << num(rate.perWall())
             << ", \"per_s_cpu\": " << num(rate.perCpu())
             << ", \"ms_per_view_wall\": " << num(1e3 / rate.perWall())
             << ", \"mean_nuv\": " << num(rate.nuv) << ratios(rate.perWall()) << "}";
        firstBackend = false;
        std::printf(
            "  %3d×%3d %-14s %9.1f /s wall %9.1f /s cpu %8.3f ms  ×%.1f castray_roi  ×%.1f "
            "castray_camera  N_uv %.1f\n",
            s[0], s[1], b.c_str(), rate.perWall(), rate.perCpu(), 1e3 / rate.perWall(),
            rate.perWall() / roiRate, rate.perWall() / cameraRate, rate.nuv);
      }
      json << ",\n       \"osmesa_2_processes\": {\"per_s_wall\": " << num(two.perWall())
           << ", \"per_s_cpu_sum\": " << num(two.perCpu()) << ratios(two.perWall()) << "}";
      json << ",\n       \"egl_2_processes\": {\"per_s_wall\": " << num(twoEgl.perWall())
           << ", \"per_s_cpu_sum\": " << num(twoEgl.perCpu()) << ratios(twoEgl.perWall()) << "}";
      std::printf(
          "  %3d×%3d osmesa×2 processes %9.1f /s wall (×%.1f castray_roi, ×%.1f castray_camera); "
          "egl×2 %9.1f /s (×%.1f, ×%.1f)\n",
          s[0], s[1], two.perWall(), two.perWall() / roiRate, two.perWall() / cameraRate,
          twoEgl.perWall(), twoEgl.perWall() / roiRate, twoEgl.perWall() / cameraRate);
      if (s[0] == 160) {
        json << ",\n       \"osmesa_2_threads\": {\"per_s_wall\": " << num(threads.perWall())
             << ", \"per_s_cpu_sum\": " << num(threads.perCpu()) << ratios(threads.perWall())
             << "}";
        std::printf("  %3d×%3d osmesa×2 threads   %9.1f /s wall\n", s[0], s[1], threads.perWall());
      }
      json << "}}";
      std::fflush(stdout);
    }
  }
  json << "\n  ],\n  \"load_average_end\": " << num(loadAverage()) << "\n}\n";
  writeFileDurably(out, json.str());
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
