#pragma once
// The typed values of the modeling loop's records (ViewRecord, PostureAttempt, SessionState in
// session.h): why a run stopped and what became of one posture attempt. Their text is defined
// here once — the strings of run_log.json and its schema (docs/run_log.schema.json, checked
// against these names by the tests), and of the Python enums' str().
#include <string>
#include <vector>

namespace hnbv {

/// Why the modeling loop stopped (set on the last view; None while it runs).
enum class StopReason {
  None,            ///< "" (not stopped; null in run_log.json)
  CoverageTarget,  ///< "coverage_target": coverage_target of the observable surface reached
  MaxViews,        ///< "max_views": the view budget is spent
  LowGain,         ///< "low_gain": the best pose's expected N_uv is below min_expected_gain
  PostureFailed,   ///< "posture_failed": every attempt's posture failed
};

/// What became of the posture of one NBV attempt.
enum class PostureStatus {
  Reached,       ///< "reached": the posture generator reached the desired pose
  Failed,        ///< "failed": it did not (PostureAttempt::reason says why); pose forbidden
  NotAttempted,  ///< "not_attempted": the gain test stopped the loop before the posture
};

const char* toString(StopReason reason);
const char* toString(PostureStatus status);
/// The inverse of toString ("" → StopReason::None); another text → std::invalid_argument
/// naming the valid ones.
StopReason parseStopReason(const std::string& text);
PostureStatus parsePostureStatus(const std::string& text);
/// Every value's text, in declaration order (StopReason: without None's "").
std::vector<std::string> stopReasonNames();
std::vector<std::string> postureStatusNames();

}  // namespace hnbv
