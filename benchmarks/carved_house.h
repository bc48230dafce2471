#pragma once
// The benchmarks' common problem: the built-in house after one view from (0, −9, 1.3), 6 m in
// front of the door, looking at it — carved, 10 landmarks picked (seed 1), snapshot taken.
// Landmarks are picked in the pixels of `render` (the counter's render intrinsics), so that
// pmin_i and the counted pv_i of eq. 7 are in one unit, as the modeling loop does.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/nbv/parameters.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv::bench {

/// 160×120 with the far plane at the stereo range: nothing beyond it can be carved.
inline RenderOptions houseRender(const StereoCamera& camera) {
  RenderOptions render = RenderOptions::ofSize(160, 120);
  render.farPlane = camera.maxRange;
  return render;
}

/// The NBV settings BENCHMARKS.md's nbv_step and nbv_landscape figures were measured with (the
/// C++ defaults before issue 14 made the modeling run's tuned values the defaults): η 0.01,
/// δ 5, 4 restarts of 300 evaluations, the current pose and ±3 m along the yaw frame's x and y.
inline NbvParameters measuredNbvParameters() {
  NbvParameters p;
  p.eta = 0.01;
  p.delta = 5.0;
  p.maxRestarts = 4;
  p.maxEvaluationsPerRun = 300;
  p.startOffsets.clear();
  const double xy[5][2] = {{0, 0}, {3, 0}, {-3, 0}, {0, 3}, {0, -3}};
  for (const auto& o : xy) {
    Vector6d v = Vector6d::Zero();
    v[0] = o[0];
    v[1] = o[1];
    p.startOffsets.push_back(v);
  }
  return p;
}

struct CarvedHouse {
  explicit CarvedHouse(double resolution = 0.1)
      : scene(builtinScene("house")),
        camera(StereoCamera::hrp2Default()),
        render(houseRender(camera)),
        view({0.0, -9.0, 1.3}, {0.0, -0.05, 1.5707963267948966}),
        grid(OccupancyGrid::regionAround(scene), resolution) {
    cloud = StereoSensor(scene, camera).capture(view, 1);
    grid.carve(cloud);
    LandmarkRequest request;
    request.count = 10;
    request.seed = 1;
    landmarks =
        pickLandmarks(grid, cloud, view, render.renderIntrinsics(camera.intrinsics), request);
    snapshot = grid.snapshot();
  }

  Scene scene;
  StereoCamera camera;
  RenderOptions render;  ///< what the landmarks' pmin_i are measured in
  CameraPose view;
  OccupancyGrid grid;
  PointCloud cloud;
  std::vector<Landmark> landmarks;
  GridSnapshot snapshot;
};

/// `count` seeded poses 1–7 m outside the snapshot box's footprint at head height (0.8–1.8 m),
/// looking at a point 2 m above its centre give or take 0.25 rad of yaw and pitch, roll within
/// ±0.2 rad (render_bench's 500 poses: seed 11).
inline std::vector<CameraPose> posesAroundBox(const GridSnapshot& snapshot, std::size_t count,
                                              unsigned seed = 11) {
  std::vector<CameraPose> poses;
  std::mt19937 rng(seed);
  const Eigen::Vector3d lo = snapshot.origin(), hi = snapshot.upperCorner(), mid = 0.5 * (lo + hi);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), dist(1.0, 7.0), height(0.8, 1.8),
      jitter(-0.25, 0.25), roll(-0.2, 0.2);
  while (poses.size() < count) {
    const double a = angle(rng), d = dist(rng);
    const Eigen::Vector2d half = 0.5 * (hi - lo).head<2>(), dir(std::cos(a), std::sin(a));
    const double t = std::min(half.x() / std::max(1e-9, std::abs(dir.x())),
                              half.y() / std::max(1e-9, std::abs(dir.y())));
    const Eigen::Vector3d c(mid.x() + (t + d) * dir.x(), mid.y() + (t + d) * dir.y(), height(rng));
    const Eigen::Vector3d to = Eigen::Vector3d(mid.x(), mid.y(), 2.0) - c;
    poses.emplace_back(
        c, Eigen::Vector3d(roll(rng), -std::atan2(to.z(), to.head<2>().norm()) + jitter(rng),
                           std::atan2(to.y(), to.x()) + jitter(rng)));
  }
  return poses;
}

}  // namespace hnbv::bench
