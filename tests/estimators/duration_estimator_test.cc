#include "estimators/duration_estimator.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

class DurationEstimatorTest : public testing::Test {
 protected:
  void Run(std::string_view signature, Outcome outcome, double duration_s,
           std::vector<std::string> context = {}) {
    ASSERT_TRUE(model_.Record(Observation{*Signature::Parse(signature), *Context::Parse(context),
                                          outcome, duration_s}));
  }
  DurationEstimate EstimateOrDie(std::string_view action, std::vector<std::string> context = {},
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
    for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0, {std::string("floor=") + floor});
  }
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kSuccess, 4.0, {"floor=grass"});
  DurationEstimate grass = EstimateOrDie("raise(arms)", {"floor=grass"});
  EXPECT_EQ(grass.source, EstimateSource::kContext);
  EXPECT_GT(grass.median_s, 3.0) << "a well-observed, different cell follows its own runs";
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

TEST(FitBetweenCellSd, RecoversASpreadOfCellMeans) {
  // Cell means spread with sd 1 around 0 and tiny within-cell noise: tau is about 1.
  std::vector<CellMean> cells;
  for (double mean : {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5}) cells.push_back({mean, 100.0});
  auto tau = FitBetweenCellSd(cells, 0.0, 0.01);
  ASSERT_TRUE(tau);
  EXPECT_NEAR(*tau, 1.0, 0.1);
  EXPECT_FALSE(FitBetweenCellSd({{0.0, 3.0}}, 0.0, 1.0));
  auto homogeneous = FitBetweenCellSd({{0.0, 10.0}, {0.01, 10.0}, {-0.01, 10.0}}, 0.0, 1.0);
  ASSERT_TRUE(homogeneous);
  EXPECT_LT(*homogeneous, 0.05) << "no spread beyond the noise: pool strongly";
}

}  // namespace
}  // namespace selfassess
