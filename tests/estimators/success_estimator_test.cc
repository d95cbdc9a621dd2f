#include "estimators/success_estimator.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

class SuccessEstimatorTest : public testing::Test {
 protected:
  void RecordN(std::string_view signature, int successes, int failures,
               std::vector<std::string> context = {}) {
    for (int i = 0; i < successes + failures; ++i) {
      Observation observation{*Signature::Parse(signature), *Context::Parse(context),
                              i < successes ? Outcome::kSuccess : Outcome::kFailure, 1.0};
      ASSERT_TRUE(model_.Record(observation));
    }
  }
  SuccessEstimate EstimateOrDie(std::string_view action, std::vector<std::string> context = {}) {
    SuccessEstimator estimator(library_, model_);
    auto estimate = estimator.Estimate(T(action), *Context::Parse(context));
    EXPECT_TRUE(estimate.has_value()) << estimate.error().message;
    return estimate.value_or(SuccessEstimate{});
  }

  ActionLibrary library_ = LoadTestLibrary();
  PerformanceModel model_;
};

TEST_F(SuccessEstimatorTest, TheExplicitPriorAnswersFirst) {
  SuccessEstimate estimate = EstimateOrDie("dance");
  EXPECT_DOUBLE_EQ(estimate.mean, 0.9);
  EXPECT_DOUBLE_EQ(estimate.alpha, 4.5);
  EXPECT_DOUBLE_EQ(estimate.beta, 0.5);
  EXPECT_EQ(estimate.source, EstimateSource::kPrior);
  EXPECT_EQ(estimate.n, 0.0);
  EXPECT_TRUE(estimate.exact);
  EXPECT_THAT(estimate.prior, testing::HasSubstr("0.9"));
  EXPECT_LT(estimate.interval.lower, 0.9);
  EXPECT_GT(estimate.interval.upper, 0.9);
}

TEST_F(SuccessEstimatorTest, OneSuccessGivesThePapersAPosterioriAnswer) {
  RecordN("dance", 1, 0);
  SuccessEstimate estimate = EstimateOrDie("dance");
  EXPECT_NEAR(estimate.mean, 0.91667, 5e-6);
  EXPECT_DOUBLE_EQ(estimate.alpha, 5.5);
  EXPECT_DOUBLE_EQ(estimate.beta, 0.5);
  EXPECT_EQ(estimate.source, EstimateSource::kSignature);
  EXPECT_EQ(estimate.n, 1.0);
}

TEST_F(SuccessEstimatorTest, AnUnknownPrimitiveIsUniform) {
  SuccessEstimate estimate = EstimateOrDie("raise(arms)");
  EXPECT_DOUBLE_EQ(estimate.mean, 0.5);
  EXPECT_EQ(estimate.source, EstimateSource::kDefault);
  EXPECT_NEAR(estimate.interval.lower, 0.05, 1e-12);
}

TEST_F(SuccessEstimatorTest, AContextCellAnswersWhenThatContextWasSeen) {
  RecordN("raise(arms)", 1, 3, {"floor=carpet"});
  RecordN("raise(arms)", 5, 0, {"floor=tile"});
  SuccessEstimate carpet = EstimateOrDie("raise(arms)", {"floor=carpet"});
  EXPECT_EQ(carpet.source, EstimateSource::kContext);
  EXPECT_EQ(carpet.n, 4.0);
  SuccessEstimate unseen = EstimateOrDie("raise(arms)", {"floor=grass"});
  EXPECT_EQ(unseen.source, EstimateSource::kSignature);
  EXPECT_EQ(unseen.n, 9.0);
}

TEST_F(SuccessEstimatorTest, AContextCellBorrowsStrengthFromItsSiblings) {
  // Eight floor values with similar rates: the concentration is large, so a sparse
  // cell (one failure) is pulled towards the signature level instead of its own 0/1.
  for (const char* floor : {"a", "b", "c", "d", "e", "f", "g"}) {
    RecordN("raise(arms)", 16, 4, {std::string("floor=") + floor});
  }
  RecordN("raise(arms)", 0, 1, {"floor=h"});
  SuccessEstimate sparse = EstimateOrDie("raise(arms)", {"floor=h"});
  EXPECT_EQ(sparse.source, EstimateSource::kContext);
  EXPECT_EQ(sparse.n, 1.0);
  EXPECT_GT(sparse.mean, 0.6) << "no pooling would give Beta(1, 2): mean 1/3";
  SuccessEstimate rich = EstimateOrDie("raise(arms)", {"floor=a"});
  // Both cells update the same pooled prior, Beta(kappa m, kappa (1 - m)) with m the
  // signature level's mean (1 + 112) / (2 + 141) = 113/143 = 0.7902 (Beta(1, 1) and all
  // 141 runs): their posteriors differ by their own counts exactly, and a posterior
  // mean lies between the prior's m and the cell's own rate 16/20 = 0.8.
  EXPECT_NEAR(rich.alpha - 16.0, sparse.alpha, 1e-12);
  EXPECT_NEAR(rich.beta - 4.0, sparse.beta - 1.0, 1e-12);
  const double kappa = sparse.alpha + sparse.beta - 1.0;  // sparse: 0 of 1
  EXPECT_NEAR(sparse.alpha / kappa, 113.0 / 143.0, 1e-12)
      << "the prior is centred on the signature level";
  EXPECT_GT(rich.mean, 113.0 / 143.0);
  EXPECT_LT(rich.mean, 0.8);
  EXPECT_THAT(sparse.prior, testing::HasSubstr("empirical Bayes"));
}

TEST_F(SuccessEstimatorTest, DistinctContextsKeepTheirOwnRates) {
  RecordN("raise(arms)", 28, 2, {"clutter=low"});
  RecordN("raise(arms)", 6, 24, {"clutter=high"});
  SuccessEstimate low = EstimateOrDie("raise(arms)", {"clutter=low"});
  SuccessEstimate high = EstimateOrDie("raise(arms)", {"clutter=high"});
  EXPECT_GT(low.mean, 0.8);
  EXPECT_LT(high.mean, 0.3);
  EXPECT_LT(high.interval.upper, low.interval.lower);
}

TEST_F(SuccessEstimatorTest, TheExplicitPriorStaysExactWhateverTheContexts) {
  RecordN("dance", 3, 0, {"floor=carpet"});
  RecordN("dance", 0, 3, {"floor=tile"});
  SuccessEstimate overall = EstimateOrDie("dance");
  EXPECT_DOUBLE_EQ(overall.alpha, 4.5 + 3.0);
  EXPECT_DOUBLE_EQ(overall.beta, 0.5 + 3.0);
  EXPECT_EQ(overall.source, EstimateSource::kSignature);
  EXPECT_EQ(EstimateOrDie("dance", {"floor=carpet"}).source, EstimateSource::kContext);
}

TEST_F(SuccessEstimatorTest, OneSeenValueAddsNothingToTheSignatureLevel) {
  RecordN("raise(arms)", 3, 1, {"floor=carpet"});
  SuccessEstimate estimate = EstimateOrDie("raise(arms)", {"floor=carpet"});
  EXPECT_EQ(estimate.source, EstimateSource::kSignature);
  EXPECT_THAT(estimate.note, testing::HasSubstr("only floor value"));
  EXPECT_DOUBLE_EQ(estimate.alpha, 4.0);
}

TEST_F(SuccessEstimatorTest, AnUnseenArgumentIsAnsweredByItsPooledAction) {
  RecordN("raise(arms)", 18, 2);
  RecordN("raise(leftarm)", 17, 3);
  SuccessEstimate unseen = EstimateOrDie("raise(rightarm)");
  EXPECT_EQ(unseen.source, EstimateSource::kAction);
  // The pooled prior's mean is (1 + 35) / (2 + 40) on a Beta(1, 1) base, exactly: only
  // its concentration is fitted. The bound is rounding only.
  EXPECT_NEAR(unseen.mean, 36.0 / 42.0, 1e-12) << "the pooled mean, on a Beta(1, 1) base";
  EXPECT_EQ(unseen.n, 40.0);
  EXPECT_THAT(unseen.prior, testing::HasSubstr("pooled over 2 signatures"));
  // The seen ones are their own data on the pooled prior.
  SuccessEstimate seen = EstimateOrDie("raise(arms)");
  EXPECT_EQ(seen.source, EstimateSource::kSignature);
  EXPECT_THAT(seen.prior, testing::HasSubstr("pooled"));
}

TEST_F(SuccessEstimatorTest, SeveralFeaturesAreAnsweredByTheLogisticModel) {
  RecordN("raise(arms)", 45, 5, {"clutter=low", "light=bright"});
  RecordN("raise(arms)", 40, 10, {"clutter=low", "light=dim"});
  RecordN("raise(arms)", 20, 30, {"clutter=high", "light=bright"});
  RecordN("raise(arms)", 15, 35, {"clutter=high", "light=dim"});
  SuccessEstimate good = EstimateOrDie("raise(arms)", {"clutter=low", "light=bright"});
  SuccessEstimate bad = EstimateOrDie("raise(arms)", {"clutter=high", "light=dim"});
  EXPECT_EQ(good.source, EstimateSource::kLogistic);
  EXPECT_FALSE(good.exact);
  EXPECT_GT(good.mean, 0.8);
  EXPECT_LT(bad.mean, 0.4);
  EXPECT_EQ(good.n, 200.0);
  EXPECT_LE(good.interval.lower, good.mean);
  EXPECT_GE(good.interval.upper, good.mean);
  SuccessEstimate numeric = EstimateOrDie("raise(arms)", {"battery=0.4"});
  EXPECT_EQ(numeric.source, EstimateSource::kLogistic);
  EXPECT_THAT(numeric.note, testing::HasSubstr("never seen"));
  // The highest-density interval is of the logistic posterior too (not of its
  // moment-matched Beta): no longer than its equal-tailed interval, and that interval
  // when highest_density is off.
  const SuccessEstimate* shortest = &bad;
  EXPECT_LE(shortest->hdi.upper - shortest->hdi.lower,
            shortest->interval.upper - shortest->interval.lower + 1e-12);
  EXPECT_GT(shortest->hdi.upper - shortest->hdi.lower,
            0.9 * (shortest->interval.upper - shortest->interval.lower));
  EstimatorOptions equal_tailed;
  equal_tailed.highest_density = false;
  auto plain = SuccessEstimator(library_, model_, equal_tailed)
                   .Estimate(T("raise(arms)"), *Context::Parse({"clutter=high", "light=dim"}));
  ASSERT_TRUE(plain) << plain.error().message;
  EXPECT_EQ(plain->hdi.lower, plain->interval.lower);
  EXPECT_EQ(plain->hdi.upper, plain->interval.upper);
}

// A logistic model that cannot be fitted (a feature recorded both as a category and as
// a number) falls back to the signature level and says why, not "did not converge".
TEST_F(SuccessEstimatorTest, ALogisticFitThatCannotBeMadeSaysWhy) {
  RecordN("raise(arms)", 3, 1, {"battery=low"});
  RecordN("raise(arms)", 2, 2, {"battery=0.4"});
  SuccessEstimate estimate = EstimateOrDie("raise(arms)", {"battery=0.4", "light=dim"});
  EXPECT_EQ(estimate.source, EstimateSource::kSignature);
  EXPECT_THAT(estimate.note, testing::HasSubstr("cannot be fitted"));
  EXPECT_THAT(estimate.note, testing::HasSubstr("battery"));
  EXPECT_DOUBLE_EQ(estimate.mean, 6.0 / 10.0);
}

TEST_F(SuccessEstimatorTest, ThresholdAndLevelAreReported) {
  EstimatorOptions options;
  options.level = 0.95;
  options.threshold = 0.8;
  SuccessEstimator estimator(library_, model_, options);
  auto estimate = estimator.Estimate(T("dance"));
  ASSERT_TRUE(estimate);
  EXPECT_EQ(estimate->level, 0.95);
  ASSERT_TRUE(estimate->probability_above);
  EXPECT_NEAR(*estimate->probability_above,
              1.0 - estimate->distribution().Cdf(0.8), 1e-12);
}

TEST_F(SuccessEstimatorTest, BadQueriesAreClearErrors) {
  SuccessEstimator estimator(library_, model_);
  auto unknown = estimator.Estimate(T("fly"));
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(unknown.error().message, testing::HasSubstr("fly"));
  auto bad_argument = estimator.Estimate(T("raise(tail)"));
  ASSERT_FALSE(bad_argument);
  EXPECT_EQ(bad_argument.error().code, ErrorCode::kNotFound);
  auto variable = estimator.Estimate(T("raise(?part)"));
  ASSERT_FALSE(variable);
  EXPECT_EQ(variable.error().code, ErrorCode::kInvalidArgument);
  EstimatorOptions bad_options;
  bad_options.level = 1.5;
  SuccessEstimator bad_level(library_, model_, bad_options);
  auto level = bad_level.Estimate(T("dance"));
  ASSERT_FALSE(level);
  EXPECT_THAT(level.error().message, testing::HasSubstr("1.5"));
}

// Without a composition handed in (estimators/composed_prior.h), a script's prior is
// uniform and says why: the estimator never composes a plan itself.
TEST_F(SuccessEstimatorTest, AScriptWithoutACompositionGivenHasAUniformPrior) {
  SuccessEstimator estimator(library_, model_);
  auto prior = estimator.PriorOf(*Signature::Parse("wave"));
  ASSERT_TRUE(prior) << prior.error().message;
  EXPECT_EQ(prior->source, EstimateSource::kDefault);
  EXPECT_DOUBLE_EQ(prior->beta.alpha(), 1.0);
  EXPECT_DOUBLE_EQ(prior->beta.beta(), 1.0);
  EXPECT_THAT(prior->description, testing::HasSubstr("no composition"));
  auto estimate = estimator.Estimate(T("wave"));
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_EQ(estimate->source, EstimateSource::kDefault);
  EXPECT_DOUBLE_EQ(estimate->mean, 0.5);
}

// A composition that is handed in is what the prior of a script is made of: a fake at
// the seam gives the moments, and the estimator caps their Beta at strength 2.
TEST_F(SuccessEstimatorTest, AScriptsPriorIsTheCompositionHandedIn) {
  class FixedComposition : public ComposedPrior {
   public:
    Result<Composition> Compose(const Term& script, int depth) const override {
      ++calls;
      last_script = script.ToString();
      last_depth = depth;
      // Mean 0.6, variance 0.0024: the moment-matched strength is 0.24/0.0024 - 1 = 99.
      return Composition{ComposedMoments{0.6, 0.36 + 0.0024}, ""};
    }
    mutable int calls = 0;
    mutable std::string last_script;
    mutable int last_depth = -1;
  };
  FixedComposition composition;
  RecordN("wave", 1, 0);
  SuccessEstimator estimator(library_, model_, {}, &composition);
  auto prior = estimator.PriorOf(*Signature::Parse("wave"));
  ASSERT_TRUE(prior) << prior.error().message;
  EXPECT_EQ(composition.last_script, "wave");
  EXPECT_EQ(composition.last_depth, 0);
  EXPECT_EQ(prior->source, EstimateSource::kComposed);
  EXPECT_NEAR(prior->beta.Mean(), 0.6, 1e-12);
  EXPECT_NEAR(prior->beta.strength(), 2.0, 1e-12) << "capped at composed_prior_max_strength";
  // A script with neither runs nor pooled siblings needs no prior to say it has no model
  // of its own: the composition is not asked.
  composition.calls = 0;
  auto own = estimator.EstimateOwn(T("wave_twice"));
  ASSERT_TRUE(own) << own.error().message;
  EXPECT_FALSE(own->has_value());
  EXPECT_EQ(composition.calls, 0);
}

TEST(SuccessEstimatorLibrary, AScriptThatIncludesItselfIsRejectedWhenLoaded) {
  auto library = ActionLibrary::LoadString("robot: {name: R}\nactions:\n  - name: a\n"
                                           "    steps: [b]\n  - name: b\n    steps: [a]\n",
                                           "loop.yaml");
  ASSERT_FALSE(library);
  EXPECT_THAT(library.error().message, testing::HasSubstr("a/0 -> b/0 -> a/0"));
}

// Every field a caller reads, compared exactly.
void ExpectSameEstimate(const SuccessEstimate& a, const SuccessEstimate& b) {
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.sd, b.sd);
  EXPECT_EQ(a.interval.lower, b.interval.lower);
  EXPECT_EQ(a.interval.upper, b.interval.upper);
  EXPECT_EQ(a.hdi.lower, b.hdi.lower);
  EXPECT_EQ(a.hdi.upper, b.hdi.upper);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.prior, b.prior);
  EXPECT_EQ(a.note, b.note);
  EXPECT_EQ(a.probability_above, b.probability_above);
}

// A long-lived estimator remembers a Beta's summary (its quantiles and highest-density
// interval) and each signature's prior; a new run changes the Beta (a new key) and the
// model's version (the priors are remade), so the answer is then a fresh estimator's.
TEST_F(SuccessEstimatorTest, RememberedSummariesAndPriorsFollowTheModel) {
  RecordN("raise(arms)", 30, 6);
  RecordN("raise(leftarm)", 10, 2);
  EstimatorOptions options;
  options.threshold = 0.7;
  SuccessEstimator estimator(library_, model_, options);
  auto first = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_EQ(first->source, EstimateSource::kSignature);
  ASSERT_THAT(first->prior, testing::HasSubstr("pooled over 2 signatures"));
  auto again = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(again);
  EXPECT_GE(estimator.summary_hits(), 1u);
  EXPECT_GE(estimator.prior_hits(), 1u);
  ExpectSameEstimate(*again, *first);

  // A sibling's runs move the pooled prior of raise(arms) while its own counts stand.
  RecordN("raise(rightarm)", 2, 10);
  auto after_sibling = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(after_sibling);
  EXPECT_THAT(after_sibling->prior, testing::HasSubstr("pooled over 3 signatures"));
  EXPECT_NE(after_sibling->mean, first->mean);
  SuccessEstimator fresh(library_, model_, options);
  ExpectSameEstimate(*after_sibling, *fresh.Estimate(T("raise(arms)")));

  // Its own run: a new Beta.
  RecordN("raise(arms)", 0, 1);
  auto after_own = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(after_own);
  EXPECT_EQ(after_own->n, 37.0);
  SuccessEstimator fresh_again(library_, model_, options);
  ExpectSameEstimate(*after_own, *fresh_again.Estimate(T("raise(arms)")));
}

}  // namespace
}  // namespace selfassess
