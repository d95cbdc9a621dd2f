#include "model/duration_model.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/students_t.hpp>
#include <boost/math/policies/policy.hpp>
#include <cmath>
#include <limits>

#include "model/number_format.h"

namespace selfassess {
namespace {
// Double precision throughout (Boost promotes to long double by default: ~6x slower
// quantiles, no difference a user could see).
using StudentT = boost::math::students_t_distribution<
    double, boost::math::policies::policy<boost::math::policies::promote_double<false>>>;
}  // namespace

namespace {

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

// Weights of FromPrior (see the header for why).
constexpr double kPriorKappa = 1.0;
constexpr double kPriorShape = 2.0;
// The weak default (see the header).
constexpr double kWeakMedianS = 1.0;
constexpr double kWeakSigmaSquared = 0.5;  // E[sigma^2]
constexpr double kWeakKappa = 0.1;
constexpr double kWeakShape = 1.25;

}  // namespace

Result<void> NormalInverseGamma::Validate() const {
  if (!std::isfinite(mean)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("Normal-Inverse-Gamma mean {}: must be finite", mean));
  }
  if (!PositiveFinite(kappa)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("Normal-Inverse-Gamma kappa {}: must be positive and finite", kappa));
  }
  if (!std::isfinite(shape) || shape <= 1.0) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("Normal-Inverse-Gamma shape {}: must be finite and above 1 "
                    "(so that the mean duration is finite)",
                    shape));
  }
  if (!PositiveFinite(scale)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("Normal-Inverse-Gamma scale {}: must be positive and finite", scale));
  }
  return Ok();
}

std::string NormalInverseGamma::ToString() const {
  return fmt::format("NIG(m={}, kappa={}, a={}, b={})", WrittenNumber(mean),
                     WrittenNumber(kappa), WrittenNumber(shape),
                     WrittenNumber(scale));
}

Result<LogNormalDurationModel> LogNormalDurationModel::FromPrior(
    const DurationPrior& prior) {
  if (!PositiveFinite(prior.median_s)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("duration_prior median_s {}: must be positive and finite",
                    prior.median_s));
  }
  if (!PositiveFinite(prior.spread)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("duration_prior spread {}: must be positive and finite",
                                 prior.spread));
  }
  NormalInverseGamma parameters{
      .mean = std::log(prior.median_s),
      .kappa = kPriorKappa,
      .shape = kPriorShape,
      .scale = prior.spread * prior.spread * (kPriorShape - 1.0)};
  if (auto valid = parameters.Validate(); !valid) {  // e.g. spread^2 underflowing to 0
    return std::unexpected(valid.error().WithContext(fmt::format(
        "duration_prior median_s {}, spread {}", prior.median_s, prior.spread)));
  }
  return LogNormalDurationModel(
      parameters,
      fmt::format("library duration_prior median {} s, spread {}",
                  WrittenNumber(prior.median_s),
                  WrittenNumber(prior.spread)),
      false);
}

LogNormalDurationModel LogNormalDurationModel::WeakDefault() {
  NormalInverseGamma parameters{.mean = std::log(kWeakMedianS),
                                .kappa = kWeakKappa,
                                .shape = kWeakShape,
                                .scale = kWeakSigmaSquared * (kWeakShape - 1.0)};
  return LogNormalDurationModel(
      parameters,
      fmt::format("weak default duration prior (median {} s, spread {}, weight {} run)",
                  WrittenNumber(kWeakMedianS),
                  FormatNumber(std::sqrt(kWeakSigmaSquared), {.significant_digits = 2}),
                  WrittenNumber(kWeakKappa)),
      true);
}

Result<LogNormalDurationModel> LogNormalDurationModel::FromParameters(
    const NormalInverseGamma& parameters) {
  if (auto valid = parameters.Validate(); !valid) return std::unexpected(valid.error());
  return LogNormalDurationModel(parameters, parameters.ToString(), false);
}

LogNormalDurationModel LogNormalDurationModel::Updated(
    const LogDurationStats& stats) const {
  SELFASSESS_CHECK(std::isfinite(stats.count) && stats.count >= 0.0);
  SELFASSESS_CHECK(std::isfinite(stats.sum) && std::isfinite(stats.sum_squares));
  if (stats.count <= 0.0) return *this;
  const NormalInverseGamma& prior = parameters_;
  const double n = stats.count;
  const double xbar = stats.sum / n;
  const double squares = std::max(0.0, stats.sum_squares - stats.sum * xbar);
  NormalInverseGamma posterior;
  posterior.kappa = prior.kappa + n;
  posterior.mean = (prior.kappa * prior.mean + n * xbar) / posterior.kappa;
  posterior.shape = prior.shape + 0.5 * n;
  const double deviation = xbar - prior.mean;
  posterior.scale = prior.scale + 0.5 * squares +
                    prior.kappa * n * deviation * deviation / (2.0 * posterior.kappa);
  return LogNormalDurationModel(posterior, description_, weak_default_);
}

double LogNormalDurationModel::PredictiveDof() const { return 2.0 * parameters_.shape; }

double LogNormalDurationModel::PredictiveScale() const {
  const NormalInverseGamma& p = parameters_;
  return std::sqrt(p.scale * (p.kappa + 1.0) / (p.shape * p.kappa));
}

double LogNormalDurationModel::PredictiveQuantileS(double q) const {
  SELFASSESS_CHECK(q > 0.0 && q < 1.0);
  StudentT t(PredictiveDof());
  return std::exp(PredictiveLocation() + PredictiveScale() * boost::math::quantile(t, q));
}

double LogNormalDurationModel::PredictiveMedianS() const {
  return std::exp(parameters_.mean);
}

double LogNormalDurationModel::ProbabilityWithinS(double t_s) const {
  SELFASSESS_CHECK(!std::isnan(t_s));
  if (t_s <= 0.0) return 0.0;
  if (std::isinf(t_s)) return 1.0;
  StudentT t(PredictiveDof());
  const double z = (std::log(t_s) - PredictiveLocation()) / PredictiveScale();
  return boost::math::cdf(t, z);
}

double LogNormalDurationModel::PosteriorVarianceMu() const {
  return PosteriorMeanSigmaSquared() / parameters_.kappa;
}

double LogNormalDurationModel::PosteriorMeanSigmaSquared() const {
  return parameters_.scale / (parameters_.shape - 1.0);
}

double LogNormalDurationModel::MeanS() const {
  return std::exp(PosteriorMeanMu() +
                  0.5 * (PosteriorMeanSigmaSquared() + PosteriorVarianceMu()));
}

LogDurationDraw LogNormalDurationModel::Draw(std::mt19937_64& rng) const {
  const NormalInverseGamma& p = parameters_;
  std::gamma_distribution<double> gamma(p.shape, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  // A Gamma(a, 1) draw of exactly 0 (possible only in underflow) would give an infinite
  // variance: floor it at the smallest normal double.
  const double g = std::max(gamma(rng), std::numeric_limits<double>::min());
  LogDurationDraw draw;
  draw.sigma_squared = p.scale / g;
  draw.mu = p.mean + std::sqrt(draw.sigma_squared / p.kappa) * normal(rng);
  return draw;
}

}  // namespace selfassess
