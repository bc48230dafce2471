#pragma once
// The NBV planning problem of one view as one object (paper §II; design.md §3-4): the planning
// snapshot of the grid, its distance field (K_d, eq. 2), the visibility counter bound to the
// snapshot and the landmarks (N_uv and pv_i), the landmarks, the forbidden poses (eq. 12), the
// start pattern and the multi-start NEWUOA search of f_e (eq. 13, §II-E). Built once per view:
//   NbvPlanner planner(grid.snapshot(), landmarks, parameters, "auto", camera.intrinsics,
//                      render, forbidden, objectStarts(...));
//   NbvSearchResult r = planner.plan(currentPose);
//   // posture failed: planner.addForbidden(r.best); r = planner.plan(currentPose);
// Landmarks' pmin_i (eq. 7) must be in the pixels the counter renders: pick them with
// renderIntrinsics(sensor, render) (pickLandmarks, grid/landmark_picking.h).
//
// Thread model: not thread-safe (the counter may hold a GL context bound to the constructing
// thread's use); use one planner per thread, or per process for GL backends.
#include <memory>
#include <string>
#include <vector>

#include "humanoid_nbv/grid/distance_field.h"
#include "humanoid_nbv/grid/landmark.h"
#include "humanoid_nbv/grid/snapshot.h"
#include "humanoid_nbv/nbv/evaluation.h"
#include "humanoid_nbv/nbv/parameters.h"
#include "humanoid_nbv/nbv/search.h"
#include "humanoid_nbv/nbv/start_patterns.h"
#include "humanoid_nbv/render/visibility_counter.h"

namespace hnbv {

/// A visibility counter of `backend` (makeVisibilityCounter's names, or "auto": "gl", and
/// "raycast" when no GL context starts); for a gain-metric `criterion` (gainMetricOf), wrapped
/// in an InformationGainCounter with the metric's fast engine.
std::unique_ptr<VisibilityCounter> makePlanningCounter(
    const std::string& backend, const GridSnapshot& snapshot,
    const std::vector<Landmark>& landmarks, const CameraIntrinsics& sensorIntrinsics,
    const RenderOptions& render, NbvCriterion criterion = NbvCriterion::UnknownVoxels,
    std::string* fallback = nullptr);

/// `parameters` with the offsets of `starts` (startOffsetsTo(current, starts)) appended to its
/// startOffsets: the parameters of a search from `current`.
NbvParameters withWorldStarts(NbvParameters parameters, const CameraPose& current,
                              const std::vector<WorldStart>& starts);

class NbvPlanner {
 public:
  /// Builds the distance field and the counter (`backend` as makePlanningCounter; the sensor's
  /// intrinsics rescaled by `render`). Throws std::invalid_argument on invalid parameters,
  /// render options or landmarks (EvaluationFunction), std::runtime_error when the backend
  /// cannot start.
  NbvPlanner(GridSnapshot snapshot, std::vector<Landmark> landmarks, NbvParameters parameters,
             std::string backend, CameraIntrinsics sensorIntrinsics, RenderOptions render = {},
             std::vector<CameraPose> forbidden = {}, std::vector<WorldStart> starts = {});
  ~NbvPlanner();
  NbvPlanner(const NbvPlanner&) = delete;
  NbvPlanner& operator=(const NbvPlanner&) = delete;

  /// The intrinsics the counter renders with (`render` applied to the sensor's): the pixels of
  /// pv_i, so pick the landmarks' pmin_i in them.
  static CameraIntrinsics renderIntrinsics(const CameraIntrinsics& sensor,
                                           const RenderOptions& render);

  /// The multi-start search from `current` (searchNextBestView with parametersAt(current)).
  NbvSearchResult plan(const CameraPose& current, const SearchProgressCallback& progress = {});
  /// The parameters of a search from `current`: parameters() with the world starts' offsets.
  NbvParameters parametersAt(const CameraPose& current) const;
  /// Every term of f_e at `pose`.
  TermBreakdown evaluate(const CameraPose& pose) { return f_->evaluate(pose); }
  /// A pose the posture generator could not reach (eq. 12): later plans avoid it.
  void addForbidden(const CameraPose& pose);

  const GridSnapshot& snapshot() const { return snapshot_; }
  const std::shared_ptr<const DistanceField>& distanceField() const { return field_; }
  VisibilityCounter& counter() { return *counter_; }
  EvaluationFunction& evaluationFunction() { return *f_; }
  const std::vector<Landmark>& landmarks() const { return f_->landmarks(); }
  const std::vector<CameraPose>& forbidden() const { return f_->forbidden(); }
  const NbvParameters& parameters() const { return parameters_; }
  const std::string& backend() const { return backend_; }
  /// Name of the visibility backend that runs ("osmesa", "egl", "raycast", ...; for a gain
  /// criterion the inner backend of the InformationGainCounter).
  const std::string& backendUsed() const { return backendUsed_; }
  /// Why "auto" fell back to the ray cast ("" when it did not).
  const std::string& backendFallback() const { return backendFallback_; }
  const CameraIntrinsics& sensorIntrinsics() const { return sensorIntrinsics_; }
  const RenderOptions& renderOptions() const { return render_; }
  const std::vector<WorldStart>& worldStarts() const { return starts_; }

 private:
  GridSnapshot snapshot_;
  NbvParameters parameters_;
  std::string backend_;
  CameraIntrinsics sensorIntrinsics_;
  RenderOptions render_;
  std::vector<WorldStart> starts_;
  std::string backendUsed_;
  std::string backendFallback_;
  std::shared_ptr<const DistanceField> field_;
  std::unique_ptr<VisibilityCounter> counter_;
  std::unique_ptr<EvaluationFunction> f_;
};

}  // namespace hnbv
