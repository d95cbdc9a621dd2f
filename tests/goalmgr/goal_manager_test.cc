#include "goalmgr/goal_manager.h"

#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "goalmgr/self_assessment.h"
#include "tests/support/fake_robot.h"
#include "tests/support/recording_observer.h"
#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::FakeRobot;
using testing_support::LoadTestLibrary;
using testing_support::RecordingObserver;

Term T(std::string_view text) { return *Term::Parse(text); }

class GoalManagerTest : public testing::Test {
 protected:
  GoalManagerTest()
      : library_(LoadTestLibrary()),
        robot_(clock_, 1.0),
        manager_(library_, *library_.MakeInitialBeliefs(), model_, robot_, clock_),
        assessment_(manager_) {
    manager_.AddObserver(&observer_);
  }

  GoalId SubmitOrDie(std::string_view target, int priority = 0) {
    auto id = manager_.Submit(T(target), priority);
    EXPECT_TRUE(id.has_value()) << id.error().message;
    return id.value_or(0);
  }

  std::string StepText(StepLocation location, GoalId id) {
    auto step = manager_.StepOf(location, id);
    if (!step) return "error: " + step.error().message;
    if (!step->has_value()) return "none";
    return (*step)->action.ToString() + " " + std::string(ToString((*step)->status));
  }

  const CellStats& Totals(std::string_view signature) {
    const SignatureCells* cells = model_.Find(*Signature::Parse(signature));
    EXPECT_NE(cells, nullptr) << signature;
    static const CellStats empty;
    return cells ? cells->total : empty;
  }

  ActionLibrary library_;
  VirtualClock clock_;
  FakeRobot robot_;
  PerformanceModel model_;
  RecordingObserver observer_;
  GoalManager manager_;
  SelfAssessment assessment_;
};

TEST_F(GoalManagerTest, DanceRunsEveryStepAndUpdatesTheModel) {
  GoalId id = SubmitOrDie("dance");
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  ASSERT_TRUE(goal);
  EXPECT_EQ(goal->status, GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), testing::ElementsAre("raise(arms)", "lower(arms)", "look(left)",
                                                   "look(right)", "look(forward)", "raise(arms)",
                                                   "lower(arms)"));
  EXPECT_DOUBLE_EQ(clock_.NowS(), 7.0);
  EXPECT_TRUE(*manager_.Beliefs().Holds(T("danced(self)")));
  EXPECT_EQ(Totals("dance").successes, 1.0);
  EXPECT_EQ(Totals("raise(arms)").successes, 2.0);
  auto estimate = assessment_.Assess(T("dance"));
  ASSERT_TRUE(estimate);
  EXPECT_NEAR(estimate->mean, 5.5 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(estimate->alpha, 5.5);
  EXPECT_DOUBLE_EQ(estimate->beta, 0.5);
  EXPECT_EQ(manager_.PastGoals().size(), 1u);
  EXPECT_TRUE(manager_.ActiveGoals().empty());
}

TEST_F(GoalManagerTest, DurationsComeFromTheClock) {
  robot_.SetDuration("look(left)", 2.5);
  SubmitOrDie("dance");
  manager_.RunUntilIdle();
  ASSERT_FALSE(observer_.executions.empty());
  bool found = false;
  for (const Observation& observation : observer_.executions) {
    if (observation.signature.key() == "look(left)") {
      found = true;
      EXPECT_DOUBLE_EQ(*observation.duration_s, 2.5);
    }
    if (observation.signature.key() == "dance") {
      EXPECT_DOUBLE_EQ(*observation.duration_s, 8.5);
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(GoalManagerTest, PauseAfterLookLeftReportsCurrentPreviousNext) {
  GoalId id = SubmitOrDie("dance");
  EXPECT_EQ(StepText(StepLocation::kCurrent, id), "raise(arms) pending");
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  ASSERT_TRUE(manager_.Suspend(id));
  EXPECT_EQ(StepText(StepLocation::kCurrent, id), "look(right) paused");
  EXPECT_EQ(StepText(StepLocation::kPrevious, id), "look(left) succeeded");
  EXPECT_EQ(StepText(StepLocation::kNext, id), "look(forward) pending");
  EXPECT_FALSE(manager_.Step()) << "a suspended goal must not run";
  EXPECT_EQ(robot_.calls().size(), 3u);
  ASSERT_TRUE(manager_.Resume(id));
  EXPECT_EQ(StepText(StepLocation::kCurrent, id), "look(right) pending");
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(id)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(StepText(StepLocation::kCurrent, id), "none");
  EXPECT_EQ(StepText(StepLocation::kPrevious, id), "lower(arms) succeeded");
}

TEST_F(GoalManagerTest, AFailedPrimitiveFailsTheScriptWithAJustification) {
  robot_.QueueOutcome("look(right)", Outcome::kFailure, 0.5, "HeadYaw stalled");
  GoalId id = SubmitOrDie("dance");
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kFailed);
  EXPECT_THAT(goal->justification, testing::HasSubstr("step 4 (look(right)) failed"));
  EXPECT_THAT(goal->justification, testing::HasSubstr("HeadYaw stalled"));
  auto tree = manager_.TreeOf(id);
  ASSERT_TRUE(tree);
  std::vector<NodeId> steps = tree->StepChildren(tree->root());
  ASSERT_EQ(steps.size(), 7u);
  EXPECT_EQ(tree->node(steps[3]).status, ActionStatus::kFailed);
  EXPECT_EQ(tree->node(steps[4]).status, ActionStatus::kCanceled);
  EXPECT_EQ(tree->node(steps[4]).justification.reason, Justification::Reason::kNotRun);
  EXPECT_EQ(Totals("dance").failures, 1.0);
  EXPECT_EQ(Totals("look(right)").failures, 1.0);
  EXPECT_EQ(model_.Find(*Signature::Parse("look(forward)")), nullptr);
  EXPECT_TRUE(*manager_.Beliefs().Holds(T("tired(self)"))) << "fail_post applied";
  EXPECT_FALSE(*manager_.Beliefs().Holds(T("danced(self)")));
}

TEST_F(GoalManagerTest, AFailedPreconditionIsJustifiedAndNotCountedAsAnAttempt) {
  SubmitOrDie("raise(arms)");
  manager_.RunUntilIdle();
  GoalId id = SubmitOrDie("dance");
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kFailed);
  EXPECT_THAT(goal->justification, testing::HasSubstr("pre-condition down(arms)"));
  EXPECT_EQ(model_.Find(*Signature::Parse("dance")), nullptr);
  auto tree = manager_.TreeOf(id);
  bool has_condition_node = false;
  for (const ExecutionNode& node : tree->nodes()) {
    if (node.kind == ExecutionNode::Kind::kCondition && node.label == "pre") {
      has_condition_node = true;
      EXPECT_EQ(node.status, ActionStatus::kFailed);
    }
  }
  EXPECT_TRUE(has_condition_node);
}

TEST_F(GoalManagerTest, AViolatedOperatingConditionStopsTheScript) {
  GoalId id = SubmitOrDie("stumble");
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kFailed);
  EXPECT_THAT(goal->justification, testing::HasSubstr("standing(self)"));
  EXPECT_EQ(robot_.CallCount("lower(arms)"), 0);
  EXPECT_EQ(Totals("stumble").failures, 1.0);
  EXPECT_EQ(Totals("fall").successes, 1.0);
}

// Scripts whose post-conditions take effect in order (DESIGN.md section 4), on top of the
// test library; and one whose post-condition cannot be made to hold (a fact derived by
// a rule is not removed by retracting it).
std::string SequentialPostLibraryYaml() {
  return std::string(testing_support::kTestLibraryYaml) + R"yaml(  - name: face_left
    steps: [look(left)]
    post: [not(looking(?any)), looking(left)]
    say: face left
  - name: close_eyes
    steps: [look(right)]
    post: [looking(up), not(looking(?any))]
    say: close my eyes
  - name: calm_down
    steps: [look(left)]
    post: [not(busy(self))]
    say: calm down
rules: ["busy(self) :- looking(left)"]
)yaml";
}

class SequentialPostConditionsTest : public testing::Test {
 protected:
  SequentialPostConditionsTest()
      : library_(*ActionLibrary::LoadString(SequentialPostLibraryYaml(), "post.yaml")),
        robot_(clock_, 1.0),
        manager_(library_, *library_.MakeInitialBeliefs(), model_, robot_, clock_) {}

  // The script's "post" check node.
  static const ExecutionNode* PostCheck(const ExecutionTree& tree) {
    for (const ExecutionNode& node : tree.nodes()) {
      if (node.kind == ExecutionNode::Kind::kCondition && node.label == "post")
        return &node;
    }
    return nullptr;
  }

  ActionLibrary library_;
  VirtualClock clock_;
  FakeRobot robot_;
  PerformanceModel model_;
  GoalManager manager_;
};

// Regression: all post-conditions used to be applied first and checked afterwards, so
// not(looking(?any)) failed once looking(left) had been asserted after it.
TEST_F(SequentialPostConditionsTest,
       ALaterPostConditionMayAssertWhatAnEarlierOneRetracted) {
  GoalId id = *manager_.Submit(T("face_left"));
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kSatisfied) << goal->justification;
  BeliefStore beliefs = manager_.Beliefs();
  EXPECT_TRUE(*beliefs.Holds(T("looking(left)")));
  EXPECT_FALSE(*beliefs.Holds(T("looking(forward)")));
  const SignatureCells* cells = model_.Find(*Signature::Parse("face_left"));
  ASSERT_NE(cells, nullptr);
  EXPECT_EQ(cells->total.successes, 1.0);
  EXPECT_EQ(cells->total.failures, 0.0);
  auto tree = manager_.TreeOf(id);
  ASSERT_TRUE(tree);
  const ExecutionNode* check = PostCheck(*tree);
  ASSERT_NE(check, nullptr);
  EXPECT_EQ(check->status, ActionStatus::kSucceeded);
  EXPECT_THAT(check->conditions,
              testing::ElementsAre(T("not(looking(?any))"), T("looking(left)")));
}

TEST_F(SequentialPostConditionsTest, ALaterRetractionWinsOverAnEarlierAssertion) {
  GoalId id = *manager_.Submit(T("close_eyes"));
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(id)->status, GoalStatus::kSatisfied)
      << manager_.GetGoal(id)->justification;
  EXPECT_FALSE(*manager_.Beliefs().Holds(T("looking(?any)")));
}

TEST_F(SequentialPostConditionsTest, APostConditionThatDoesNotHoldStillFailsTheScript) {
  GoalId id = *manager_.Submit(T("calm_down"));
  manager_.RunUntilIdle();
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kFailed);
  EXPECT_EQ(goal->justification, "the post-condition not(busy(self)) did not hold");
  auto tree = manager_.TreeOf(id);
  ASSERT_TRUE(tree);
  EXPECT_EQ(tree->node(tree->root()).justification.reason,
            Justification::Reason::kPostconditionFailed);
  const ExecutionNode* check = PostCheck(*tree);
  ASSERT_NE(check, nullptr);
  EXPECT_EQ(check->status, ActionStatus::kFailed);
  EXPECT_EQ(check->justification.condition, T("not(busy(self))"));
}

// Regression: FindGoal returned the newest active goal even when it had not started, so
// "What is the current step of dance?" described a queued dance instead of the paused
// one.
TEST_F(GoalManagerTest, FindGoalPrefersAStartedGoalThenAPendingOneThenAPastOne) {
  EXPECT_FALSE(manager_.FindGoal(T("dance")));
  GoalId first = SubmitOrDie("dance");
  GoalId second = SubmitOrDie("dance");
  GoalId third = SubmitOrDie("dance");
  EXPECT_EQ(manager_.FindGoal(T("dance")), third)
      << "nothing started: the newest pending";
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  ASSERT_TRUE(manager_.Suspend(first));
  EXPECT_EQ(manager_.FindGoal(T("dance")), first) << "the started (paused) one";
  EXPECT_EQ(StepText(StepLocation::kCurrent, *manager_.FindGoal(T("dance"))),
            "look(right) paused");
  ASSERT_TRUE(manager_.Resume(first));
  ASSERT_TRUE(manager_.RunUntilFinished(T("dance")));
  EXPECT_EQ(manager_.GetGoal(first)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(manager_.FindGoal(T("dance")), third) << "a pending one before a past one";
  ASSERT_TRUE(manager_.Step());  // the second dance starts
  EXPECT_EQ(manager_.GetGoal(second)->status, GoalStatus::kActive);
  EXPECT_EQ(manager_.FindGoal(T("dance")), second);
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.FindGoal(T("dance")), third) << "all ended: the one that ended last";
  EXPECT_EQ(manager_.FindGoal(T("danced(self)")), std::nullopt)
      << "the target or action must unify";
}

// While a goal runs, Assess() answers in situ, at the level asked for; an explicit
// context asks about a new attempt in that context, a priori.
TEST_F(GoalManagerTest, AssessHonoursTheLevelInSituAndAnExplicitContextAPriori) {
  SubmitOrDie("dance");
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  auto in_situ = assessment_.Assess(T("dance"));
  ASSERT_TRUE(in_situ) << in_situ.error().message;
  EXPECT_THAT(in_situ->note, testing::HasSubstr("in situ"));
  auto narrow = assessment_.Assess(T("dance"), std::nullopt, 0.5);
  ASSERT_TRUE(narrow) << narrow.error().message;
  EXPECT_THAT(narrow->note, testing::HasSubstr("in situ"))
      << "a level alone stays in situ";
  EXPECT_DOUBLE_EQ(narrow->mean, in_situ->mean);
  EXPECT_DOUBLE_EQ(narrow->level, 0.5);
  EXPECT_LT(narrow->interval.upper - narrow->interval.lower,
            in_situ->interval.upper - in_situ->interval.lower);
  auto a_priori = assessment_.Assess(T("dance"), Context());
  ASSERT_TRUE(a_priori) << a_priori.error().message;
  EXPECT_THAT(a_priori->note, testing::Not(testing::HasSubstr("in situ")));
  // A new attempt now, under the current beliefs (the head no longer looks forward).
  GoalManagerOptions defaults;
  AssessorOptions options = defaults.assessment;
  options.success = defaults.estimator;
  options.durations = false;
  BeliefStore beliefs = manager_.Beliefs();
  auto expected =
      PlanAssessor(library_, model_, &beliefs, options).Assess(T("dance"), Context());
  ASSERT_TRUE(expected) << expected.error().message;
  EXPECT_DOUBLE_EQ(a_priori->mean, expected->success.mean);
  EXPECT_NE(a_priori->mean, in_situ->mean);
}

TEST_F(GoalManagerTest, CancelStopsTheGoalAndCancelsWhatIsLeft) {
  GoalId id = SubmitOrDie("dance");
  ASSERT_TRUE(manager_.RunUntilFinished(T("lower(arms)")));
  ASSERT_TRUE(manager_.Cancel(id));
  EXPECT_EQ(manager_.GetGoal(id)->status, GoalStatus::kCanceled);
  EXPECT_FALSE(manager_.Step());
  EXPECT_EQ(robot_.calls().size(), 2u);
  EXPECT_EQ(Totals("dance").canceled, 1.0);
  EXPECT_FALSE(manager_.Cancel(id)) << "an ended goal cannot be canceled again";
}

// Regression: a stop that arrives in the last moment of a primitive does not cancel it
// (RealClock::SleepFor can return the full duration then), so the primitive succeeded and
// the cancel was left for the next Advance(); a goal paused by request is never advanced
// again, and stayed suspended although "Stop." had answered "Okay.".
TEST_F(GoalManagerTest, ACancelThatArrivesAsAPrimitiveCompletesIsCarriedOut) {
  GoalId id = SubmitOrDie("dance");
  ASSERT_TRUE(manager_.Step());  // the dance starts
  int hooks = 0;
  robot_.SetAfterSleep([&](const Signature&) {
    if (hooks++ > 0) return;
    EXPECT_TRUE(manager_.Suspend(id));  // "Pause." then "Stop." while raise(arms) ends
    EXPECT_TRUE(manager_.Cancel(id));
  });
  ASSERT_TRUE(manager_.Step());  // raise(arms)
  auto goal = manager_.GetGoal(id);
  EXPECT_EQ(goal->status, GoalStatus::kCanceled);
  EXPECT_FALSE(manager_.Step());
  EXPECT_EQ(hooks, 1);
  EXPECT_THAT(robot_.calls(), testing::ElementsAre("raise(arms)"));
  EXPECT_EQ(Totals("raise(arms)").successes, 1.0) << "the primitive did complete";
  EXPECT_EQ(Totals("dance").canceled, 1.0);
  EXPECT_TRUE(manager_.ActiveGoals().empty());
  ASSERT_EQ(manager_.PastGoals().size(), 1u);
  auto tree = manager_.TreeOf(id);
  ASSERT_TRUE(tree);
  for (const ExecutionNode& node : tree->nodes()) {
    EXPECT_TRUE(IsTerminal(node.status)) << node.action.ToString();
  }
}

TEST_F(GoalManagerTest, AStateGoalSelectsTheScriptByPostCondition) {
  GoalId id = SubmitOrDie("danced(self)");
  EXPECT_EQ(manager_.GetGoal(id)->action, T("dance"));
  EXPECT_EQ(manager_.GetGoal(id)->kind, Goal::Kind::kState);
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(id)->status, GoalStatus::kSatisfied);
  GoalId again = SubmitOrDie("danced(self)");
  EXPECT_EQ(manager_.GetGoal(again)->status, GoalStatus::kSatisfied) << "already holds";
}

TEST_F(GoalManagerTest, UnknownGoalsAreRejected) {
  auto id = manager_.Submit(T("fly"));
  ASSERT_FALSE(id);
  EXPECT_EQ(id.error().code, ErrorCode::kNotFound);
  EXPECT_FALSE(manager_.Submit(T("raise(tail)")));
  EXPECT_FALSE(manager_.Submit(T("not(danced(self))")));
  EXPECT_TRUE(manager_.ActiveGoals().empty());
}

TEST_F(GoalManagerTest, AHigherPriorityGoalPreemptsAtTheNextStepBoundary) {
  GoalId low = SubmitOrDie("wave", 0);
  ASSERT_TRUE(manager_.Step());  // wave starts (a script: no primitive yet)
  ASSERT_TRUE(manager_.Step());  // raise(arms)
  GoalId high = SubmitOrDie("look(left)", 5);
  ASSERT_TRUE(manager_.Step());
  EXPECT_EQ(manager_.GetGoal(low)->status, GoalStatus::kSuspended);
  EXPECT_THAT(manager_.GetGoal(low)->justification, testing::HasSubstr("preempted"));
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(high)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(manager_.GetGoal(low)->status, GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(), testing::ElementsAre("raise(arms)", "look(left)", "lower(arms)"));
}

// Regression: Resume() made the goal active while another goal ran, and Schedule then
// treated the later of the two active goals as the running one, so the resumed dance
// waited for the wave to end whatever their priorities. A goal resumed at equal or
// higher priority takes over at the next step boundary; the other is preempted and
// resumes by itself afterwards.
TEST_F(GoalManagerTest, AResumedGoalTakesOverFromAGoalOfEqualPriority) {
  GoalId dance = SubmitOrDie("dance");
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  ASSERT_TRUE(manager_.Suspend(dance));
  GoalId wave = SubmitOrDie("wave");
  ASSERT_TRUE(manager_.RunUntilFinished(T("raise(arms)"), wave));
  ASSERT_TRUE(manager_.Resume(dance));
  EXPECT_EQ(manager_.GetGoal(dance)->status, GoalStatus::kActive);
  EXPECT_EQ(manager_.GetGoal(wave)->status, GoalStatus::kSuspended);
  EXPECT_FALSE(manager_.GetGoal(wave)->suspended_by_request);
  EXPECT_THAT(manager_.GetGoal(wave)->justification,
              testing::HasSubstr("preempted by goal"));
  EXPECT_EQ(manager_.CurrentGoal(), dance)
      << "the running goal, not the later-started one";
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(dance)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(manager_.GetGoal(wave)->status, GoalStatus::kSatisfied);
  EXPECT_THAT(robot_.calls(),
              testing::ElementsAre("raise(arms)", "lower(arms)", "look(left)",  // dance
                                   "raise(arms)",                               // wave
                                   "look(right)", "look(forward)", "raise(arms)",
                                   "lower(arms)",    // the rest of the dance
                                   "lower(arms)"));  // the rest of the wave
}

TEST_F(GoalManagerTest, AResumedGoalOfLowerPriorityWaitsForTheRunningOne) {
  GoalId dance = SubmitOrDie("dance", 0);
  ASSERT_TRUE(manager_.RunUntilFinished(T("look(left)")));
  ASSERT_TRUE(manager_.Suspend(dance));
  GoalId wave = SubmitOrDie("wave", 5);
  ASSERT_TRUE(manager_.RunUntilFinished(T("raise(arms)"), wave));
  ASSERT_TRUE(manager_.Resume(dance));
  auto waiting = manager_.GetGoal(dance);
  EXPECT_EQ(waiting->status, GoalStatus::kSuspended);
  EXPECT_FALSE(waiting->suspended_by_request) << "it resumes by itself";
  EXPECT_THAT(waiting->justification, testing::HasSubstr("waiting for goal"));
  EXPECT_EQ(StepText(StepLocation::kCurrent, dance), "look(right) paused");
  EXPECT_EQ(manager_.GetGoal(wave)->status, GoalStatus::kActive);
  EXPECT_EQ(manager_.CurrentGoal(), wave);
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(dance)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(manager_.GetGoal(wave)->status, GoalStatus::kSatisfied);
  EXPECT_THAT(
      robot_.calls(),
      testing::ElementsAre("raise(arms)", "lower(arms)", "look(left)", "raise(arms)",
                           "lower(arms)",  // the wave ends first
                           "look(right)", "look(forward)", "raise(arms)", "lower(arms)"));
}

TEST(GoalManagerResume, WithoutPreemptionAResumedGoalWaitsForTheRunningOne) {
  ActionLibrary library = LoadTestLibrary();
  VirtualClock clock;
  FakeRobot robot(clock, 1.0);
  PerformanceModel model;
  GoalManagerOptions options;
  options.preempt = false;
  GoalManager manager(library, *library.MakeInitialBeliefs(), model, robot, clock,
                      options);
  GoalId dance = *manager.Submit(T("dance"), 5);
  ASSERT_TRUE(manager.RunUntilFinished(T("look(left)")));
  ASSERT_TRUE(manager.Suspend(dance));
  GoalId wave = *manager.Submit(T("wave"), 0);
  ASSERT_TRUE(manager.RunUntilFinished(T("raise(arms)"), wave));
  ASSERT_TRUE(manager.Resume(dance));
  EXPECT_EQ(manager.GetGoal(dance)->status, GoalStatus::kSuspended);
  EXPECT_EQ(manager.GetGoal(wave)->status, GoalStatus::kActive);
  manager.RunUntilIdle();
  EXPECT_EQ(manager.GetGoal(dance)->status, GoalStatus::kSatisfied);
  EXPECT_THAT(robot.calls(),
              testing::ElementsAre("raise(arms)", "lower(arms)", "look(left)",
                                   "raise(arms)", "lower(arms)", "look(right)",
                                   "look(forward)", "raise(arms)", "lower(arms)"));
}

TEST_F(GoalManagerTest, EqualPriorityGoalsRunInArrivalOrder) {
  GoalId first = SubmitOrDie("look(left)");
  GoalId second = SubmitOrDie("look(right)");
  manager_.RunUntilIdle();
  auto past = manager_.PastGoals();
  ASSERT_EQ(past.size(), 2u);
  EXPECT_EQ(past[0].id, first);
  EXPECT_EQ(past[1].id, second);
}

TEST_F(GoalManagerTest, PredictionsAreMadeBeforeTheGoalAndEveryStep) {
  GoalId id = SubmitOrDie("dance");
  manager_.RunUntilIdle();
  ASSERT_EQ(observer_.predictions.size(), 8u);
  EXPECT_EQ(observer_.predictions[0].action, "dance");
  EXPECT_DOUBLE_EQ(observer_.predictions[0].estimate.mean, 0.9);
  EXPECT_EQ(observer_.predictions[1].action, "raise(arms)");
  EXPECT_DOUBLE_EQ(observer_.predictions[1].estimate.mean, 0.5);
  // The second raise(arms) was predicted after the first one succeeded.
  EXPECT_NEAR(observer_.predictions[6].estimate.mean, 2.0 / 3.0, 1e-12);
  auto tree = manager_.TreeOf(id);
  ASSERT_TRUE(tree->node(tree->root()).prediction);
}

TEST_F(GoalManagerTest, NestedScriptsGrowTheTree) {
  GoalId id = SubmitOrDie("wave_twice");
  manager_.RunUntilIdle();
  EXPECT_EQ(manager_.GetGoal(id)->status, GoalStatus::kSatisfied);
  auto tree = manager_.TreeOf(id);
  std::vector<NodeId> top = tree->StepChildren(tree->root());
  ASSERT_EQ(top.size(), 2u);
  EXPECT_EQ(tree->node(top[0]).action, T("wave"));
  EXPECT_EQ(tree->StepChildren(top[0]).size(), 2u);
  EXPECT_EQ(tree->node(tree->StepChildren(top[0])[0]).depth, 2);
  EXPECT_EQ(Totals("wave").successes, 2.0);
  EXPECT_EQ(Totals("raise(arms)").successes, 2.0);
}

TEST_F(GoalManagerTest, ObserversSeeEveryStatusChange) {
  SubmitOrDie("look(left)");
  manager_.RunUntilIdle();
  std::vector<GoalStatus> statuses;
  for (const Goal& goal : observer_.goals) statuses.push_back(goal.status);
  EXPECT_EQ(statuses.front(), GoalStatus::kPending);
  EXPECT_EQ(statuses.back(), GoalStatus::kSatisfied);
  EXPECT_NE(std::find(statuses.begin(), statuses.end(), GoalStatus::kActive), statuses.end());
}

TEST_F(GoalManagerTest, RunUntilFinishedNeedsARunningGoal) {
  auto result = manager_.RunUntilFinished(T("look(left)"));
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().code, ErrorCode::kFailedPrecondition);
  SubmitOrDie("wave");
  auto never = manager_.RunUntilFinished(T("look(up)"));
  ASSERT_FALSE(never);
  EXPECT_EQ(never.error().code, ErrorCode::kNotFound);
}

TEST(GoalManagerWorker, PauseWorksWhileTheRobotMovesInRealTime) {
  ActionLibrary library = LoadTestLibrary();
  RealClock clock;
  FakeRobot robot(clock, 0.05);
  PerformanceModel model;
  GoalManager manager(library, *library.MakeInitialBeliefs(), model, robot, clock);
  manager.StartWorker();
  GoalId id = *manager.Submit(T("dance"));
  while (robot.calls().size() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  ASSERT_TRUE(manager.Suspend(id));
  ASSERT_TRUE(manager.WaitIdle(5.0));
  std::size_t calls_when_paused = robot.calls().size();
  auto current = manager.StepOf(StepLocation::kCurrent, id);
  ASSERT_TRUE(current && current->has_value());
  EXPECT_EQ((*current)->status, ActionStatus::kPaused);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  EXPECT_EQ(robot.calls().size(), calls_when_paused) << "nothing runs while paused";
  ASSERT_TRUE(manager.Resume(id));
  ASSERT_TRUE(manager.WaitIdle(5.0));
  EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kSatisfied);
  EXPECT_EQ(robot.calls().size(), 7u);
}

TEST(GoalManagerWorker, CancelStopsARunningPrimitive) {
  ActionLibrary library = LoadTestLibrary();
  RealClock clock;
  FakeRobot robot(clock, 30.0);
  PerformanceModel model;
  GoalManager manager(library, *library.MakeInitialBeliefs(), model, robot, clock);
  manager.StartWorker();
  GoalId id = *manager.Submit(T("raise(arms)"));
  while (robot.calls().empty()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  double started = clock.NowS();
  ASSERT_TRUE(manager.Cancel(id));
  ASSERT_TRUE(manager.WaitIdle(5.0));
  EXPECT_LT(clock.NowS() - started, 5.0);
  EXPECT_EQ(manager.GetGoal(id)->status, GoalStatus::kCanceled);
}

}  // namespace
}  // namespace selfassess
