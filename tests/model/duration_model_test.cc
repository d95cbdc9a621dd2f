#include "model/duration_model.h"

#include <gtest/gtest.h>

#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <random>
#include <string>

namespace selfassess {
namespace {

LogDurationStats StatsOf(std::initializer_list<double> log_durations) {
  LogDurationStats stats;
  for (double x : log_durations) stats.Add(x);
  return stats;
}

LogNormalDurationModel LibraryPrior(double median_s, double spread) {
  auto model =
      LogNormalDurationModel::FromPrior({.median_s = median_s, .spread = spread});
  EXPECT_TRUE(model.has_value());
  return *model;
}

TEST(DurationModel, FromPriorSetsDocumentedParameters) {
  LogNormalDurationModel model = LibraryPrior(1.27, 0.3);
  const NormalInverseGamma& p = model.parameters();
  EXPECT_DOUBLE_EQ(p.mean, std::log(1.27));
  EXPECT_DOUBLE_EQ(p.kappa, 1.0);
  EXPECT_DOUBLE_EQ(p.shape, 2.0);
  EXPECT_DOUBLE_EQ(p.scale, 0.09);
  // E[sigma^2] = spread^2; the first-run predictive is t_4(log median, spread).
  EXPECT_DOUBLE_EQ(model.PosteriorMeanSigmaSquared(), 0.09);
  EXPECT_DOUBLE_EQ(model.PredictiveDof(), 4.0);
  EXPECT_NEAR(model.PredictiveScale(), 0.3, 1e-15);
  EXPECT_NEAR(model.PredictiveMedianS(), 1.27, 1e-12);
  EXPECT_FALSE(model.is_weak_default());
  EXPECT_EQ(model.description(), "library duration_prior median 1.27 s, spread 0.3");
}

TEST(DurationModel, WeakDefaultIsWideAroundOneSecond) {
  LogNormalDurationModel model = LogNormalDurationModel::WeakDefault();
  EXPECT_TRUE(model.is_weak_default());
  EXPECT_TRUE(model.parameters().Validate().has_value());
  EXPECT_NEAR(model.PredictiveMedianS(), 1.0, 1e-15);
  // The header's claims: NIG(0, 0.1, 1.25, 0.125); first-run predictive t_2.5 with
  // scale sqrt(1.1), 80% interval 0.16 s to 6.1 s; mean_s = exp(0.5 x 11 / 2) = 15.64 s.
  EXPECT_DOUBLE_EQ(model.parameters().kappa, 0.1);
  EXPECT_DOUBLE_EQ(model.parameters().shape, 1.25);
  EXPECT_DOUBLE_EQ(model.parameters().scale, 0.125);
  EXPECT_NEAR(model.PredictiveScale(), std::sqrt(1.1), 1e-15);
  EXPECT_NEAR(model.PredictiveQuantileS(0.1), 0.162886, 1e-6);
  EXPECT_NEAR(model.PredictiveQuantileS(0.9), 6.13925, 1e-5);
  EXPECT_NEAR(model.MeanS(), 15.6426, 1e-4);
  EXPECT_NE(model.description().find("weak default"), std::string::npos);
}

TEST(DurationModel, RejectsBadPriorsNamingTheValue) {
  struct Case {
    DurationPrior prior;
    std::string expected;
  };
  for (const Case& c : {Case{{-1.0, 0.3}, "duration_prior median_s -1: must be positive"},
                        Case{{0.0, 0.3}, "duration_prior median_s 0: must be positive"},
                        Case{{NAN, 0.3}, "duration_prior median_s nan"},
                        Case{{1.0, 0.0}, "duration_prior spread 0: must be positive"},
                        Case{{1.0, -0.5}, "duration_prior spread -0.5: must be positive"},
                        Case{{1.0, INFINITY}, "duration_prior spread inf"}}) {
    auto model = LogNormalDurationModel::FromPrior(c.prior);
    ASSERT_FALSE(model.has_value()) << c.expected;
    EXPECT_EQ(model.error().code, ErrorCode::kInvalidArgument);
    EXPECT_NE(model.error().message.find(c.expected), std::string::npos)
        << model.error().message;
  }
}

TEST(DurationModel, RejectsInvalidParameters) {
  EXPECT_FALSE(LogNormalDurationModel::FromParameters({0.0, 0.0, 2.0, 1.0}));
  EXPECT_FALSE(
      LogNormalDurationModel::FromParameters({0.0, 1.0, 1.0, 1.0}));  // shape <= 1
  EXPECT_FALSE(LogNormalDurationModel::FromParameters({0.0, 1.0, 2.0, -1.0}));
  EXPECT_FALSE(LogNormalDurationModel::FromParameters({NAN, 1.0, 2.0, 1.0}));
  auto error = LogNormalDurationModel::FromParameters({0.0, 1.0, 0.5, 1.0});
  ASSERT_FALSE(error);
  EXPECT_NE(error.error().message.find("shape 0.5"), std::string::npos);
  EXPECT_TRUE(LogNormalDurationModel::FromParameters({-3.0, 0.01, 1.01, 1e-3}));
}

TEST(DurationModel, ConjugateUpdateMatchesHandComputedPosterior) {
  // Prior median 2 s, spread 0.5: m0 = log 2, kappa0 = 1, a0 = 2, b0 = 0.25. Data
  // x = 0.5, 1, 1.5: n = 3, xbar = 1, S = 0.5. By hand (30-digit arithmetic):
  //   kappa_n = 4, m_n = (log 2 + 3) / 4 = 0.92328679513998633, a_n = 3.5,
  //   b_n = 0.25 + 0.25 + 3 (1 - log 2)^2 / 8 = 0.53530949479936655.
  LogNormalDurationModel posterior =
      LibraryPrior(2.0, 0.5).Updated(StatsOf({0.5, 1.0, 1.5}));
  const NormalInverseGamma& p = posterior.parameters();
  EXPECT_DOUBLE_EQ(p.kappa, 4.0);
  EXPECT_NEAR(p.mean, 0.92328679513998633, 1e-15);
  EXPECT_DOUBLE_EQ(p.shape, 3.5);
  EXPECT_NEAR(p.scale, 0.53530949479936655, 1e-15);
  // Predictive t: 7 dof, scale sqrt(b (kappa + 1) / (a kappa)) = 0.43724359621193447.
  EXPECT_DOUBLE_EQ(posterior.PredictiveDof(), 7.0);
  EXPECT_NEAR(posterior.PredictiveScale(), 0.43724359621193447, 1e-15);
  EXPECT_NEAR(posterior.PredictiveMedianS(), 2.5175514822166714, 1e-14);
  // mean_s = exp(m + (E[s^2] + Var[mu]) / 2), E[s^2] = b / 2.5, Var[mu] = E[s^2] / 4.
  EXPECT_NEAR(posterior.MeanS(), 2.8780534172539687, 1e-13);
  EXPECT_NEAR(posterior.PosteriorVarianceMu(), 0.053530949479936655, 1e-15);
  // The description says where the prior came from, also after updates.
  EXPECT_EQ(posterior.description(), "library duration_prior median 2 s, spread 0.5");
}

TEST(DurationModel, SequentialUpdatesEqualOneBatch) {
  LogNormalDurationModel prior = LibraryPrior(3.0, 0.7);
  LogNormalDurationModel batch = prior.Updated(StatsOf({0.1, 2.0, 1.3, 0.7}));
  LogNormalDurationModel sequential = prior;
  for (double x : {0.1, 2.0, 1.3, 0.7}) sequential = sequential.Updated(StatsOf({x}));
  EXPECT_NEAR(batch.parameters().mean, sequential.parameters().mean, 1e-14);
  EXPECT_NEAR(batch.parameters().kappa, sequential.parameters().kappa, 1e-14);
  EXPECT_NEAR(batch.parameters().shape, sequential.parameters().shape, 1e-14);
  EXPECT_NEAR(batch.parameters().scale, sequential.parameters().scale, 1e-13);
}

TEST(DurationModel, PredictiveQuantilesAreStudentTOnLogDuration) {
  LogNormalDurationModel posterior =
      LibraryPrior(2.0, 0.5).Updated(StatsOf({0.5, 1.0, 1.5}));
  boost::math::students_t_distribution<double> t(7.0);
  for (double q : {0.01, 0.1, 0.5, 0.9, 0.99}) {
    const double expected =
        std::exp(0.92328679513998633 + 0.43724359621193447 * boost::math::quantile(t, q));
    EXPECT_NEAR(posterior.PredictiveQuantileS(q), expected, 1e-12 * expected) << q;
  }
  // Table value: t_7 0.9-quantile 1.4149 (R: qt(0.9, 7) = 1.414924).
  EXPECT_NEAR(std::log(posterior.PredictiveQuantileS(0.9)),
              0.92328679513998633 + 0.43724359621193447 * 1.414924, 1e-6);
}

TEST(DurationModel, ProbabilityWithinInvertsTheQuantile) {
  for (const LogNormalDurationModel& model :
       {LibraryPrior(1.0, 0.3), LogNormalDurationModel::WeakDefault(),
        LibraryPrior(10.0, 0.5).Updated(StatsOf({2.1, 2.5, 2.2, 2.4, 2.3}))}) {
    for (double q : {0.001, 0.05, 0.1, 0.5, 0.9, 0.95, 0.999}) {
      EXPECT_NEAR(model.ProbabilityWithinS(model.PredictiveQuantileS(q)), q, 1e-12) << q;
    }
    EXPECT_EQ(model.ProbabilityWithinS(0.0), 0.0);
    EXPECT_EQ(model.ProbabilityWithinS(-1.0), 0.0);
    EXPECT_EQ(model.ProbabilityWithinS(INFINITY), 1.0);
  }
}

TEST(DurationModel, NoNaNWithoutDataOneObservationOrZeroDurations) {
  // Extreme log durations (a microsecond) stay finite too. (Zero durations never reach
  // the model: performance_model.cc keeps them out of the duration statistics.)
  const double zero = std::log(1e-6);
  for (const LogDurationStats& stats :
       {LogDurationStats{}, StatsOf({0.3}), StatsOf({zero}), StatsOf({zero, zero, zero}),
        StatsOf({zero, 5.0})}) {
    for (const LogNormalDurationModel& prior :
         {LibraryPrior(1.0, 0.3), LogNormalDurationModel::WeakDefault()}) {
      LogNormalDurationModel posterior = prior.Updated(stats);
      ASSERT_TRUE(posterior.parameters().Validate().has_value()) << stats.count;
      EXPECT_GT(posterior.parameters().scale, 0.0);
      for (double q : {0.1, 0.5, 0.9}) {
        EXPECT_TRUE(std::isfinite(posterior.PredictiveQuantileS(q)));
      }
      EXPECT_TRUE(std::isfinite(posterior.MeanS()));
      EXPECT_FALSE(std::isnan(posterior.ProbabilityWithinS(1.0)));
    }
  }
  // Identical observations: S is clamped at zero, never negative from rounding.
  LogNormalDurationModel same = LibraryPrior(1.0, 0.3).Updated(StatsOf({0.1, 0.1, 0.1}));
  EXPECT_GE(same.parameters().scale, 0.09);
}

TEST(DurationModel, UpdateWithNoDataIsTheIdentity) {
  LogNormalDurationModel prior = LibraryPrior(4.0, 0.2);
  LogNormalDurationModel same = prior.Updated(LogDurationStats{});
  EXPECT_EQ(same.parameters().mean, prior.parameters().mean);
  EXPECT_EQ(same.parameters().scale, prior.parameters().scale);
}

TEST(DurationModel, DrawsHaveThePosteriorMoments) {
  // Posterior of the hand-computed case: E[mu] = m_n, E[sigma^2] = b/(a-1) = 0.21412,
  // Var[sigma^2] = b^2 / ((a-1)^2 (a-2)) = 0.030566, Var[mu] = 0.053531. With 200,000
  // draws the standard errors are 5.2e-4 (mu) and 3.9e-4 (sigma^2): tolerance 4 se.
  LogNormalDurationModel posterior =
      LibraryPrior(2.0, 0.5).Updated(StatsOf({0.5, 1.0, 1.5}));
  std::mt19937_64 rng(20240611);
  const int draws = 200000;
  double sum_mu = 0.0, sum_sigma_squared = 0.0;
  for (int i = 0; i < draws; ++i) {
    LogDurationDraw draw = posterior.Draw(rng);
    sum_mu += draw.mu;
    sum_sigma_squared += draw.sigma_squared;
  }
  EXPECT_NEAR(sum_mu / draws, 0.92328679513998633, 4 * 5.2e-4);
  EXPECT_NEAR(sum_sigma_squared / draws, 0.21412379791974662, 4 * 3.9e-4);
}

}  // namespace
}  // namespace selfassess
