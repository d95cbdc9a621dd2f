#include "estimators/logistic_context.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace selfassess {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

double Sigmoid(double eta) { return 1.0 / (1.0 + std::exp(-eta)); }

// E[σ(m + s Z)^power], Z ~ N(0, 1), by the trapezoid rule on [−12, 12] with 240,001
// points: the integrand is smooth, the error is far below 1e-9 (checked against s = 0).
double BruteForceSigmoidMoment(double m, double s, int power = 1) {
  constexpr int kPoints = 240'000;
  constexpr double kLimit = 12.0;
  double step = 2.0 * kLimit / kPoints, sum = 0.0;
  for (int i = 0; i <= kPoints; ++i) {
    double t = -kLimit + i * step;
    double weight = (i == 0 || i == kPoints) ? 0.5 : 1.0;
    sum += weight * std::pow(Sigmoid(m + s * t), power) * std::exp(-0.5 * t * t);
  }
  return sum * step / std::sqrt(2.0 * std::numbers::pi);
}

Context Make(const std::vector<std::string>& features) {
  auto context = Context::Parse(features);
  EXPECT_TRUE(context.has_value()) << context.error().message;
  return *context;
}

// Two categorical features and a numeric one, counts from a known model.
std::vector<ContextCounts> MixedData() {
  std::vector<ContextCounts> data;
  const char* clutter[] = {"low", "high"};
  const char* light[] = {"bright", "dim", "dark"};
  double battery[] = {0.2, 0.6, 1.0};
  for (int c = 0; c < 2; ++c) {
    for (int l = 0; l < 3; ++l) {
      for (int b = 0; b < 3; ++b) {
        double eta = 0.5 - 1.2 * c - 0.4 * l + 1.5 * battery[b];
        double trials = 40.0 + 10.0 * b;
        double successes = std::round(trials * Sigmoid(eta));
        data.push_back(
            {Make({std::string("clutter=") + clutter[c], std::string("light=") + light[l],
                   "battery=" + std::to_string(battery[b])}),
             successes, trials - successes});
      }
    }
  }
  return data;
}

TEST(LogisticContext, GradientMatchesFiniteDifferences) {
  std::vector<ContextCounts> data = MixedData();
  LogisticOptions options;
  options.base_log_odds_mean = 0.3;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> theta(
      7);  // intercept, battery, clutter=high/low, light=bright/dark/dim
  for (double& value : theta) value = normal(rng);
  std::vector<double> gradient;
  auto cost = internal::LogisticNegativeLogPosterior(data, options, theta, &gradient);
  ASSERT_TRUE(cost.has_value()) << cost.error().message;
  ASSERT_EQ(gradient.size(), theta.size());
  // Central differences: truncation h² f'''/6 ~ 1e-10 · 1e3, rounding ε |f| / h ~
  // 2e-16 · 1e3 / 1e-5 = 2e-8; both far below the tolerance 1e-5 (1 + |g|).
  constexpr double kStep = 1e-5;
  for (std::size_t j = 0; j < theta.size(); ++j) {
    std::vector<double> up = theta, down = theta;
    up[j] += kStep;
    down[j] -= kStep;
    double numeric =
        (*internal::LogisticNegativeLogPosterior(data, options, up, nullptr) -
         *internal::LogisticNegativeLogPosterior(data, options, down, nullptr)) /
        (2.0 * kStep);
    EXPECT_NEAR(gradient[j], numeric, 1e-5 * (1.0 + std::abs(numeric)))
        << "coefficient " << j;
  }
}

TEST(LogisticContext, MapHasZeroGradientAndCovarianceIsInverseHessian) {
  std::vector<ContextCounts> data = MixedData();
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_TRUE(model->converged()) << model->message();
  std::vector<LogisticContextModel::Coefficient> coefficients = model->coefficients();
  const std::size_t p = coefficients.size();
  std::vector<double> theta;
  for (const auto& coefficient : coefficients) theta.push_back(coefficient.mean);
  std::vector<double> gradient;
  ASSERT_TRUE(
      internal::LogisticNegativeLogPosterior(data, {}, theta, &gradient).has_value());
  // Converged means gᵀ H⁻¹ g / 2 <= 1e-8, so by Cauchy–Schwarz |g_j| <= sqrt(2e-8 H_jj)
  // and H_jj <= trials / 4 + 1.
  double bound = std::sqrt(2e-8 * (model->observations() / 4.0 + 1.0));
  for (std::size_t j = 0; j < p; ++j) EXPECT_LE(std::abs(gradient[j]), bound) << j;

  // Hessian by central differences of the (exact) gradient; Σ H must be the identity.
  std::vector<double> hessian(p * p);
  constexpr double kStep = 1e-5;
  for (std::size_t j = 0; j < p; ++j) {
    std::vector<double> up = theta, down = theta, g_up, g_down;
    up[j] += kStep;
    down[j] -= kStep;
    ASSERT_TRUE(internal::LogisticNegativeLogPosterior(data, {}, up, &g_up).has_value());
    ASSERT_TRUE(
        internal::LogisticNegativeLogPosterior(data, {}, down, &g_down).has_value());
    for (std::size_t i = 0; i < p; ++i)
      hessian[i * p + j] = (g_up[i] - g_down[i]) / (2 * kStep);
  }
  std::vector<double> covariance = model->covariance();
  ASSERT_EQ(covariance.size(), p * p);
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = 0; j < p; ++j) {
      EXPECT_DOUBLE_EQ(covariance[i * p + j], covariance[j * p + i]);
      double product = 0.0;
      for (std::size_t k = 0; k < p; ++k)
        product += covariance[i * p + k] * hessian[k * p + j];
      // FD Hessian error ~ 1e-6 relative; Σ entries are O(1).
      EXPECT_NEAR(product, i == j ? 1.0 : 0.0, 1e-4) << i << "," << j;
    }
    EXPECT_NEAR(coefficients[i].sd, std::sqrt(covariance[i * p + i]), 1e-15);
  }
  // Positive definite: the Cholesky factorization succeeds with positive pivots.
  std::vector<double> factor = covariance;
  for (std::size_t j = 0; j < p; ++j) {
    for (std::size_t k = 0; k < j; ++k)
      factor[j * p + j] -= factor[j * p + k] * factor[j * p + k];
    ASSERT_GT(factor[j * p + j], 0.0) << "pivot " << j;
    factor[j * p + j] = std::sqrt(factor[j * p + j]);
    for (std::size_t i = j + 1; i < p; ++i) {
      for (std::size_t k = 0; k < j; ++k)
        factor[i * p + j] -= factor[i * p + k] * factor[j * p + k];
      factor[i * p + j] /= factor[j * p + j];
    }
  }
}

TEST(LogisticContext, CoefficientNamesFollowTheEncoding) {
  auto model = LogisticContextModel::Fit(MixedData());
  ASSERT_TRUE(model.has_value());
  std::vector<std::string> names;
  for (const auto& coefficient : model->coefficients()) names.push_back(coefficient.name);
  EXPECT_THAT(names, ElementsAre("intercept", "battery", "clutter=high", "clutter=low",
                                 "light=bright", "light=dark", "light=dim"));
  double trials = 0.0;
  for (const auto& entry : MixedData()) trials += entry.successes + entry.failures;
  EXPECT_DOUBLE_EQ(model->observations(), trials);
}

TEST(LogisticContext, WithoutDataThePredictionIsThePrior) {
  LogisticOptions options;
  options.base_log_odds_mean = 1.0;
  auto model = LogisticContextModel::Fit({}, options);
  ASSERT_TRUE(model.has_value());
  EXPECT_TRUE(model->converged()) << model->message();
  EXPECT_EQ(model->observations(), 0.0);
  // Empty context: η ~ N(1, 1.5²).
  LogisticContextModel::Prediction prior = model->Predict({}, 0.9);
  EXPECT_FALSE(prior.extrapolated);
  EXPECT_DOUBLE_EQ(prior.linear_mean, 1.0);
  EXPECT_DOUBLE_EQ(prior.linear_sd, 1.5);
  // Gauss–Hermite at sd 1.5 is accurate to ~1e-10; 1e-8 leaves room.
  EXPECT_NEAR(prior.mean, BruteForceSigmoidMoment(1.0, 1.5), 1e-8);
  double second = BruteForceSigmoidMoment(1.0, 1.5, 2);
  EXPECT_NEAR(prior.sd, std::sqrt(second - prior.mean * prior.mean), 1e-7);
  constexpr double kZ90 = 1.6448536269514722;
  EXPECT_NEAR(prior.interval.lower, Sigmoid(1.0 - kZ90 * 1.5), 1e-12);
  EXPECT_NEAR(prior.interval.upper, Sigmoid(1.0 + kZ90 * 1.5), 1e-12);
  EXPECT_TRUE(prior.interval.Contains(prior.mean));
  // The moment-matched Beta has the prediction's mean and variance.
  double strength = prior.alpha + prior.beta;
  EXPECT_NEAR(prior.alpha / strength, prior.mean, 1e-12);
  EXPECT_NEAR(prior.alpha * prior.beta / (strength * strength * (strength + 1)),
              prior.sd * prior.sd, 1e-12);
  // Every feature unseen: η ~ N(1, 1.5² + 1² (clutter=high) + 0.5² · 1² (battery=0.5)).
  LogisticContextModel::Prediction unseen =
      model->Predict(Make({"clutter=high", "battery=0.5"}), 0.9);
  EXPECT_TRUE(unseen.extrapolated);
  double sd = std::sqrt(2.25 + 1.0 + 0.25);
  EXPECT_NEAR(unseen.linear_sd, sd, 1e-12);
  EXPECT_NEAR(unseen.mean, BruteForceSigmoidMoment(1.0, sd), 1e-8);
}

TEST(LogisticContext, LotsOfDataInOneContextApproachesTheEmpiricalRate) {
  std::vector<ContextCounts> data = {{Make({"clutter=high"}), 7000.0, 3000.0}};
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value());
  EXPECT_TRUE(model->converged()) << model->message();
  LogisticContextModel::Prediction prediction =
      model->Predict(Make({"clutter=high"}), 0.9);
  EXPECT_FALSE(prediction.extrapolated);
  // The prior on η = θ_0 + θ_high is N(0, 1.5² + 1) against Fisher information
  // n p (1 - p) = 2100: it pulls η by ~logit(0.7) / (3.25 · 2100) = 1.2e-4 (3e-5 in p);
  // the posterior sd of p is sqrt(0.21 / 10^4) = 0.0046. 1e-3 is generous yet fails for a
  // wrong likelihood.
  EXPECT_NEAR(prediction.mean, 0.7, 1e-3);
  EXPECT_NEAR(prediction.sd, std::sqrt(0.7 * 0.3 / 10000.0), 2e-4);
  EXPECT_LT(prediction.interval.width(), 0.02);
}

TEST(LogisticContext, AnUnseenValueIsFlaggedAndWider) {
  std::vector<ContextCounts> data = {{Make({"clutter=low"}), 180.0, 20.0},
                                     {Make({"clutter=high"}), 60.0, 140.0}};
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value());
  auto low = model->Predict(Make({"clutter=low"}), 0.9);
  auto medium = model->Predict(Make({"clutter=medium"}), 0.9);
  EXPECT_FALSE(low.extrapolated);
  EXPECT_TRUE(medium.extrapolated);
  EXPECT_GT(medium.interval.width(), 2.0 * low.interval.width());
  // The new level contributes 0 with its prior variance on top of the intercept's.
  std::vector<double> covariance = model->covariance();
  std::vector<LogisticContextModel::Coefficient> coefficients = model->coefficients();
  EXPECT_NEAR(medium.linear_mean, coefficients[0].mean, 1e-12);
  EXPECT_NEAR(medium.linear_sd * medium.linear_sd, covariance[0] + 1.0, 1e-12);
  // A feature the fit never saw: the same, plus its own prior variance.
  auto with_light = model->Predict(Make({"clutter=low", "light=dark"}), 0.9);
  EXPECT_TRUE(with_light.extrapolated);
  EXPECT_NEAR(with_light.linear_mean, low.linear_mean, 1e-12);
  EXPECT_NEAR(with_light.linear_sd * with_light.linear_sd,
              low.linear_sd * low.linear_sd + 1.0, 1e-12);
  // Clutter absent from the query: the average of its two levels, not extrapolated.
  auto absent = model->Predict({}, 0.9);
  EXPECT_FALSE(absent.extrapolated);
  EXPECT_NEAR(absent.linear_mean,
              coefficients[0].mean + 0.5 * (coefficients[1].mean + coefficients[2].mean),
              1e-12);
  EXPECT_GT(absent.mean, model->Predict(Make({"clutter=high"}), 0.9).mean);
  EXPECT_LT(absent.mean, low.mean);
  // An unseen level shared by both sides of a contrast cancels.
  auto shared = model->Contrast(Make({"clutter=low", "light=dark"}),
                                Make({"clutter=high", "light=dark"}));
  auto plain = model->Contrast(Make({"clutter=low"}), Make({"clutter=high"}));
  EXPECT_NEAR(shared.mean, plain.mean, 1e-12);
  EXPECT_NEAR(shared.sd, plain.sd, 1e-12);
  // The empirical log odds ratio log(180/20) - log(60/140) = 3.045 has sampling variance
  // 1/180 + 1/20 + 1/60 + 1/140 = 0.0794; the contrast's prior is N(0, 2) (two N(0, 1)
  // levels), so the normal-normal posterior mean is 3.045 · 2 / (2 + 0.0794) = 2.928 with
  // sd (1/2 + 1/0.0794)^-½ = 0.276. The likelihood is only nearly Gaussian, hence the
  // tolerances 0.02 and 0.01.
  EXPECT_NEAR(plain.mean, (std::log(9.0) - std::log(60.0 / 140.0)) * 2.0 / 2.079365,
              0.02);
  EXPECT_NEAR(plain.sd, 0.2764, 0.01);
}

TEST(LogisticContext, NumericFeaturesAreCentredSlopes) {
  // p = σ(-1 + 2 battery) at battery 0.2, 0.5, 0.8 with 2000 trials each (centre 0.5).
  std::vector<ContextCounts> data;
  for (double battery : {0.2, 0.5, 0.8}) {
    double successes = std::round(2000.0 * Sigmoid(-1.0 + 2.0 * battery));
    data.push_back(
        {Make({"battery=" + std::to_string(battery)}), successes, 2000.0 - successes});
  }
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value());
  EXPECT_TRUE(model->converged()) << model->message();
  auto coefficients = model->coefficients();
  ASSERT_EQ(coefficients.size(), 2u);
  EXPECT_EQ(coefficients[1].name, "battery");
  // The slope's sd is ~ 1 / sqrt(Σ n p(1-p) (x - 0.5)²) = 1 / sqrt(4000 · 0.24 · 0.09) =
  // 0.11; rounding the counts moves it by < 0.01. Three sd.
  EXPECT_NEAR(coefficients[1].mean, 2.0, 3.0 * coefficients[1].sd);
  // The intercept is the log-odds at the centre, battery = 0.5: logit 0.5 = 0.
  EXPECT_NEAR(coefficients[0].mean, 0.0, 3.0 * coefficients[0].sd);
  EXPECT_DOUBLE_EQ(model->Predict({}, 0.9).linear_mean,
                   model->Predict(Make({"battery=0.5"}), 0.9).linear_mean);
  auto slope = model->Contrast(Make({"battery=1"}), Make({"battery=0"}));
  EXPECT_NEAR(slope.mean, coefficients[1].mean, 1e-12);
  EXPECT_NEAR(slope.sd, coefficients[1].sd, 1e-12);
  EXPECT_GT(model->Predict(Make({"battery=0.9"}), 0.9).mean,
            model->Predict(Make({"battery=0.1"}), 0.9).mean);
  // A numeric feature the fit never saw adds value² · coefficient_sd².
  auto base = model->Predict(Make({"battery=0.5"}), 0.9);
  auto with_temperature = model->Predict(Make({"battery=0.5", "temperature=3"}), 0.9);
  EXPECT_FALSE(base.extrapolated);
  EXPECT_TRUE(with_temperature.extrapolated);
  EXPECT_NEAR(with_temperature.linear_sd * with_temperature.linear_sd,
              base.linear_sd * base.linear_sd + 9.0, 1e-12);
  // A numeric feature given as a category: a new categorical feature, battery centred.
  auto as_category = model->Predict(Make({"battery=low"}), 0.9);
  EXPECT_TRUE(as_category.extrapolated);
  EXPECT_NEAR(as_category.linear_mean, base.linear_mean, 1e-12);
}

TEST(LogisticContext, WidePosteriorsUseAccurateQuadrature) {
  // An unseen numeric feature with value x gives linear sd ~ x: across the switch from
  // Gauss–Hermite (sd <= 2) to Gauss–Kronrod the mean stays within 1e-6 of brute force.
  auto model = LogisticContextModel::Fit({}, {.base_log_odds_mean = 1.0});
  ASSERT_TRUE(model.has_value());
  for (double x : {0.5, 1.0, 1.4, 1.5, 2.0, 3.0, 10.0, 30.0}) {
    auto prediction = model->Predict(Make({"temperature=" + std::to_string(x)}), 0.9);
    double s = prediction.linear_sd;
    EXPECT_NEAR(s, std::sqrt(2.25 + x * x), 1e-12);
    double mean = BruteForceSigmoidMoment(1.0, s);
    EXPECT_NEAR(prediction.mean, mean, 1e-6) << "sd " << s;
    EXPECT_NEAR(prediction.sd,
                std::sqrt(BruteForceSigmoidMoment(1.0, s, 2) - mean * mean), 1e-6)
        << "sd " << s;
  }
}

TEST(LogisticContext, ExtremeDataNeverGivesNaN) {
  std::vector<ContextCounts> data = {
      {Make({"floor=carpet", "battery=0.9"}), 10000.0, 0.0},
      {Make({"floor=tile", "battery=0.1"}), 0.0, 10000.0},
      {Make({"floor=wood"}), 1e7, 0.0}};
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value()) << model.error().message;
  EXPECT_TRUE(model->converged()) << model->message();
  for (const auto& coefficient : model->coefficients()) {
    EXPECT_TRUE(std::isfinite(coefficient.mean) && std::isfinite(coefficient.sd))
        << coefficient.name;
  }
  for (const Context& context :
       {Make({"floor=carpet", "battery=0.9"}), Make({"floor=tile", "battery=0.1"}),
        Make({"floor=wood"}), Make({"floor=ice", "battery=1e6"}), Make({"battery=-1e9"}),
        Context()}) {
    for (double level : {1e-9, 0.5, 0.9, 1.0 - 1e-12}) {
      auto prediction = model->Predict(context, level);
      SCOPED_TRACE(context.ToString() + " level " + std::to_string(level));
      for (double value : {prediction.mean, prediction.sd, prediction.linear_mean,
                           prediction.linear_sd, prediction.alpha, prediction.beta,
                           prediction.interval.lower, prediction.interval.upper}) {
        EXPECT_TRUE(std::isfinite(value));
      }
      EXPECT_GE(prediction.mean, 0.0);
      EXPECT_LE(prediction.mean, 1.0);
      EXPECT_GE(prediction.interval.lower, 0.0);
      EXPECT_LE(prediction.interval.upper, 1.0);
      EXPECT_LE(prediction.interval.lower, prediction.interval.upper);
      EXPECT_GT(prediction.alpha, 0.0);
      EXPECT_GT(prediction.beta, 0.0);
    }
  }
  // The prior keeps the MAP finite (η ≈ 8.5 and -7 here): the means are near 1 and 0.
  EXPECT_GT(model->Predict(Make({"floor=carpet", "battery=0.9"}), 0.9).mean, 0.995);
  EXPECT_LT(model->Predict(Make({"floor=tile", "battery=0.1"}), 0.9).mean, 0.005);
}

TEST(LogisticContext, NonConvergenceIsReportedNotAnError) {
  LogisticOptions options;
  options.max_iterations = 1;
  auto model = LogisticContextModel::Fit(MixedData(), options);
  ASSERT_TRUE(model.has_value());
  EXPECT_FALSE(model->converged());
  EXPECT_THAT(model->message(), HasSubstr("did not converge"));
  EXPECT_LE(model->iterations(), 1);
  auto prediction = model->Predict(Make({"clutter=high"}), 0.9);
  EXPECT_TRUE(std::isfinite(prediction.mean) && std::isfinite(prediction.sd));
  // With enough iterations the same data converges.
  auto converged = LogisticContextModel::Fit(MixedData());
  ASSERT_TRUE(converged.has_value());
  EXPECT_TRUE(converged->converged()) << converged->message();
  EXPECT_THAT(converged->message(), HasSubstr("converged"));
  EXPECT_GT(converged->iterations(), 1);
}

TEST(LogisticContext, EntriesWithoutTrialsDefineNothing) {
  std::vector<ContextCounts> data = {{Make({"clutter=low"}), 5.0, 5.0},
                                     {Make({"clutter=high", "battery=0.4"}), 0.0, 0.0}};
  auto model = LogisticContextModel::Fit(data);
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(model->coefficients().size(), 2u);  // intercept, clutter=low
  EXPECT_TRUE(model->Predict(Make({"clutter=high"}), 0.9).extrapolated);
}

TEST(LogisticContext, BadInputIsAnError) {
  auto expect_invalid = [](std::vector<ContextCounts> data, LogisticOptions options,
                           const std::string& needle) {
    auto model = LogisticContextModel::Fit(data, options);
    ASSERT_FALSE(model.has_value()) << needle;
    EXPECT_EQ(model.error().code, ErrorCode::kInvalidArgument);
    EXPECT_THAT(model.error().message, HasSubstr(needle));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_invalid({{Make({"clutter=low"}), -1.0, 3.0}}, {}, "counts must be finite");
  expect_invalid({{Make({"clutter=low"}), nan, 3.0}}, {}, "counts must be finite");
  expect_invalid({{Make({"clutter=low"}), 1.0, inf}}, {}, "entry 0 ('clutter=low')");
  expect_invalid({{Make({"x=low"}), 1.0, 1.0}, {Make({"x=2"}), 1.0, 1.0}}, {},
                 "numeric in some entries and categorical in others");
  Context not_finite;
  not_finite.Set("battery", FeatureValue::Numeric(nan));
  expect_invalid({{not_finite, 1.0, 1.0}}, {}, "'battery' is not finite");
  expect_invalid({}, {.base_log_odds_sd = 0.0}, "base_log_odds_sd");
  expect_invalid({}, {.coefficient_sd = -1.0}, "coefficient_sd");
  expect_invalid({}, {.coefficient_sd = inf}, "coefficient_sd");
  expect_invalid({}, {.base_log_odds_mean = nan}, "base_log_odds_mean");
  expect_invalid({}, {.max_iterations = 0}, "max_iterations");
  std::vector<double> wrong_size = {0.0, 0.0, 0.0};
  auto cost = internal::LogisticNegativeLogPosterior({}, {}, wrong_size, nullptr);
  ASSERT_FALSE(cost.has_value());
  EXPECT_EQ(cost.error().code, ErrorCode::kInvalidArgument);
}

// The shortest interval of σ(η), η ~ N(m, s²), holding `level`: against a brute-force
// scan of the lower tail probability u on a fine grid (with Φ⁻¹ by bisection on erfc,
// independent of the implementation's Boost quantile).
TEST(LogitNormalHighestDensity, IsTheShortestIntervalWithTheLevel) {
  auto phi_inverse = [](double u) {
    double lo = -40.0;
    double hi = 40.0;
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::numbers::sqrt2) < u ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  auto sigmoid = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  struct Case {
    double m, s, level;
  };
  for (const Case& c : {Case{0.5, 0.8, 0.9}, Case{2.0, 0.5, 0.95}, Case{-1.0, 1.2, 0.8},
                        Case{0.0, 3.0, 0.9}}) {
    double best = 2.0;
    for (int i = 1; i < 20000; ++i) {
      const double u = (1.0 - c.level) * i / 20000.0;
      best = std::min(best, sigmoid(c.m + c.s * phi_inverse(u + c.level)) -
                                sigmoid(c.m + c.s * phi_inverse(u)));
    }
    Interval hdi = LogitNormalHighestDensity(c.m, c.s, c.level);
    // The grid's spacing bounds how far its minimum sits above the true one.
    EXPECT_NEAR(hdi.upper - hdi.lower, best, 1e-5) << c.m << " " << c.s;
    EXPECT_LE(hdi.upper - hdi.lower, best + 1e-9) << c.m << " " << c.s;
    // It holds `level` of the distribution: Φ(logit upper) − Φ(logit lower) = level.
    auto logit = [](double p) { return std::log(p / (1.0 - p)); };
    auto cdf = [&](double p) {
      if (p <= 0.0) return 0.0;
      if (p >= 1.0) return 1.0;
      return 0.5 * std::erfc(-(logit(p) - c.m) / c.s / std::numbers::sqrt2);
    };
    EXPECT_NEAR(cdf(hdi.upper) - cdf(hdi.lower), c.level, 1e-6) << c.m << " " << c.s;
  }
  // U-shaped (s = 3): the shortest interval runs to an end of [0, 1].
  Interval u_shaped = LogitNormalHighestDensity(0.0, 3.0, 0.9);
  EXPECT_TRUE(u_shaped.lower < 1e-6 || u_shaped.upper > 1.0 - 1e-6);
  Interval point = LogitNormalHighestDensity(1.0, 0.0, 0.9);
  EXPECT_DOUBLE_EQ(point.lower, point.upper);
}

}  // namespace
}  // namespace selfassess
