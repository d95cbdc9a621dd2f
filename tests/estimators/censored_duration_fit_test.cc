// Tests of the censored duration fit and of EstimateDuration built on it.
#include "estimators/censored_duration_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "estimators/duration_estimate.h"
#include "model/duration_model.h"

namespace selfassess {
namespace {

LogDurationStats StatsOf(const std::vector<double>& log_durations) {
  LogDurationStats stats;
  for (double x : log_durations) stats.Add(x);
  return stats;
}

LogNormalDurationModel LibraryPrior(double median_s, double spread) {
  return *LogNormalDurationModel::FromPrior({.median_s = median_s, .spread = spread});
}

void ExpectRelativelyNear(double actual, double expected, double relative,
                          const std::string& what) {
  EXPECT_NEAR(actual, expected, relative * std::abs(expected)) << what;
}

TEST(CensoredDurationFit, LogSurvivalIsAccurateAndFiniteEverywhere) {
  // Reference values from 40-digit arithmetic (mpmath: log(erfc(z / sqrt 2) / 2)).
  EXPECT_NEAR(LogNormalSurvival(0.0), -0.69314718055994531, 1e-15);
  EXPECT_NEAR(LogNormalSurvival(1.0), -1.8410216450092635, 1e-14);
  EXPECT_NEAR(LogNormalSurvival(5.0), -15.064998393988726, 1e-12);
  EXPECT_NEAR(LogNormalSurvival(-3.0), -0.0013508099647481938, 1e-15);
  // Either side of the switch to the asymptotic series at z = 30.
  EXPECT_NEAR(LogNormalSurvival(29.9), -451.32291245852863, 1e-10);
  EXPECT_NEAR(LogNormalSurvival(30.1), -457.32956441638226, 1e-10);
  EXPECT_NEAR(LogNormalSurvival(40.0), -804.60844201375379, 1e-10);
  EXPECT_NEAR(LogNormalSurvival(100.0), -5005.5242086942051, 1e-9);
  EXPECT_EQ(LogNormalSurvival(-40.0), 0.0);
  EXPECT_TRUE(std::isfinite(LogNormalSurvival(1e6)));
  EXPECT_TRUE(std::isfinite(LogNormalSurvival(-1e6)));
}

TEST(CensoredDurationFit, GradientAndHessianMatchFiniteDifferences) {
  const NormalInverseGamma prior{.mean = 0.5, .kappa = 0.7, .shape = 2.5, .scale = 0.4};
  const LogDurationStats stats = StatsOf({0.2, 0.9, 1.4, 0.6});
  // Censoring points below, near and far above mu (z from about -4 to about 60,
  // through the asymptotic branch of log Q).
  const std::vector<double> censored = {-1.0, 0.8, 1.5, 2.0, 30.0};
  const double h = 1e-5;
  for (auto [mu, tau] :
       {std::pair{0.7, -0.3}, std::pair{1.5, 0.2}, std::pair{-0.5, -0.7}}) {
    double gradient[2], hessian[3];
    CensoredLogPosterior(prior, stats, censored, mu, tau, gradient, hessian);
    auto at = [&](double m, double t, double* g) {
      return CensoredLogPosterior(prior, stats, censored, m, t, g);
    };
    double g_plus[2], g_minus[2];
    // Central differences: truncation error h^2 f'''/6, below 1e-8 here; rounding
    // error eps |L| / h about 1e-9 for |L| < 100.
    const double d_mu = (at(mu + h, tau, g_plus) - at(mu - h, tau, g_minus)) / (2 * h);
    EXPECT_NEAR(gradient[0], d_mu, 1e-6 * (1.0 + std::abs(d_mu)));
    EXPECT_NEAR(hessian[0], (g_plus[0] - g_minus[0]) / (2 * h),
                1e-5 * (1.0 + std::abs(hessian[0])));
    EXPECT_NEAR(hessian[1], (g_plus[1] - g_minus[1]) / (2 * h),
                1e-5 * (1.0 + std::abs(hessian[1])));
    const double d_tau = (at(mu, tau + h, g_plus) - at(mu, tau - h, g_minus)) / (2 * h);
    EXPECT_NEAR(gradient[1], d_tau, 1e-6 * (1.0 + std::abs(d_tau)));
    EXPECT_NEAR(hessian[1], (g_plus[0] - g_minus[0]) / (2 * h),
                1e-5 * (1.0 + std::abs(hessian[1])));
    EXPECT_NEAR(hessian[2], (g_plus[1] - g_minus[1]) / (2 * h),
                1e-5 * (1.0 + std::abs(hessian[2])));
  }
}

TEST(CensoredDurationFit, WithoutCensoringEqualsTheClosedForm) {
  // The grid integrates the same posterior the conjugate update gives exactly; the
  // brief's tolerance is 1e-3 relative on the median, and the quantiles, moments and
  // mean_s are held to the same bound, from n = 0 (heavy-tailed t_4) to n = 30.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(std::log(3.0), 0.4);
  for (int n : {0, 1, 2, 5, 30}) {
    std::vector<double> xs;
    for (int i = 0; i < n; ++i) xs.push_back(normal(rng));
    for (const LogNormalDurationModel& prior :
         {LibraryPrior(2.0, 0.5), LogNormalDurationModel::WeakDefault()}) {
      const LogDurationStats stats = StatsOf(xs);
      auto fit = CensoredDurationPosterior::Fit(prior, stats, {});
      ASSERT_TRUE(fit.has_value()) << fit.error().message;
      const LogNormalDurationModel exact = prior.Updated(stats);
      const std::string what = "n " + std::to_string(n) + ", " + prior.description();
      ExpectRelativelyNear(fit->PredictiveMedianS(), exact.PredictiveMedianS(), 1e-3,
                           what);
      for (double q : {0.05, 0.1, 0.9, 0.95}) {
        ExpectRelativelyNear(fit->PredictiveQuantileS(q), exact.PredictiveQuantileS(q),
                             1e-3, what + " q " + std::to_string(q));
      }
      // mu is log seconds: 1e-3 on it is the 1e-3 relative on the median exp(mu).
      EXPECT_NEAR(fit->PosteriorMeanMu(), exact.PosteriorMeanMu(), 1e-3) << what;
      ExpectRelativelyNear(fit->PosteriorVarianceMu(), exact.PosteriorVarianceMu(), 1e-3,
                           what);
      ExpectRelativelyNear(fit->PosteriorMeanSigmaSquared(),
                           exact.PosteriorMeanSigmaSquared(), 1e-3, what);
      // mean_s = exp(E[mu] + V) with V = (E[sigma^2] + Var[mu]) / 2 turns a relative
      // error d of the moments into a relative error of about d V: scale the bound by V
      // (V = 2.75 for the weak default at n = 0, whose sigma^2 tail is like s^-2.25).
      const double v = std::log(exact.MeanS()) - exact.PosteriorMeanMu();
      ExpectRelativelyNear(fit->MeanS(), exact.MeanS(), 1e-3 * std::max(1.0, v), what);
      EXPECT_NEAR(fit->ProbabilityWithinS(3.0), exact.ProbabilityWithinS(3.0), 1e-4)
          << what;
    }
  }
}

TEST(CensoredDurationFit, MapMatchesTheClosedFormModeWithoutCensoring) {
  // Mode of the NIG posterior density in (mu, tau = log sigma): mu = m_n and
  // sigma^2 = (2 b_n + 0) / (2 a_n + 1) (the Jacobian of tau shifts a by 1/2).
  const LogDurationStats stats = StatsOf({0.1, 0.4, 0.3, 0.9});
  auto fit = CensoredDurationPosterior::Fit(LibraryPrior(1.5, 0.4), stats, {});
  ASSERT_TRUE(fit);
  const NormalInverseGamma p = LibraryPrior(1.5, 0.4).Updated(stats).parameters();
  EXPECT_NEAR(fit->map_mu(), p.mean, 1e-7);
  EXPECT_NEAR(fit->map_sigma(), std::sqrt(2 * p.scale / (2 * p.shape + 1)), 1e-7);
  EXPECT_GT(fit->summary().grid_cells, 100);
}

TEST(CensoredDurationFit, HeavyCensoringMovesTheMedianUp) {
  // Ten runs around 1 s, then ten time-outs at 3 s: the runs that timed out would have
  // taken longer than 3 s, so the median must rise above the uncensored-only answer,
  // and P(done within 3 s) must fall.
  std::vector<double> xs = {-0.2, -0.1, 0.0, 0.05, 0.1, 0.15, -0.05, 0.2, 0.0, 0.1};
  const LogDurationStats stats = StatsOf(xs);
  const std::vector<double> censored(10, std::log(3.0));
  const LogNormalDurationModel prior = LibraryPrior(1.0, 0.5);
  auto fit = CensoredDurationPosterior::Fit(prior, stats, censored);
  ASSERT_TRUE(fit) << fit.error().message;
  const LogNormalDurationModel dropped = prior.Updated(stats);
  EXPECT_GT(fit->PredictiveMedianS(), 1.2 * dropped.PredictiveMedianS());
  EXPECT_LT(fit->ProbabilityWithinS(3.0), dropped.ProbabilityWithinS(3.0) - 0.2);
  // Independent reference: brute-force integration of the same posterior on an 801 x 801
  // grid (spacing 0.004 in mu and log sigma, +-1.6 around the mode) gives 0.62196;
  // the tolerance covers that grid's own error.
  EXPECT_NEAR(fit->ProbabilityWithinS(3.0), 0.62196, 2e-4);
  EXPECT_GT(fit->map_sigma(), std::sqrt(dropped.PosteriorMeanSigmaSquared()));
}

TEST(CensoredDurationFit, DrawsFollowTheGrid) {
  // The draws' mean of mu and of sigma^2 match the grid's moments: 100,000 draws, each
  // mean within 4 of its standard errors, sd / sqrt(100000) with sd the draws' own
  // (0.14 for mu, 0.096 for sigma^2 here: 4 se = 1.8e-3 and 1.2e-3).
  const LogDurationStats stats = StatsOf({0.5, 0.8, 1.1, 0.7, 0.9});
  const std::vector<double> censored = {1.0, 1.2};
  auto fit = CensoredDurationPosterior::Fit(LibraryPrior(2.0, 0.5), stats, censored);
  ASSERT_TRUE(fit);
  std::mt19937_64 rng(99);
  double sum_mu = 0.0, sum_sigma_squared = 0.0;
  double squares_mu = 0.0, squares_sigma_squared = 0.0;
  const int draws = 100000;
  for (int i = 0; i < draws; ++i) {
    const LogDurationDraw draw = fit->Draw(rng);
    sum_mu += draw.mu;
    sum_sigma_squared += draw.sigma_squared;
    squares_mu += draw.mu * draw.mu;
    squares_sigma_squared += draw.sigma_squared * draw.sigma_squared;
  }
  const double mean_mu = sum_mu / draws;
  const double mean_sigma_squared = sum_sigma_squared / draws;
  const double se_mu = std::sqrt((squares_mu / draws - mean_mu * mean_mu) / draws);
  const double se_sigma_squared = std::sqrt(
      (squares_sigma_squared / draws - mean_sigma_squared * mean_sigma_squared) / draws);
  EXPECT_LT(4 * se_mu, 3e-3);  // never looser than the bound this test had
  EXPECT_LT(4 * se_sigma_squared, 3e-3);
  EXPECT_NEAR(mean_mu, fit->PosteriorMeanMu(), 4 * se_mu);
  EXPECT_NEAR(mean_sigma_squared, fit->PosteriorMeanSigmaSquared(), 4 * se_sigma_squared);
}

TEST(CensoredDurationFit, RejectsBadInputAndOptions) {
  const LogNormalDurationModel prior = LogNormalDurationModel::WeakDefault();
  const std::vector<double> bad = {1.0, NAN};
  auto fit = CensoredDurationPosterior::Fit(prior, {}, bad);
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(fit.error().message.find("nan"), std::string::npos);
  CensoredFitOptions options;
  options.mu_points = 3;
  auto invalid = options.Validate();
  ASSERT_FALSE(invalid);
  EXPECT_NE(invalid.error().message.find("mu_points 3"), std::string::npos);
  options = {};
  options.log_density_drop = NAN;
  EXPECT_FALSE(options.Validate());
  options = {};
  options.max_iterations = 0;
  EXPECT_FALSE(options.Validate());
}

TEST(DurationEstimate, ClosedFormWhenNothingIsCensored) {
  const LogNormalDurationModel prior = LibraryPrior(1.27, 0.3);
  const LogDurationStats stats = StatsOf({0.2, 0.25, 0.3});
  auto estimate = EstimateDuration(prior, stats, {}, kDefaultDurationQuantiles, 1.5);
  ASSERT_TRUE(estimate) << estimate.error().message;
  const LogNormalDurationModel posterior = prior.Updated(stats);
  EXPECT_DOUBLE_EQ(estimate->median_s, posterior.PredictiveMedianS());
  EXPECT_DOUBLE_EQ(estimate->mean_s, posterior.MeanS());
  ASSERT_EQ(estimate->quantiles.size(), 3u);
  EXPECT_EQ(estimate->quantiles[0].first, 0.1);
  EXPECT_DOUBLE_EQ(estimate->quantiles[0].second, posterior.PredictiveQuantileS(0.1));
  EXPECT_DOUBLE_EQ(estimate->quantiles[2].second, posterior.PredictiveQuantileS(0.9));
  EXPECT_LT(estimate->quantiles[0].second, estimate->quantiles[1].second);
  EXPECT_LT(estimate->quantiles[1].second, estimate->quantiles[2].second);
  EXPECT_DOUBLE_EQ(estimate->quantiles[1].second, estimate->median_s);
  ASSERT_TRUE(estimate->probability_within);
  EXPECT_DOUBLE_EQ(*estimate->probability_within, posterior.ProbabilityWithinS(1.5));
  EXPECT_EQ(estimate->n, 3.0);
  EXPECT_EQ(estimate->censored, 0.0);
  EXPECT_FALSE(estimate->censored_fit);
  EXPECT_FALSE(estimate->fit_failed);
  EXPECT_EQ(estimate->source, EstimateSource::kContext);
  EXPECT_EQ(estimate->prior, "library duration_prior median 1.27 s, spread 0.3");
}

TEST(DurationEstimate, SourceWithoutObservationsNamesThePrior) {
  auto library =
      EstimateDuration(LibraryPrior(2.0, 0.3), {}, {}, kDefaultDurationQuantiles, {});
  ASSERT_TRUE(library);
  EXPECT_EQ(library->source, EstimateSource::kPrior);
  EXPECT_NEAR(library->median_s, 2.0, 1e-12);
  EXPECT_FALSE(library->probability_within);
  auto weak = EstimateDuration(LogNormalDurationModel::WeakDefault(), {}, {}, {}, {});
  ASSERT_TRUE(weak);
  EXPECT_EQ(weak->source, EstimateSource::kDefault);
  EXPECT_TRUE(weak->quantiles.empty());
  EXPECT_TRUE(std::isfinite(weak->mean_s));
}

TEST(DurationEstimate, CensoredRunsGoThroughTheFit) {
  const LogNormalDurationModel prior = LibraryPrior(1.0, 0.5);
  const LogDurationStats stats = StatsOf({0.0, 0.1, -0.1, 0.2});
  const std::vector<double> censored = {std::log(2.5), std::log(2.5)};
  auto estimate =
      EstimateDuration(prior, stats, censored, kDefaultDurationQuantiles, 2.5);
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_TRUE(estimate->censored_fit);
  EXPECT_FALSE(estimate->fit_failed);
  EXPECT_EQ(estimate->censored, 2.0);
  EXPECT_EQ(estimate->n, 4.0);
  auto fit = CensoredDurationPosterior::Fit(prior, stats, censored);
  ASSERT_TRUE(fit);
  EXPECT_DOUBLE_EQ(estimate->median_s, fit->PredictiveMedianS());
  EXPECT_DOUBLE_EQ(*estimate->probability_within, fit->ProbabilityWithinS(2.5));
  EXPECT_NE(estimate->note.find("2 censored runs"), std::string::npos) << estimate->note;
}

TEST(DurationEstimate, AllCensoredAtOneValueNeverGivesNaNAndSaysWhatItDid) {
  // Twenty time-outs at 5 s and nothing else: only lower bounds. The posterior is
  // proper (the prior is), every run took more than 5 s, so the median exceeds 5 s.
  const std::vector<double> censored(20, std::log(5.0));
  for (const LogNormalDurationModel& prior :
       {LogNormalDurationModel::WeakDefault(), LibraryPrior(1.0, 0.3)}) {
    auto estimate = EstimateDuration(prior, {}, censored, kDefaultDurationQuantiles, 5.0);
    ASSERT_TRUE(estimate) << estimate.error().message;
    EXPECT_TRUE(estimate->censored_fit) << estimate->note;
    EXPECT_TRUE(std::isfinite(estimate->mean_s));
    EXPECT_GT(estimate->median_s, 5.0);
    for (const auto& [q, seconds] : estimate->quantiles)
      EXPECT_TRUE(std::isfinite(seconds)) << q;
    EXPECT_LT(*estimate->probability_within, 0.5);
    EXPECT_NE(estimate->note.find("every run was censored"), std::string::npos)
        << estimate->note;
    EXPECT_EQ(estimate->n, 0.0);
    EXPECT_EQ(estimate->censored, 20.0);
  }
}

TEST(DurationEstimate, OneTimeOutOnTheWeakDefaultIntegratesTheSigmaTail) {
  // Issue 12: the weak default (m = 0, κ = 0.1, a = 1.25, b = 0.125) and one time-out
  // at 10 s gave mean_s 424,833 s for 429,396 s. The reference integrates out mu in
  // closed form: given s = σ², mu ~ N(0, s/κ) and X = mu + σ ε, the censoring weight is
  // P(X > c) = Q(z), z = c / sqrt(s/κ + s), and mu | s, X > c has mean (s/κ) λ(z) /
  // sqrt(s/κ + s) and variance (s/κ)(1 - λ(λ - z) / (1 + κ)), λ = φ(z)/Q(z); the
  // remaining integrals over log σ (density s^-a e^(-b/s) Q(z)) by mpmath.quad at 40
  // digits, split at log σ = -8, -3, ..., 128, 200, 300 (moving the splits changes no
  // digit shown). The σ² tail decays only like s^-1.25 here, so E[σ²] and Var[mu] need
  // it far out.
  const std::vector<double> censored = {std::log(10.0)};
  auto fit =
      CensoredDurationPosterior::Fit(LogNormalDurationModel::WeakDefault(), {}, censored);
  ASSERT_TRUE(fit) << fit.error().message;
  // The header's bounds for this case: 1e-6 on the moments (mu in log seconds: 1e-6
  // absolute), 1e-5 relative on mean_s = exp(E[mu] + (E[σ²] + Var[mu]) / 2).
  EXPECT_NEAR(fit->PosteriorMeanMu(), 3.8505649297537162328, 1e-6);
  ExpectRelativelyNear(fit->PosteriorVarianceMu(), 15.965886905333512348, 1e-6, "Var mu");
  ExpectRelativelyNear(fit->PosteriorMeanSigmaSquared(), 2.2732506813713143357, 1e-6,
                       "E[sigma^2]");
  auto estimate = EstimateDuration(LogNormalDurationModel::WeakDefault(), {}, censored,
                                   kDefaultDurationQuantiles, std::nullopt);
  ASSERT_TRUE(estimate) << estimate.error().message;
  ExpectRelativelyNear(estimate->mean_s, 429395.51652030328175, 1e-5, "mean_s");
}

TEST(DurationEstimate, FallsBackToTheClosedFormWhenTheFitFails) {
  // One Ceres iteration from a start far from the mode (fifty time-outs at 60 s
  // against runs of about 1 s) cannot converge: the estimate is the closed form
  // without the censored runs, and says so.
  const LogNormalDurationModel prior = LibraryPrior(1.0, 0.5);
  const LogDurationStats stats = StatsOf({0.0, 0.1, -0.1});
  const std::vector<double> censored(50, std::log(60.0));
  CensoredFitOptions options;
  options.max_iterations = 1;
  auto estimate =
      EstimateDuration(prior, stats, censored, kDefaultDurationQuantiles, {}, options);
  ASSERT_TRUE(estimate) << estimate.error().message;
  EXPECT_TRUE(estimate->fit_failed);
  EXPECT_FALSE(estimate->censored_fit);
  EXPECT_NE(estimate->note.find("did not converge"), std::string::npos) << estimate->note;
  EXPECT_NE(estimate->note.find("closed form without the 50 censored runs"),
            std::string::npos)
      << estimate->note;
  EXPECT_DOUBLE_EQ(estimate->median_s, prior.Updated(stats).PredictiveMedianS());
  EXPECT_FALSE(std::isnan(estimate->mean_s));
  // With the default options the same data fit fine.
  auto fitted = EstimateDuration(prior, stats, censored, kDefaultDurationQuantiles, {});
  ASSERT_TRUE(fitted);
  EXPECT_TRUE(fitted->censored_fit);
  EXPECT_GT(fitted->median_s, 10.0);
}

TEST(DurationEstimate, RejectsBadRequestsNamingTheValue) {
  const LogNormalDurationModel prior = LogNormalDurationModel::WeakDefault();
  const std::vector<double> levels = {0.1, 1.5};
  auto bad_level = EstimateDuration(prior, {}, {}, levels, {});
  ASSERT_FALSE(bad_level);
  EXPECT_EQ(bad_level.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(bad_level.error().message.find("quantile level 1.5"), std::string::npos);
  const std::vector<double> zero = {0.0};
  EXPECT_FALSE(EstimateDuration(prior, {}, {}, zero, {}));
  auto negative = EstimateDuration(prior, {}, {}, kDefaultDurationQuantiles, -2.0);
  ASSERT_FALSE(negative);
  EXPECT_NE(negative.error().message.find("within_s -2"), std::string::npos);
  EXPECT_FALSE(EstimateDuration(prior, {}, {}, kDefaultDurationQuantiles, NAN));
  const std::vector<double> infinite = {INFINITY};
  EXPECT_FALSE(EstimateDuration(prior, {}, infinite, kDefaultDurationQuantiles, {}));
  LogDurationStats corrupt;
  corrupt.count = -1.0;
  EXPECT_FALSE(EstimateDuration(prior, corrupt, {}, kDefaultDurationQuantiles, {}));
  // P(done within 0 s) is 0; within +inf is 1.
  EXPECT_EQ(*EstimateDuration(prior, {}, {}, {}, 0.0)->probability_within, 0.0);
  EXPECT_EQ(*EstimateDuration(prior, {}, {}, {}, INFINITY)->probability_within, 1.0);
}

}  // namespace
}  // namespace selfassess
