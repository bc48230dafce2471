#include "humanoid_nbv/modeling/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <tuple>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/core/timing.h"
#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/grid/landmark_picking.h"
#include "humanoid_nbv/modeling/view_planner.h"
#include "humanoid_nbv/nbv/coarse_to_fine.h"
#include "humanoid_nbv/nbv/evaluation.h"
#include "humanoid_nbv/nbv/planner.h"
#include "humanoid_nbv/registration/model_quality.h"
#include "humanoid_nbv/render/textured_stereo.h"
#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv {

namespace {

/// Whether the camera's optical axis from `pose` meets the box within the camera's range
/// (slab test): the centre of the image sees the object.
bool axisMeetsBox(const StereoCamera& camera, const CameraPose& pose,
                  const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d o = pose.position(), v = pose.viewDirection();
  double t0 = 0.0, t1 = camera.maxRange;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(v[k]) < 1e-12) {
      if (o[k] < box.min()[k] || o[k] > box.max()[k]) return false;
      continue;
    }
    double a = (box.min()[k] - o[k]) / v[k], b = (box.max()[k] - o[k]) / v[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  return t0 <= t1;
}

using Clock = SteadyClock;

std::uint64_t splitMix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

std::uint64_t viewSeed(std::uint64_t seed, int view, int stage) {
  return splitMix(splitMix(splitMix(seed) ^ static_cast<std::uint64_t>(view)) ^
                  (static_cast<std::uint64_t>(stage) << 32));
}

const OptionTable<ModelingOptions>& ModelingOptions::table() {
  using O = ModelingOptions;
  using R = OptionRange;
  static const OptionTable<O> t = [] {
    OptionTable<O> t("ModelingOptions", "modeling",
                     "Settings of the modeling loop (paper §III-B): grid, landmarks, stop rules, "
                     "visibility render and the extra NBV starts around and inside the object.");
    t.real("resolution", &O::resolution, "m", R::above(0), "Grid voxel size.")
        .real("roi_margin", &O::roiMargin, "m", R::atLeast(0),
              "ROI = object bounds grown by this on every side (z from 0).")
        .integer("landmarks_per_view", &O::landmarksPerView, "", R::atLeast(0),
                 "Known voxels of each view that become landmarks.")
        .real("landmark_min_pixels_fraction", &O::landmarkMinPixelsFraction, "", R::above(0),
              "pmin_i as a fraction of the pixels the landmark covers when picked.")
        .integer("max_views", &O::maxViews, "", R::atLeast(1), "View budget (views sensed).")
        .real("coverage_target", &O::coverageTarget, "", R::leftOpen(0, 1),
              "Coverage target: a fraction of the observable surface voxels occupied (of all "
              "surface voxels when no observable mask is set); evaluated (views to the target), "
              "a stop only with stop_at_coverage_target.")
        .flag("stop_at_coverage_target", &O::stopAtCoverageTarget,
              "Stop once coverage_target is reached (an experiment's stop: it reads the ground "
              "truth, which the robot does not have).")
        .real("min_expected_gain", &O::minExpectedGain, "voxels", R::atLeast(0),
              "The robot's own stop (low_gain): the best pose's expected N_uv is below this.")
        .real("min_gain_fraction", &O::minGainFraction, "", R::closed(0, 1),
              "... or below this fraction of the map's occupied voxels (the next view would grow "
              "the model by less).")
        .flag("forbid_empty_views", &O::forbidEmptyViews,
              "A view that revealed fewer than min_expected_gain unknown voxels makes its "
              "desired pose a forbidden pose (eq. 12), so the search does not return to it.")
        .integer("max_posture_attempts", &O::maxPostureAttempts, "", R::atLeast(1),
                 "NBV + posture attempts per view (a failed posture makes its pose forbidden).")
        .text("backend", &O::backend,
              "Visibility counter: auto (GL, else the exact CPU ray cast), gl, osmesa, egl or "
              "raycast.")
        .integer("render_width", &O::renderWidth, "px", R::closed(1, 4096),
                 "Visibility render width.")
        .integer("render_height", &O::renderHeight, "px", R::closed(1, 4096),
                 "Visibility render height.")
        .optionalReal("render_far_plane", &O::renderFarPlane, "m", R::above(0).orInfinite(),
                      "Far clipping distance of the visibility render; None: the stereo "
                      "camera's max_range (N_uv counts only what the sensor can measure), or "
                      "for an object too big to frame within 0.6 max_range the distance from "
                      "the framing ring to its far side when nearer; inf: no limit.")
        .integer("ring_starts", &O::ringStarts, "", R::closed(0, 64),
                 "Extra NBV starts evenly in azimuth on a circle around the object, at the "
                 "current camera height, looking at its centre (0: none).")
        .optionalReal("ring_radius", &O::ringRadius, "m", R::above(0),
                      "Radius of the ring; None: half the object's larger footprint side plus "
                      "half the camera's max_range.")
        .integer("centre_starts", &O::centreStarts, "", R::closed(0, 64),
                 "Extra NBV starts at the object's centre, yaws evenly spread (objects the "
                 "camera can enter).")
        .integer("framing_starts", &O::framingStarts, "", R::closed(0, 64),
                 "Extra NBV starts at the ring baselines' candidate views (the ring that frames "
                 "the object, two aim heights alternating, with their height and pitch), so that "
                 "NEWUOA refines the best of them (0: none).")
        .integer("inner_ring_starts", &O::innerRingStarts, "", R::closed(0, 64),
                 "Extra NBV starts on an ellipse inside the object's footprint, looking at its "
                 "centre (objects the camera can enter: the house preset uses 8).")
        .real("inner_ring_scale", &O::innerRingScale, "", R::open(0, 1),
              "Half-axes of the inner ring as a fraction of the footprint's half sides.")
        .flag("fit_camera_height_to_robot", &O::fitCameraHeightToRobot,
              "Lower nbv.z_max to the highest camera height at which the robot reaches every "
              "pitch of [pitch_min, pitch_max] in free space.")
        .real("shadow_depth", &O::shadowDepth, "m", R::atLeast(0),
              "Carving leaves the voxels this far behind each measured point alone unless the "
              "view hits them (0: off; 1.0 for thin objects; OccupancyGrid::setShadowDepth).")
        .flag("frustum_check", &O::frustumCheck,
              "Carving gives no free update to voxels partly outside the view's pixel rays.")
        .text("planner", &O::planner,
              "Next-view planner: nbv (the paper's NEWUOA search, default), ring, ring2, random "
              "or oracle (modeling/view_planner.h).")
        .integer("ring_views", &O::ringViews, "", R::closed(1, 64),
                 "Views per ring of the ring/ring2 baselines (and the oracle's ring2 poses).")
        .integer("oracle_candidates", &O::oracleCandidates, "", R::closed(1, 1024),
                 "Candidate views the oracle scores per view.")
        .integer("coarse_render_factor", &O::coarseRenderFactor, "", R::closed(1, 16),
                 "Coarse-to-fine counting (opt-in): the NBV search renders this many times "
                 "smaller in each direction, its refine_candidates best starts are recounted at "
                 "the full render size (1: off, the search counts at full size).")
        .integer("refine_candidates", &O::refineCandidates, "", R::closed(1, 64),
                 "Best starts of a coarse search recounted at the full render size.")
        .integer("workers", &O::workers, "", R::closed(0, 64),
                 "Worker processes of each NBV search, one GL context each (0: one per core; "
                 "1: none, the search runs in the run's process); same result for any count.")
        .seed("seed", &O::seed, "Session seed: every random draw derives from it (viewSeed).")
        .optionalPose("initial_pose", &O::initialPose,
                      "First camera pose; None: the half-sitting robot on the object's -y side.")
        .check([](const O& o) {
          std::vector<std::string> names = visibilityBackendNames();
          names.insert(names.begin(), "auto");
          std::string choices;
          for (const std::string& n : names) choices += (choices.empty() ? "" : ", ") + n;
          requireArg(std::find(names.begin(), names.end(), o.backend) != names.end(),
                     "unknown modeling.backend '", o.backend, "' (choose one of ", choices, ")");
          const std::vector<std::string> planners = viewPlannerNames();
          std::string plannerChoices;
          for (const std::string& n : planners)
            plannerChoices += (plannerChoices.empty() ? "" : ", ") + n;
          requireArg(std::find(planners.begin(), planners.end(), o.planner) != planners.end(),
                     "unknown planner '", o.planner, "' (choose one of ", plannerChoices, ")");
        });
    return t;
  }();
  return t;
}

void ModelingOptions::validate() const { table().validate(*this); }

ModelingSession::ModelingSession(const Scene& scene, const RobotModel& robot,
                                 const StereoCamera& camera, const NbvParameters& nbv,
                                 const PostureOptions& posture, const ModelingOptions& options,
                                 const RegistrationOptions& registration)
    : scene_(scene),
      robot_(robot),
      camera_(camera),
      nbv_(nbv),
      options_(options),
      registration_(registration),
      grid_((options.validate(), registration.validate(), scene.validate(),
             OccupancyGrid::regionAround(scene, options.roiMargin)),
            options.resolution) {
  camera_.validate();
  nbv_.validate();
  posture.validate();
  grid_.setShadowDepth(options_.shadowDepth);
  grid_.setFrustumCheck(options_.frustumCheck);
  truth_ = std::make_unique<SurfaceGroundTruth>(scene_.object, grid_);
  sensor_ = std::make_unique<StereoSensor>(scene_, camera_);
  posture_ = std::make_unique<PostureGenerator>(robot_, posture);
  posture_->setObstacles(scene_.obstacles);
  if (options_.fitCameraHeightToRobot) {
    std::vector<double> pitches;
    for (int i = 0; i < 5; ++i)
      pitches.push_back(nbv_.pitchMin + 0.25 * i * (nbv_.pitchMax - nbv_.pitchMin));
    try {
      // Both ends fitted to the robot's own reach (a tall robot that cannot crouch to z_min
      // gets a higher z_min); the error says which way to move the range.
      std::tie(nbv_.zMin, nbv_.zMax) =
          posture_->reachableCameraRange(pitches, nbv_.zMin, nbv_.zMax);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(concat("NBV ranges beyond the robot: ", e.what(),
                                         "; or set modeling.fit_camera_height_to_robot = false"));
    }
  }

  if (options_.initialPose) {
    const CameraPose target = *options_.initialPose;
    const PostureResult res = posture_->solve(target);
    requireArg(res.success, "the initial camera pose ", target.toString(),
               " is not reachable by the robot (posture generator: ", res.reason, ")");
    state_.nextQ = res.q;
    state_.nextDesired = target;
  } else {
    state_.nextQ = defaultInitialPosture(scene_, robot_, camera_, nbv_);
    state_.nextDesired = robot_.cameraPose(state_.nextQ);
    // A robot whose camera's optical axis misses the object from there (a head mounted looking
    // down, a camera above a small object): the same place, looking at the object's centre
    // (pitch within the NBV range, height within [z_min, z_max]). And a reference posture that
    // breaks the generator's own constraints (TALOS's SRDF half-sitting tilts its soles by
    // 0.1°; its capsules are within the self-collision margin): the generator's posture for
    // that camera pose. Solved in free space, as the default posture is placed: the first view
    // does not depend on obstacles the robot has not seen; kept only if the robot reaches it.
    const PostureGenerator freeSpace(robot_, posture);
    CameraPose goal = state_.nextDesired;
    const bool aim = !axisMeetsBox(camera_, goal, scene_.objectBounds());
    if (aim) {
      const Eigen::Vector3d centre = scene_.objectBounds().center();
      Eigen::Vector3d c = goal.position();
      c.z() = std::clamp(c.z(), nbv_.zMin, nbv_.zMax);
      const Eigen::Vector3d d = centre - c;
      const double pitch =
          std::clamp(std::atan2(-d.z(), d.head<2>().norm()), nbv_.pitchMin, nbv_.pitchMax);
      goal = CameraPose(c, Eigen::Vector3d(0.0, pitch, std::atan2(d.y(), d.x())));
    }
    if (aim || !freeSpace.feasible(freeSpace.residuals(goal, state_.nextQ))) {
      const PostureResult res = freeSpace.solve(goal);
      if (res.success) {
        state_.nextQ = res.q;
        state_.nextDesired = goal;
      }
    }
  }
  state_.nextPose = robot_.cameraPose(state_.nextQ).wrapped();
  StartPatternOptions pattern;
  pattern.ringStarts = options_.ringStarts;
  pattern.ringRadius = options_.ringRadius.value_or(0.0);  // 0: the default radius
  pattern.centreStarts = options_.centreStarts;
  pattern.innerRingStarts = options_.innerRingStarts;
  pattern.innerRingScale = options_.innerRingScale;
  starts_ = objectStarts(scene_.objectBounds(), camera_.maxRange, pattern);
  for (const CameraPose& p :
       ring2Poses(scene_, camera_, nbv_, options_.ringViews, options_.framingStarts)) {
    WorldStart s;
    s.xy = p.position().head<2>();
    s.yaw = p.yaw();
    s.z = p.position().z();
    s.pitch = p.pitch();
    starts_.push_back(s);
  }
}

ModelingSession::~ModelingSession() = default;

Eigen::VectorXd ModelingSession::defaultInitialPosture(const Scene& scene, const RobotModel& robot,
                                                       const StereoCamera& camera,
                                                       const NbvParameters& nbv) {
  const Eigen::AlignedBox3d b = scene.objectBounds();
  const double width = b.max().x() - b.min().x();
  const double hfov = camera.intrinsics.horizontalFovDeg() * kPi / 180.0;
  const double fit = 0.5 * width / std::tan(0.5 * hfov);
  const double standoff = std::max(2.0 * nbv.dMin, std::min(0.6 * camera.maxRange, fit));
  const Eigen::Vector2d target(0.5 * (b.min().x() + b.max().x()), b.min().y() - standoff);
  const double targetYaw = kPi / 2;

  Eigen::VectorXd q = robot.halfSitting();
  const CameraPose c0 = robot.cameraPose(q);
  const double delta = targetYaw - c0.yaw();
  const Eigen::Rotation2Dd rot(delta);
  const Eigen::Vector2d camXY = rot * c0.position().head<2>();
  const Eigen::Vector2d baseXY = rot * q.head<2>() + (target - camXY);
  q[0] = baseXY.x();
  q[1] = baseXY.y();
  q[5] = wrapAngle(q[5] + delta);
  return q;
}

void ModelingSession::setObservableMask(std::vector<std::uint8_t> mask) {
  const UseGuard::Exclusive busy(use_);
  requireArg(mask.empty() || mask.size() == truth_->surfaceMask().size(),
             "observable mask must have ", truth_->surfaceMask().size(),
             " entries (the grid's voxels), got ", mask.size());
  observableCount_ = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    mask[i] = (mask[i] && truth_->surfaceMask()[i]) ? 1 : 0;
    observableCount_ += mask[i];
  }
  observable_ = std::move(mask);
}

void ModelingSession::restore(const OccupancyGrid& grid, const SessionState& state) {
  const UseGuard::Exclusive busy(use_);
  requireArg(grid.dims() == grid_.dims() && (grid.origin() - grid_.origin()).norm() < 1e-9 &&
                 std::abs(grid.resolution() - grid_.resolution()) < 1e-12,
             "the checkpoint's grid does not match this session's lattice (dims ",
             grid.dims().transpose(), " vs ", grid_.dims().transpose(), ")");
  robot_.checkConfiguration(state.nextQ);
  // next_view indexes views 0 … max_views (max_views: finished); beyond it step() would count
  // past INT_MAX and name files view_-2147483648 (issue 18 W5).
  requireArg(state.nextView >= 0 && state.nextView <= options_.maxViews,
             "next_view must be in [0, max_views = ", options_.maxViews, "], got ", state.nextView);
  grid_ = grid;
  grid_.setOccupiedIsFinal(true);
  grid_.setShadowDepth(options_.shadowDepth);
  grid_.setFrustumCheck(options_.frustumCheck);
  grid_.setLandmarks(state.landmarks);
  state_ = state;
}

OccupancyGrid ModelingSession::gridCopy() const {
  const UseGuard::Shared reading(use_);
  return grid_;
}

void ModelingSession::saveGrid(const std::string& path) const {
  const UseGuard::Shared reading(use_);
  grid_.save(path);
}

void ModelingSession::restoreFromFile(const std::string& gridPath, const SessionState& state) {
  const UseGuard::Exclusive busy(use_);
  restore(OccupancyGrid::load(gridPath, grid_.region()), state);
}

ViewRecord ModelingSession::step(const ModelingCallback& callback) {
  const UseGuard::Exclusive busy(use_);
  if (state_.finished) throw std::logic_error("the modeling session has finished");
  const auto tView = Clock::now();
  const int v = state_.nextView;
  auto report = [&](const char* stage, int attempt = 0, const SearchProgress* search = nullptr) {
    if (callback) callback(ModelingEvent{stage, v, attempt, search});
  };

  ViewRecord rec;
  rec.index = v;
  rec.desired = state_.nextDesired;
  rec.achieved = state_.nextPose;
  rec.q = state_.nextQ;
  rec.predictedUnknown = state_.nextPredicted;
  rec.predictedUnknownAtAchieved = state_.nextPredictedAtAchieved;

  // Sense.
  report("sense");
  auto t0 = Clock::now();
  // Odometry drift and registration (issue 17, registration/view_registration.h; off by
  // default, and then nothing below changes): the sensor captures from the TRUE pose, the view
  // is carved at `mapPose` — the believed pose, or the pose registered to the landmarks.
  const bool registering = registration_.active();
  CameraPose sensedPose = rec.achieved;
  RegistrationSeeds seeds;
  if (registering) {
    seeds = {viewSeed(options_.seed, v, 4), viewSeed(options_.seed, v, 5),
             viewSeed(options_.seed, v, 6), viewSeed(options_.seed, v, 7)};
    sensedPose = beginRegistrationView(registration_, state_.registration, v, rec.achieved, seeds,
                                       rec.registration);
  }
  double registrationSeconds = secondsSince(t0);  // the registration stage's own time
  const auto tCapture = Clock::now();
  // The ray cast on two threads (the same image as on one): the NBV workers are idle while
  // the robot senses (issue 20).
  PointCloud cloud = sensor_->capture(sensedPose, viewSeed(options_.seed, v, 0), 2);
  rec.points = cloud.size();
  rec.seconds.sense = secondsSince(tCapture);
  CameraPose mapPose = rec.achieved;
  PointCloud trueCloud;  // the capture in the true world frame (registering only)
  Eigen::Isometry3d mapFromTrue = Eigen::Isometry3d::Identity();
  StereoFeatures features;  // the feature path's, at the true pose
  if (registering) {
    t0 = Clock::now();
    DetectionModel model;
    model.camera = camera_;
    model.renderIntrinsics = renderOptions().renderIntrinsics(camera_.intrinsics);
    model.voxelSize = grid_.resolution();
    model.beta = nbv_.beta;
    model.phi = nbv_.phi;
    model.disparitySigma = registration_.disparitySigma;
    model.pixelSigma = registration_.pixelSigma;
    model.falseMatchFraction = registration_.falseMatchFraction;
    if (registration_.usesFeatures()) {
      features = viewFeatures(sensedPose);
      mapPose =
          registerViewFeatures(registration_, state_.registration, v, sensedPose, rec.achieved,
                               features, grid_.resolution(), seeds, rec.registration);
    } else {
      mapPose = registerView(registration_, state_.registration, v, sensedPose, rec.achieved,
                             sensor_->rayCaster(), model, seeds, rec.registration);
    }
    mapFromTrue = mapPose.isometry() * sensedPose.isometry().inverse();
    trueCloud = std::move(cloud);
    cloud = transformCloud(trueCloud, mapFromTrue);
    registrationSeconds += secondsSince(t0);
  }

  // Landmarks seen again: earlier landmarks whose voxel holds an object point of this view.
  rec.landmarksVisible = landmarksHit(grid_, cloud, state_.landmarks);

  // Carve.
  report("carve");
  t0 = Clock::now();
  const CarveStats carve = grid_.carve(cloud);
  rec.revealed = carve.revealed;
  // A planned view that revealed (next to) nothing: its pose joins the forbidden poses (the map
  // would predict the same gain there again; ModelingOptions::forbidEmptyViews).
  if (options_.forbidEmptyViews && v > 0 && double(carve.revealed) < options_.minExpectedGain)
    state_.forbidden.push_back(rec.desired);
  rec.newlyOccupied = carve.newlyOccupied;
  rec.seconds.carve = secondsSince(t0);

  // Landmarks.
  report("landmarks");
  t0 = Clock::now();
  // pmin_i (eq. 7) in the pixels that the visibility counter counts pv_i in: its render
  // intrinsics, not the sensor's (a 160×120 render of a 320×240 sensor has 1/4 the pixels).
  LandmarkRequest request;
  request.count = options_.landmarksPerView;
  request.seed = viewSeed(options_.seed, v, 1);
  request.viewIndex = v;
  request.firstId = static_cast<int>(state_.landmarks.size());
  request.pminFraction = options_.landmarkMinPixelsFraction;
  const std::vector<Landmark> picked = pickLandmarks(
      grid_, cloud, mapPose, renderOptions().renderIntrinsics(camera_.intrinsics), request);
  state_.landmarks.insert(state_.landmarks.end(), picked.begin(), picked.end());
  rec.landmarksPicked = static_cast<int>(picked.size());
  rec.landmarksTotal = static_cast<int>(state_.landmarks.size());
  rec.seconds.landmarks = secondsSince(t0);
  if (registering) {
    t0 = Clock::now();
    const std::vector<LandmarkTrack> tracks =
        trackLandmarks(grid_, cloud, trueCloud, picked, mapFromTrue);
    const std::size_t firstTrack = state_.registration.tracks.size();
    state_.registration.tracks.insert(state_.registration.tracks.end(), tracks.begin(),
                                      tracks.end());
    if (registration_.usesFeatures())
      keepLandmarkFeatures(registration_, state_.registration, firstTrack, features, mapPose,
                           sensedPose);
    registrationSeconds += secondsSince(t0);
  }

  // Snapshot and coverage.
  report("snapshot");
  t0 = Clock::now();
  const GridSnapshot snapshot = grid_.snapshot();
  const auto counts = snapshot.counts();
  rec.freeVoxels = counts[0];
  rec.unknownLeft = counts[1];
  rec.occupiedVoxels = counts[2];
  rec.surfaceCovered = truth_->coveredCount(snapshot);
  rec.coverageAll = truth_->size() > 0 ? double(rec.surfaceCovered) / double(truth_->size()) : 0;
  if (!observable_.empty()) {
    rec.observableCovered = coveredCount(observable_, snapshot);
    rec.coverageObservable =
        observableCount_ > 0 ? double(rec.observableCovered) / double(observableCount_) : 0;
  } else {
    rec.observableCovered = rec.surfaceCovered;
    rec.coverageObservable = rec.coverageAll;
  }
  if (registering) {
    const auto tQuality = Clock::now();
    const ModelQuality quality = modelQuality(*truth_, snapshot);
    rec.registration.surfaceOccupied = quality.surfaceOccupied;
    rec.registration.occupiedOffSurface = quality.occupiedOffSurface;
    rec.registration.occupiedFarFromSurface = quality.occupiedFarFromSurface;
    registrationSeconds += secondsSince(tQuality);
  }
  rec.seconds.registration = registrationSeconds;

  state_.nextView = v + 1;
  auto finish = [&](StopReason reason) {
    state_.finished = true;
    state_.stopReason = reason;
    rec.stopReason = reason;
    rec.seconds.total = secondsSince(tView);
  };
  if (options_.stopAtCoverageTarget && rec.coverageObservable >= options_.coverageTarget) {
    rec.seconds.snapshot = secondsSince(t0);
    finish(StopReason::CoverageTarget);
    return rec;
  }
  if (v + 1 >= options_.maxViews) {
    rec.seconds.snapshot = secondsSince(t0);
    finish(StopReason::MaxViews);
    return rec;
  }

  // Posture for a desired pose: on success the next view's state; the attempt is recorded.
  auto attemptPosture = [&](PostureAttempt a, int attempt) {
    report("posture", attempt);
    const auto tp = Clock::now();
    const PostureResult pr = posture_->solve(a.desired);
    const double postureSeconds = secondsSince(tp);
    rec.seconds.posture += postureSeconds;
    a.status = pr.success ? PostureStatus::Reached : PostureStatus::Failed;
    a.reason = pr.reason;
    a.postureIterations = pr.iterations;
    a.postureSeconds = postureSeconds;
    a.achieved = pr.achievedCamera;
    a.positionError = (pr.achievedCamera.position() - a.desired.position()).norm();
    rec.attempts.push_back(a);
    if (pr.success) {
      state_.nextDesired = a.desired;
      state_.nextPose = pr.achievedCamera.wrapped();
      state_.nextQ = pr.q;
      state_.nextPredicted = a.expectedUnknownVoxels;
    }
    return pr.success;
  };

  if (options_.planner != "nbv") {  // a baseline (modeling/view_planner.h)
    posture_->setDistanceField(std::make_shared<const DistanceField>(snapshot));
    rec.seconds.snapshot = secondsSince(t0);
    report("nbv");
    t0 = Clock::now();
    const BaselineContext context{scene_,
                                  *sensor_,
                                  nbv_,
                                  snapshot,
                                  observable_,
                                  v,
                                  viewSeed(options_.seed, v, 3),
                                  options_.ringViews,
                                  options_.oracleCandidates,
                                  options_.maxPostureAttempts};
    const std::vector<BaselineProposal> proposals = baselineProposals(options_.planner, context);
    rec.seconds.nbv = secondsSince(t0);
    for (std::size_t i = 0; i < proposals.size(); ++i) {
      PostureAttempt a;
      a.desired = proposals[i].pose;
      a.expectedUnknownVoxels = proposals[i].score;  // the oracle's newly covered voxels, or −1
      a.expectedUnknown = double(proposals[i].score);
      a.nbvSeconds = i == 0 ? rec.seconds.nbv : 0.0;
      a.nbvStopReason = options_.planner;
      if (attemptPosture(a, int(i))) {
        state_.nextPredictedAtAchieved = -1;
        rec.seconds.total = secondsSince(tView);
        return rec;
      }
    }
    finish(StopReason::PostureFailed);
    return rec;
  }

  NbvParameters params = nbv_;
  params.seed = viewSeed(options_.seed, v, 2);
  NbvPlanner planner(snapshot, state_.landmarks, params, options_.backend, camera_.intrinsics,
                     renderOptions(), state_.forbidden, starts_);
  backendUsed_ = planner.backendUsed();
  backendFallback_ = planner.backendFallback();
  posture_->setDistanceField(planner.distanceField());
  // Coarse-to-fine (opt-in: coarse_render_factor > 1; nbv/coarse_to_fine.h): the search runs on
  // a planner rendering factor× smaller, its best starts are recounted on `planner`.
  std::unique_ptr<NbvPlanner> coarse;
  if (options_.coarseRenderFactor > 1) {
    const RenderOptions full = renderOptions();
    const RenderOptions small = coarseRender(full, camera_.intrinsics, options_.coarseRenderFactor);
    coarse = std::make_unique<NbvPlanner>(
        snapshot,
        landmarksForRender(state_.landmarks, full.renderIntrinsics(camera_.intrinsics),
                           small.renderIntrinsics(camera_.intrinsics)),
        params, backendUsed_, camera_.intrinsics, small, state_.forbidden, starts_);
  }
  NbvPlanner& searched = coarse ? *coarse : planner;
  rec.seconds.snapshot = secondsSince(t0);

  for (int attempt = 0; attempt < options_.maxPostureAttempts; ++attempt) {
    report("nbv", attempt);
    t0 = Clock::now();
    const SearchProgressCallback progress = [&](const SearchProgress& p) {
      report("nbv", attempt, &p);
    };
    // From where the robot is in its map (the achieved pose unless registration moved it).
    NbvSearchResult nbvResult = executor_
                                    ? planWithExecutor(searched, *executor_, mapPose, progress)
                                    : searched.plan(mapPose, progress);
    if (coarse)
      nbvResult = refineAtFullResolution(planner, std::move(nbvResult),
                                         planner.parametersAt(mapPose), options_.refineCandidates);
    const double nbvSeconds = secondsSince(t0);
    rec.seconds.nbv += nbvSeconds;

    PostureAttempt a;
    a.desired = nbvResult.best;
    a.expectedUnknown = nbvResult.breakdown.unknown;
    a.expectedUnknownVoxels = nbvResult.breakdown.unknownVoxels;
    a.fE = nbvResult.breakdown.fE;
    a.nbvEvaluations = nbvResult.evaluations;
    a.nbvSeconds = nbvSeconds;
    a.nbvStopReason = nbvResult.stopReason;
    rec.nbvEvaluations += nbvResult.evaluations;

    const double gainFloor =
        std::max(options_.minExpectedGain, options_.minGainFraction * double(rec.occupiedVoxels));
    if (double(nbvResult.breakdown.unknownVoxels) < gainFloor) {
      a.status = PostureStatus::NotAttempted;  // searched, but no posture tried
      a.reason = double(nbvResult.breakdown.unknownVoxels) < options_.minExpectedGain
                     ? "not attempted (expected gain below min_expected_gain)"
                     : "not attempted (expected gain below min_gain_fraction of the occupied "
                       "voxels)";
      rec.attempts.push_back(a);
      finish(StopReason::LowGain);
      return rec;
    }
    if (attemptPosture(a, attempt)) {
      state_.nextPredictedAtAchieved = planner.counter().count(state_.nextPose).unknownVoxels;
      rec.seconds.total = secondsSince(tView);
      return rec;
    }
    state_.forbidden.push_back(nbvResult.best);
    planner.addForbidden(nbvResult.best);
    if (coarse) coarse->addForbidden(nbvResult.best);
  }
  finish(StopReason::PostureFailed);
  return rec;
}

void ModelingSession::setStartExecutor(std::shared_ptr<StartExecutor> executor) {
  const UseGuard::Exclusive busy(use_);
  executor_ = std::move(executor);
}

StereoFeatures ModelingSession::viewFeatures(const CameraPose& truePose) const {
  // The GL backend of the visibility counter when modeling.backend names one, else the default
  // (HNBV_GL, or the first that starts): the feature path needs GL even with backend "raycast".
  SurfaceTexture texture;
  texture.seed = std::uint64_t(registration_.textureSeed);
  texture.cell = registration_.textureCell;
  // One renderer (one GL context) per view, as the visibility counter: no context outlives the
  // step, so that step() may run on any thread (an EGL context is bound to its thread).
  std::unique_ptr<TexturedStereoRenderer> renderer;
  try {
    const GLBackend backend = options_.backend == "osmesa" || options_.backend == "egl"
                                  ? parseGLBackend(options_.backend)
                                  : defaultGLBackend();
    renderer =
        std::make_unique<TexturedStereoRenderer>(scene_, camera_.intrinsics, texture, backend);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        concat("registration.landmarks = 'features' renders the stereo "
               "pair with GL, which did not start: ",
               e.what()));
  }
  StereoFeatureOptions fo;
  fo.detector = registration_.featureDetector;
  fo.maxFeatures = registration_.maxFeatures;
  fo.epipolarTolerance = registration_.epipolarTolerance;
  fo.matchRatio = registration_.matchRatio;
  return detectStereoFeatures(renderer->renderStereo(truePose, camera_.baseline), camera_, fo);
}

RenderOptions ModelingSession::renderOptions() const {
  RenderOptions render;
  render.width = options_.renderWidth;
  render.height = options_.renderHeight;
  // None: the camera's max range, nearer for an object too big to frame (framingFarPlane);
  // inf: no limit (RenderOptions' None).
  const double far = options_.renderFarPlane.value_or(framingFarPlane(scene_, camera_, nbv_));
  if (std::isfinite(far)) render.farPlane = far;
  return render;
}

NbvParameters ModelingSession::viewParameters(const CameraPose& current, int view) const {
  NbvParameters params = nbv_;
  params.seed = viewSeed(options_.seed, view, 2);
  return withWorldStarts(params, current, starts_);
}

std::vector<ViewRecord> ModelingSession::run(const ModelingCallback& callback) {
  std::vector<ViewRecord> out;
  while (!finished()) out.push_back(step(callback));
  return out;
}

}  // namespace hnbv
