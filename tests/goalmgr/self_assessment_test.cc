// SelfAssessment (goalmgr/self_assessment.h): answers from the goal manager's snapshots,
// with long-lived assessors over its own copy of the model, refreshed when the model
// changes; and the goal manager's options checked at construction.
#include "goalmgr/self_assessment.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "goalmgr/goal_manager.h"
#include "tests/support/fake_robot.h"
#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::FakeRobot;
using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

class SelfAssessmentTest : public testing::Test {
 protected:
  SelfAssessmentTest()
      : library_(LoadTestLibrary()),
        robot_(clock_, 1.0),
        manager_(library_, *library_.MakeInitialBeliefs(), model_, robot_, clock_),
        assessment_(manager_) {}

  ActionLibrary library_;
  VirtualClock clock_;
  FakeRobot robot_;
  PerformanceModel model_;
  GoalManager manager_;
  SelfAssessment assessment_;
};

TEST_F(SelfAssessmentTest, AnswersWhatTheModelSaysNowNotWhatItSaidWhenFirstAsked) {
  auto before = assessment_.Assess(T("raise(arms)"));
  ASSERT_TRUE(before) << before.error().message;
  EXPECT_DOUBLE_EQ(before->mean, 0.5);  // Beta(1, 1): nothing known
  // The manager's model learns; the next question sees it (the copy is refreshed
  // because the model's version changed).
  ASSERT_TRUE(manager_.Submit(T("dance")));
  manager_.RunUntilIdle();
  auto after = assessment_.Assess(T("raise(arms)"));
  ASSERT_TRUE(after) << after.error().message;
  EXPECT_DOUBLE_EQ(after->mean, 3.0 / 4.0) << "two successes on Beta(1, 1)";
  EXPECT_EQ(after->n, 2.0);
}

TEST_F(SelfAssessmentTest, AQuestionAskedAgainIsAnsweredTheSame) {
  auto first = assessment_.AssessDuration(T("wave"));
  auto again = assessment_.AssessDuration(T("wave"));
  ASSERT_TRUE(first && again);
  EXPECT_EQ(first->median_s, again->median_s);
  EXPECT_EQ(first->quantiles, again->quantiles);
}

TEST_F(SelfAssessmentTest, InSituOfARunningGoalAndErrorsForOthers) {
  auto id = manager_.Submit(T("dance"));
  ASSERT_TRUE(id);
  auto not_started = assessment_.AssessInSitu(*id);
  ASSERT_FALSE(not_started);
  EXPECT_EQ(not_started.error().code, ErrorCode::kFailedPrecondition);
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  auto in_situ = assessment_.AssessInSitu(*id);
  ASSERT_TRUE(in_situ) << in_situ.error().message;
  EXPECT_EQ(in_situ->method, AssessmentMethod::kInSituOwnModel);
  EXPECT_GT(in_situ->success.mean, 0.9) << "three of seven steps done on a 0.9 prior";
  EXPECT_THAT(in_situ->success.note, testing::HasSubstr("after 3 of 7 steps"));
  auto unknown = assessment_.AssessInSitu(*id + 100);
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
}

TEST_F(SelfAssessmentTest, ComparesAndExplainsInTheCurrentContext) {
  auto comparison = assessment_.Compare(T("dance"), T("wave"), CompareBy::kSuccess);
  ASSERT_TRUE(comparison) << comparison.error().message;
  EXPECT_EQ(comparison->better, 0) << "0.9 against wave's 0.25";
  auto by_deadline =
      assessment_.Compare(T("dance"), T("wave"), CompareBy::kDeadline, 30.0);
  ASSERT_TRUE(by_deadline) << by_deadline.error().message;
  EXPECT_EQ(by_deadline->deadline_s, 30.0);
  auto explanation = assessment_.Explain(T("wave"));
  ASSERT_TRUE(explanation) << explanation.error().message;
  ASSERT_TRUE(explanation->most_likely_to_fail);
}

// The manager checks its options when it is built: an invalid one is a programmer's
// error that aborts, naming the option.
TEST(GoalManagerOptionsDeathTest, AnInvalidOptionAbortsTheConstruction) {
  ActionLibrary library = LoadTestLibrary();
  VirtualClock clock;
  FakeRobot robot(clock, 1.0);
  PerformanceModel model;
  GoalManagerOptions options;
  options.assessment.monte_carlo.samples = 0;
  EXPECT_DEATH(
      GoalManager(library, *library.MakeInitialBeliefs(), model, robot, clock, options),
      "samples 0");
  GoalManagerOptions level;
  level.estimator.level = 1.5;
  EXPECT_DEATH(
      GoalManager(library, *library.MakeInitialBeliefs(), model, robot, clock, level),
      "1.5");
}

}  // namespace
}  // namespace selfassess
