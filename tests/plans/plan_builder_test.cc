// The plan builder and the plan assessor over a small library with every control
// step: hand-computed compositions, what-if hypotheses, in situ coherence,
// explanations, comparisons, and Monte Carlo against the exact answer.
#include "plans/plan_assessor.h"

#include <cmath>
#include <optional>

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
  - name: slow
    primitive: true
    duration_prior: {median_s: 3.0, spread: 0.2}
  - name: flaky
    primitive: true
    duration_prior: {median_s: 4.0, spread: 0.2}
  - name: flaky_then_slow
    steps: [flaky, slow]
  - name: grip
    primitive: true
    duration_prior: {median_s: 3.0, spread: 0.3}
  - name: grip_and_look
    steps: [grip, look(left)]
  - name: search
    steps:
      - retry: look(left)
        attempts: 2
    prior: {mean: 0.8, strength: 4}
  - name: search_and_grasp
    steps: [search, grasp]
  - name: enter_twice
    steps: [look(left), look(right), look(left)]
  - name: stretch
    pre: [down(arms)]
    operating: [standing(?actor)]
    steps: [grasp]
  - name: pick_fast_success
    steps:
      - choose:
          - [flaky]
          - [slow]
        by: duration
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
  EXPECT_EQ(blocked.method, AssessmentMethod::kExactComposition);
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
  // open's median given success 1 s (its prior: it has never succeeded) beats push's
  // 2 s whatever their success.
  RecordN("push", 10, 0, 2.0);
  RecordN("open", 0, 10);
  EXPECT_NEAR(AssessOrDie("pick_fast").success.mean, 1.0 / 12.0, 1e-12);
}

// flaky fails nine times in ten after 0.2 s; its one success took 4 s.
void RecordFlaky(PerformanceModel& model) {
  for (int i = 0; i < 10; ++i) {
    ASSERT_TRUE(model.Record(Observation{*Signature::Parse("flaky"), Context(),
                                         i == 0 ? Outcome::kSuccess : Outcome::kFailure,
                                         i == 0 ? 4.0 : 0.2}));
  }
}

TEST_F(PlanTest, APlanTakesTheTimeOfItsSuccessfulRuns) {
  // flaky_then_slow: most runs end after flaky's 0.2 s failure, but a run that
  // succeeds takes flaky's 4 s and slow's 3 s. "How long" is the time given success,
  // as for an action's own model; the all-runs figures stay in the simulation.
  RecordFlaky(model_);
  PlanAssessment plan = AssessOrDie("flaky_then_slow");
  // The band: the steps' medians add to 4 + 3 = 7 s; the median of the sum differs from
  // that only through the skew of two spread-0.2 log-normals (7.07 s here), and its
  // Monte Carlo error over the ~3,400 successes is about 0.02 s. A plan that dropped a
  // step (4 s or 3 s) or counted failed runs (median 0.34 s) falls outside it.
  EXPECT_GT(plan.duration.median_s, 6.0);
  EXPECT_LT(plan.duration.median_s, 8.0);
  ASSERT_EQ(plan.duration.quantiles.size(), 3u);
  EXPECT_GT(plan.duration.quantiles.front().second, 5.0) << "10% of successes take > 5 s";
  EXPECT_GT(plan.duration.mean_s, 6.0);
  ASSERT_TRUE(plan.simulation);
  EXPECT_LT(plan.simulation->duration_quantiles_s[1].second.value, 1.0)
      << "over all runs the median is a quick failure";
  EXPECT_THAT(plan.duration.note, testing::HasSubstr("given success"));
}

TEST_F(PlanTest, ChooseAndCompareByDurationDoNotRewardFailingFast) {
  // flaky fails fast (0.2 s) but takes 4 s when it succeeds; slow takes 3 s.
  RecordFlaky(model_);
  PlanAssessment chosen = AssessOrDie("pick_fast_success");
  EXPECT_NEAR(chosen.success.mean, 0.5, 1e-12) << "choose takes slow (Beta(1, 1))";
  AssessorOptions options;
  options.monte_carlo.samples = 20000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto compared = assessor.Compare(T("flaky_then_slow"), T("slow"), CompareBy::kDuration,
                                   std::nullopt, Context());
  ASSERT_TRUE(compared) << compared.error().message;
  EXPECT_EQ(compared->better, 1) << compared->reason;
  EXPECT_GT(compared->first_value, 6.0);
}

TEST_F(PlanTest, APreOrOperatingConditionThatDoesNotHoldMeansNoSuccess) {
  // The beliefs hold blocked(door) only: stretch's pre-condition down(arms) fails.
  PlanAssessment refused = AssessOrDie("stretch");
  EXPECT_EQ(refused.method, AssessmentMethod::kConditionNotMet);
  EXPECT_EQ(refused.success.unmet_condition, "down(arms)");
  EXPECT_EQ(refused.duration.unmet_condition, "down(arms)");
  EXPECT_EQ(refused.success.mean, 0.0);
  EXPECT_EQ(refused.success.sd, 0.0);
  EXPECT_EQ(refused.success.interval.upper, 0.0);
  EXPECT_TRUE(std::isfinite(refused.success.alpha) && refused.success.alpha > 0.0);
  EXPECT_LT(refused.success.distribution().Mean(), 1e-8) << "a valid Beta near the point mass";
  EXPECT_THAT(refused.success.note, testing::HasSubstr("down(arms)"));
  EXPECT_TRUE(refused.duration.quantiles.empty());
  // Assumed to hold: the pre-condition passes; the operating standing(self) does not.
  Hypotheses arms_down;
  arms_down.assume_true = {T("down(arms)")};
  PlanAssessment sitting = AssessOrDie("stretch", arms_down);
  EXPECT_EQ(sitting.success.mean, 0.0);
  EXPECT_THAT(sitting.success.note, testing::HasSubstr("standing(self)"));
  Hypotheses ready = arms_down;
  ready.assume_true.push_back(T("standing(self)"));
  EXPECT_NEAR(AssessOrDie("stretch", ready).success.mean, 0.5, 1e-12) << "grasp's Beta(1, 1)";
  // Without beliefs the conditions are undecided: assessed as if they held, and said.
  PlanAssessor blind(library_, model_, nullptr, AssessorOptions{});
  auto undecided = blind.Assess(T("stretch"), Context());
  ASSERT_TRUE(undecided) << undecided.error().message;
  EXPECT_NEAR(undecided->success.mean, 0.5, 1e-12);
  EXPECT_THAT(undecided->success.note, testing::HasSubstr("not checked (no beliefs)"));
  // check_conditions off (model snapshots): what it knows, whatever holds now.
  AssessorOptions knows;
  knows.check_conditions = false;
  auto known = PlanAssessor(library_, model_, &beliefs_, knows).Assess(T("stretch"), Context());
  ASSERT_TRUE(known) << known.error().message;
  EXPECT_NEAR(known->success.mean, 0.5, 1e-12);
  EXPECT_NE(known->method, AssessmentMethod::kConditionNotMet);
}

// The Nao library (nao/library/nao.yaml) with its initial beliefs and no experience.
class PlanConditions : public testing::Test {
 protected:
  void SetUp() override {
    auto library = ActionLibrary::LoadFile(std::string(SELFASSESS_SOURCE_DIR) +
                                           "/nao/library/nao.yaml");
    ASSERT_TRUE(library) << library.error().message;
    library_ = std::move(*library);
    beliefs_ = *library_->MakeInitialBeliefs();
  }
  // An assessor over the library and beliefs_ (which the test may change), its Monte
  // Carlo with `samples` samples.
  PlanAssessor Assessor(std::size_t samples) {
    AssessorOptions options;
    options.monte_carlo.samples = samples;
    return PlanAssessor(*library_, model_, &beliefs_, options);
  }

  std::optional<ActionLibrary> library_;
  BeliefStore beliefs_;
  PerformanceModel model_;
};

TEST_F(PlanConditions, ExerciseWithArmsUpCannotSucceed) {
  PlanAssessor assessor = Assessor(5000);
  auto arms_down = assessor.Assess(T("exercise"), Context());
  ASSERT_TRUE(arms_down) << arms_down.error().message;
  EXPECT_GT(arms_down->success.mean, 0.0);
  beliefs_.Retract(T("down(arms)"));
  auto arms_up = assessor.Assess(T("exercise"), Context());
  ASSERT_TRUE(arms_up) << arms_up.error().message;
  EXPECT_EQ(arms_up->success.mean, 0.0);
  EXPECT_THAT(arms_up->success.note, testing::HasSubstr("down(arms)"));
  // kick_ball's operating condition: a robot that is not standing is told it cannot.
  Hypotheses sitting;
  sitting.assume_false = {T("standing(self)")};
  auto kick = assessor.Assess(T("kick_ball"), Context(), sitting);
  ASSERT_TRUE(kick) << kick.error().message;
  EXPECT_EQ(kick->success.mean, 0.0);
}

TEST_F(PlanConditions, CompletedStepsAgreeWithInSitu) {
  // dance (its own prior 0.9) over seven steps on Beta(1, 1)s, raise(arms) and
  // lower(arms) twice each: "--completed 3" and in situ after three steps must both
  // scale by C_7 / C_3 (the steps done share unknowns with the rest).
  PlanAssessor assessor = Assessor(2000);
  auto baseline = assessor.Baseline(T("dance"), Context());
  ASSERT_TRUE(baseline) << baseline.error().message;
  for (int done : {1, 3, 6}) {
    auto in_situ = assessor.AssessInSitu(T("dance"), Context(), *baseline, Progress{done, 0.0});
    ASSERT_TRUE(in_situ) << in_situ.error().message;
    Hypotheses completed;
    completed.completed = done;
    auto what_if = assessor.Assess(T("dance"), Context(), completed);
    ASSERT_TRUE(what_if) << what_if.error().message;
    EXPECT_NEAR(what_if->success.mean, in_situ->success.mean, 1e-12) << done << " done";
    EXPECT_GT(what_if->success.mean, 0.9);
  }
}

TEST_F(PlanTest, CompletedStepsOfAComposedPlanAgreeWithInSitu) {
  // enter_twice: [look(left), look(right), look(left)] on Beta(1, 1)s:
  // P(rest | first done) = E[p_l^2] E[p_r] / E[p_l] = (1/6) / (1/2) = 1/3 (in situ's
  // exact conditioning), not the unconditional E[p_r] E[p_l] = 1/4.
  Hypotheses first;
  first.completed = 1;
  PlanAssessment what_if = AssessOrDie("enter_twice", first);
  EXPECT_NEAR(what_if.success.mean, 1.0 / 3.0, 1e-12) << what_if.success.note;
}

TEST_F(PlanTest, AStepWithControlStepsAndOnlyASuccessPriorGetsASimulatedDuration) {
  // search has a prior of its own (a leaf of the plan) but no runs and no
  // duration_prior: its duration is its plan's, look(left) once or twice (0.5 s each).
  PlanAssessment plan = AssessOrDie("search_and_grasp");
  EXPECT_NEAR(plan.success.mean, 0.8 * 0.5, 1e-12);
  // The band: a mixture of 0.5 s + 1 s and 1 s + 1 s (a second look after a failed
  // first), each with spread 0.2, so the median lies between 1.5 s and 2 s up to the
  // spread (1.58 s here); dropping grasp (0.5 s or 1 s) or the search (1 s) falls
  // below it, a third look above.
  EXPECT_GT(plan.duration.median_s, 1.4) << "about 0.5 s (or 1 s) and grasp's 1 s";
  EXPECT_LT(plan.duration.median_s, 2.2);
}

TEST_F(PlanTest, AnActionWithItsOwnModelIsALeafUnlessExpanded) {
  PlanAssessment own = AssessOrDie("glance");
  EXPECT_EQ(own.method, AssessmentMethod::kOwnModel);
  EXPECT_DOUBLE_EQ(own.success.mean, 0.9);
  PlanBuildOptions expand;
  expand.expand_root = true;
  ComposingSuccessEstimator success(library_, model_);
  DurationEstimator durations(library_, model_);
  DurationOptions failure_options;
  failure_options.failures = true;
  DurationEstimator failures(library_, model_, failure_options);
  const StepDurations step_durations{durations, failures};
  PlanBuilder builder(library_, model_, &beliefs_, success.estimator(), step_durations, expand);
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

TEST_F(PlanTest, InSituConditionsTheCurrentStepOnTheTimeItHasRun) {
  // grip succeeds 8 times in 10 after about 3 s and fails after about 0.5 s. Two
  // seconds into grip, a failure would almost surely have ended: the plan succeeds
  // about as often as its last step, look(left) on Beta(1, 1), instead of E[p] / 2.
  const double success_s[] = {2.6, 2.8, 2.9, 3.0, 3.0, 3.1, 3.2, 3.4};
  const double failure_s[] = {0.45, 0.55};
  for (double seconds : success_s) {
    ASSERT_TRUE(model_.Record(
        Observation{*Signature::Parse("grip"), Context(), Outcome::kSuccess, seconds}));
  }
  for (double seconds : failure_s) {
    ASSERT_TRUE(model_.Record(
        Observation{*Signature::Parse("grip"), Context(), Outcome::kFailure, seconds}));
  }
  AssessorOptions options;
  options.monte_carlo.samples = 40000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto baseline = assessor.Baseline(T("grip_and_look"), Context());
  ASSERT_TRUE(baseline) << baseline.error().message;
  EXPECT_NEAR(baseline->a_priori_mean, 0.75 * 0.5, 1e-12);
  auto fresh = assessor.AssessInSitu(T("grip_and_look"), Context(), *baseline, Progress{0, 0.0});
  ASSERT_TRUE(fresh) << fresh.error().message;
  EXPECT_NEAR(fresh->success.mean, 0.375, 1e-12);
  auto running =
      assessor.AssessInSitu(T("grip_and_look"), Context(), *baseline, Progress{0, 2.0});
  ASSERT_TRUE(running) << running.error().message;
  // Not quite 0.5: two failure runs leave the failure durations' spread uncertain (a
  // heavy-tailed predictive), so some failures could still be running at 2 s.
  EXPECT_GT(running->success.mean, 0.45) << running->success.note;
  EXPECT_LT(running->success.mean, 0.5 + 0.02) << running->success.note;
  EXPECT_THAT(running->success.note, testing::HasSubstr("has run 2 s"));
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

// glance has its own model (prior 0.9) over three unknown looks: the steps alone
// would fail 1 - E[p_l^2] E[p_r] = 1 - (1/3)(1/2) = 5/6 of the time, the action 1/10.
// The failure shares are scaled to 0.1, and an improvement follows the in situ rule.
TEST_F(PlanTest, ExplainScalesToTheActionsOwnModel) {
  AssessorOptions options;
  options.monte_carlo.samples = 40000;
  PlanAssessor assessor(library_, model_, &beliefs_, options);
  auto explanation = assessor.Explain(T("glance"), Context());
  ASSERT_TRUE(explanation) << explanation.error().message;
  EXPECT_DOUBLE_EQ(explanation->success, 0.9);
  double shares = 0.0;
  for (const StepRisk& risk : explanation->steps) shares += risk.failure_share;
  EXPECT_NEAR(shares, 0.1, 1e-9);
  ASSERT_TRUE(explanation->best_improvement);
  // Perfect look(left): the steps' success becomes E[p_r] = 1/2, so 0.9^(log 0.5 / log(1/6)).
  EXPECT_EQ(explanation->best_improvement->step, "look(left)");
  EXPECT_NEAR(explanation->best_improvement->success_if_perfect,
              std::pow(0.9, std::log(0.5) / std::log(1.0 / 6.0)), 1e-9);
  EXPECT_THAT(explanation->note, testing::HasSubstr("scaled to its own model"));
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
