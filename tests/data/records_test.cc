// The records' Validate() rules and the store's wall-clock timestamp format.
#include "data/records.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <regex>
#include <string>

#include "data/timestamp.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::HasSubstr;

template <typename Record>
void ExpectInvalid(const Record& record, const std::string& fragment) {
  auto valid = record.Validate();
  ASSERT_FALSE(valid.has_value()) << fragment;
  EXPECT_EQ(valid.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(valid.error().message, HasSubstr(fragment));
}

TEST(Records, MissionKinds) {
  MissionRecord mission;
  for (const char* kind : {"demo", "chat", "simulate", "record", "import"}) {
    mission.kind = kind;
    EXPECT_TRUE(mission.Validate().has_value()) << kind;
  }
  mission.kind = "";
  ExpectInvalid(mission, "mission kind ''");
}

TEST(Records, GoalRules) {
  GoalRecord goal;
  goal.goal = "dance";
  EXPECT_TRUE(goal.Validate().has_value());
  goal.status = "done";
  ExpectInvalid(goal, "status 'done'");
  goal.status = "satisfied";
  goal.ended_s = std::nan("");
  ExpectInvalid(goal, "ended_s");
  goal.ended_s.reset();
  goal.goal = "";
  ExpectInvalid(goal, "goal text is empty");
}

TEST(Records, NodeRules) {
  NodeRecord node;
  node.kind = "action";
  node.signature = "raise(arms)";
  node.arguments = R"({"part": "arms"})";
  EXPECT_TRUE(node.Validate().has_value());
  node.arguments = "{not json";
  ExpectInvalid(node, "JSON object");
  node.arguments = "";
  node.kind = "step";
  ExpectInvalid(node, "kind 'step'");
  node.kind = "condition";
  node.status = "done";
  ExpectInvalid(node, "status 'done'");
  node.status = "checking-preconditions";
  node.duration_s = -0.5;
  ExpectInvalid(node, "must not be negative");
  node.duration_s = 0.0;
  EXPECT_TRUE(node.Validate().has_value());
}

TEST(Records, PredictionRules) {
  PredictionRecord prediction;
  prediction.signature = "dance";
  prediction.mean = 0.5;
  EXPECT_TRUE(prediction.Validate().has_value());
  prediction.upper = 1.2;
  ExpectInvalid(prediction, "upper 1.2 is not a probability");
  prediction.upper = 0.9;
  prediction.level = 1.0;
  ExpectInvalid(prediction, "level 1");
  prediction.level = 0.9;
  prediction.sd = std::nan("");
  ExpectInvalid(prediction, "sd must be finite");
  prediction.sd = 0.1;
  prediction.n = -1;
  ExpectInvalid(prediction, "n must not be negative");
  prediction.n = 3;
  prediction.model_state = "{\"prior\":";
  ExpectInvalid(prediction, "model_state is not JSON");
  prediction.model_state = R"({"prior": {"alpha": 1, "beta": 1}})";
  EXPECT_TRUE(prediction.Validate().has_value());
}

TEST(Records, SnapshotRules) {
  ModelSnapshotRow row;
  row.signature = "raise(arms)";
  row.phase = "after";
  EXPECT_TRUE(row.Validate().has_value());
  row.phase = "later";
  ExpectInvalid(row, "phase 'later'");
  row.phase = "before";
  row.alpha = -2;
  ExpectInvalid(row, "alpha");
}

TEST(Records, ExecutionUsesObservationValidate) {
  ExecutionRecord execution(testing_support::Obs("raise(arms)", Outcome::kSuccess, -1.0));
  ExpectInvalid(execution, "raise(arms)");
}

TEST(Timestamp, FormatsUtcWithMilliseconds) {
  using namespace std::chrono;
  const sys_time<milliseconds> time = sys_days{year{2026} / December / 12} + hours{10} +
                                      minutes{7} + seconds{55} + milliseconds{123};
  EXPECT_EQ(FormatUtcTimestamp(time), "2026-12-12T10:07:55.123Z");
  EXPECT_EQ(FormatUtcTimestamp(system_clock::time_point{}), "1970-01-01T00:00:00.000Z");
  EXPECT_EQ(FormatUtcTimestamp(time + microseconds{999}), "2026-12-12T10:07:55.123Z");
}

TEST(Timestamp, NowLooksLikeATimestamp) {
  const std::string now = NowUtcTimestamp();
  EXPECT_TRUE(
      std::regex_match(now, std::regex(R"(20\d\d-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)")))
      << now;
}

}  // namespace
}  // namespace selfassess
