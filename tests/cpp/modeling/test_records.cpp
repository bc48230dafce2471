// The typed record values (modeling/records.h): one text per value, parsed back, errors named.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "humanoid_nbv/modeling/records.h"

using namespace hnbv;

TEST(Records, StopReasonsAndPostureStatusesRoundTripThroughTheirText) {
  std::set<std::string> seen;
  for (const std::string& name : stopReasonNames()) {
    EXPECT_TRUE(seen.insert(name).second) << name;
    EXPECT_FALSE(name.empty());
    EXPECT_EQ(toString(parseStopReason(name)), name);
  }
  EXPECT_EQ(stopReasonNames().size(), 4u);
  EXPECT_EQ(parseStopReason(""), StopReason::None);
  EXPECT_STREQ(toString(StopReason::CoverageTarget), "coverage_target");
  for (const std::string& name : postureStatusNames())
    EXPECT_EQ(toString(parsePostureStatus(name)), name);
  EXPECT_STREQ(toString(PostureStatus::NotAttempted), "not_attempted");
  try {
    parseStopReason("tired");
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'low_gain'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parsePostureStatus("reached "), std::invalid_argument);
}
