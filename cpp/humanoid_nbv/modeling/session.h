#pragma once
// The modeling loop of the paper's §III-B (docs/design.md §6): a humanoid builds the occupancy grid
// of an unknown object view after view.
//
// One view (ModelingSession::step()), v = 0, 1, ...:
//   sense      disparity map of the scene from the ACHIEVED camera pose of view v (exact ray
//              cast, stereo quantisation), back-projected to a point cloud;
//   carve      space carving of the grid with that cloud;
//   landmarks  `landmarksPerView` known voxels of this view become landmarks;
//   (stop)     the view budget (or, opt-in, the coverage target of the observable surface
//              voxels: it reads the ground truth);
//   snapshot   planning snapshot, its distance field (K_d, posture collisions) and the
//              visibility counter bound to it;
//   nbv        the multi-start NEWUOA search of f_e (eq. 13) from the current camera pose;
//   (stop)     the robot's own rule, on its map only: the expected gain N_uv of the best pose
//              below `minExpectedGain` or below `minGainFraction` × the occupied voxels;
//   posture    the whole-body posture generator for the desired pose (the scene's obstacle boxes
//              and the grid's non-free distance field); on failure the desired pose joins the
//              forbidden list (eq. 12) and nbv + posture run again, at most
//              `maxPostureAttempts` times (every attempt is recorded with its reason);
//   the achieved camera pose (forward kinematics of the solved q, not the desired pose) is the
//   pose of view v + 1.
//
// Determinism. Every random draw takes a seed derived from ModelingOptions::seed, the view index
// and the stage (viewSeed()), so a session restored from a checkpoint (restore()) makes the same
// draws as an uninterrupted one. The posture generator's wall-clock limit is the only
// time-dependent part of the loop: keep PostureOptions::timeLimit well above a typical solve
// (the CLI uses 10 s; maxIterations bounds the solve) so that it never fires.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "humanoid_nbv/core/options.h"
#include "humanoid_nbv/core/pose.h"
#include "humanoid_nbv/core/use_guard.h"
#include "humanoid_nbv/grid/ground_truth.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/observable_surface.h"
#include "humanoid_nbv/grid/occupancy_grid.h"
#include "humanoid_nbv/modeling/records.h"
#include "humanoid_nbv/nbv/parallel_starts.h"
#include "humanoid_nbv/nbv/parameters.h"
#include "humanoid_nbv/nbv/search.h"
#include "humanoid_nbv/nbv/start_patterns.h"
#include "humanoid_nbv/posture/posture_generator.h"
#include "humanoid_nbv/registration/registration_options.h"
#include "humanoid_nbv/registration/view_registration.h"
#include "humanoid_nbv/render/visibility_counter.h"
#include "humanoid_nbv/robot/robot_model.h"
#include "humanoid_nbv/scene/scene.h"
#include "humanoid_nbv/sensor/stereo.h"

namespace hnbv {

/// Settings of the modeling loop. Defaults are the CLI's (`humanoid-nbv model`), tuned on the
/// built-in scenes; what is specific to the house (objects the camera can enter) is in the
/// house preset (python/humanoid_nbv/data/presets/house.toml). Field docs, units and ranges:
/// table() below and docs/configuration.md.
struct ModelingOptions {
  double resolution = 0.1;  ///< grid voxel size, m
  double roiMargin = 0.5;   ///< ROI = object bounds grown by this on every side (z from 0), m
  int landmarksPerView = 10;
  double landmarkMinPixelsFraction = 0.5;  ///< pmin fraction (LandmarkRequest)
  /// View budget (views sensed), ≥ 1: keeps the house run under 3 minutes on 2 cores.
  int maxViews = 120;
  /// The coverage target: a fraction of the OBSERVABLE surface voxels (in (0, 1]; when no
  /// observable mask is set, of all surface voxels). An evaluation (the run log's views to
  /// the target); a stop only with stopAtCoverageTarget, since it reads the ground truth.
  double coverageTarget = 0.9;
  /// Stop once coverageTarget is reached: an experiment's stop (it reads the ground truth,
  /// which a robot does not have); off by default, when the run stops on the robot's own map.
  bool stopAtCoverageTarget = false;
  /// The robot's own stop (its map only), "low_gain": the best pose's expected N_uv (unknown
  /// voxels visible) is below minExpectedGain, or below minGainFraction × the map's occupied
  /// voxels (the next view would grow the model by less than that fraction).
  double minExpectedGain = 5.0;
  double minGainFraction = 0.005;
  /// A view that revealed fewer than minExpectedGain unknown voxels makes its desired pose a
  /// forbidden pose (eq. 12), as a posture failure does: the search does not go back to a pose
  /// whose predicted N_uv the sensor does not realise (unknown voxels that the view's own
  /// carving leaves unknown: in a shadow, at the image's edge), which it would otherwise pick
  /// again and again from its own map.
  bool forbidEmptyViews = true;
  int maxPostureAttempts = 8;  ///< NBV + posture attempts per view, ≥ 1
  /// Visibility backend: "gl", "osmesa", "egl", "raycast" (render/visibility_counter.h) or
  /// "auto": "gl", and "raycast" when no GL context starts.
  std::string backend = "auto";
  int renderWidth = 160;  ///< visibility render size, pixels
  int renderHeight = 120;
  /// Far clipping distance of the visibility render, m: nullopt (default) = the stereo
  /// camera's maxRange, so that N_uv counts only unknown voxels that the sensor can measure
  /// (without it the search backs away: farther poses see more of the object, but the sensor
  /// sees nothing beyond maxRange) — nearer for an object too big to frame within 0.6 ×
  /// maxRange (the sculpture: 8.46 m), where it stops at the object's far side seen from the
  /// framing ring (view_planner.h framingFarPlane); +inf = no limit.
  std::optional<double> renderFarPlane;
  /// Extra NBV starts on a ring around the object (not in the paper, whose starts all lie
  /// around the current pose: §III-B notes that a local pattern leaves the robot in a local
  /// minimum on a big object; the paper's local starts alone leave the robot on one side of the
  /// house): `ringStarts` poses evenly in azimuth on a horizontal circle of radius `ringRadius`
  /// (m; nullopt = half the object's larger footprint side plus half the camera's maxRange)
  /// around the object's centre, at the current camera height, looking at the centre's
  /// vertical axis (pitch 0, roll 0). Added to NbvParameters::startOffsets each view.
  int ringStarts = 8;
  std::optional<double> ringRadius;
  /// Extra NBV starts at the object's centre (xy of its bounds, current camera height, pitch
  /// and roll 0), `centreStarts` yaws evenly from 0: for objects the camera can enter. On the
  /// house the inner ring replaces them (they no longer won and only cost time).
  int centreStarts = 0;
  /// Extra NBV starts at the baselines' candidate views (view_planner.h ring2Poses): the first
  /// `framingStarts` poses of the ring2 sequence — `ringViews` azimuths on the ring that frames
  /// the object, camera at z_min aimed at a quarter of its height or at z_max aimed at three
  /// quarters, alternating — with their height and pitch, so that NEWUOA refines the best of the
  /// views a fixed plan would take (not in the paper; §II-E allows any sampling of starts).
  int framingStarts = 8;
  /// Extra NBV starts inside the object's footprint, for objects the camera can enter (the
  /// house preset: 8): `innerRingStarts` poses evenly in azimuth on an ellipse around the
  /// object's centre whose half-axes are `innerRingScale` × the footprint's half sides (x, y),
  /// at the current camera height, looking at the centre (pitch and roll 0). Close to the walls
  /// and looking across the inside, they reach what the centre starts miss: the far side's
  /// walls and the ceiling, which the camera's pitch range only shows from a few metres away.
  int innerRingStarts = 0;
  double innerRingScale = 0.7;
  /// Lower the NBV's z_max (eq. 1) to the highest camera height at which the robot reaches
  /// every pitch of 5 spread over [pitch_min, pitch_max] in free space
  /// (PostureGenerator::reachableCameraHeight; about a second at session start): a box of
  /// heights × pitches beyond the robot's reach makes the search pick poses that the posture
  /// generator can only refuse (the shipped robot: z_max 1.6 → about 1.3 m).
  bool fitCameraHeightToRobot = true;
  /// Carving of thin objects (OccupancyGrid::setShadowDepth, setFrustumCheck): the shadow
  /// depth behind measured points, m (0 = off, default; 1 m keeps every observable surface voxel
  /// of the thin "figure" recoverable together with the frustum test), and the frustum test
  /// (on by default since issue 13: without it the NBV's figure run loses 8 % of its observable
  /// voxels and stops on low_gain). Both keep unknown what a view saw only in part; on the house
  /// those voxels (behind walls seen through windows, at the images' edges) draw the search, so
  /// the house preset turns the frustum test off (BENCHMARKS.md "Planning quality").
  double shadowDepth = 0.0;
  bool frustumCheck = true;
  /// Planner of the next view (modeling/view_planner.h): "nbv" (the paper's NEWUOA search of
  /// f_e, default), or a baseline in the same loop: "ring", "ring2", "random", "oracle".
  std::string planner = "nbv";
  int ringViews = 8;          ///< views per ring of "ring"/"ring2" (and the oracle's ring2 poses)
  int oracleCandidates = 32;  ///< candidate views the oracle scores per view (ring2 + random)
  /// Coarse-to-fine counting (issue 20; nbv/coarse_to_fine.h), opt-in: with a factor > 1 the NBV
  /// search renders factor× smaller in each direction (landmarks' pmin_i scaled to its pixels)
  /// and its `refineCandidates` best starts are counted again at the full render size; the
  /// lowest full-size f_e is the next view. 1 (default): off.
  int coarseRenderFactor = 1;
  int refineCandidates = 3;
  /// Worker processes of each NBV search (issue 20): its starts are spread over them, each with
  /// its own GL context, and the result is the same for every count. 0 = one per core (the
  /// default); 1 = no pool, the search runs in this process. The pool is the Python package's
  /// (humanoid_nbv.pool.PlanningPool, attached by run_modeling through setStartExecutor): a
  /// session used from C++ alone runs its searches in its own process whatever this says.
  int workers = 0;
  std::uint64_t seed = 1;
  /// First camera pose. Empty: the default of defaultInitialPose().
  std::optional<CameraPose> initialPose;

  /// The field table (core/options.h); defaults are the member initialisers above.
  static const OptionTable<ModelingOptions>& table();
  /// Throws std::invalid_argument naming the bad field ("modeling.max_views must be ≥ 1, ...").
  void validate() const;
};

/// Seed of one random draw: a SplitMix64 mix of the session seed, the view index and the stage
/// (0 sensor noise, 1 landmarks, 2 NBV random sampling, 3.. free). Same inputs, same seed.
std::uint64_t viewSeed(std::uint64_t seed, int view, int stage);

/// One NBV search + posture attempt of a view.
struct PostureAttempt {
  CameraPose desired;            ///< the NBV's best pose
  double expectedUnknown = 0.0;  ///< N_uv predicted at `desired` (the criterion's count)
  std::int64_t expectedUnknownVoxels = 0;
  double fE = 0.0;  ///< f_e at `desired`
  std::int64_t nbvEvaluations = 0;
  double nbvSeconds = 0.0;
  std::string nbvStopReason;
  PostureStatus status = PostureStatus::NotAttempted;  ///< reached, failed or not attempted
  /// The posture generator's result ("converged", "infeasible", ...; PostureResult::reason), or
  /// why it was not attempted.
  std::string reason;
  bool success() const { return status == PostureStatus::Reached; }  ///< posture found
  int postureIterations = 0;
  double postureSeconds = 0.0;
  CameraPose achieved;         ///< FK of the posture (meaningful when success)
  double positionError = 0.0;  ///< |achieved − desired| position, m
};

/// Wall-clock seconds per stage of one view (not deterministic; kept apart in the log).
struct StageTimes {
  double sense = 0.0, carve = 0.0, landmarks = 0.0, snapshot = 0.0, nbv = 0.0, posture = 0.0;
  /// The registration stage (issue 17; 0 when it is off): drift, re-detection or the feature
  /// path's renders and features, RANSAC, landmark tracks and model quality.
  double registration = 0.0;
  double total = 0.0;
};

/// Everything logged about view v.
struct ViewRecord {
  int index = 0;
  CameraPose desired;   ///< the pose asked for (view 0: the initial pose)
  CameraPose achieved;  ///< the pose the camera was at when sensing (FK of q)
  Eigen::VectorXd q;    ///< the robot posture at this view (nq,)
  /// N_uv that the NBV which chose this view predicted at `desired` (-1 for view 0), and the
  /// same count at `achieved` from that planning snapshot (-1 for view 0).
  std::int64_t predictedUnknown = -1;
  std::int64_t predictedUnknownAtAchieved = -1;
  std::int64_t revealed = 0;       ///< unknown voxels this view made known (CarveStats)
  std::int64_t newlyOccupied = 0;  ///< voxels this view made occupied
  std::int64_t points = 0;         ///< object/ground/obstacle points of the cloud
  std::int64_t unknownLeft = 0;    ///< unknown voxels in the ROI after carving
  std::int64_t freeVoxels = 0, occupiedVoxels = 0;
  std::int64_t surfaceCovered = 0;     ///< surface voxels occupied
  std::int64_t observableCovered = 0;  ///< observable surface voxels occupied
  double coverageAll = 0.0;            ///< of all surface voxels
  double coverageObservable = 0.0;     ///< of the observable surface voxels
  int landmarksVisible = 0;  ///< earlier landmarks whose voxel a point of this view falls in
  int landmarksPicked = 0;
  int landmarksTotal = 0;
  std::vector<PostureAttempt> attempts;  ///< planning for the next view, in order
  std::int64_t nbvEvaluations = 0;       ///< summed over the attempts
  /// Set on the last view (records.h); None before.
  StopReason stopReason = StopReason::None;
  /// Odometry drift and registration of this view (issue 17); active only when
  /// RegistrationOptions::active() (its time: seconds.registration).
  RegistrationRecord registration;
  StageTimes seconds;
};

/// Where the loop stands between two views: enough, with the grid, to continue exactly.
struct SessionState {
  int nextView = 0;  ///< index of the next view to sense
  CameraPose nextDesired;
  CameraPose nextPose;    ///< achieved pose of the next view
  Eigen::VectorXd nextQ;  ///< its posture
  std::int64_t nextPredicted = -1;
  std::int64_t nextPredictedAtAchieved = -1;
  std::vector<Landmark> landmarks;
  std::vector<CameraPose> forbidden;
  bool finished = false;
  StopReason stopReason = StopReason::None;
  /// Odometry error, last believed pose and landmark tracks (issue 17; unused when off).
  RegistrationState registration;
};

/// Reported during step(): `stage` is "sense", "carve", "landmarks", "snapshot", "nbv",
/// "posture"; `search` is set for NBV progress (after every local run).
struct ModelingEvent {
  std::string stage;
  int view = 0;
  int attempt = 0;
  const SearchProgress* search = nullptr;
};
using ModelingCallback = std::function<void(const ModelingEvent&)>;

/// Thread model: one thread at a time. step(), run(), restore(), restoreFromFile() and
/// setObservableMask() hold its UseGuard exclusively (a second thread calling any of them, or
/// saveGrid() / gridCopy(), meanwhile gets std::logic_error); its callback may use the session
/// from the stepping thread.
class ModelingSession {
 public:
  /// Builds the grid over OccupancyGrid::regionAround(scene, roiMargin), its ground truth, the
  /// sensor and the posture generator. Throws std::invalid_argument on bad options/parameters.
  /// `registration` (issue 17): odometry drift and landmark registration, both off by default
  /// (then every view is sensed and carved at the achieved pose, as before). With drift the
  /// sensor captures from the TRUE camera pose (registration/odometry.h) and the view is carved
  /// at the believed pose — the achieved pose, FK of q in the robot's map — or, with
  /// register_views, at the pose registered to the landmarks seen before; the next NBV search
  /// starts from that pose.
  ModelingSession(const Scene& scene, const RobotModel& robot, const StereoCamera& camera,
                  const NbvParameters& nbv, const PostureOptions& posture,
                  const ModelingOptions& options, const RegistrationOptions& registration = {});
  ~ModelingSession();

  /// The default first view: the half-sitting robot (its own camera height and head pitch)
  /// standing on the object's front side (−y), facing +y, its camera on the object's centre
  /// line x at distance max(2·d_min, min(0.6·maxRange, fit)) from the object's −y face, with
  /// `fit` the distance at which the object's width fills the horizontal field of view. Returns
  /// the posture q; the camera pose is robot.cameraPose(q). A session whose camera's optical
  /// axis would miss the object's bounding box from it (or meet it beyond the stereo range)
  /// starts instead from the posture generator's solution for the same camera position
  /// (height clamped to [z_min, z_max]) looking at the centre (pitch clamped to the NBV range),
  /// when the robot reaches it in free space (as the default posture, obstacles are not
  /// considered for the first view); a default posture that breaks the generator's own
  /// constraints (residuals: soles not flat, capsules within the margin) is likewise replaced
  /// by the generator's posture for its camera pose.
  static Eigen::VectorXd defaultInitialPosture(const Scene& scene, const RobotModel& robot,
                                               const StereoCamera& camera,
                                               const NbvParameters& nbv);

  /// Senses the next view and plans the one after it (see the file comment). Throws
  /// std::logic_error when finished().
  ViewRecord step(const ModelingCallback& callback = {});
  /// step() until finished(); returns the new records.
  std::vector<ViewRecord> run(const ModelingCallback& callback = {});
  bool finished() const { return state_.finished; }
  StopReason stopReason() const { return state_.stopReason; }

  const SessionState& state() const { return state_; }
  /// Continues from a checkpoint: the grid as saved after view state.nextView − 1 (e.g. loaded
  /// from its .ot file) and the state then. Throws std::invalid_argument when the grid's lattice
  /// differs from this session's or q has the wrong size.
  void restore(const OccupancyGrid& grid, const SessionState& state);

  /// Observable mask (C-order over the grid lattice) for coverageObservable; empty: use all
  /// surface voxels. Throws std::invalid_argument on a wrong size.
  void setObservableMask(std::vector<std::uint8_t> mask);
  const std::vector<std::uint8_t>& observableMask() const { return observable_; }
  std::int64_t observableCount() const { return observableCount_; }

  const OccupancyGrid& grid() const { return grid_; }
  /// A copy of the grid, made without OctoMap's messages (its octree copy prints).
  OccupancyGrid gridCopy() const;
  /// grid().save(path) without OctoMap's progress messages on stdout/stderr.
  void saveGrid(const std::string& path) const;
  /// restore() from a grid file written by saveGrid(".ot"), loaded over this session's ROI.
  void restoreFromFile(const std::string& gridPath, const SessionState& state);
  const SurfaceGroundTruth& groundTruth() const { return *truth_; }
  const Scene& scene() const { return scene_; }
  const RobotModel& robot() const { return robot_; }
  const StereoCamera& camera() const { return camera_; }
  const NbvParameters& nbvParameters() const { return nbv_; }
  const ModelingOptions& options() const { return options_; }
  const RegistrationOptions& registrationOptions() const { return registration_; }
  const PostureGenerator& postureGenerator() const { return *posture_; }
  /// The NBV parameters of one view from `current`: nbvParameters() with the view's seed and
  /// the object-centred starts of ModelingOptions (ring, centre, inner ring: objectStarts())
  /// appended to startOffsets (as offsets in current's yaw frame), as the view's NbvPlanner.
  NbvParameters viewParameters(const CameraPose& current, int view) const;
  /// The visibility counter's render size and far plane (ModelingOptions.render_*); landmarks
  /// are picked in the same pixels (pmin_i and pv_i of eq. 7 in one unit).
  RenderOptions renderOptions() const;
  /// The feature path's stereo features of a view captured at `truePose` (issue 17): the
  /// textured stereo pair rendered there (a GL context of its own, made and freed here; the GL
  /// backend of modeling.backend when it names one, else defaultGLBackend()) and
  /// detectStereoFeatures with [registration]'s feature settings. Throws std::runtime_error
  /// when no GL context starts.
  StereoFeatures viewFeatures(const CameraPose& truePose) const;
  /// Name of the visibility backend that ran ("" before the first planning step).
  const std::string& backendUsed() const { return backendUsed_; }
  /// Why backend "auto" did not use GL, and what it used instead ("" when it did, or for any
  /// other backend): the GL→ray-cast fallback is explicit, never silent.
  const std::string& backendFallback() const { return backendFallback_; }
  /// Where the starts of each NBV search run (nbv/parallel_starts.h; e.g. the Python worker
  /// pool of ModelingOptions.workers): null (the default) runs them in this process. The
  /// result is the same either way.
  void setStartExecutor(std::shared_ptr<StartExecutor> executor);
  const std::shared_ptr<StartExecutor>& startExecutor() const { return executor_; }

 private:
  Scene scene_;
  RobotModel robot_;
  StereoCamera camera_;
  NbvParameters nbv_;
  ModelingOptions options_;
  RegistrationOptions registration_;
  OccupancyGrid grid_;
  std::unique_ptr<SurfaceGroundTruth> truth_;
  std::unique_ptr<StereoSensor> sensor_;
  std::unique_ptr<PostureGenerator> posture_;
  std::vector<std::uint8_t> observable_;
  std::int64_t observableCount_ = 0;
  SessionState state_;
  std::string backendUsed_;
  std::vector<WorldStart> starts_;  ///< the object-centred start pattern (nbv/start_patterns.h)
  std::string backendFallback_;
  std::shared_ptr<StartExecutor> executor_;  ///< null: the NBV starts run in this process
  UseGuard use_{"ModelingSession"};          // step / restore exclusive; saveGrid / gridCopy shared
};

}  // namespace hnbv
