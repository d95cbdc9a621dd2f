// Calibration of the Beta-Bernoulli update (model/beta_bernoulli.h) when the truth is
// drawn from the prior: credible-interval coverage, and simulation-based calibration
// (Talts, Betancourt, Simpson, Vehtari & Gelman 2018, "Validating Bayesian inference
// algorithms with simulation-based calibration", arXiv:1804.06788).
//
// Model: p ~ Beta(a, b), k | p ~ Binomial(n, p), posterior Beta(a + k, b + n - k).
// When p is drawn from the prior itself, a correct posterior covers p with its 90%
// interval with probability exactly 0.9, for every n, and the rank of p among L
// posterior draws is uniform on {0, ..., L}.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <boost/math/distributions/chi_squared.hpp>
#include <cmath>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "model/beta_bernoulli.h"

namespace selfassess {
namespace {

// p ~ Beta(alpha, beta) as X / (X + Y), X ~ Gamma(alpha, 1), Y ~ Gamma(beta, 1).
double SampleBeta(std::mt19937_64& rng, double alpha, double beta) {
  double x = std::gamma_distribution<double>(alpha, 1.0)(rng);
  double y = std::gamma_distribution<double>(beta, 1.0)(rng);
  return x / (x + y);
}

struct Case {
  double prior_alpha;
  double prior_beta;
  int trials;
};

void PrintTo(const Case& c, std::ostream* out) {
  *out << "Beta(" << c.prior_alpha << ", " << c.prior_beta << "), n = " << c.trials;
}

std::string CaseName(const testing::TestParamInfo<Case>& info) {
  return "Beta" + std::to_string(static_cast<int>(info.param.prior_alpha)) + "_" +
         std::to_string(static_cast<int>(info.param.prior_beta)) + "_N" +
         std::to_string(info.param.trials);
}

const auto kCases = testing::Values(
    Case{2, 3, 0}, Case{2, 3, 1}, Case{2, 3, 5}, Case{2, 3, 20}, Case{2, 3, 100},
    Case{1, 1, 0}, Case{1, 1, 1}, Case{1, 1, 5}, Case{1, 1, 20}, Case{1, 1, 100});

unsigned SeedFor(const Case& c, unsigned salt) {
  return salt * 1000003u + static_cast<unsigned>(c.prior_alpha) * 7919u +
         static_cast<unsigned>(c.prior_beta) * 104729u + static_cast<unsigned>(c.trials);
}

// --- Coverage -------------------------------------------------------------------------
//
// 4,000 replicates: the number covered is Binomial(4000, 0.9), sd of the coverage
// sqrt(0.9 * 0.1 / 4000) = 0.0047; the band [0.88, 0.92] is ±4.2 sd (a correct
// implementation fails one case with probability ~3e-5). An interval holding 86% or 94%
// instead of 90% is 8.5 sd from 0.9, so it fails with near certainty.
constexpr int kCoverageReplicates = 4000;
constexpr double kLevel = 0.9;

class BetaCoverageTest : public testing::TestWithParam<Case> {};

TEST_P(BetaCoverageTest, NinetyPercentIntervalsCoverTheTruthNinetyPercentOfTheTime) {
  const Case c = GetParam();
  std::mt19937_64 rng(SeedFor(c, 1));
  const BetaBernoulli prior =
      BetaBernoulli::FromAlphaBeta(c.prior_alpha, c.prior_beta).value();
  // The posterior depends on the data only through k: its n + 1 possible intervals are
  // computed once (the HDI search is the expensive part of this test).
  std::vector<Interval> equal_tailed_by_k;
  std::vector<Interval> hdi_by_k;
  for (int k = 0; k <= c.trials; ++k) {
    const BetaBernoulli posterior = prior.Updated(k, c.trials - k);
    equal_tailed_by_k.push_back(posterior.CredibleInterval(kLevel));
    hdi_by_k.push_back(posterior.HighestDensityInterval(kLevel));
  }
  int equal_tailed_covered = 0;
  int hdi_covered = 0;
  for (int r = 0; r < kCoverageReplicates; ++r) {
    const double p = SampleBeta(rng, c.prior_alpha, c.prior_beta);
    const int k = std::binomial_distribution<int>(c.trials, p)(rng);
    if (equal_tailed_by_k[k].Contains(p)) ++equal_tailed_covered;
    if (hdi_by_k[k].Contains(p)) ++hdi_covered;
  }
  const double equal_tailed =
      static_cast<double>(equal_tailed_covered) / kCoverageReplicates;
  const double hdi = static_cast<double>(hdi_covered) / kCoverageReplicates;
  EXPECT_GE(equal_tailed, 0.88);
  EXPECT_LE(equal_tailed, 0.92);
  EXPECT_GE(hdi, 0.88);
  EXPECT_LE(hdi, 0.92);
  RecordProperty("equal_tailed_coverage", std::to_string(equal_tailed));
  RecordProperty("hdi_coverage", std::to_string(hdi));
}

INSTANTIATE_TEST_SUITE_P(PriorAndTrials, BetaCoverageTest, kCases, CaseName);

// --- Simulation-based calibration
// ---------------------------------------------------------
//
// N = 2,000 simulations; L = 99 posterior draws each, so the rank of p (the number of
// draws below it) is uniform on {0, ..., 99}; 20 bins of 5 ranks, 100 expected per bin.
// Pearson's X² = Σ (O - E)² / E is chi-square with 19 degrees of freedom under
// uniformity; the test asserts its upper-tail p-value > 0.001 (Talts et al. use the
// histogram; the chi-square test is the usual numerical summary of it).
constexpr int kSbcSimulations = 2000;
constexpr int kPosteriorDraws = 99;
constexpr int kBins = 20;
constexpr int kRanksPerBin = (kPosteriorDraws + 1) / kBins;

// `posterior_of(k)` maps the data to the Beta whose draws are ranked.
template <typename PosteriorOf>
double SbcPValue(const Case& c, unsigned seed, PosteriorOf posterior_of) {
  std::mt19937_64 rng(seed);
  std::array<int, kBins> histogram{};
  for (int s = 0; s < kSbcSimulations; ++s) {
    const double p = SampleBeta(rng, c.prior_alpha, c.prior_beta);
    const int k = std::binomial_distribution<int>(c.trials, p)(rng);
    const BetaBernoulli posterior = posterior_of(k);
    int rank = 0;
    for (int l = 0; l < kPosteriorDraws; ++l) {
      if (SampleBeta(rng, posterior.alpha(), posterior.beta()) < p) ++rank;
    }
    ++histogram[rank / kRanksPerBin];
  }
  const double expected = static_cast<double>(kSbcSimulations) / kBins;
  double statistic = 0.0;
  for (int count : histogram)
    statistic += (count - expected) * (count - expected) / expected;
  const boost::math::chi_squared_distribution<double> chi_squared(kBins - 1);
  return boost::math::cdf(boost::math::complement(chi_squared, statistic));
}

class BetaSbcTest : public testing::TestWithParam<Case> {};

TEST_P(BetaSbcTest, RanksOfTheTruthAmongPosteriorDrawsAreUniform) {
  const Case c = GetParam();
  const BetaBernoulli prior =
      BetaBernoulli::FromAlphaBeta(c.prior_alpha, c.prior_beta).value();
  const double p_value =
      SbcPValue(c, SeedFor(c, 2), [&](int k) { return prior.Updated(k, c.trials - k); });
  EXPECT_GT(p_value, 0.001);
  RecordProperty("chi_squared_p_value", std::to_string(p_value));
}

INSTANTIATE_TEST_SUITE_P(PriorAndTrials, BetaSbcTest, kCases, CaseName);

// The SBC test must be able to fail: an update that counts every observation twice is
// overconfident (posterior sd too small by ~1/sqrt(2)); the truth then falls in the tails
// of the draws and the rank histogram is U-shaped. With n = 20 the chi-square statistic
// is in the hundreds, p-value far below 0.001.
TEST(BetaSbc, DetectsAnOverconfidentUpdate) {
  const Case c{2, 3, 20};
  const BetaBernoulli prior =
      BetaBernoulli::FromAlphaBeta(c.prior_alpha, c.prior_beta).value();
  const double p_value = SbcPValue(c, SeedFor(c, 3), [&](int k) {
    return prior.Updated(2.0 * k, 2.0 * (c.trials - k));
  });
  EXPECT_LT(p_value, 0.001);
}

// Likewise for a biased update (the prior's failures forgotten: Beta(a + k, n - k + 1)
// from a Beta(2, 3) prior): ranks pile up on one side.
TEST(BetaSbc, DetectsABiasedUpdate) {
  const Case c{2, 3, 5};
  const double p_value = SbcPValue(c, SeedFor(c, 4), [&](int k) {
    return BetaBernoulli::FromAlphaBeta(c.prior_alpha + k, 1.0 + c.trials - k).value();
  });
  EXPECT_LT(p_value, 0.001);
}

}  // namespace
}  // namespace selfassess
