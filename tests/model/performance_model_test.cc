#include "model/performance_model.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace selfassess {
namespace {

using ::testing::HasSubstr;

Observation Obs(const char* signature, std::vector<std::string> context, Outcome outcome,
                std::optional<double> duration_s) {
  return Observation{*Signature::Parse(signature), *Context::Parse(context), outcome,
                     duration_s};
}

TEST(PerformanceModel, AggregatesEveryLevel) {
  PerformanceModel model;
  ASSERT_TRUE(model.Record(Obs("raise(arms)", {"floor=carpet"}, Outcome::kSuccess, 1.0)));
  ASSERT_TRUE(model.Record(Obs("raise(arms)", {"floor=tile"}, Outcome::kFailure, 2.0)));
  ASSERT_TRUE(model.Record(Obs("raise(head)", {"floor=carpet"}, Outcome::kSuccess, 1.5)));
  EXPECT_EQ(model.size(), 3u);

  const SignatureCells* arms = model.Find(*Signature::Parse("raise(arms)"));
  ASSERT_NE(arms, nullptr);
  EXPECT_EQ(arms->total.successes, 1.0);
  EXPECT_EQ(arms->total.failures, 1.0);
  EXPECT_EQ(arms->by_context.size(), 2u);

  Feature carpet{"floor", FeatureValue::Categorical("carpet")};
  const CellStats* carpet_cell = model.FindFeatureCell(*Signature::Parse("raise(arms)"), carpet);
  ASSERT_NE(carpet_cell, nullptr);
  EXPECT_EQ(carpet_cell->successes, 1.0);
  EXPECT_EQ(carpet_cell->failures, 0.0);

  const CellStats* action = model.FindAction("raise");
  ASSERT_NE(action, nullptr);
  EXPECT_EQ(action->successes, 2.0);
  EXPECT_EQ(action->failures, 1.0);
  EXPECT_EQ(model.SignaturesOf("raise").size(), 2u);
  EXPECT_EQ(model.FindAction("look"), nullptr);
}

TEST(PerformanceModel, TimeoutsFailAndAreCensoredCancellationsOnlyCensored) {
  PerformanceModel model;
  ASSERT_TRUE(model.Record(Obs("grasp(cup)", {}, Outcome::kTimeout, 10.0)));
  ASSERT_TRUE(model.Record(Obs("grasp(cup)", {}, Outcome::kCanceled, 4.0)));
  ASSERT_TRUE(model.Record(Obs("grasp(cup)", {}, Outcome::kSuccess, 3.0)));
  const CellStats& cell = model.Find(*Signature::Parse("grasp(cup)"))->total;
  EXPECT_EQ(cell.successes, 1.0);
  EXPECT_EQ(cell.failures, 1.0);
  EXPECT_EQ(cell.timeouts, 1.0);
  EXPECT_EQ(cell.canceled, 1.0);
  EXPECT_EQ(cell.trials(), 2.0);
  ASSERT_EQ(cell.censored_log_durations.size(), 2u);
  EXPECT_DOUBLE_EQ(cell.censored_log_durations[0], std::log(10.0));
  EXPECT_DOUBLE_EQ(cell.success_log_durations.sum, std::log(3.0));
}

TEST(PerformanceModel, RejectsBadDurationsAndChangesNothing) {
  PerformanceModel model;
  // 1e308 s used to be accepted and made every later median NaN; 1e-320 s dragged the
  // log-duration mean by 737 nats (model/value_ranges.h).
  for (double bad : {-1.0, double{NAN}, double{INFINITY}, 1e308, 1.0001e7, 1e-320, 1e-7}) {
    auto result = model.Record(Obs("look(left)", {}, Outcome::kSuccess, bad));
    ASSERT_FALSE(result) << bad;
    EXPECT_EQ(result.error().code, ErrorCode::kInvalidArgument);
    EXPECT_THAT(result.error().message,
                HasSubstr("a duration must be 0 or from 1e-06 s to 10000000 s"));
  }
  EXPECT_EQ(model.size(), 0u);
  EXPECT_EQ(model.Find(*Signature::Parse("look(left)")), nullptr);
}

// 0 s (a step rejected before it moved) counts its outcome, not its duration: one
// log(0) clamped to a tiny value would wreck the log-normal's mean and spread.
TEST(PerformanceModel, ZeroDurationsCountTheOutcomeButNotTheDuration) {
  PerformanceModel model;
  ASSERT_TRUE(model.Record(Obs("look(left)", {}, Outcome::kSuccess, 0.0)));
  ASSERT_TRUE(model.Record(Obs("look(left)", {}, Outcome::kFailure, 0.0)));
  ASSERT_TRUE(model.Record(Obs("look(left)", {}, Outcome::kTimeout, 0.0)));
  ASSERT_TRUE(model.Record(Obs("look(left)", {}, Outcome::kSuccess, 2.0)));
  const CellStats& cell = model.Find(*Signature::Parse("look(left)"))->total;
  EXPECT_EQ(cell.successes, 2.0);
  EXPECT_EQ(cell.failures, 2.0);
  EXPECT_EQ(cell.success_log_durations.count, 1.0);
  EXPECT_DOUBLE_EQ(cell.success_log_durations.sum, std::log(2.0));
  EXPECT_EQ(cell.failure_log_durations.count, 0.0);
  EXPECT_TRUE(cell.censored_log_durations.empty());
}

TEST(PerformanceModel, RecordCellEqualsRecordingEachExecution) {
  std::vector<Observation> observations = {
      Obs("grasp(cup)", {"clutter=high"}, Outcome::kSuccess, 2.0),
      Obs("grasp(cup)", {"clutter=high"}, Outcome::kFailure, 3.0),
      Obs("grasp(cup)", {"clutter=high"}, Outcome::kTimeout, 9.0)};
  PerformanceModel one_by_one;
  CellStats cell;
  for (const Observation& observation : observations) {
    ASSERT_TRUE(one_by_one.Record(observation));
    cell.Add(observation);
  }
  PerformanceModel aggregated;
  aggregated.RecordCell(observations[0].signature, observations[0].context, cell);
  aggregated.RecordCell(observations[0].signature, observations[0].context, CellStats());
  EXPECT_EQ(aggregated.size(), one_by_one.size());
  Feature high{"clutter", FeatureValue::Categorical("high")};
  for (const PerformanceModel* model : {&one_by_one, &aggregated}) {
    const CellStats* feature = model->FindFeatureCell(observations[0].signature, high);
    ASSERT_NE(feature, nullptr);
    EXPECT_EQ(feature->successes, 1.0);
    EXPECT_EQ(feature->failures, 2.0);
    EXPECT_EQ(model->FindAction("grasp")->timeouts, 1.0);
    EXPECT_DOUBLE_EQ(model->Find(observations[0].signature)->total.success_log_durations.sum,
                     std::log(2.0));
  }
}

TEST(Outcome, ParsesAndPrints) {
  EXPECT_EQ(*ParseOutcome("success"), Outcome::kSuccess);
  EXPECT_EQ(*ParseOutcome("Cancelled"), Outcome::kCanceled);
  EXPECT_EQ(ToString(Outcome::kTimeout), "timeout");
  auto bad = ParseOutcome("maybe");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("maybe"), std::string::npos);
}

}  // namespace
}  // namespace selfassess
