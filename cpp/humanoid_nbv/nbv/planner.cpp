#include "humanoid_nbv/nbv/planner.h"

#include <future>
#include <stdexcept>

#include "humanoid_nbv/core/check.h"
#include "humanoid_nbv/render/information_gain.h"

namespace hnbv {

std::unique_ptr<VisibilityCounter> makePlanningCounter(
    const std::string& backend, const GridSnapshot& snapshot,
    const std::vector<Landmark>& landmarks, const CameraIntrinsics& intrinsics,
    const RenderOptions& render, NbvCriterion criterion, std::string* fallback) {
  // A gain-metric criterion: the metric's fast engine around the visibility backend.
  const GainMetric metric = gainMetricOf(criterion);
  if (metric != GainMetric::None)
    return std::make_unique<InformationGainCounter>(
        makePlanningCounter(backend, snapshot, landmarks, intrinsics, render,
                            NbvCriterion::UnknownVoxels, fallback),
        std::make_unique<FastGainEngine>(snapshot, intrinsics, render), metric);
  if (backend == "auto") {
    try {
      return makeVisibilityCounter("gl", snapshot, landmarks, intrinsics, render);
    } catch (const std::runtime_error& error) {
      // Explicit, not silent: the reason is kept (NbvPlanner::backendFallback(), the run log's
      // "backend_fallback", a warning through Python logging).
      auto counter = makeVisibilityCounter("raycast", snapshot, landmarks, intrinsics, render);
      if (fallback)
        *fallback = concat("backend 'auto': no GL context started (", error.what(),
                           "); using the exact CPU ray cast '", counter->backendName(),
                           "' instead (slower, same counts)");
      return counter;
    }
  }
  return makeVisibilityCounter(backend, snapshot, landmarks, intrinsics, render);
}

NbvParameters withWorldStarts(NbvParameters parameters, const CameraPose& current,
                              const std::vector<WorldStart>& starts) {
  for (const Vector6d& offset : startOffsetsTo(current, starts))
    parameters.startOffsets.push_back(offset);
  return parameters;
}

NbvPlanner::NbvPlanner(GridSnapshot snapshot, std::vector<Landmark> landmarks,
                       NbvParameters parameters, std::string backend,
                       CameraIntrinsics sensorIntrinsics, RenderOptions render,
                       std::vector<CameraPose> forbidden, std::vector<WorldStart> starts)
    : snapshot_(std::move(snapshot)),
      parameters_(std::move(parameters)),
      backend_(std::move(backend)),
      sensorIntrinsics_(sensorIntrinsics),
      render_(render),
      starts_(std::move(starts)) {
  parameters_.validate();
  render_.validate();
  sensorIntrinsics_.validate();
  // The distance field on a second thread while this one builds the counter (face mesh, GL
  // upload): both only read the snapshot, and a planner is built for every view on the
  // critical path of the modeling loop (issue 20). Its exceptions come out of get().
  std::future<std::shared_ptr<const DistanceField>> field = std::async(
      std::launch::async, [this] { return std::make_shared<const DistanceField>(snapshot_); });
  try {
    counter_ = makePlanningCounter(backend_, snapshot_, landmarks, sensorIntrinsics_, render_,
                                   parameters_.criterion, &backendFallback_);
  } catch (...) {
    field.wait();  // it reads snapshot_: done before the members go
    throw;
  }
  field_ = field.get();
  const std::string name = counter_->backendName();  // "<inner>+<metric>/<engine>" when wrapped
  backendUsed_ = name.substr(0, name.find('+'));
  f_ = std::make_unique<EvaluationFunction>(*counter_, *field_, std::move(landmarks),
                                            std::move(forbidden), parameters_);
}

NbvPlanner::~NbvPlanner() = default;

CameraIntrinsics NbvPlanner::renderIntrinsics(const CameraIntrinsics& sensor,
                                              const RenderOptions& render) {
  return render.renderIntrinsics(sensor);
}

NbvParameters NbvPlanner::parametersAt(const CameraPose& current) const {
  return withWorldStarts(parameters_, current, starts_);
}

NbvSearchResult NbvPlanner::plan(const CameraPose& current,
                                 const SearchProgressCallback& progress) {
  return searchNextBestView(*f_, current, parametersAt(current), progress);
}

void NbvPlanner::addForbidden(const CameraPose& pose) { f_->addForbidden(pose); }

}  // namespace hnbv
