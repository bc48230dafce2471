#include "humanoid_nbv/modeling/records.h"

#include <stdexcept>

#include "humanoid_nbv/core/check.h"

namespace hnbv {

namespace {

constexpr StopReason kStopReasons[] = {StopReason::CoverageTarget, StopReason::LowGain,
                                       StopReason::MaxViews, StopReason::PostureFailed};
constexpr PostureStatus kPostureStatuses[] = {PostureStatus::Reached, PostureStatus::Failed,
                                              PostureStatus::NotAttempted};

template <class E, std::size_t N>
E parse(const std::string& text, const E (&values)[N], const char* what) {
  std::string names;
  for (E v : values) {
    if (text == toString(v)) return v;
    names += (names.empty() ? "'" : ", '") + std::string(toString(v)) + "'";
  }
  throw std::invalid_argument(concat("unknown ", what, " '", text, "' (valid: ", names, ")"));
}

}  // namespace

const char* toString(StopReason reason) {
  switch (reason) {
    case StopReason::None:
      return "";
    case StopReason::CoverageTarget:
      return "coverage_target";
    case StopReason::MaxViews:
      return "max_views";
    case StopReason::LowGain:
      return "low_gain";
    case StopReason::PostureFailed:
      return "posture_failed";
  }
  return "";
}

const char* toString(PostureStatus status) {
  switch (status) {
    case PostureStatus::Reached:
      return "reached";
    case PostureStatus::Failed:
      return "failed";
    case PostureStatus::NotAttempted:
      return "not_attempted";
  }
  return "";
}

StopReason parseStopReason(const std::string& text) {
  if (text.empty()) return StopReason::None;
  return parse(text, kStopReasons, "stop reason");
}

PostureStatus parsePostureStatus(const std::string& text) {
  return parse(text, kPostureStatuses, "posture status");
}

std::vector<std::string> stopReasonNames() {
  std::vector<std::string> out;
  for (StopReason r : kStopReasons) out.emplace_back(toString(r));
  return out;
}

std::vector<std::string> postureStatusNames() {
  std::vector<std::string> out;
  for (PostureStatus s : kPostureStatuses) out.emplace_back(toString(s));
  return out;
}

}  // namespace hnbv
