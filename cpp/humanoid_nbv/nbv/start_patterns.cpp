#include "humanoid_nbv/nbv/start_patterns.h"

#include <cmath>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

void StartPatternOptions::validate() const {
  requireArg(ringStarts >= 0, "ring_starts must be >= 0, got ", ringStarts);
  requireArg(std::isfinite(ringRadius) && ringRadius >= 0, "ring_radius must be >= 0 m, got ",
             ringRadius);
  requireArg(centreStarts >= 0, "centre_starts must be >= 0, got ", centreStarts);
  requireArg(innerRingStarts >= 0, "inner_ring_starts must be >= 0, got ", innerRingStarts);
  requireArg(std::isfinite(innerRingScale) && innerRingScale > 0,
             "inner_ring_scale must be > 0, got ", innerRingScale);
}

std::vector<WorldStart> ellipseStarts(const Eigen::Vector2d& centre, const Eigen::Vector2d& axes,
                                      int count, double scale) {
  std::vector<WorldStart> out;
  for (int i = 0; i < count; ++i) {
    const double azimuth = 2 * kPi * i / count;
    WorldStart s;
    // scale · (a·cos φ, b·sin φ) in this order: the start poses of earlier versions, bit for bit.
    s.xy = centre +
           scale * Eigen::Vector2d(axes.x() * std::cos(azimuth), axes.y() * std::sin(azimuth));
    const Eigen::Vector2d toCentre = centre - s.xy;
    if (axes.isZero() || scale == 0.0)
      s.yaw = azimuth;  // at the centre: yaws evenly from 0
    else if (axes.x() == axes.y())
      s.yaw = azimuth + kPi;  // on a circle: straight back to the centre
    else
      s.yaw = std::atan2(toCentre.y(), toCentre.x());
    out.push_back(s);
  }
  return out;
}

std::vector<WorldStart> objectStarts(const Eigen::AlignedBox3d& b, double cameraMaxRange,
                                     const StartPatternOptions& options) {
  options.validate();
  const Eigen::Vector2d centre = 0.5 * (b.min().head<2>() + b.max().head<2>());
  const Eigen::Vector2d size = b.max().head<2>() - b.min().head<2>();
  const double radius =
      options.ringRadius > 0 ? options.ringRadius : 0.5 * size.maxCoeff() + 0.5 * cameraMaxRange;
  std::vector<WorldStart> out =
      ellipseStarts(centre, Eigen::Vector2d::Ones(), options.ringStarts, radius);
  for (const auto& patterns :
       {ellipseStarts(centre, Eigen::Vector2d::Zero(), options.centreStarts),
        ellipseStarts(centre, size, options.innerRingStarts, options.innerRingScale * 0.5)})
    out.insert(out.end(), patterns.begin(), patterns.end());
  return out;
}

std::vector<Vector6d> startOffsetsTo(const CameraPose& current,
                                     const std::vector<WorldStart>& starts) {
  // startingPoses() adds offsets turned by the current yaw: turn the world offset back.
  const Eigen::Rotation2Dd toYawFrame(-current.yaw());
  std::vector<Vector6d> out;
  for (const WorldStart& s : starts) {
    const Eigen::Vector2d d = toYawFrame * (s.xy - current.position().head<2>());
    Vector6d offset;
    const double dz = std::isnan(s.z) ? 0.0 : s.z - current.position().z();
    offset << d.x(), d.y(), dz, -current.roll(), s.pitch - current.pitch(),
        wrapAngle(s.yaw - current.yaw());
    out.push_back(offset);
  }
  return out;
}

}  // namespace hnbv
