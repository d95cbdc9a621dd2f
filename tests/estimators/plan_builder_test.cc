// The plan builder and the plan assessor over a small library with every control
// step: hand-computed compositions, what-if hypotheses, in situ coherence,
// explanations, comparisons, and Monte Carlo against the exact answer.
#include "estimators/plan_assessor.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace selfassess {
namespace {

Term T(std::string_view text) { return *Term::Parse(text); }

constexpr std::string_view kLibrary = R"(robot: {name: R}
types:
  direction: [left, right]
beliefs: [blocked(door)]
actions:
  - name: push
    primitive: true
    duration_prior: {median_s: 2.0, spread: 0.2}
  - name: open
    primitive: true
    duration_prior: {median_s: 1.0, spread: 0.2}
  - name: grasp
    primitive: true
    duration_prior: {median_s: 1.0, spread: 0.2}
  - name: look
    args: [?d:direction]
    primitive: true
    duration_prior: {median_s: 0.5, spread: 0.2}
  - name: enter
    steps:
      - look(left)
      - if: [blocked(door)]
        then: [push]
        else: [open]
  - name: enter_unknown
    steps:
      - if: [blocked(door)]
        p: 0.3
        then: [push]
        else: [open]
  - name: fetch
    steps:
      - retry: grasp
        attempts: 3
  - name: drill
    steps:
      - repeat: [look(left), look(right)]
        times: 2
  - name: pick
    steps:
      - choose:
          - [push]
          - [open]
        by: success
  - name: pick_fast
    steps:
      - choose:
          - [push]
          - [open]
        by: duration
  - name: glance
    steps: [look(left), look(right), look(left)]
    prior: {mean: 0.9, strength: 5}
)";

class PlanTest : public testing::Test {
 protected:
  PlanTest() : library_(*ActionLibrary::LoadString(kLibrary, "plans.yaml")) {
    beliefs_ = *library_.MakeInitialBeliefs();
  }
  void RecordN(std::string_view signature, int successes, int failures,
               double duration_s = 1.0) {
    for (int i = 0; i < successes + failures; ++i) {
      ASSERT_TRUE(model_.Record(Observation{*Signature::Parse(signature), Context(),
                                            i < successes ? Outcome::kSuccess : Outcome::kFailure,
                                            duration_s}));
    }
  }
  PlanAssessment AssessOrDie(std::string_view action, const Hypotheses& hypotheses = {}) {
    AssessorOptions options;
    options.monte_carlo.samples = 40000;
    PlanAssessor assessor(library_, model_, &beliefs_, options);
    auto assessment = assessor.Assess(T(action), Context(), hypotheses);
    EXPECT_TRUE(assessment.has_value()) << assessment.error().message;
    return assessment.value_or(PlanAssessment{});
  }

  ActionLibrary library_;
  BeliefStore beliefs_;
  PerformanceModel model_;
};

TEST_F(PlanTest, AnIfWithoutPIsDecidedByTheBeliefs) {
  RecordN("push", 9, 1);  // p_push = 10/12
  RecordN("open", 1, 9);  // p_open = 2/12
  PlanAssessment blocked = AssessOrDie("enter");
  EXPECT_EQ(blocked.method, "exact composition");
  EXPECT_NEAR(blocked.success.mean, 0.5 * 10.0 / 12.0, 1e-12);
  Hypotheses open_door;
  open_door.assume_false = {T("blocked(door)")};
  EXPECT_NEAR(AssessOrDie("enter", open_door).success.mean, 0.5 * 2.0 / 12.0, 1e-12);
}

TEST_F(PlanTest, AnIfWithPMixesByTheLearnedConditionProbability) {
  RecordN("push", 9, 1);
  // Without observations of the condition: q ~ Beta(0.3 * 2, 0.7 * 2), mean 0.3.
  EXPECT_NEAR(AssessOrDie("enter_unknown").success.mean, 0.3 * 10.0 / 12.0 + 0.7 * 0.5, 1e-12);
  // Eight of ten observations found the door blocked: q = (0.6 + 8) / (2 + 10).
  RecordN("blocked(door)", 8, 2);
  const double q = 8.6 / 12.0;
  EXPECT_NEAR(AssessOrDie("enter_unknown").success.mean, q * 10.0 / 12.0 + (1 - q) * 0.5, 1e-12);
}

TEST_F(PlanTest, RetryRepeatAndChooseCompose) {
  EXPECT_NEAR(AssessOrDie("fetch").success.mean, 0.75, 1e-12);  // 1 - E[(1-p)^3]
  // repeat 2 of [look(left), look(right)]: one p each, squared: E[p^2]^2 = (1/3)^2.
  EXPECT_NEAR(AssessOrDie("drill").success.mean, 1.0 / 9.0, 1e-12);
  RecordN("open", 9, 1);
  EXPECT_NEAR(AssessOrDie("pick").success.mean, 10.0 / 12.0, 1e-12) << "choose takes open";
}

TEST_F(PlanTest, ChooseByDurationTakesTheFasterAlternative) {
  // open's median 1 s beats push's 2 s whatever their success.
  RecordN("push", 10, 0);
  RecordN("open", 0, 10);
  EXPECT_NEAR(AssessOrDie("pick_fast").success.mean, 1.0 / 12.0, 1e-12);
}

TEST_F(PlanTest, AnActionWithItsOwnModelIsALeafUnlessExpanded) {
  PlanAssessment own = AssessOrDie("glance");
  EXPECT_EQ(own.method, "own model");
  EXPECT_DOUBLE_EQ(own.success.mean, 0.9);
  PlanBuildOptions expand;
  expand.expand_root = true;
  SuccessEstimator success(library_, model_);
  DurationEstimator durations(library_, model_);
  DurationOptions failure_options;
  failure_options.failures = true;
  DurationEstimator failures(library_, model_, failure_options);
  PlanBuilder builder(library_, model_, &beliefs_, success, durations, failures, expand);
  auto plan = builder.Build(T("glance"), Context());
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->nodes[plan->root].kind, PlanNode::Kind::kSequence);
  EXPECT_EQ(plan->LeafCount(), 3u);
  EXPECT_EQ(plan->variables.size(), 2u) << "look(left) occurs twice, one variable";
}

TEST_F(PlanTest, WhatIfsChangeNothingAndNameBadHypotheses) {
  Hypotheses without;
  without.removed = {T("look(left)")};
  EXPECT_NEAR(AssessOrDie("drill", without).success.mean, 1.0 / 3.0, 1e-12);
  AssessorOptions options;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  Hypotheses too_many;
  too_many.completed = 9;
  auto error = assessor.Assess(T("drill"), Context(), too_many);
  ASSERT_FALSE(error);
  EXPECT_EQ(error.error().code, ErrorCode::kInvalidArgument);
  Hypotheses unknown;
  unknown.removed = {T("push")};
  auto missing = assessor.Assess(T("drill"), Context(), unknown);
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().message, testing::HasSubstr("no step push"));
  EXPECT_EQ(model_.size(), 0u);
}

TEST_F(PlanTest, InSituStartsAtTheAPrioriAnswerAndNeverFallsWhileStepsSucceed) {
  RecordN("look(left)", 3, 1);
  AssessorOptions options;
  options.monte_carlo.samples = 5000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  for (std::string_view action : {"glance", "drill"}) {
    auto baseline = assessor.Baseline(T(action), Context());
    ASSERT_TRUE(baseline) << baseline.error().message;
    const int steps = static_cast<int>(baseline->prefix_success.size()) - 1;
    double previous = 0.0;
    for (int done = 0; done <= steps; ++done) {
      auto in_situ = assessor.AssessInSitu(T(action), Context(), *baseline, Progress{done, 0.0});
      ASSERT_TRUE(in_situ) << in_situ.error().message;
      if (done == 0) {
        EXPECT_NEAR(in_situ->success.mean, baseline->a_priori_mean, 1e-12) << action;
      }
      EXPECT_GE(in_situ->success.mean, previous - 1e-12) << action << " after " << done;
      previous = in_situ->success.mean;
    }
    EXPECT_NEAR(previous, 1.0, 1e-12) << action << ": every step done";
  }
}

TEST_F(PlanTest, InSituOfAComposedPlanIsExactConditioning) {
  // glance without its prior: [look(left), look(right), look(left)] on Beta(1,1)s:
  // P(all) = E[p_l^2] E[p_r] = 1/6; after the first step P(rest) = P(all) / E[p_l] = 1/3.
  AssessorOptions options;
  options.monte_carlo.samples = 5000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  InSituBaseline baseline;
  baseline.a_priori_mean = 1.0 / 6.0;
  baseline.own_model = false;
  baseline.prefix_success = {1.0, 0.5, 0.25, 1.0 / 6.0};
  auto in_situ = assessor.AssessInSitu(T("drill"), Context(), baseline, Progress{1, 0.0});
  ASSERT_TRUE(in_situ);
  EXPECT_NEAR(in_situ->success.mean, 1.0 / 3.0, 1e-12);
}

TEST_F(PlanTest, TheRemainingTimeShrinksAsTheCurrentStepRuns) {
  AssessorOptions options;
  options.monte_carlo.samples = 20000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto baseline = assessor.Baseline(T("fetch"), Context());
  ASSERT_TRUE(baseline);
  auto fresh = assessor.AssessInSitu(T("fetch"), Context(), *baseline, Progress{0, 0.0});
  auto later = assessor.AssessInSitu(T("fetch"), Context(), *baseline, Progress{0, 0.9});
  ASSERT_TRUE(fresh && later);
  // grasp takes about 1 s; 0.9 s into it, the rest of the plan is much shorter.
  EXPECT_LT(later->duration.median_s, 0.6 * fresh->duration.median_s);
}

TEST_F(PlanTest, ExplainNamesTheRiskiestStepAndTheBestImprovement) {
  RecordN("look(left)", 19, 1);
  RecordN("look(right)", 2, 18);
  AssessorOptions options;
  options.monte_carlo.samples = 20000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto explanation = assessor.Explain(T("drill"), Context());
  ASSERT_TRUE(explanation) << explanation.error().message;
  ASSERT_TRUE(explanation->most_likely_to_fail);
  EXPECT_EQ(explanation->most_likely_to_fail->step, "look(right)");
  ASSERT_TRUE(explanation->best_improvement);
  EXPECT_EQ(explanation->best_improvement->step, "look(right)");
  EXPECT_GT(explanation->best_improvement->success_if_perfect, explanation->success);
}

TEST_F(PlanTest, CompareBySuccessDurationAndDeadline) {
  RecordN("push", 18, 2, 2.5);
  RecordN("open", 10, 10, 1.0);
  AssessorOptions options;
  options.monte_carlo.samples = 20000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto by_success = assessor.Compare(T("push"), T("open"), CompareBy::kSuccess, std::nullopt, Context());
  ASSERT_TRUE(by_success);
  EXPECT_EQ(by_success->better, 0);
  auto by_duration = assessor.Compare(T("push"), T("open"), CompareBy::kDuration, std::nullopt, Context());
  ASSERT_TRUE(by_duration);
  EXPECT_EQ(by_duration->better, 1) << "open takes about 1 s, push 2.5 s";
  auto by_deadline = assessor.Compare(T("push"), T("open"), CompareBy::kDeadline, 1.5, Context());
  ASSERT_TRUE(by_deadline);
  EXPECT_EQ(by_deadline->better, 1) << "push almost never finishes within 1.5 s";
  EXPECT_FALSE(assessor.Compare(T("push"), T("open"), CompareBy::kDeadline, std::nullopt, Context()));
}

TEST_F(PlanTest, MonteCarloAgreesWithTheExactAnswerWithinFourStandardErrors) {
  // Shared signatures inside a retry and a repeat: the exact engine answers; the
  // sampled P(success) must lie within 4 of its standard errors (a false alarm has
  // probability about 6e-5).
  RecordN("look(left)", 5, 3);
  RecordN("grasp", 2, 2);
  for (std::string_view action : {"drill", "fetch", "enter_unknown"}) {
    PlanAssessment assessment = AssessOrDie(action);
    ASSERT_TRUE(assessment.simulation) << action;
    const MonteCarloFigure& sampled = assessment.simulation->success;
    EXPECT_NEAR(sampled.value, assessment.success.mean, 4.0 * sampled.standard_error) << action;
  }
}

}  // namespace
}  // namespace selfassess
