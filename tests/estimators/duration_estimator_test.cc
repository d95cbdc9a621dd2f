#include "estimators/duration_estimator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <cmath>
#include <regex>
#include <string>
#include <vector>

#include "tests/support/test_library.h"

namespace selfassess {
namespace {

using testing_support::LoadTestLibrary;

Term T(std::string_view text) { return *Term::Parse(text); }

// The conjugate update of model/duration_model.h by n runs that all took exp(x)
// seconds (sample mean x, S = 0): kappa_n = kappa + n, m_n = (kappa m + n x) / kappa_n,
// a_n = a + n / 2, b_n = b + kappa n (x - m)^2 / (2 kappa_n). Written out here so the
// tests check the estimator against the formula, not against the model's own code.
NormalInverseGamma UpdatedByEqualRuns(const NormalInverseGamma& prior, int n, double x) {
  const double kappa = prior.kappa + n;
  return NormalInverseGamma{(prior.kappa * prior.mean + n * x) / kappa, kappa,
                            prior.shape + n / 2.0,
                            prior.scale + prior.kappa * n * (x - prior.mean) *
                                              (x - prior.mean) / (2.0 * kappa)};
}

// raise's duration_prior {median_s: 1.0, spread: 0.3}: m = log 1 = 0, kappa = 1 (the
// median worth one run), a = 2, b = 0.3^2 (LogNormalDurationModel::FromPrior).
constexpr NormalInverseGamma kRaisePrior{0.0, 1.0, 2.0, 0.09};
// The weak default of an action without duration_prior (lower, look): m = 0,
// kappa = 0.1, a = 1.25, b = 0.125.
constexpr NormalInverseGamma kWeakDefault{0.0, 0.1, 1.25, 0.125};

// The log-normal (median exp(m), sd s of log seconds) the composition matches to a
// step's predictive: its median, and s from its 10-90% range, (log q90 - log q10) /
// (2 z_0.9). The predictive of log seconds is a Student-t with 2a degrees of freedom,
// location m and scale sqrt(b (kappa + 1) / (a kappa)), symmetric about m, so
// s = t_2a^-1(0.9) scale / z_0.9.
struct StepLogNormal {
  double m = 0.0;
  double s = 0.0;
};
StepLogNormal MatchedLogNormal(const NormalInverseGamma& posterior) {
  const double scale = std::sqrt(posterior.scale * (posterior.kappa + 1.0) /
                                 (posterior.shape * posterior.kappa));
  const boost::math::students_t_distribution<double> t(2.0 * posterior.shape);
  const boost::math::normal_distribution<double> normal(0.0, 1.0);
  return {posterior.mean,
          boost::math::quantile(t, 0.9) * scale / boost::math::quantile(normal, 0.9)};
}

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
  // The prior's m = log 1 s = 0 is worth kappa = 1 run; 20 runs at log 2 give
  // m_20 = (1 * 0 + 20 log 2) / 21, and the predictive median (exp of the location of
  // a symmetric t) is exp(m_20) = 2^(20/21) = 1.9351 s. A dropped prior would give
  // 2 s, 3.4% higher; the bound is rounding only.
  const double expected_s = std::pow(2.0, 20.0 / 21.0);
  EXPECT_NEAR(estimate.median_s, expected_s, 1e-12 * expected_s);
}

TEST_F(DurationEstimatorTest, FailedRunsAreKeptApart) {
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0);
  for (int i = 0; i < 10; ++i) Run("raise(arms)", Outcome::kFailure, 5.0);
  DurationOptions failures;
  failures.failures = true;
  // Each kind on raise's prior (m = 0, worth kappa = 1 run) alone: the successes at
  // log 1 = 0 leave m at 0, a median of exactly 1 s (20 runs mixed would give
  // 5^(10/21) = 2.15 s); the failures give m = 10 log 5 / 11, a median of 5^(10/11) =
  // 4.3194 s (5 s without the prior). The bounds are rounding only.
  EXPECT_NEAR(EstimateOrDie("raise(arms)").median_s, 1.0, 1e-12);
  const double failure_s = std::pow(5.0, 10.0 / 11.0);
  EXPECT_NEAR(EstimateOrDie("raise(arms)", {}, failures).median_s, failure_s,
              1e-12 * failure_s);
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
  // One recorded signature is not pooled: the action's 5 runs at log 0.5 on look's
  // weak default (m = 0, kappa = 0.1): m = 5 log 0.5 / 5.1, a median of 0.5^(50/51) =
  // 0.50684 s (0.5 s without the prior). The bound is rounding only.
  const double expected_s = std::pow(0.5, 50.0 / 51.0);
  EXPECT_NEAR(estimate.median_s, expected_s, 1e-12 * expected_s);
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
  // The exact composition (Fenton–Wilkinson): each step's posterior predictive is
  // matched to a log-normal (MatchedLogNormal), whose mean is exp(m + s^2 / 2) and
  // variance (exp(s^2) - 1) mean^2; the sum's mean M and variance V are matched to a
  // log-normal with s_w^2 = log(1 + V / M^2): mean M = 3.0081 s, median
  // M exp(-s_w^2 / 2) = 3.00056 s, where steps without their priors (exactly 1 s and
  // 2 s, no spread) would give 3 s. The bounds are rounding only.
  double mean_s = 0.0;
  double variance = 0.0;
  for (const StepLogNormal step :
       {MatchedLogNormal(UpdatedByEqualRuns(kRaisePrior, 30, 0.0)),
        MatchedLogNormal(UpdatedByEqualRuns(kWeakDefault, 30, std::log(2.0)))}) {
    const double step_mean_s = std::exp(step.m + step.s * step.s / 2.0);
    mean_s += step_mean_s;
    variance += std::expm1(step.s * step.s) * step_mean_s * step_mean_s;
  }
  const double s_squared = std::log1p(variance / (mean_s * mean_s));
  const double median_s = mean_s * std::exp(-s_squared / 2.0);
  EXPECT_NEAR(estimate.median_s, median_s, 1e-9 * median_s);
  EXPECT_NEAR(estimate.mean_s, mean_s, 1e-9 * mean_s);
  ASSERT_TRUE(estimate.probability_within);
  // P(sum <= 3.5 s) = Phi(log(3.5 / median) / s_w) = 0.98505.
  const boost::math::normal_distribution<double> normal(0.0, 1.0);
  EXPECT_NEAR(*estimate.probability_within,
              boost::math::cdf(normal, std::log(3.5 / median_s) / std::sqrt(s_squared)),
              1e-9);
  // After runs of its own, the script's composed duration is only its prior: that
  // median worth one run (kappa = 1), then 10 runs at log 6: the median is
  // exp((log composed + 10 log 6) / 11) = 5.6337 s (6 s without the prior).
  for (int i = 0; i < 10; ++i) Run("wave", Outcome::kSuccess, 6.0);
  DurationEstimate own = EstimateOrDie("wave");
  EXPECT_EQ(own.source, EstimateSource::kSignature);
  const double own_s = std::exp((std::log(median_s) + 10.0 * std::log(6.0)) / 11.0);
  EXPECT_NEAR(own.median_s, own_s, 1e-9 * own_s);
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
  // Its own prior is look's weak default (m = 0, kappa = 0.1): runs of 0.5, 0.6 and
  // 0.4 s give m = log(0.5 * 0.6 * 0.4) / 3.1, a median of 0.12^(1/3.1) = 0.50462 s (the
  // runs' geometric mean 0.49324 s without the prior). The bound is rounding only.
  const double right_s = std::pow(0.12, 1.0 / 3.1);
  EXPECT_NEAR(right.median_s, right_s, 1e-12 * right_s);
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
  // Identical cells: the cell agrees with its censoring-aware centre. Both medians come
  // from censored fits, each within 1e-3 of its posterior's
  // (CensoredDurationFit.WithoutCensoringEqualsTheClosedForm), and the posteriors differ
  // only through the cell's prior on sigma^2 (worth 4 runs against its 20): 1% covers
  // both (0.1% here), while the old centre on the uncensored runs (1 s, 16% below)
  // fails it.
  EXPECT_NEAR(cell.median_s, overall.median_s, 0.01 * overall.median_s)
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
  // The pooled prior is centred on the action level: the 20 runs (ten each at 0.45 s
  // and 0.55 s) on look's weak default (m = 0, kappa = 0.1) give m = 10 log(0.45 *
  // 0.55) / 20.1, a median of 0.2475^(10/20.1) = 0.49922 s (the runs' geometric mean
  // 0.49749 s without the prior). The bound is rounding only.
  const double pooled_s = std::pow(0.2475, 10.0 / 20.1);
  EXPECT_NEAR(unseen->median_s, pooled_s, 1e-12 * pooled_s);
  EXPECT_THAT(unseen->note, testing::HasSubstr("pooled over the signatures of look"));
  EXPECT_GT(Quantile(*unseen, 0.9) / Quantile(*unseen, 0.1), 1.0);
}

// Every field a caller reads, compared exactly: a remembered answer must be the answer.
void ExpectSameEstimate(const DurationEstimate& a, const DurationEstimate& b) {
  EXPECT_EQ(a.mean_s, b.mean_s);
  EXPECT_EQ(a.median_s, b.median_s);
  EXPECT_EQ(a.quantiles, b.quantiles);
  EXPECT_EQ(a.n, b.n);
  EXPECT_EQ(a.censored, b.censored);
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.censored_fit, b.censored_fit);
  EXPECT_EQ(a.prior, b.prior);
  EXPECT_EQ(a.note, b.note);
  EXPECT_EQ(a.parameters.mean, b.parameters.mean);
  EXPECT_EQ(a.parameters.kappa, b.parameters.kappa);
}

// A long-lived estimator keeps each censored fit until the runs it was fitted to
// change: asked again, it refits nothing; a run of another action leaves the fit of
// raise(arms) alone; a new run of raise(arms) refits it, and the answer is then the one
// a fresh estimator gives (not the remembered one).
TEST_F(DurationEstimatorTest, ACensoredFitIsKeptUntilItsRunsChange) {
  for (int i = 0; i < 12; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0 + 0.05 * (i % 5));
  for (int i = 0; i < 4; ++i) Run("raise(arms)", Outcome::kTimeout, 1.5);
  for (int i = 0; i < 6; ++i) Run("raise(leftarm)", Outcome::kSuccess, 1.2);
  Run("raise(leftarm)", Outcome::kCanceled, 0.6);
  DurationEstimator estimator(library_, model_);
  auto first = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_TRUE(first->censored_fit);
  const std::uint64_t fits = estimator.memo().misses();
  EXPECT_GE(fits, 2u) << "the signature's fit and its action's (the pooled prior's centre)";

  auto again = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(again);
  EXPECT_EQ(estimator.memo().misses(), fits) << "nothing refitted";
  EXPECT_GT(estimator.memo().hits(), 0u);
  ExpectSameEstimate(*again, *first);

  Run("look(left)", Outcome::kSuccess, 0.5);  // another action: raise's runs unchanged
  auto after_other = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(after_other);
  EXPECT_EQ(estimator.memo().misses(), fits) << "a run of look refits no raise cell";
  ExpectSameEstimate(*after_other, *first);

  Run("raise(arms)", Outcome::kTimeout, 1.5);
  auto after_own = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(after_own);
  EXPECT_GT(estimator.memo().misses(), fits) << "the new time-out is fitted";
  EXPECT_EQ(after_own->censored, 5.0);
  EXPECT_GT(after_own->median_s, first->median_s);
  ExpectSameEstimate(*after_own, EstimateOrDie("raise(arms)"));
}

// The pooled prior of a signature is kept only while the model's version stands: a
// sibling's new run (raise(leftarm)) moves raise(arms)'s prior, and the long-lived
// estimator answers as a fresh one does.
TEST_F(DurationEstimatorTest, APooledPriorFollowsItsSiblingsRuns) {
  for (int i = 0; i < 8; ++i) Run("raise(arms)", Outcome::kSuccess, 1.0 + 0.1 * (i % 3));
  for (int i = 0; i < 8; ++i) Run("raise(leftarm)", Outcome::kSuccess, 2.0 + 0.1 * (i % 3));
  DurationEstimator estimator(library_, model_);
  auto before = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(before);
  EXPECT_THAT(before->prior, testing::HasSubstr("pooled over 2 signatures"));
  for (int i = 0; i < 8; ++i) Run("raise(rightarm)", Outcome::kSuccess, 4.0);
  auto after = estimator.Estimate(T("raise(arms)"));
  ASSERT_TRUE(after);
  EXPECT_THAT(after->prior, testing::HasSubstr("pooled over 3 signatures"));
  EXPECT_NE(after->median_s, before->median_s);
  ExpectSameEstimate(*after, EstimateOrDie("raise(arms)"));
}

TEST(DurationEstimateMemo, RemembersByEveryInputAndDropsTheOldestWhenFull) {
  DurationEstimateMemo memo(2);
  const LogNormalDurationModel prior = LogNormalDurationModel::WeakDefault();
  LogDurationStats stats;
  stats.Add(0.1);
  const std::vector<double> censored = {0.5, 0.5};
  int computed = 0;
  auto compute = [&] {
    ++computed;
    DurationEstimate estimate;
    estimate.median_s = computed;
    return Result<DurationEstimate>(estimate);
  };
  EXPECT_EQ(memo.GetOrCompute(prior, stats, censored, 0, compute)->median_s, 1.0);
  EXPECT_EQ(memo.GetOrCompute(prior, stats, censored, 0, compute)->median_s, 1.0);
  EXPECT_EQ(computed, 1);
  // Another variant, another censored run, another statistic: each a new key.
  EXPECT_EQ(memo.GetOrCompute(prior, stats, censored, 1, compute)->median_s, 2.0);
  const std::vector<double> more = {0.5, 0.5, 0.7};
  EXPECT_EQ(memo.GetOrCompute(prior, stats, more, 0, compute)->median_s, 3.0);
  EXPECT_EQ(memo.size(), 2u);
  LogDurationStats changed = stats;
  changed.Add(0.2);
  EXPECT_EQ(memo.GetOrCompute(prior, changed, censored, 0, compute)->median_s, 4.0);
  // The first answer was the oldest of capacity 2: dropped, so computed again.
  EXPECT_EQ(memo.GetOrCompute(prior, stats, censored, 0, compute)->median_s, 5.0);
  EXPECT_EQ(memo.hits(), 1u);
  EXPECT_EQ(memo.misses(), 5u);
  // Errors are not remembered.
  int failed = 0;
  auto fail = [&] {
    ++failed;
    return Result<DurationEstimate>(MakeError(ErrorCode::kInternal, "no"));
  };
  EXPECT_FALSE(memo.GetOrCompute(prior, stats, more, 1, fail));
  EXPECT_FALSE(memo.GetOrCompute(prior, stats, more, 1, fail));
  EXPECT_EQ(failed, 2);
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
  // Cell means spread with sd 1 around 0 and tiny within-cell noise: each mean is
  // Normal(0, tau^2 + 0.01 / 100), and the marginal likelihood is maximal where
  // tau^2 + 1e-4 is the means' mean square (2.25 + 1 + 0.25) * 2 / 7 = 1:
  // tau = sqrt(0.9999). Brent's method finds a minimum to about sqrt(machine epsilon)
  // (1.5e-8) in log tau; 1e-6 still tells sqrt(0.9999) from 1 (5e-5 apart).
  std::vector<CellMean> cells;
  for (double mean : {-1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5})
    cells.push_back({mean, 100.0});
  auto tau = FitBetweenCellSd(cells, 0.0, 0.01);
  ASSERT_TRUE(tau);
  EXPECT_NEAR(*tau, std::sqrt(0.9999), 1e-6);
  EXPECT_FALSE(FitBetweenCellSd({{0.0, 3.0}}, 0.0, 1.0));
  // The means' mean square 6.7e-5 is below the noise 1 / 10 of each: the likelihood
  // falls with tau everywhere, so tau is the search's lower bound 1e-4 (to Brent's
  // precision, relative 1.5e-8 in log tau).
  auto homogeneous =
      FitBetweenCellSd({{0.0, 10.0}, {0.01, 10.0}, {-0.01, 10.0}}, 0.0, 1.0);
  ASSERT_TRUE(homogeneous);
  EXPECT_NEAR(*homogeneous, 1e-4, 1e-8) << "no spread beyond the noise: pool strongly";
}

}  // namespace
}  // namespace selfassess
