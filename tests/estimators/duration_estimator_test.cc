#include "estimators/duration_estimator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

class DurationEstimatorTest : public testing::Test {
 protected:
  void Run(std::string_view signature, Outcome outcome, double duration_s,
           std::vector<std::string> context = {}) {
    ASSERT_TRUE(model_.Record(Observation{
        *Signature::Parse(signature), *Context::Parse(context), outcome, duration_s}));
  }
  DurationEstimate EstimateOrDie(std::string_view action,
                                 std::vector<std::string> context = {},
                                 DurationOptions options = {}) {
    DurationEstimator estimator(library_, model_, options);
    auto estimate = estimator.Estimate(T(action), *Context::Parse(context));
    EXPECT_TRUE(estimate.has_value()) << estimate.error().message;
    return estimate.value_or(DurationEstimate{});
  }
  double Quantile(const DurationEstimate& estimate, double q) {
    for (const auto& [level, seconds] : estimate.quantiles) {
      if (level == q) return seconds;
    }
    ADD_FAILURE() << "no quantile " << q;
    return 0.0;
  }

  ActionLibrary library_ = LoadTestLibrary();
  PerformanceModel model_;
};

TEST_F(DurationEstimatorTest, ThePriorAloneAnswersFirst) {
  // raise has duration_prior {median_s: 1.0, spread: 0.3}.
  DurationEstimate estimate = EstimateOrDie("raise(arms)");
  EXPECT_EQ(estimate.source, EstimateSource::kPrior);
  EXPECT_NEAR(estimate.median_s, 1.0, 1e-9);
  EXPECT_EQ(estimate.quantiles.size(), 3u);
  EXPECT_LT(Quantile(estimate, 0.1), 1.0);
  EXPECT_GT(Quantile(estimate, 0.9), 1.0);
  EXPECT_EQ(EstimateOrDie("lower(arms)").source, EstimateSource::kDefault);
}

TEST_F(DurationEstimatorTest, RunsMoveTheSignatureLevel) {
  for (int i = 0; i < 20; ++i) Run("raise(arms)", Outcome::kSuccess, 2.0);
  DurationEstimate estimate = EstimateOrDie("raise(arms)");
  EXPECT_EQ(estimate.source, EstimateSource::kSignature);
  EXPECT_EQ(estimate.n, 20.0);
  EXPECT_NEAR(estimate.median_s, 2.0, 0.1);
}

TEST_F(DurationEstimatorTest, FailedRunsAreKeptApart) {
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0);
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kFailure, 5.0);
  DurationOptions failures;
  failures.failures = true;
  EXPECT_LT(EstimateOrDie("raise(arms)").median_s, 1.2);
  EXPECT_GT(EstimateOrDie("raise(arms)", {}, failures).median_s, 4.0);
}

TEST_F(DurationEstimatorTest, TimeoutsAreCensoredNotDropped) {
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0);
  DurationEstimate without = EstimateOrDie("raise(arms)");
  for (int i = 0; i < 6; ++i) Run("raise(arms)", Outcome::kTimeout, 1.5);
  DurationEstimate with = EstimateOrDie("raise(arms)");
  EXPECT_TRUE(with.censored_fit);
  EXPECT_EQ(with.censored, 6.0);
  EXPECT_GT(with.median_s, without.median_s);
}

TEST_F(DurationEstimatorTest, ContextCellsArePooledTowardsTheSignature) {
  for (const char* floor : {"a", "b", "c", "d"}) {
    for (int i = 0; i < 10; ++i)
      Run("raise(arms)", Outcome::kSuccess, 1.0, {std::string("floor=") + floor});
  }
  for (int i = 0; i < 10; ++i)
    Run("raise(arms)", Outcome::kSuccess, 4.0, {"floor=grass"});
  DurationEstimate grass = EstimateOrDie("raise(arms)", {"floor=grass"});
  EXPECT_EQ(grass.source, EstimateSource::kContext);
  EXPECT_GT(grass.median_s, 3.0)
      << "a well-observed, different cell follows its own runs";
  EXPECT_THAT(grass.prior, testing::HasSubstr("empirical Bayes"));
  DurationEstimate unseen = EstimateOrDie("raise(arms)", {"floor=sand"});
  EXPECT_EQ(unseen.source, EstimateSource::kSignature);
  EXPECT_THAT(unseen.note, testing::HasSubstr("no runs in floor=sand"));
}

TEST_F(DurationEstimatorTest, AnUnseenArgumentUsesItsAction) {
  for (int i = 0; i < 5; ++i) Run("look(left)", Outcome::kSuccess, 0.5);
  DurationEstimate estimate = EstimateOrDie("look(up)");
  EXPECT_EQ(estimate.source, EstimateSource::kAction);
  EXPECT_NEAR(estimate.median_s, 0.5, 0.2);
}

TEST_F(DurationEstimatorTest, AScriptSumsItsSteps) {
  // wave = raise(arms) + lower(arms); with 30 runs each of 1 s and 2 s the sum is
  // about 3 s.
  for (int i = 0; i < 30; ++i) {
    Run("raise(arms)", Outcome::kSuccess, 1.0);
    Run("lower(arms)", Outcome::kSuccess, 2.0);
  }
  DurationOptions options;
  options.within_s = 3.5;
  DurationEstimate estimate = EstimateOrDie("wave", {}, options);
  EXPECT_EQ(estimate.source, EstimateSource::kComposed);
  EXPECT_NEAR(estimate.median_s, 3.0, 0.2);
  ASSERT_TRUE(estimate.probability_within);
  EXPECT_GT(*estimate.probability_within, 0.5);
  // After runs of its own, the script's composed duration is only its prior.
  for (int i = 0; i < 10; ++i) Run("wave", Outcome::kSuccess, 6.0);
  DurationEstimate own = EstimateOrDie("wave");
  EXPECT_EQ(own.source, EstimateSource::kSignature);
  EXPECT_GT(own.median_s, 5.0);
}

TEST_F(DurationEstimatorTest, BadOptionsAndTermsAreErrors) {
  DurationOptions bad;
  bad.quantiles = {0.5, 1.0};
  DurationEstimator estimator(library_, model_, bad);
  auto estimate = estimator.Estimate(T("raise(arms)"));
  ASSERT_FALSE(estimate);
  EXPECT_EQ(estimate.error().code, ErrorCode::kInvalidArgument);
  DurationEstimator plain(library_, model_);
  EXPECT_EQ(plain.Estimate(T("fly")).error().code, ErrorCode::kNotFound);
}

// In the fallback tests below, fifty time-outs at 60 s against three runs of about
// 1 s cannot be fitted in one Ceres iteration (as in censored_duration_fit_test.cc).
TEST_F(DurationEstimatorTest, AFailedSignatureFitFallsBackToThePriorAndSaysSo) {
  // Regression: the closed form without the censored runs used to answer as
  // "signature" (biased short). raise(arms) is its action's only signature, so the
  // action's runs are the same and fail too: the duration_prior answers.
  for (double seconds : {1.0, 1.1, 0.9}) Run("raise(arms)", Outcome::kSuccess, seconds);
  for (int i = 0; i < 50; ++i) Run("raise(arms)", Outcome::kTimeout, 60.0);
  DurationOptions failing;
  failing.censored_fit.max_iterations = 1;
  for (std::vector<std::string> context :
       {std::vector<std::string>{}, std::vector<std::string>{"floor=wood"}}) {
    DurationEstimate estimate = EstimateOrDie("raise(arms)", context, failing);
    EXPECT_EQ(estimate.source, EstimateSource::kPrior);
    EXPECT_FALSE(estimate.fit_failed) << "the prior alone needs no fit";
    EXPECT_NEAR(estimate.median_s, 1.0, 1e-9) << "the duration_prior's median";
    EXPECT_THAT(estimate.note,
                testing::HasSubstr("the censored fit of raise(arms) failed"));
    EXPECT_THAT(estimate.note, testing::HasSubstr("answered by the prior alone"));
    EXPECT_FALSE(std::isnan(estimate.mean_s));
    for (const auto& [q, seconds] : estimate.quantiles)
      EXPECT_TRUE(std::isfinite(seconds));
  }
  // With the default options the same runs are fitted at the signature level.
  DurationEstimate fitted = EstimateOrDie("raise(arms)");
  EXPECT_EQ(fitted.source, EstimateSource::kSignature);
  EXPECT_TRUE(fitted.censored_fit);
  EXPECT_GT(fitted.median_s, 2.0);
}

TEST_F(DurationEstimatorTest, AFailedFitWalksThroughTheActionLevel) {
  // look(left) cannot be fitted; look(right) has plain runs, so the action level is
  // tried next (pooled over both, which holds the same time-outs and fails too), then
  // the weak default: every step is in the note, nothing is NaN.
  for (double seconds : {1.0, 1.1, 0.9}) Run("look(left)", Outcome::kSuccess, seconds);
  for (int i = 0; i < 50; ++i) Run("look(left)", Outcome::kTimeout, 60.0);
  for (double seconds : {0.5, 0.6, 0.4}) Run("look(right)", Outcome::kSuccess, seconds);
  DurationOptions failing;
  failing.censored_fit.max_iterations = 1;
  DurationEstimate estimate = EstimateOrDie("look(left)", {}, failing);
  EXPECT_EQ(estimate.source, EstimateSource::kDefault);
  EXPECT_NEAR(estimate.median_s, 1.0, 1e-9) << "the weak default's median";
  EXPECT_THAT(estimate.note, testing::HasSubstr("the censored fit of look(left) failed"));
  EXPECT_THAT(estimate.note,
              testing::HasSubstr("every look signature's runs failed too"));
  EXPECT_FALSE(std::isnan(estimate.mean_s));
  // look(right) has no censored runs of its own, but its prior is pooled towards an
  // action level that cannot be fitted: it keeps its own prior and says why.
  DurationEstimate right = EstimateOrDie("look(right)", {}, failing);
  EXPECT_EQ(right.source, EstimateSource::kSignature);
  EXPECT_THAT(right.note, testing::HasSubstr("is not pooled towards them"));
  EXPECT_NEAR(right.median_s, 0.5, 0.1);
}

TEST_F(DurationEstimatorTest, ContextCellsArePooledTowardsTheCensoredSignatureLevel) {
  // Regression: the context prior used to be centred on the signature's uncensored runs
  // only, with a weight of up to 1e4 runs. Every floor behaves alike: runs of 0.9 s
  // and 1.1 s, and as many time-outs at 1.2 s. The signature level's censored fit puts
  // the median above 1.1 s; the uncensored centre would say 1 s.
  for (const char* floor : {"a", "b", "c", "d"}) {
    const std::string context = std::string("floor=") + floor;
    for (int i = 0; i < 10; ++i) {
      Run("lower(arms)", Outcome::kSuccess, i % 2 == 0 ? 0.9 : 1.1, {context});
      Run("lower(arms)", Outcome::kTimeout, 1.2, {context});
    }
  }
  DurationEstimate overall = EstimateOrDie("lower(arms)");
  DurationEstimate cell = EstimateOrDie("lower(arms)", {"floor=a"});
  ASSERT_EQ(cell.source, EstimateSource::kContext);
  EXPECT_TRUE(cell.censored_fit);
  EXPECT_GT(overall.median_s, 1.1);
  EXPECT_NEAR(cell.median_s, overall.median_s, 0.03 * overall.median_s)
      << "identical cells: the cell agrees with its censoring-aware centre";
  EXPECT_THAT(cell.prior, testing::HasSubstr("over 4 floor values"));
  // The prior is never worth more runs than the signature level has (80 runs, 40 of
  // them censored): its weight is at most the parent's kappa, not 1e4.
  std::smatch weight;
  ASSERT_TRUE(
      std::regex_search(cell.prior, weight, std::regex("weight ([0-9.e+-]+) runs")))
      << cell.prior;
  EXPECT_LE(std::stod(weight[1].str()), overall.parameters.kappa * (1.0 + 1e-3));
  EXPECT_GT(std::stod(weight[1].str()), 10.0) << "no effect of the floor: strong pooling";
}

TEST_F(DurationEstimatorTest, ASignatureIsPooledTowardsItsAction) {
  // Four look signatures at about 0.5 s; look(down) has one run of 0.8 s. Its prior is
  // centred on the action and, since the signatures nearly agree, weighs a few runs:
  // the one run moves it only part of the way, where its own prior (the weak default,
  // worth 0.1 run) would follow that run almost entirely.
  for (const char* direction : {"left", "right", "up", "forward"}) {
    for (int i = 0; i < 10; ++i) {
      Run(std::string("look(") + direction + ")", Outcome::kSuccess,
          i % 2 == 0 ? 0.45 : 0.55);
    }
  }
  Run("look(down)", Outcome::kSuccess, 0.8);
  DurationEstimate down = EstimateOrDie("look(down)");
  EXPECT_EQ(down.source, EstimateSource::kSignature);
  EXPECT_EQ(down.n, 1.0);
  EXPECT_THAT(down.prior, testing::HasSubstr("pooled over 5 signatures of look/1"));
  LogDurationStats one_run;
  one_run.Add(std::log(0.8));
  const double unpooled =
      LogNormalDurationModel::WeakDefault().Updated(one_run).PredictiveMedianS();
  EXPECT_GT(unpooled, 0.75);
  EXPECT_GT(down.median_s, 0.5);
  EXPECT_LT(down.median_s - 0.5, 0.5 * (unpooled - 0.5))
      << "pulled towards the action's 0.5 s";
  // A well-observed, different signature follows its own runs.
  for (int i = 0; i < 30; ++i)
    Run("look(down)", Outcome::kSuccess, i % 2 == 0 ? 2.8 : 3.2);
  DurationEstimate many = EstimateOrDie("look(down)");
  EXPECT_GT(many.median_s, 2.5);
  // With no runs of its own (a signature the model has never seen): the pooled prior.
  PerformanceModel fresh;
  for (const char* direction : {"left", "right"}) {
    for (int i = 0; i < 10; ++i) {
      ASSERT_TRUE(fresh.Record(
          Observation{*Signature::Parse(std::string("look(") + direction + ")"),
                      Context(), Outcome::kSuccess, i % 2 == 0 ? 0.45 : 0.55}));
    }
  }
  DurationEstimator estimator(library_, fresh);
  auto unseen = estimator.Estimate(T("look(up)"));
  ASSERT_TRUE(unseen);
  EXPECT_EQ(unseen->source, EstimateSource::kAction);
  EXPECT_NEAR(unseen->median_s, 0.5, 0.05);
  EXPECT_THAT(unseen->note, testing::HasSubstr("pooled over the signatures of look"));
  EXPECT_GT(Quantile(*unseen, 0.9) / Quantile(*unseen, 0.1), 1.0);
}

TEST(CensoredCellMean, IsTheSampleMeanWithoutCensoringAndHigherWithIt) {
  LogDurationStats stats;
  for (double x : {0.0, 0.2, -0.2, 0.1}) stats.Add(x);
  auto plain = CensoredCellMean(stats, {}, 0.3);
  ASSERT_TRUE(plain);
  EXPECT_NEAR(plain->mean, stats.Mean(), 1e-12);
  EXPECT_EQ(plain->count, 4.0);
  const std::vector<double> censored = {0.1, 0.2};
  auto with = CensoredCellMean(stats, censored, 0.3);
  ASSERT_TRUE(with);
  EXPECT_GT(with->mean, plain->mean + 0.05) << "runs that took at least 1.1 s and 1.2 s";
  EXPECT_GT(with->count, 4.0);
  EXPECT_LT(with->count, 6.0) << "a censored run is worth less than a run";
  // Stationary: the slope of the censored log likelihood vanishes at the returned mu.
  double slope = 4.0 * (stats.Mean() - with->mean) / (0.3 * 0.3);
  for (double c : censored) {
    const double z = (c - with->mean) / 0.3;
    slope +=
        std::exp(-0.5 * z * z - 0.5 * std::log(2.0 * M_PI) - LogNormalSurvival(z)) / 0.3;
  }
  EXPECT_NEAR(slope, 0.0, 1e-6);
  EXPECT_FALSE(CensoredCellMean(LogDurationStats{}, censored, 0.3));
  EXPECT_FALSE(CensoredCellMean(stats, censored, 0.0));
}

TEST(FitBetweenCellSd, RecoversASpreadOfCellMeans) {
  // Cell means spread with sd 1 around 0 and tiny within-cell noise: tau is about 1.
  std::vector<CellMean> cells;
  for (double mean : {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5})
    cells.push_back({mean, 100.0});
  auto tau = FitBetweenCellSd(cells, 0.0, 0.01);
  ASSERT_TRUE(tau);
  EXPECT_NEAR(*tau, 1.0, 0.1);
  EXPECT_FALSE(FitBetweenCellSd({{0.0, 3.0}}, 0.0, 1.0));
  auto homogeneous =
      FitBetweenCellSd({{0.0, 10.0}, {0.01, 10.0}, {-0.01, 10.0}}, 0.0, 1.0);
  ASSERT_TRUE(homogeneous);
  EXPECT_LT(*homogeneous, 0.05) << "no spread beyond the noise: pool strongly";
}

}  // namespace
}  // namespace selfassess
