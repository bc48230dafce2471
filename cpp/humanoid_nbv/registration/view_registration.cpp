#include "humanoid_nbv/registration/view_registration.h"

#include "humanoid_nbv/registration/odometry.h"
#include "humanoid_nbv/registration/rigid_ransac.h"

namespace hnbv {

PointCloud transformCloud(const PointCloud& cloud, const Eigen::Isometry3d& t) {
  PointCloud out = cloud;
  const Eigen::Matrix3d R = t.linear();
  const Eigen::Vector3d c = t.translation();
  // Row-major N×3: p' = p·Rᵀ + c.
  out.points = (cloud.points * R.transpose()).rowwise() + c.transpose();
  out.normals = cloud.normals * R.transpose();
  out.freeRayEnds = (cloud.freeRayEnds * R.transpose()).rowwise() + c.transpose();
  out.origin = t * cloud.origin;
  out.rotation = R * cloud.rotation;
  return out;
}

CameraPose beginRegistrationView(const RegistrationOptions& o, RegistrationState& s, int view,
                                 const CameraPose& believed, const RegistrationSeeds& seeds,
                                 RegistrationRecord& rec) {
  rec = RegistrationRecord{};
  rec.active = true;
  rec.believedPose = believed;
  rec.candidates = int(s.tracks.size());
  Eigen::Isometry3d E(s.odometryError);
  Eigen::Isometry3d H = Eigen::Isometry3d::Identity();
  if (o.drift && view > 0 && s.lastBelieved) {
    // The pivot: where the robot truly stands before this move's error (E⁻¹ of its belief).
    const Eigen::Vector3d pivot = E.inverse() * believed.position();
    const Eigen::Isometry3d W =
        driftIncrement(o, *s.lastBelieved, believed, pivot, seeds.drift, &rec.walked, &rec.turned);
    E = E * W;
    H = headNoise(o, seeds.head);
  } else if (s.lastBelieved) {
    rec.walked = (believed.position() - s.lastBelieved->position()).head<2>().norm();
    rec.turned = std::abs(wrapAngle(believed.yaw() - s.lastBelieved->yaw()));
  }
  s.odometryError = E.matrix();
  s.lastBelieved = believed;
  const CameraPose truth =
      o.drift && view > 0 ? poseFromIsometry(E.inverse() * believed.isometry() * H) : believed;
  rec.truePose = truth;
  rec.correctedPose = believed;
  rec.believedPositionError = positionError(believed, truth);
  rec.believedAngleError = angleError(believed, truth);
  rec.positionError = rec.believedPositionError;
  rec.angleError = rec.believedAngleError;
  return truth;
}

CameraPose registerView(const RegistrationOptions& o, RegistrationState& s, int view,
                        const CameraPose& truePose, const CameraPose& believed,
                        const RayCaster& caster, const DetectionModel& model,
                        const RegistrationSeeds& seeds, RegistrationRecord& rec) {
  if (!o.registerViews || view == 0) return believed;
  rec.attempted = true;
  const std::vector<LandmarkDetection> found =
      redetectLandmarks(s.tracks, truePose, caster, model, seeds.detection);
  Eigen::Matrix3Xd src(3, Eigen::Index(found.size())), dst(3, Eigen::Index(found.size()));
  for (std::size_t i = 0; i < found.size(); ++i) {
    src.col(Eigen::Index(i)) = found[i].cameraPoint;
    dst.col(Eigen::Index(i)) = s.tracks[std::size_t(found[i].matched)].mapPoint;
    rec.falseMatches += found[i].falseMatch() ? 1 : 0;
  }
  rec.matches = int(found.size());
  RigidRansacOptions ro;
  ro.iterations = o.ransacIterations;
  ro.inlierThreshold = o.inlierThreshold;
  ro.minInliers = o.minInliers;
  ro.seed = seeds.ransac;
  const RigidFit fit = ransacRigid(src, dst, ro);
  rec.inliers = fit.inliers;
  rec.residual = fit.rms;
  for (std::size_t i = 0; i < found.size(); ++i)
    if (fit.inlier[i] && found[i].falseMatch()) ++rec.falseInliers;
  rec.success = fit.success;
  rec.reason = fit.reason;
  if (!fit.success) return believed;
  const CameraPose corrected = poseFromIsometry(fit.transform);
  // The error left: the map now places the camera at `corrected`, truly at truePose.
  s.odometryError = (fit.transform * truePose.isometry().inverse()).matrix();
  s.lastBelieved = corrected;  // the next move starts from where the robot now knows it is
  rec.correctedPose = corrected;
  rec.positionError = positionError(corrected, truePose);
  rec.angleError = angleError(corrected, truePose);
  return corrected;
}

}  // namespace hnbv
