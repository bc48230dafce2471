// Benchmark of one full NBV step (issue 5): the house after one view, the real GL visibility
// counter at 160×120, the default multi-start NEWUOA search — wall time, evaluations, best
// N_uv — and the best f_e against evaluations for every method on the same problem.
//
//   build/dev/benchmarks/nbv_step [--backend gl] [--out benchmarks/results/nbv_step.json]
#include <time.h>

#include <algorithm>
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
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/nbv/search.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

using namespace hnbv;

namespace {

// CPU time of the calling thread (s): llvmpipe with LP_NUM_THREADS=0 renders on it, so this is
// the step's own work even when other processes load the machine.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Best f_e after k evaluations (history is the best-so-far sequence).
double bestAt(const NbvSearchResult& r, std::size_t k) {
  if (r.history.empty()) return std::nan("");
  return r.history[std::min(k, r.history.size()) - 1];
}

std::string json(double v) { return std::isfinite(v) ? std::to_string(v) : "null"; }

}  // namespace

int main(int argc, char** argv) {
  // llvmpipe renders on the calling thread (the per-core figures; Mesa reads it at driver load).
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::string backend = "gl", out = "benchmarks/results/nbv_step.json";
  int repeats = 3;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--backend")) backend = argv[i + 1];
    if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
    if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
  }

  const bench::CarvedHouse house;
  const StereoCamera& camera = house.camera;
  const CameraPose& view = house.view;
  const std::vector<Landmark>& landmarks = house.landmarks;
  const GridSnapshot& snapshot = house.snapshot;
  const auto c = snapshot.counts();
  std::printf("house after one view: %ld free, %ld unknown, %ld occupied voxels, %zu landmarks\n",
              long(c[0]), long(c[1]), long(c[2]), landmarks.size());

  const auto tSetup = std::chrono::steady_clock::now();
  const DistanceField field(snapshot);
  const RenderOptions& render = house.render;  // 160×120
  auto counter = makeVisibilityCounter(backend, snapshot, landmarks, camera.intrinsics, render);
  const double setupSeconds = seconds(tSetup);

  const NbvParameters defaults = bench::measuredNbvParameters();
  EvaluationFunction f(*counter, field, landmarks, {}, defaults);

  // Counter speed alone on this problem.
  const auto tCount = std::chrono::steady_clock::now();
  const double cCount = threadCpuSeconds();
  for (int i = 0; i < 500; ++i) f(view);
  const double perEvaluation = seconds(tCount) / 500;
  const double perEvaluationCpu = (threadCpuSeconds() - cCount) / 500;

  // One full NBV step with the default multi-start, repeated (best and median time).
  std::vector<double> times, cpuTimes;
  NbvSearchResult step;
  for (int r = 0; r < repeats; ++r) {
    const double c0 = threadCpuSeconds();
    step = searchNextBestView(f, view, defaults);
    cpuTimes.push_back(threadCpuSeconds() - c0);
    times.push_back(step.seconds);
  }
  std::sort(times.begin(), times.end());
  std::sort(cpuTimes.begin(), cpuTimes.end());
  const TermBreakdown& b = step.breakdown;
  std::printf("backend %s: %.3f ms per evaluation at the first view (%.3f ms CPU); setup %.3f s\n",
              counter->backendName(), 1e3 * perEvaluation, 1e3 * perEvaluationCpu, setupSeconds);
  std::printf(
      "NBV step: %.3f s wall, %.3f s CPU (medians of %d), %ld evaluations, N_uv %ld, f_e %.2f\n"
      "  best %s\n",
      times[times.size() / 2], cpuTimes[cpuTimes.size() / 2], repeats, long(step.evaluations),
      long(b.unknownVoxels), b.fE, step.best.toString().c_str());

  // The same step on a 80×60 render (4× fewer pixels), its result re-evaluated at 160×120.
  RenderOptions small = render;
  small.width = 80;
  small.height = 60;
  auto smallCounter = makeVisibilityCounter(backend, snapshot, landmarks, camera.intrinsics, small);
  // pmin_i in the 80×60 render's pixels: a quarter of the 160×120 ones (both picks would give
  // the same voxels; only the projected area differs).
  std::vector<Landmark> smallLandmarks = landmarks;
  for (Landmark& l : smallLandmarks) l.minPixels = std::max(1.0, l.minPixels / 4);
  const NbvParameters& smallParameters = defaults;
  EvaluationFunction fSmall(*smallCounter, field, smallLandmarks, {}, smallParameters);
  const double cSmall = threadCpuSeconds();
  const NbvSearchResult stepSmall = searchNextBestView(fSmall, view, smallParameters);
  const double cpuSmall = threadCpuSeconds() - cSmall;
  const TermBreakdown bSmall = f.evaluate(stepSmall.best);
  std::printf("NBV step at 80x60: %.3f s wall, %.3f s CPU, %ld evaluations, N_uv %ld at 160x120\n",
              stepSmall.seconds, cpuSmall, long(stepSmall.evaluations), long(bSmall.unknownVoxels));

  // Best f_e against evaluations, every method from the same starts.
  struct Row {
    std::string method;
    NbvSearchResult r;
  };
  std::vector<Row> rows;
  for (NbvMethod m : {NbvMethod::NEWUOA, NbvMethod::BOBYQA, NbvMethod::COBYLA,
                      NbvMethod::NelderMead, NbvMethod::Sbplx}) {
    NbvParameters p = defaults;
    p.method = m;
    rows.push_back({toString(m), searchNextBestView(f, view, p)});
  }
  NbvParameters random = defaults;
  random.method = NbvMethod::RandomSampling;
  random.randomSamples = static_cast<int>(step.evaluations);  // NEWUOA's budget
  rows.push_back({"random_sampling", searchNextBestView(f, view, random)});
  // Smoothing option: the same NEWUOA step with the pixel tie-breaker λp.
  NbvParameters smooth = defaults;
  smooth.lambdaP = 0.01;
  rows.push_back({"newuoa_lambda_p_0.01", searchNextBestView(f, view, smooth)});
  NbvParameters coarse = defaults;
  coarse.finalRadius = 0.2;
  rows.push_back({"newuoa_final_radius_0.2", searchNextBestView(f, view, coarse)});
  NbvParameters older = defaults;
  older.finalRadius = 0.01;
  rows.push_back({"newuoa_final_radius_0.01", searchNextBestView(f, view, older)});
  NbvParameters fine = defaults;
  fine.finalRadius = 0.002;
  rows.push_back({"newuoa_final_radius_0.002", searchNextBestView(f, view, fine)});

  const std::vector<std::size_t> budgets = {50, 100, 200, 500, 1000, 2000, 5000};
  std::printf("\n%-26s %8s %7s %8s", "method", "evals", "N_uv", "seconds");
  for (std::size_t k : budgets) std::printf(" %9s", ("f@" + std::to_string(k)).c_str());
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%-26s %8ld %7ld %8.3f", row.method.c_str(), long(row.r.evaluations),
                long(row.r.breakdown.unknownVoxels), row.r.seconds);
    for (std::size_t k : budgets) std::printf(" %9.1f", bestAt(row.r, k));
    std::printf("\n");
  }

  std::ostringstream o;  // written durably at the end (core/durable_file)
  o << "{\n  \"benchmark\": \"nbv_step\",\n  \"scene\": \"house after one view, 0.1 m\",\n"
    << "  \"backend\": \"" << counter->backendName() << "\",\n  \"render\": \"" << *render.width
    << "x" << *render.height << "\",\n  \"landmarks\": " << landmarks.size()
    << ",\n  \"unknown_voxels_in_grid\": " << c[1] << ",\n  \"setup_seconds\": " << setupSeconds
    << ",\n  \"seconds_per_evaluation\": " << perEvaluation
    << ",\n  \"cpu_seconds_per_evaluation\": " << perEvaluationCpu
    << ",\n  \"step\": {\"seconds_median\": " << times[times.size() / 2]
    << ", \"cpu_seconds_median\": " << cpuTimes[cpuTimes.size() / 2]
    << ", \"seconds_min\": " << times.front() << ", \"evaluations\": " << step.evaluations
    << ", \"best_unknown_voxels\": " << b.unknownVoxels << ", \"best_f_e\": " << b.fE
    << ", \"starts\": " << step.starts.size()
    << "},\n  \"step_80x60\": {\"seconds\": " << stepSmall.seconds
    << ", \"cpu_seconds\": " << cpuSmall << ", \"evaluations\": " << stepSmall.evaluations
    << ", \"best_unknown_voxels_at_160x120\": " << bSmall.unknownVoxels << "},\n  \"methods\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    o << "    {\"method\": \"" << row.method << "\", \"evaluations\": " << row.r.evaluations
      << ", \"seconds\": " << row.r.seconds << ", \"best_f_e\": " << json(row.r.breakdown.fE)
      << ", \"best_unknown_voxels\": " << row.r.breakdown.unknownVoxels << ", \"best_f_e_at\": {";
    for (std::size_t j = 0; j < budgets.size(); ++j)
      o << (j ? ", " : "") << "\"" << budgets[j] << "\": " << json(bestAt(row.r, budgets[j]));
    o << "}}" << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  o << "  ]\n}\n";
  writeFileDurably(out, o.str());
  std::printf("\nwrote %s\n", out.c_str());
  return 0;
}
