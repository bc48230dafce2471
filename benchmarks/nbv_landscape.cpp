// Benchmark of landscapes (paper Fig. 2-3) on the house after one view: positions per second
// for the GL counter in one thread, and for the CPU ray-cast counter on 1 and 2 threads
// (computeLandscapeThreads, one counter per thread). Processes for GL: see
// benchmarks/nbv_landscape_processes.py.
//
//   build/dev/benchmarks/nbv_landscape [--out benchmarks/results/nbv_landscape.json]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "carved_house.h"
#include "humanoid_nbv/core/durable_file.h"
#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/nbv/landscape.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

using namespace hnbv;

int main(int argc, char** argv) {
  // llvmpipe renders on the calling thread (the per-core figures; Mesa reads it at driver load).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::string out = "benchmarks/results/nbv_landscape.json";
  int n = 6;  // n × n positions
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    if (!std::strcmp(argv[i], "--n")) n = std::atoi(argv[i + 1]);
  }
  const bench::CarvedHouse house;
  const StereoCamera& camera = house.camera;
  const std::vector<Landmark>& landmarks = house.landmarks;
  const GridSnapshot& snapshot = house.snapshot;
  const DistanceField field(snapshot);
  const RenderOptions& render = house.render;
  NbvParameters p = bench::measuredNbvParameters();
  p.maxRestarts = 1;
  LandscapeOptions o;  // look at the house centre
  o.lookAt = {0.0, 0.0, 2.0};
  std::vector<double> xs, ys;
  for (int i = 0; i < n; ++i) {
    xs.push_back(-8.0 + 16.0 * i / (n - 1));
    ys.push_back(-12.0 + 6.0 * i / (n - 1));
  }

  struct Row {
    std::string what;
    int threads;
    double seconds;
    std::int64_t evaluations;
  };
  std::vector<Row> rows;
  {
    auto counter = makeVisibilityCounter("gl", snapshot, landmarks, camera.intrinsics, render);
    EvaluationFunction f(*counter, field, landmarks, {}, p);
    const Landscape l = computeLandscape(f, xs, ys, 1.3, p, o);
    rows.push_back({counter->backendName(), 1, l.seconds, l.totalEvaluations});
  }
  for (int threads : {1, 2}) {
    const Landscape l = computeLandscapeThreads(
        [&] {
          return makeVisibilityCounter("raycast", snapshot, landmarks, camera.intrinsics, render);
        },
        field, landmarks, {}, p, xs, ys, 1.3, o, threads);
    rows.push_back({"raycast", threads, l.seconds, l.totalEvaluations});
  }
  std::ostringstream f;  // written durably at the end (core/durable_file)
  f << "{\n  \"benchmark\": \"nbv_landscape\",\n  \"positions\": " << n * n << ",\n  \"render\": \""
    << *render.width << "x" << *render.height << "\",\n  \"rows\": [\n";
  std::printf("%-10s %7s %9s %11s %13s\n", "backend", "threads", "seconds", "evaluations",
              "positions/s");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    std::printf("%-10s %7d %9.2f %11ld %13.2f\n", r.what.c_str(), r.threads, r.seconds,
                long(r.evaluations), n * n / r.seconds);
    f << "    {\"backend\": \"" << r.what << "\", \"threads\": " << r.threads
      << ", \"seconds\": " << r.seconds << ", \"evaluations\": " << r.evaluations
      << ", \"positions_per_second\": " << n * n / r.seconds << "}"
      << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  f << "  ]\n}\n";
  writeFileDurably(out, f.str());
  std::printf("wrote %s\n", out.c_str());
}
