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
  EXPECT_NEAR(beta.Pdf(hdi.lower), beta.Pdf(hdi.upper), 1e-4);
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
