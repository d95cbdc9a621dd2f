// The composed prior of a script (plans/plan_composition.h) and the composed answer for
// a script without a model of its own (PlanAssessor): its plan's exact moments.
#include "plans/plan_composition.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "plans/plan_assessor.h"
#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

class PlanCompositionTest : public testing::Test {
 protected:
  void RecordN(std::string_view signature, int successes, int failures) {
    for (int i = 0; i < successes + failures; ++i) {
      Observation observation{*Signature::Parse(signature),
                              {},
                              i < successes ? Outcome::kSuccess : Outcome::kFailure,
                              1.0};
      ASSERT_TRUE(model_.Record(observation));
    }
  }
  // The assessor's answer for a script without a model of its own: its composition.
  SuccessEstimate EstimateOrDie(std::string_view action, AssessorOptions options = {}) {
    options.durations = false;
    PlanAssessor assessor(library_, model_, /*beliefs=*/nullptr, options);
    auto assessment = assessor.Assess(T(action), Context());
    EXPECT_TRUE(assessment.has_value()) << assessment.error().message;
    return assessment ? assessment->success : SuccessEstimate{};
  }

  ActionLibrary library_ = LoadTestLibrary();
  PerformanceModel model_;
};

TEST_F(PlanCompositionTest, AScriptWithoutAPriorComposesItsSteps) {
  // wave = raise(arms), lower(arms): independent Beta(1,1) each, product mean 1/4;
  // E[X^2] = (1/3)^2, so Var = 1/9 - 1/16.
  SuccessEstimate estimate = EstimateOrDie("wave");
  EXPECT_EQ(estimate.source, EstimateSource::kComposed);
  EXPECT_DOUBLE_EQ(estimate.mean, 0.25);
  EXPECT_NEAR(estimate.sd, std::sqrt(1.0 / 9.0 - 1.0 / 16.0), 1e-12);
  EXPECT_FALSE(estimate.exact);
}

TEST_F(PlanCompositionTest, RepeatedSignaturesShareOneProbability) {
  // wave_twice = raise, lower, raise, lower: E[p_r^2] E[p_l^2] = (1/3)(1/3), not 1/16.
  SuccessEstimate estimate = EstimateOrDie("wave_twice");
  EXPECT_NEAR(estimate.mean, 1.0 / 9.0, 1e-12);
  // E[p^4] for Beta(1,1) is 1/5, so E[X^2] = 1/25.
  EXPECT_NEAR(estimate.sd * estimate.sd, 1.0 / 25.0 - 1.0 / 81.0, 1e-12);
}

TEST_F(PlanCompositionTest, StepsWithExperienceEnterTheComposition) {
  RecordN("raise(arms)", 8, 0);
  RecordN("lower(arms)", 3, 1);
  SuccessEstimate estimate = EstimateOrDie("wave");
  EXPECT_NEAR(estimate.mean, (9.0 / 10.0) * (4.0 / 6.0), 1e-12);
  EXPECT_EQ(estimate.n, 12.0);
}

TEST_F(PlanCompositionTest, AComposedPriorIsCappedSoExperienceDominates) {
  RecordN("raise(arms)", 50, 0);
  RecordN("lower(arms)", 50, 0);
  RecordN("wave", 0, 3);
  ComposingSuccessEstimator estimator(library_, model_);
  auto prior = estimator.estimator().PriorOf(*Signature::Parse("wave"));
  ASSERT_TRUE(prior);
  EXPECT_EQ(prior->source, EstimateSource::kComposed);
  EXPECT_NEAR(prior->beta.strength(), 2.0, 1e-9);
  auto estimate = estimator.estimator().Estimate(T("wave"));
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_EQ(estimate->source, EstimateSource::kSignature);
  EXPECT_LT(estimate->mean, 0.5) << "three failures outweigh a prior of strength 2";
}

TEST_F(PlanCompositionTest, CompositionDeeperThanTheLimitIsAnError) {
  AssessorOptions options;
  options.build.max_depth = 1;
  PlanAssessor assessor(library_, model_, nullptr, options);
  auto estimate = assessor.Assess(T("wave_twice"), Context());
  ASSERT_FALSE(estimate);
  EXPECT_EQ(estimate.error().code, ErrorCode::kLimitExceeded);
  EXPECT_THAT(estimate.error().message, testing::HasSubstr("deeper than 1"));
}

// The priors of scripts composed inside the priors of scripts stop at the limit too,
// through the composition's depth: a chain of scripts with runs of their own.
TEST_F(PlanCompositionTest, PriorsComposedInsidePriorsStopAtTheLimit) {
  RecordN("wave", 1, 0);
  RecordN("wave_twice", 1, 0);
  EstimatorOptions options;
  PlanBuildOptions build;
  build.max_depth = 1;
  ComposingSuccessEstimator estimator(library_, model_, options, build);
  // wave_twice's prior composes wave (one script deeper), whose own prior composes
  // raise and lower (two deeper): beyond max_depth 1.
  auto prior = estimator.estimator().PriorOf(*Signature::Parse("wave_twice"));
  ASSERT_FALSE(prior);
  EXPECT_EQ(prior.error().code, ErrorCode::kLimitExceeded);
  build.max_depth = 2;
  ComposingSuccessEstimator deep_enough(library_, model_, options, build);
  EXPECT_TRUE(deep_enough.estimator().PriorOf(*Signature::Parse("wave_twice")));
}

// A script with control steps and experience of its own: its prior is its plan's
// composition (exact, moment-matched, capped), not a uniform Beta(1, 1).
TEST(PlanCompositionControlSteps, AControlStepScriptsPriorIsItsComposedPlan) {
  auto library = ActionLibrary::LoadString(
      "robot: {name: R}\nactions:\n  - name: kick\n    primitive: true\n"
      "  - name: score\n    steps:\n      - retry: kick\n        attempts: 2\n"
      "  - name: sit\n    primitive: true\n"
      "  - name: settle\n    steps:\n      - if: [tired(self)]\n        then: [sit]\n",
      "control.yaml");
  ASSERT_TRUE(library) << library.error().message;
  PerformanceModel model;
  ASSERT_TRUE(model.Record({*Signature::Parse("score"), {}, Outcome::kSuccess, 1.0}));
  ASSERT_TRUE(model.Record({*Signature::Parse("settle"), {}, Outcome::kSuccess, 1.0}));
  ComposingSuccessEstimator composing(*library, model);
  const SuccessEstimator& estimator = composing.estimator();
  // score = 1 - (1 - p)^2 with p ~ Beta(1, 1): E = 1 - 1/3 = 2/3; E[S^2] = E[(2p -
  // p^2)^2] = 4/3 - 4/4 + 1/5 = 8/15, so Var = 8/15 - 4/9 = 4/45 and the moment-matched
  // strength is m(1 - m)/Var - 1 = (2/9)/(4/45) - 1 = 1.5: Beta(1, 0.5), updated to
  // Beta(2, 0.5).
  auto prior = estimator.PriorOf(*Signature::Parse("score"));
  ASSERT_TRUE(prior) << prior.error().message;
  EXPECT_EQ(prior->source, EstimateSource::kComposed);
  EXPECT_NEAR(prior->beta.alpha(), 1.0, 1e-12);
  EXPECT_NEAR(prior->beta.beta(), 0.5, 1e-12);
  auto estimate = estimator.Estimate(T("score"));
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_EQ(estimate->source, EstimateSource::kSignature);
  EXPECT_NEAR(estimate->mean, 2.0 / 2.5, 1e-12);
  // An `if` decided by beliefs has no composition without them: uniform, saying why.
  auto settle = estimator.PriorOf(*Signature::Parse("settle"));
  ASSERT_TRUE(settle) << settle.error().message;
  EXPECT_EQ(settle->source, EstimateSource::kDefault);
  EXPECT_THAT(settle->description, testing::HasSubstr("tired(self)"));
}

// A `choose ... by: duration` inside a composed prior is ranked by the steps' real
// durations: the fast alternative (median 1 s) over the slow one (median 10 s). Ranked
// on default durations, the two would tie and the first (slow) would be taken.
TEST(PlanCompositionChoose, AChoiceByDurationUsesTheStepsDurations) {
  auto library = ActionLibrary::LoadString(
      "robot: {name: R}\nactions:\n"
      "  - name: slow\n    primitive: true\n    prior: {mean: 0.9, strength: 10}\n"
      "    duration_prior: {median_s: 10, spread: 0.1}\n"
      "  - name: fast\n    primitive: true\n    prior: {mean: 0.1, strength: 10}\n"
      "    duration_prior: {median_s: 1, spread: 0.1}\n"
      "  - name: pick\n    steps:\n      - choose:\n          - [slow]\n          - [fast]\n"
      "        by: duration\n",
      "choose.yaml");
  ASSERT_TRUE(library) << library.error().message;
  PerformanceModel model;
  ASSERT_TRUE(model.Record({*Signature::Parse("pick"), {}, Outcome::kSuccess, 1.0}));
  ComposingSuccessEstimator composing(*library, model);
  auto prior = composing.estimator().PriorOf(*Signature::Parse("pick"));
  ASSERT_TRUE(prior) << prior.error().message;
  EXPECT_EQ(prior->source, EstimateSource::kComposed);
  // One leaf, fast's Beta(1, 9): the composed mean is fast's 0.1 exactly.
  EXPECT_NEAR(prior->beta.Mean(), 0.1, 1e-12);
}

// The composition is computed once per script and model version, however often the
// estimator asks: the second answer is the first, and a new run changes it.
TEST_F(PlanCompositionTest, ACompositionIsKeptUntilTheModelChanges) {
  RecordN("wave", 1, 0);
  ComposingSuccessEstimator estimator(library_, model_);
  auto first = estimator.estimator().PriorOf(*Signature::Parse("wave"));
  auto again = estimator.estimator().PriorOf(*Signature::Parse("wave"));
  ASSERT_TRUE(first && again);
  EXPECT_EQ(first->beta.alpha(), again->beta.alpha());
  RecordN("raise(arms)", 0, 5);
  auto after = estimator.estimator().PriorOf(*Signature::Parse("wave"));
  ASSERT_TRUE(after);
  EXPECT_LT(after->beta.Mean(), first->beta.Mean()) << "raise(arms) failed five times";
}

}  // namespace
}  // namespace selfassess
