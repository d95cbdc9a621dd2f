#include "model/beta_bernoulli.h"

#include <cmath>

#include <gtest/gtest.h>

namespace selfassess {
namespace {

TEST(BetaBernoulli, DefaultIsUniform) {
  BetaBernoulli uniform;
  EXPECT_DOUBLE_EQ(uniform.Mean(), 0.5);
  EXPECT_DOUBLE_EQ(uniform.Variance(), 1.0 / 12.0);
  Interval interval = uniform.CredibleInterval(0.9);
  EXPECT_NEAR(interval.lower, 0.05, 1e-12);
  EXPECT_NEAR(interval.upper, 0.95, 1e-12);
}

TEST(BetaBernoulli, MeanStrengthGivesThePapersDancePrior) {
  auto prior = BetaBernoulli::FromMeanStrength(0.9, 5.0);
  ASSERT_TRUE(prior);
  EXPECT_DOUBLE_EQ(prior->alpha(), 4.5);
  EXPECT_DOUBLE_EQ(prior->beta(), 0.5);
  EXPECT_DOUBLE_EQ(prior->Mean(), 0.9);
}

TEST(BetaBernoulli, PosteriorMeanAfterOneSuccess) {
  BetaBernoulli posterior = BetaBernoulli::FromMeanStrength(0.9, 5.0)->Updated(1, 0);
  EXPECT_DOUBLE_EQ(posterior.alpha(), 5.5);
  EXPECT_DOUBLE_EQ(posterior.beta(), 0.5);
  EXPECT_NEAR(posterior.Mean(), 0.9166666666666666, 1e-15);
}

TEST(BetaBernoulli, RejectsImpossibleParameters) {
  EXPECT_FALSE(BetaBernoulli::FromAlphaBeta(0.0, 1.0));
  EXPECT_FALSE(BetaBernoulli::FromAlphaBeta(1.0, -1.0));
  EXPECT_FALSE(BetaBernoulli::FromAlphaBeta(NAN, 1.0));
  EXPECT_FALSE(BetaBernoulli::FromAlphaBeta(1.0, INFINITY));
  EXPECT_FALSE(BetaBernoulli::FromMeanStrength(1.0, 5.0));
  EXPECT_FALSE(BetaBernoulli::FromMeanStrength(0.0, 5.0));
  EXPECT_FALSE(BetaBernoulli::FromMeanStrength(1.5, 5.0));
  EXPECT_FALSE(BetaBernoulli::FromMeanStrength(0.5, 0.0));
  auto error = BetaBernoulli::FromMeanStrength(1.5, 5.0);
  EXPECT_NE(error.error().message.find("1.5"), std::string::npos);
}

// Boost's incomplete beta gives P(p > 0.5) = -124.4 for Beta(5e17, 5e17) and throws for
// Beta(1e11, 1e12); past 1e9 pseudo-observations on both sides the summaries use the
// normal limit. Its error there: the quantile moves by about skewness / 6 (z^2 - 1) sd,
// for Beta(1e11, 1e12) 5.4e-6 / 6 * 1.7 * 2.7e-7 = 4e-13, so 1e-11 is a safe bound.
TEST(BetaBernoulli, HugeParametersUseTheNormalLimit) {
  auto symmetric = *BetaBernoulli::FromAlphaBeta(5e17, 5e17);
  EXPECT_NEAR(symmetric.ProbabilityAbove(0.5), 0.5, 1e-12);
  const double sd = 0.5 / std::sqrt(1e18 + 1.0);
  EXPECT_NEAR(symmetric.Sd(), sd, 1e-20);
  Interval interval = symmetric.CredibleInterval(0.9);
  EXPECT_NEAR(interval.lower, 0.5 - 1.6448536269514722 * sd, 1e-15);
  EXPECT_NEAR(interval.upper, 0.5 + 1.6448536269514722 * sd, 1e-15);

  auto skewed = *BetaBernoulli::FromAlphaBeta(1e11, 1e12);
  const double mean = 1.0 / 11.0;
  const double skewed_sd = std::sqrt(mean * (1.0 - mean) / (1.1e12 + 1.0));
  EXPECT_NEAR(skewed.Quantile(0.05), mean - 1.6448536269514722 * skewed_sd, 1e-11);
  EXPECT_NEAR(skewed.Cdf(mean), 0.5, 1e-5);
}

// No exception and no NaN from any finite positive alpha and beta (README.md: never
// NaN): 1e-310 made Boost throw "numeric overflow", 1e200 made the variance NaN.
TEST(BetaBernoulli, EverySummaryIsFiniteForExtremeParameters) {
  for (double alpha : {1e-310, 1e-300, 1e-9, 0.5, 3.0, 1e10, 1e20, 1e200, 1e300}) {
    for (double beta : {1e-310, 1e-9, 0.5, 7.0, 1e12, 1e150, 1e300}) {
      auto distribution = *BetaBernoulli::FromAlphaBeta(alpha, beta);
      SCOPED_TRACE(distribution.ToString());
      EXPECT_TRUE(std::isfinite(distribution.Variance()));
      EXPECT_GE(distribution.Variance(), 0.0);
      for (double q : {0.0, 0.05, 0.5, 0.95, 1.0}) {
        const double quantile = distribution.Quantile(q);
        EXPECT_TRUE(quantile >= 0.0 && quantile <= 1.0) << "q " << q << ": " << quantile;
      }
      const double above = distribution.ProbabilityAbove(0.5);
      EXPECT_TRUE(above >= 0.0 && above <= 1.0) << above;
      Interval interval = distribution.CredibleInterval(0.9);
      EXPECT_LE(interval.lower, interval.upper);
      Interval hdi = distribution.HighestDensityInterval(0.9);
      EXPECT_TRUE(hdi.lower >= 0.0 && hdi.upper <= 1.0 && hdi.lower <= hdi.upper);
    }
  }
}

TEST(BetaBernoulli, CredibleIntervalHasTheRequestedTails) {
  auto beta = *BetaBernoulli::FromAlphaBeta(3.0, 7.0);
  Interval interval = beta.CredibleInterval(0.9);
  EXPECT_NEAR(beta.Cdf(interval.lower), 0.05, 1e-10);
  EXPECT_NEAR(beta.Cdf(interval.upper), 0.95, 1e-10);
  // Beta(3, 7): the 5% quantile is 0.0977 and the 95% quantile 0.5496 (R: qbeta).
  EXPECT_NEAR(interval.lower, 0.09775, 1e-4);
  EXPECT_NEAR(interval.upper, 0.54964, 1e-4);
}

TEST(BetaBernoulli, HighestDensityIntervalIsShortestWithEqualDensityAtEnds) {
  auto beta = *BetaBernoulli::FromAlphaBeta(2.0, 5.0);
  Interval hdi = beta.HighestDensityInterval(0.9);
  Interval equal_tailed = beta.CredibleInterval(0.9);
  EXPECT_NEAR(beta.Cdf(hdi.upper) - beta.Cdf(hdi.lower), 0.9, 1e-9);
  EXPECT_LT(hdi.width(), equal_tailed.width());
  EXPECT_NEAR(beta.Pdf(hdi.lower), beta.Pdf(hdi.upper), 1e-12);
}

// Reference HDIs solved with mpmath at 40 digits by bisection alone
// (tests/model/testdata/beta_hdi_mpmath.py prints this table): both ends to 1e-12
// relative (they agree to 3e-14). The golden-section search over quantiles that the
// Newton iteration replaced was off by up to 2.7e-7 relative (Beta(2.5, 4000)).
TEST(BetaBernoulli, HighestDensityIntervalMatchesMpmath) {
  struct Case {
    double a, b, level, lower, upper;
  };
  const Case cases[] = {
      {2, 5, 0.9, 0.030150864398200833, 0.52528864270226916},
      {3, 7, 0.9, 0.073929037304708017, 0.51515436635438448},
      {1.5, 1.5, 0.5, 0.2980136233502414, 0.7019863766497586},
      {50, 3, 0.95, 0.8816480901193874, 0.99368599755809009},
      {1001, 10, 0.9, 0.98524550348348272, 0.99513762972294974},
      {2.5, 4000, 0.99, 1.264452936733583e-5, 0.0018887441969696062},
      {30.5, 12.5, 0.8, 0.62618234904034536, 0.80162388933111249},
      {1.2, 3, 0.9, 0.0001104931680026042, 0.57507413215258049},
      {4, 1.5, 0.99, 0.25981644236884985, 0.99977200075726816},
      {1000, 2000, 0.9, 0.31916858459997135, 0.34747623965336715},
  };
  for (const Case& c : cases) {
    auto beta = *BetaBernoulli::FromAlphaBeta(c.a, c.b);
    Interval hdi = beta.HighestDensityInterval(c.level);
    EXPECT_NEAR(hdi.lower, c.lower, 1e-12 * c.lower) << beta.ToString() << " " << c.level;
    EXPECT_NEAR(hdi.upper, c.upper, 1e-12 * c.upper) << beta.ToString() << " " << c.level;
  }
}

// Near a = 1 the density rises from 0 so steeply that the HDI starts below 1e-35; the
// bracketed Newton iteration must still land inside [0, mode] with the right mass.
TEST(BetaBernoulli, HighestDensityIntervalJustAboveOneIsStillExact) {
  for (double a : {1.0 + 1e-9, 1.01, 1.1}) {
    auto beta = *BetaBernoulli::FromAlphaBeta(a, 3.0);
    Interval hdi = beta.HighestDensityInterval(0.9);
    const double mode = (a - 1.0) / (a + 1.0);
    EXPECT_GE(hdi.lower, 0.0);
    EXPECT_LE(hdi.lower, mode);
    EXPECT_NEAR(beta.Cdf(hdi.upper) - beta.Cdf(hdi.lower), 0.9, 1e-12) << a;
  }
}

TEST(BetaBernoulli, HighestDensityIntervalOfAMonotoneDensityTouchesZero) {
  auto beta = *BetaBernoulli::FromAlphaBeta(0.5, 5.0);
  Interval hdi = beta.HighestDensityInterval(0.9);
  EXPECT_NEAR(hdi.lower, 0.0, 1e-12);
  EXPECT_NEAR(beta.Cdf(hdi.upper), 0.9, 1e-9);
}

TEST(BetaBernoulli, ProbabilityAboveAndRawMoments) {
  auto beta = *BetaBernoulli::FromAlphaBeta(2.0, 2.0);
  EXPECT_NEAR(beta.ProbabilityAbove(0.5), 0.5, 1e-12);
  // E[p^2] = a(a+1) / ((a+b)(a+b+1)) = 6/20.
  EXPECT_DOUBLE_EQ(beta.RawMoment(2), 0.3);
  EXPECT_DOUBLE_EQ(beta.RawMoment(0), 1.0);
  EXPECT_NEAR(beta.RawMoment(2) - beta.Mean() * beta.Mean(), beta.Variance(), 1e-15);
}

TEST(BetaBernoulli, MomentMatchingRecoversParameters) {
  auto beta = *BetaBernoulli::FromAlphaBeta(4.0, 6.0);
  BetaBernoulli matched = BetaBernoulli::MomentMatched(beta.Mean(), beta.Variance());
  EXPECT_NEAR(matched.alpha(), 4.0, 1e-9);
  EXPECT_NEAR(matched.beta(), 6.0, 1e-9);
  // A variance no Beta has is clamped to the minimum strength, never NaN.
  BetaBernoulli clamped = BetaBernoulli::MomentMatched(0.5, 0.3, 0.01);
  EXPECT_NEAR(clamped.strength(), 0.01, 1e-12);
}

TEST(BetaBernoulli, ValidateLevelNamesTheSource) {
  EXPECT_TRUE(ValidateLevel(0.9, "--level"));
  auto bad = ValidateLevel(1.0, "--level");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("--level"), std::string::npos);
  EXPECT_FALSE(ValidateLevel(0.0, "x"));
  EXPECT_FALSE(ValidateLevel(NAN, "x"));
  EXPECT_FALSE(ValidateProbability(1.5, "p"));
  EXPECT_TRUE(ValidateProbability(1.0, "p"));
}

}  // namespace
}  // namespace selfassess
