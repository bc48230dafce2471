#include "humanoid_nbv/registration/view_registration.h"

#include <algorithm>

#include "humanoid_nbv/core/check.h"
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

namespace {

/// RANSAC + Umeyama from the measured camera-frame points `src` to their matched map points
/// `dst` (track: the landmark track each match is matched to; isFalse: which matches the
/// simulation knows to be wrong), and the pose to carve at.
CameraPose registerMatches(const RegistrationOptions& o, RegistrationState& s,
                           const CameraPose& truePose, const CameraPose& believed,
                           const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst,
                           const std::vector<int>& track, const std::vector<bool>& isFalse,
                           const RegistrationSeeds& seeds, RegistrationRecord& rec) {
  rec.matches = int(src.cols());
  rec.falseMatches = int(std::count(isFalse.begin(), isFalse.end(), true));
  RigidRansacOptions ro;
  ro.iterations = o.ransacIterations;
  ro.inlierThreshold = o.inlierThreshold;
  ro.minInliers = o.minInliers;
  ro.seed = seeds.ransac;
  const RigidFit fit = ransacRigid(src, dst, ro);
  rec.inliers = fit.inliers;
  rec.residual = fit.rms;
  for (std::size_t i = 0; i < isFalse.size(); ++i)
    if (fit.inlier[i] && isFalse[i]) ++rec.falseInliers;
  rec.success = fit.success;
  rec.reason = fit.reason;
  if (fit.success) {
    // Inliers on too few landmarks (the feature path keeps several features per landmark, all
    // within a few decimetres): the rotation is barely constrained, the fit may swing the
    // camera by metres. Refused like too few inliers.
    std::vector<int> on;
    for (std::size_t i = 0; i < track.size(); ++i)
      if (fit.inlier[i]) on.push_back(track[i]);
    std::sort(on.begin(), on.end());
    rec.inlierLandmarks = int(std::unique(on.begin(), on.end()) - on.begin());
    if (rec.inlierLandmarks < o.minInlierLandmarks) {
      rec.success = false;
      rec.reason = concat(fit.inliers, " inliers on ", rec.inlierLandmarks,
                          " landmarks, fewer than min_inlier_landmarks ", o.minInlierLandmarks);
    }
  }
  if (!rec.success) return believed;
  const CameraPose corrected = poseFromIsometry(fit.transform);
  // The error left: the map now places the camera at `corrected`, truly at truePose.
  s.odometryError = (fit.transform * truePose.isometry().inverse()).matrix();
  s.lastBelieved = corrected;  // the next move starts from where the robot now knows it is
  rec.correctedPose = corrected;
  rec.positionError = positionError(corrected, truePose);
  rec.angleError = angleError(corrected, truePose);
  return corrected;
}

}  // namespace

CameraPose registerView(const RegistrationOptions& o, RegistrationState& s, int view,
                        const CameraPose& truePose, const CameraPose& believed,
                        const RayCaster& caster, const DetectionModel& model,
                        const RegistrationSeeds& seeds, RegistrationRecord& rec) {
  if (!o.registerViews || view == 0) return believed;
  rec.attempted = true;
  const std::vector<LandmarkDetection> found =
      redetectLandmarks(s.tracks, truePose, caster, model, seeds.detection);
  Eigen::Matrix3Xd src(3, Eigen::Index(found.size())), dst(3, Eigen::Index(found.size()));
  std::vector<bool> isFalse(found.size());
  std::vector<int> track(found.size());
  for (std::size_t i = 0; i < found.size(); ++i) {
    src.col(Eigen::Index(i)) = found[i].cameraPoint;
    dst.col(Eigen::Index(i)) = s.tracks[std::size_t(found[i].matched)].mapPoint;
    track[i] = found[i].matched;
    isFalse[i] = found[i].falseMatch();
  }
  return registerMatches(o, s, truePose, believed, src, dst, track, isFalse, seeds, rec);
}

CameraPose registerViewFeatures(const RegistrationOptions& o, RegistrationState& s, int view,
                                const CameraPose& truePose, const CameraPose& believed,
                                const StereoFeatures& features, double voxelSize,
                                const RegistrationSeeds& seeds, RegistrationRecord& rec) {
  rec.keypoints = features.leftKeypoints;
  rec.stereoFeatures = features.size();
  rec.mapFeatures = int(s.features.size());
  if (!o.registerViews || view == 0) return believed;
  rec.attempted = true;
  std::vector<std::uint8_t> train;
  for (const FeatureLandmark& f : s.features) {
    requireArg(int(f.descriptor.size()) == features.descriptorBytes,
               "registerViewFeatures: a map feature's descriptor has ", f.descriptor.size(),
               " bytes, the view's ", features.descriptorBytes,
               " (features of another detector in the state)");
    train.insert(train.end(), f.descriptor.begin(), f.descriptor.end());
  }
  const std::vector<DescriptorMatch> matches =
      features.size() > 0 && !s.features.empty()
          ? matchDescriptors(features.detector, features.descriptors, train,
                             features.descriptorBytes, o.matchRatio)
          : std::vector<DescriptorMatch>{};
  Eigen::Matrix3Xd src(3, Eigen::Index(matches.size())), dst(3, Eigen::Index(matches.size()));
  std::vector<bool> isFalse(matches.size());
  std::vector<int> track(matches.size());
  const Eigen::Isometry3d trueFromHead = truePose.isometry();
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const FeatureLandmark& f = s.features[std::size_t(matches[i].train)];
    src.col(Eigen::Index(i)) = features.points.col(matches[i].query);
    dst.col(Eigen::Index(i)) = f.mapPoint;
    track[i] = f.track;
    isFalse[i] =
        (trueFromHead * features.points.col(matches[i].query) - f.truePoint).norm() > voxelSize;
  }
  return registerMatches(o, s, truePose, believed, src, dst, track, isFalse, seeds, rec);
}

int keepLandmarkFeatures(const RegistrationOptions& o, RegistrationState& s, std::size_t firstTrack,
                         const StereoFeatures& features, const CameraPose& mapPose,
                         const CameraPose& truePose) {
  requireArg(firstTrack <= s.tracks.size(), "keepLandmarkFeatures: first track ", firstTrack,
             " beyond the ", s.tracks.size(), " tracks");
  const std::size_t nTracks = s.tracks.size() - firstTrack;
  if (nTracks == 0 || features.size() == 0) return 0;
  const Eigen::Isometry3d mapFromHead = mapPose.isometry(), trueFromHead = truePose.isometry();
  // (distance, feature) per new track.
  std::vector<std::vector<std::pair<double, int>>> near(nTracks);
  for (int n = 0; n < features.size(); ++n) {
    const Eigen::Vector3d m = mapFromHead * features.points.col(n);
    double best = o.landmarkFeatureRadius;
    int bestTrack = -1;
    for (std::size_t t = 0; t < nTracks; ++t) {
      const double d = (m - s.tracks[firstTrack + t].mapPoint).norm();
      if (d <= best) {
        best = d;
        bestTrack = int(t);
      }
    }
    if (bestTrack >= 0) near[std::size_t(bestTrack)].emplace_back(best, n);
  }
  int kept = 0;
  for (std::size_t t = 0; t < nTracks; ++t) {
    std::vector<std::pair<double, int>>& list = near[t];
    std::stable_sort(list.begin(), list.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    if (list.size() > std::size_t(o.featuresPerLandmark))
      list.resize(std::size_t(o.featuresPerLandmark));
    for (const auto& [d, n] : list) {
      FeatureLandmark f;
      f.track = int(firstTrack + t);
      f.mapPoint = mapFromHead * features.points.col(n);
      f.truePoint = trueFromHead * features.points.col(n);
      f.descriptor.assign(features.descriptor(n),
                          features.descriptor(n) + features.descriptorBytes);
      s.features.push_back(std::move(f));
      ++kept;
    }
  }
  return kept;
}

}  // namespace hnbv
