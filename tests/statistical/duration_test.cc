// Statistical tests of the duration model against known truth: predictive and
// credible coverage, simulation-based calibration (Talts et al. 2018, "Validating
// Bayesian inference algorithms with simulation-based calibration") of the conjugate
// Normal-Inverse-Gamma update and of the censored fit, and the bias that dropping
// censored runs causes. Fixed seeds; each tolerance is derived where it is used.
#include <gtest/gtest.h>

#include <algorithm>
#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "estimators/censored_duration_fit.h"
#include "estimators/duration_estimate.h"
#include "model/duration_model.h"

namespace selfassess {
namespace {

// The generating prior of every simulation: a library duration_prior of median 10 s
// and spread 0.5, i.e. NIG(m = log 10, kappa = 1, a = 2, b = 0.25).
LogNormalDurationModel SimulationPrior() {
  return *LogNormalDurationModel::FromPrior({.median_s = 10.0, .spread = 0.5});
}

// Wall-clock timer that prints the test's runtime (timings are reported, never asserted).
class Timer {
 public:
  explicit Timer(std::string name) : name_(std::move(name)), start_(Clock::now()) {}
  ~Timer() {
    const double seconds = std::chrono::duration<double>(Clock::now() - start_).count();
    std::printf("[ runtime  ] %s: %.2f s\n", name_.c_str(), seconds);
  }

 private:
  using Clock = std::chrono::steady_clock;
  std::string name_;
  Clock::time_point start_;
};

// Chi-square test of uniformity of ranks in {0, ..., draws} over `bins` equal bins.
// REQUIRES: (draws + 1) divisible by bins. Returns the p-value.
double RankUniformityPValue(const std::vector<int>& ranks, int draws, int bins) {
  std::vector<double> counts(bins, 0.0);
  const int per_bin = (draws + 1) / bins;
  for (int rank : ranks) counts[rank / per_bin] += 1.0;
  const double expected = static_cast<double>(ranks.size()) / bins;
  double statistic = 0.0;
  for (double count : counts)
    statistic += (count - expected) * (count - expected) / expected;
  boost::math::chi_squared_distribution<double> chi_squared(bins - 1);
  return boost::math::cdf(boost::math::complement(chi_squared, statistic));
}

int RankAmong(double truth, const std::vector<double>& draws) {
  return static_cast<int>(
      std::count_if(draws.begin(), draws.end(), [truth](double d) { return d < truth; }));
}

// (1) Coverage. The predictive is exact under the generating prior, so the 90% central
// interval [q0.05, q0.95] of the next duration covers a fresh duration with
// probability 0.9 exactly; over 4,000 replicates the binomial sd is
// sqrt(0.9 0.1 / 4000) = 0.0047 and [0.88, 0.92] is +-4.2 sd. The reported quantiles
// q0.1, q0.5, q0.9 are checked the same way at +-4.5 binomial sd each.
TEST(DurationStatistics, PredictiveIntervalsCoverNewDurations) {
  Timer timer("predictive coverage, closed form, 5 x 4000 replicates");
  const LogNormalDurationModel prior = SimulationPrior();
  const int replicates = 4000;
  std::mt19937_64 rng(1001);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  for (int n : {0, 1, 5, 20, 100}) {
    int covered = 0;
    std::vector<int> below(3, 0);
    const std::vector<double> levels = {0.1, 0.5, 0.9};
    for (int r = 0; r < replicates; ++r) {
      const LogDurationDraw truth = prior.Draw(rng);
      const double sigma = std::sqrt(truth.sigma_squared);
      LogDurationStats stats;
      for (int i = 0; i < n; ++i) stats.Add(truth.mu + sigma * standard_normal(rng));
      auto estimate = EstimateDuration(prior, stats, {}, levels, {});
      ASSERT_TRUE(estimate);
      const LogNormalDurationModel posterior = prior.Updated(stats);
      const double next_s = std::exp(truth.mu + sigma * standard_normal(rng));
      if (posterior.PredictiveQuantileS(0.05) <= next_s &&
          next_s <= posterior.PredictiveQuantileS(0.95)) {
        ++covered;
      }
      for (int k = 0; k < 3; ++k) {
        if (next_s <= estimate->quantiles[k].second) ++below[k];
      }
    }
    const double coverage = static_cast<double>(covered) / replicates;
    std::printf(
        "[ coverage ] n %3d: 90%% predictive interval %.4f; P(next <= q) %.4f %.4f "
        "%.4f\n",
        n, coverage, below[0] / double(replicates), below[1] / double(replicates),
        below[2] / double(replicates));
    EXPECT_GE(coverage, 0.88) << "n " << n;
    EXPECT_LE(coverage, 0.92) << "n " << n;
    for (int k = 0; k < 3; ++k) {
      const double q = levels[k];
      EXPECT_NEAR(below[k] / double(replicates), q,
                  4.5 * std::sqrt(q * (1 - q) / replicates))
          << "n " << n << ", q " << q;
    }
  }
}

// (1b) Credible coverage of the true median exp(mu): the marginal posterior of mu is
// t_{2a}(m, sqrt(b / (a kappa))), so its 90% equal-tailed interval covers the true mu
// in 90% of replicates drawn from the prior (same binomial band as above).
TEST(DurationStatistics, CredibleIntervalOfTheMedianCoversTheTruth) {
  Timer timer("credible coverage of the median, 4 x 4000 replicates");
  const LogNormalDurationModel prior = SimulationPrior();
  const int replicates = 4000;
  std::mt19937_64 rng(1002);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  for (int n : {1, 5, 20, 100}) {
    int covered = 0;
    for (int r = 0; r < replicates; ++r) {
      const LogDurationDraw truth = prior.Draw(rng);
      LogDurationStats stats;
      for (int i = 0; i < n; ++i) {
        stats.Add(truth.mu + std::sqrt(truth.sigma_squared) * standard_normal(rng));
      }
      const NormalInverseGamma p = prior.Updated(stats).parameters();
      boost::math::students_t_distribution<double> t(2 * p.shape);
      const double half_width =
          boost::math::quantile(t, 0.95) * std::sqrt(p.scale / (p.shape * p.kappa));
      if (std::abs(truth.mu - p.mean) <= half_width) ++covered;
    }
    const double coverage = static_cast<double>(covered) / replicates;
    std::printf("[ coverage ] n %3d: 90%% credible interval of the median %.4f\n", n,
                coverage);
    EXPECT_GE(coverage, 0.88) << "n " << n;
    EXPECT_LE(coverage, 0.92) << "n " << n;
  }
}

// (2) SBC of the conjugate update: theta ~ prior, data ~ theta, L = 99 posterior draws;
// the rank of the true mu (and sigma^2) among the draws is uniform on {0..99} when the
// posterior is right. 2,000 simulations in 20 bins (100 expected per bin); chi-square
// with 19 dof, p > 0.001 (a correct posterior fails 1 time in 1,000).
TEST(DurationStatistics, SimulationBasedCalibrationOfTheConjugateUpdate) {
  Timer timer("SBC of the NIG update, 2000 simulations");
  const LogNormalDurationModel prior = SimulationPrior();
  const int simulations = 2000, draws = 99, bins = 20;
  std::mt19937_64 rng(2002);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  std::vector<int> mu_ranks, sigma_ranks;
  const int sizes[] = {1, 3, 10, 30};
  for (int s = 0; s < simulations; ++s) {
    const LogDurationDraw truth = prior.Draw(rng);
    LogDurationStats stats;
    for (int i = 0; i < sizes[s % 4]; ++i) {
      stats.Add(truth.mu + std::sqrt(truth.sigma_squared) * standard_normal(rng));
    }
    const LogNormalDurationModel posterior = prior.Updated(stats);
    std::vector<double> mus, sigmas;
    for (int d = 0; d < draws; ++d) {
      const LogDurationDraw draw = posterior.Draw(rng);
      mus.push_back(draw.mu);
      sigmas.push_back(draw.sigma_squared);
    }
    mu_ranks.push_back(RankAmong(truth.mu, mus));
    sigma_ranks.push_back(RankAmong(truth.sigma_squared, sigmas));
  }
  const double p_mu = RankUniformityPValue(mu_ranks, draws, bins);
  const double p_sigma = RankUniformityPValue(sigma_ranks, draws, bins);
  std::printf("[ SBC      ] NIG update: p(mu) %.4f, p(sigma^2) %.4f\n", p_mu, p_sigma);
  EXPECT_GT(p_mu, 0.001);
  EXPECT_GT(p_sigma, 0.001);
}

// Simulated runs of one cell with right censoring that does not depend on theta:
// a fixed time-out at log(10 s) + 0.3 for every run (about 25% of runs under the
// prior), and 10% of runs canceled at an independent random time
// log(10 s) + N(0, 0.5^2) when that comes first.
struct CensoredSample {
  LogDurationStats uncensored;
  std::vector<double> censored;
};

CensoredSample SimulateCensoredRuns(const LogDurationDraw& truth, int runs,
                                    double timeout_log_s, std::mt19937_64& rng) {
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  std::bernoulli_distribution canceled(0.1);
  CensoredSample sample;
  for (int i = 0; i < runs; ++i) {
    const double x = truth.mu + std::sqrt(truth.sigma_squared) * standard_normal(rng);
    double limit = timeout_log_s;
    if (canceled(rng))
      limit = std::min(limit, std::log(10.0) + 0.5 * standard_normal(rng));
    if (x < limit) {
      sample.uncensored.Add(x);
    } else {
      sample.censored.push_back(limit);
    }
  }
  return sample;
}

// (3) SBC of the censored fit: as (2) with the censored likelihood and the grid
// posterior's draws. 1,000 simulations of 5, 10 or 20 runs (cost: one fit each),
// L = 99, 20 bins (50 expected per bin), chi-square 19 dof, p > 0.001. Every fit
// must converge; the censored fraction is checked to be near the intended 30%.
TEST(DurationStatistics, SimulationBasedCalibrationOfTheCensoredFit) {
  Timer timer("SBC of the censored fit, 1000 simulations");
  const LogNormalDurationModel prior = SimulationPrior();
  const int simulations = 1000, draws = 99, bins = 20;
  std::mt19937_64 rng(3003);
  std::vector<int> mu_ranks, sigma_ranks;
  double runs = 0.0, censored = 0.0;
  int failures = 0;
  const int sizes[] = {5, 10, 20};
  for (int s = 0; s < simulations; ++s) {
    const LogDurationDraw truth = prior.Draw(rng);
    const CensoredSample sample =
        SimulateCensoredRuns(truth, sizes[s % 3], std::log(10.0) + 0.3, rng);
    runs += sizes[s % 3];
    censored += static_cast<double>(sample.censored.size());
    auto fit = CensoredDurationPosterior::Fit(prior, sample.uncensored, sample.censored);
    if (!fit) {
      ++failures;
      ADD_FAILURE() << fit.error().message;
      continue;
    }
    std::vector<double> mus, sigmas;
    for (int d = 0; d < draws; ++d) {
      const LogDurationDraw draw = fit->Draw(rng);
      mus.push_back(draw.mu);
      sigmas.push_back(draw.sigma_squared);
    }
    mu_ranks.push_back(RankAmong(truth.mu, mus));
    sigma_ranks.push_back(RankAmong(truth.sigma_squared, sigmas));
  }
  const double p_mu = RankUniformityPValue(mu_ranks, draws, bins);
  const double p_sigma = RankUniformityPValue(sigma_ranks, draws, bins);
  std::printf("[ SBC      ] censored fit: %.1f%% censored, p(mu) %.4f, p(sigma^2) %.4f\n",
              100.0 * censored / runs, p_mu, p_sigma);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(censored / runs, 0.2);
  EXPECT_LT(censored / runs, 0.4);
  EXPECT_GT(p_mu, 0.001);
  EXPECT_GT(p_sigma, 0.001);
}

// (3b) Predictive coverage with censoring: the censored fit's 90% predictive interval
// of the next (uncensored) duration. 1,500 replicates of 20 runs: binomial sd 0.0077,
// band [0.875, 0.925] = +-3.2 sd.
TEST(DurationStatistics, CensoredFitPredictiveIntervalsCoverNewDurations) {
  Timer timer("predictive coverage, censored fit, 1500 replicates");
  const LogNormalDurationModel prior = SimulationPrior();
  const int replicates = 1500;
  std::mt19937_64 rng(3004);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  int covered = 0, fitted = 0;
  for (int r = 0; r < replicates; ++r) {
    const LogDurationDraw truth = prior.Draw(rng);
    const CensoredSample sample =
        SimulateCensoredRuns(truth, 20, std::log(10.0) + 0.3, rng);
    const std::vector<double> levels = {0.05, 0.95};
    auto estimate =
        EstimateDuration(prior, sample.uncensored, sample.censored, levels, {});
    ASSERT_TRUE(estimate);
    if (estimate->censored_fit) ++fitted;
    const double next_s =
        std::exp(truth.mu + std::sqrt(truth.sigma_squared) * standard_normal(rng));
    if (estimate->quantiles[0].second <= next_s &&
        next_s <= estimate->quantiles[1].second) {
      ++covered;
    }
  }
  const double coverage = static_cast<double>(covered) / replicates;
  std::printf(
      "[ coverage ] censored fit (%d of %d fitted): 90%% predictive interval %.4f\n",
      fitted, replicates, coverage);
  EXPECT_GE(coverage, 0.875);
  EXPECT_LE(coverage, 0.925);
}

// (4) Censoring bias. Truth: log-normal with median 10 s and sigma 0.3; every run times
// out at the true 70% quantile, 10 exp(0.3 z_0.7) = 11.70 s, so 30% of runs are
// censored; 50 runs per replicate, 400 replicates, under the weak default prior.
//   Why dropping censored runs biases the median down: the censored runs are exactly
//   the slow ones, so the kept runs are a sample of log-normal durations truncated
//   above at the 70% quantile, whose log mean is mu - sigma phi(z_0.7) / 0.7 =
//   mu - 0.497 sigma: the median comes out exp(-0.149) = 0.86 of the truth, 14% short.
//   The censored fit keeps "took at least 11.7 s" for each time-out and is consistent.
// Tolerances: the censored fit's log median has sd about sigma / sqrt(50) x 1.2
// (information lost to censoring) = 0.051, so E|median_fit / true - 1| is about
// 0.8 x 0.051 = 0.041 < 0.05 (the mean of 400 has sd 0.0016); with sigma = 0.5 it
// would be 0.068, which is why sigma 0.3 is used. The dropped fit's error is the 14%
// bias plus noise, so its mean error is above 0.10 by a wide margin.
TEST(DurationStatistics, CensoredFitRecoversTheMedianWhereDroppingFails) {
  Timer timer("censoring bias, 400 replicates of 50 runs");
  const double true_median_s = 10.0, sigma = 0.3;
  const double z70 = 0.52440051270804067;  // Phi^-1(0.7)
  const double timeout_s = true_median_s * std::exp(sigma * z70);
  const LogNormalDurationModel prior = LogNormalDurationModel::WeakDefault();
  const int replicates = 400, runs = 50;
  std::mt19937_64 rng(4004);
  std::normal_distribution<double> standard_normal(0.0, 1.0);
  double fit_error = 0.0, dropped_error = 0.0, fit_ratio = 0.0, censored = 0.0;
  for (int r = 0; r < replicates; ++r) {
    LogDurationStats uncensored;
    std::vector<double> censored_log;
    for (int i = 0; i < runs; ++i) {
      const double x = std::log(true_median_s) + sigma * standard_normal(rng);
      if (x < std::log(timeout_s)) {
        uncensored.Add(x);
      } else {
        censored_log.push_back(std::log(timeout_s));
      }
    }
    censored += static_cast<double>(censored_log.size());
    auto with_censored = EstimateDuration(prior, uncensored, censored_log, {}, {});
    auto dropped = EstimateDuration(prior, uncensored, {}, {}, {});
    ASSERT_TRUE(with_censored && dropped);
    EXPECT_TRUE(with_censored->censored_fit) << with_censored->note;
    fit_error += std::abs(with_censored->median_s / true_median_s - 1.0);
    fit_ratio += with_censored->median_s / true_median_s;
    dropped_error += std::abs(dropped->median_s / true_median_s - 1.0);
  }
  fit_error /= replicates;
  dropped_error /= replicates;
  fit_ratio /= replicates;
  std::printf(
      "[ censor   ] %.1f%% censored; mean |median/true - 1|: censored fit %.4f "
      "(mean ratio %.4f), dropping censored runs %.4f\n",
      100.0 * censored / (replicates * runs), fit_error, fit_ratio, dropped_error);
  EXPECT_LT(fit_error, 0.05);
  EXPECT_GT(dropped_error, 0.10);
  // Nearly unbiased on average: the mean ratio's sd is about 0.051 / sqrt(400) =
  // 0.0026; the weak prior's pull (its sum of squares and its 1 s centre inflate
  // sigma a little, measured at about +0.5% on the median with a library prior at the
  // truth vs. the weak default) and E[exp(error)] - 1 ≈ 0.051^2 / 2 = 0.0013 add up to
  // about 0.01, so the band is 0.02.
  EXPECT_NEAR(fit_ratio, 1.0, 0.02);
}

}  // namespace
}  // namespace selfassess
