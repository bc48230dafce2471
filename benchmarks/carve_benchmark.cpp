// Space carving of one 320×240 disparity map into the house grid: this project's carving
// (OccupancyGrid::carve) against OctoMap's OcTree::insertPointCloud on the same points, at 0.1 m
// and 0.05 m, in the same run. Also times the sensor (ray-cast depth → disparity → cloud).
//
//   build/dev/benchmarks/carve_benchmark [output.json] [repetitions]
#include <octomap/OcTree.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "humanoid_nbv/core/durable_file.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/sensor/stereo.h"

using namespace hnbv;
using Clock = std::chrono::steady_clock;

namespace {
double cpuMs() {  // this thread's CPU time: less sensitive than wall time to a shared machine
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}
double ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
struct Summary {
  double median, min, max;
};
Summary summarise(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}
std::string json(const Summary& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "{\"median_ms\": %.4f, \"min_ms\": %.4f, \"max_ms\": %.4f}",
                s.median, s.min, s.max);
  return buf;
}
}  // namespace

int main(int argc, char** argv) {
  const std::string out = argc > 1 ? argv[1] : "benchmarks/results/carve_benchmark.json";
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 15;
  const Scene scene = builtinScene("house");
  const StereoCamera cam = StereoCamera::hrp2Default();
  const StereoSensor sensor(scene, cam);
  // A first view: 5 m in front of the door (y = −8), head height 1.5 m, looking at the house
  // (+y) and slightly up.
  const CameraPose pose(Eigen::Vector3d(0.0, -8.0, 1.5), Eigen::Vector3d(0.0, -0.15, M_PI / 2));

  std::vector<double> tRender, tRender2, tDisp, tCloud;
  DepthImage depth;
  DisparityMap disp;
  PointCloud cloud;
  for (int r = 0; r < reps; ++r) {
    auto t0 = Clock::now();
    depth = sensor.rayCaster().render(pose, cam.intrinsics, 1);
    auto t1 = Clock::now();
    depth = sensor.rayCaster().render(pose, cam.intrinsics, 2);
    auto t2 = Clock::now();
    disp = toDisparity(depth, cam, 1);
    auto t3 = Clock::now();
    cloud = toPointCloud(disp, pose, cam, &scene.object);
    auto t4 = Clock::now();
    tRender.push_back(ms(t0, t1));
    tRender2.push_back(ms(t1, t2));
    tDisp.push_back(ms(t2, t3));
    tCloud.push_back(ms(t3, t4));
  }
  std::ostringstream js;  // written durably at the end (core/durable_file)
  std::string load;
  {
    std::ifstream f("/proc/loadavg");
    std::getline(f, load);
  }
  js << "{\n  \"benchmark\": \"carve_benchmark\",\n  \"scene\": \"house\",\n"
     << "  \"loadavg_at_start\": \"" << load << "\",\n"
     << "  \"image\": [" << cam.intrinsics.width << ", " << cam.intrinsics.height << "],\n"
     << "  \"pose\": [0.0, -8.0, 1.5, 0.0, -0.15, 1.5708],\n"
     << "  \"repetitions\": " << reps << ",\n"
     << "  \"points\": " << cloud.size() << ",\n  \"free_rays\": " << cloud.freeRayEnds.rows()
     << ",\n  \"sensor\": {\"render_1_thread\": " << json(summarise(tRender))
     << ", \"render_2_threads\": " << json(summarise(tRender2))
     << ", \"to_disparity\": " << json(summarise(tDisp))
     << ", \"to_point_cloud\": " << json(summarise(tCloud)) << "},\n  \"carving\": [\n";
  std::printf(
      "sensor: render %.2f ms (1 thread), %.2f ms (2 threads), disparity %.2f ms, cloud %.2f ms\n",
      summarise(tRender).median, summarise(tRender2).median, summarise(tDisp).median,
      summarise(tCloud).median);
  std::printf("cloud: %d points, %ld free rays\n", cloud.size(), long(cloud.freeRayEnds.rows()));
  bool first = true;
  for (double res : {0.1, 0.05}) {
    const OccupancyGrid empty(OccupancyGrid::regionAround(scene, 0.5), res);
    std::vector<double> own, ownCpu, ownSync, omap, omapFull, plainCpu;
    CarveStats stats, ostats, pstats;
    // The carving rule before "a view frees only what it saw whole": no shadows, no frustum test.
    PointCloud plainCloud = cloud;
    plainCloud.hasView = false;
    std::size_t octomapNodes = 0;
    for (int r = 0; r < reps; ++r) {
      OccupancyGrid g = empty;
      g.setShadowDepth(1.0);  // the thin-object setting (ModelingOptions::shadowDepth)
      const double c0 = cpuMs();
      auto t0 = Clock::now();
      stats = g.carve(cloud, cloud.origin);
      auto t1 = Clock::now();
      ownCpu.push_back(cpuMs() - c0);
      (void)g.octree();  // sync the mirror
      {
        OccupancyGrid p = empty;
        p.setShadowDepth(0.0);
        const double p0 = cpuMs();
        pstats = p.carve(plainCloud, plainCloud.origin);
        plainCpu.push_back(cpuMs() - p0);
      }
      auto t2 = Clock::now();
      own.push_back(ms(t0, t1));
      ownSync.push_back(ms(t0, t2));
      // OctoMap: insertPointCloud of the hits, then the free rays truncated at maxRange, into a
      // fresh tree (the state that carveWithOctomap starts from on an empty grid).
      octomap::OcTree tree(res);
      octomap::Pointcloud hits, far;
      for (int n = 0; n < cloud.size(); ++n)
        hits.push_back(float(cloud.points(n, 0)), float(cloud.points(n, 1)),
                       float(cloud.points(n, 2)));
      for (Eigen::Index n = 0; n < cloud.freeRayEnds.rows(); ++n)
        far.push_back(float(cloud.freeRayEnds(n, 0)), float(cloud.freeRayEnds(n, 1)),
                      float(cloud.freeRayEnds(n, 2)));
      const octomap::point3d o(float(cloud.origin.x()), float(cloud.origin.y()),
                               float(cloud.origin.z()));
      auto t3 = Clock::now();
      tree.insertPointCloud(hits, o, -1.0, false, false);
      auto t4 = Clock::now();
      tree.insertPointCloud(far, o, 0.999 * cam.maxRange, false, false);
      auto t5 = Clock::now();
      omap.push_back(ms(t3, t4));
      omapFull.push_back(ms(t3, t5));
      octomapNodes = tree.size();
      if (r == 0) {
        OccupancyGrid h = empty;
        ostats = h.carveWithOctomap(cloud, cloud.origin);
      }
    }
    const auto sOwn = summarise(own), sSync = summarise(ownSync), sO = summarise(omap),
               sOF = summarise(omapFull);
    std::printf(
        "res %.2f m: carve CPU time %.2f ms (median); without shadows and frustum test %.2f ms "
        "(ratio %.3f)\n",
        res, summarise(ownCpu).median, summarise(plainCpu).median,
        summarise(ownCpu).median / summarise(plainCpu).median);
    std::printf(
        "res %.2f m (%ld voxels): carve %.2f ms (+ octree sync %.2f ms); octomap "
        "insertPointCloud hits %.2f ms, hits + free rays %.2f ms; speed-up x%.1f\n",
        res, long(empty.numVoxels()), sOwn.median, sSync.median, sO.median, sOF.median,
        sOF.median / sOwn.median);
    std::printf("   own: free %ld occupied %ld revealed %ld | octomap: free %ld occupied %ld\n",
                long(stats.newlyFree), long(stats.newlyOccupied), long(stats.revealed),
                long(ostats.newlyFree), long(ostats.newlyOccupied));
    js << (first ? "" : ",\n") << "    {\"resolution\": " << res
       << ", \"voxels\": " << empty.numVoxels() << ", \"carve\": " << json(sOwn)
       << ", \"carve_cpu_time\": " << json(summarise(ownCpu))
       << ", \"carve_cpu_time_no_shadows_no_frustum\": " << json(summarise(plainCpu))
       << ", \"carve_no_shadows_no_frustum_changes\": {\"newly_free\": " << pstats.newlyFree
       << ", \"newly_occupied\": " << pstats.newlyOccupied << "}"
       << ", \"carve_plus_octree_sync\": " << json(sSync)
       << ", \"octomap_insert_hits\": " << json(sO)
       << ", \"octomap_insert_hits_and_free_rays\": " << json(sOF)
       << ", \"octomap_tree_nodes\": " << octomapNodes
       << ", \"carve_changes\": {\"newly_free\": " << stats.newlyFree
       << ", \"newly_occupied\": " << stats.newlyOccupied << ", \"shadowed\": " << stats.shadowed
       << ", \"partly_seen\": " << stats.partlySeen << "}"
       << ", \"octomap_changes_in_roi\": {\"newly_free\": " << ostats.newlyFree
       << ", \"newly_occupied\": " << ostats.newlyOccupied << "}}";
    first = false;
  }
  js << "\n  ]\n}\n";
  writeFileDurably(out, js.str());
  std::printf("wrote %s\n", out.c_str());
  return 0;
}
