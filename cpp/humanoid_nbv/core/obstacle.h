#pragma once
// Known obstacles of the environment (paper §II-B: e.g. an obstacle that blocks the robot's legs
// without occluding the camera's view).
#include <Eigen/Geometry>
#include <string>

namespace hnbv {

struct ObstacleBox {
  Eigen::AlignedBox3d box;   ///< world frame, m
  bool occludesView = true;  ///< drawn by the sensor and the renderer when true
  std::string name;
};

}  // namespace hnbv
