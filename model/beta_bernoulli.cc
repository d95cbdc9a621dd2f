#include "model/beta_bernoulli.h"

#include <algorithm>
#include <cmath>

#include <boost/math/distributions/beta.hpp>
#include <fmt/format.h>

#include "model/golden_section.h"
#include "model/number_format.h"

namespace selfassess {
namespace {

// Double precision throughout: Boost's default promotes to long double internally,
// which costs about 6x in quantiles for no accuracy a user could see (within 1 ulp).
using DoublePolicy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using Beta = boost::math::beta_distribution<double, DoublePolicy>;

Beta Distribution(double alpha, double beta) { return Beta(alpha, beta); }

bool PositiveFinite(double x) { return std::isfinite(x) && x > 0.0; }

}  // namespace

Result<BetaBernoulli> BetaBernoulli::FromAlphaBeta(double alpha, double beta) {
  if (!PositiveFinite(alpha) || !PositiveFinite(beta)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("Beta({}, {}): alpha and beta must be positive and finite",
                                 alpha, beta));
  }
  return BetaBernoulli(alpha, beta);
}

Result<BetaBernoulli> BetaBernoulli::FromMeanStrength(double mean, double strength) {
  if (!std::isfinite(mean) || mean <= 0.0 || mean >= 1.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("prior mean {} must lie strictly between 0 and 1", mean));
  }
  if (!PositiveFinite(strength)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("prior strength {} must be positive and finite", strength));
  }
  // beta as strength - alpha: exact for the usual decimal priors (0.9 x 5 = 4.5, 0.5).
  const double alpha = mean * strength;
  const double beta = strength - alpha;
  return BetaBernoulli(alpha, beta > 0.0 ? beta : (1.0 - mean) * strength);
}

BetaBernoulli BetaBernoulli::MomentMatched(double mean, double variance, double min_strength,
                                           double max_strength) {
  SELFASSESS_CHECK(mean > 0.0 && mean < 1.0 && variance >= 0.0);
  double strength = variance > 0.0 ? mean * (1.0 - mean) / variance - 1.0 : max_strength;
  strength = std::clamp(strength, min_strength, max_strength);
  return BetaBernoulli(mean * strength, (1.0 - mean) * strength);
}

void BetaBernoulli::Update(double successes, double failures) {
  SELFASSESS_CHECK(successes >= 0.0 && failures >= 0.0);
  alpha_ += successes;
  beta_ += failures;
}

BetaBernoulli BetaBernoulli::Updated(double successes, double failures) const {
  BetaBernoulli copy = *this;
  copy.Update(successes, failures);
  return copy;
}

double BetaBernoulli::Mean() const { return alpha_ / (alpha_ + beta_); }

double BetaBernoulli::Variance() const {
  double s = alpha_ + beta_;
  return alpha_ * beta_ / (s * s * (s + 1.0));
}

double BetaBernoulli::Sd() const { return std::sqrt(Variance()); }

double BetaBernoulli::RawMoment(int k) const {
  SELFASSESS_CHECK(k >= 0);
  double moment = 1.0;
  for (int j = 0; j < k; ++j) moment *= (alpha_ + j) / (alpha_ + beta_ + j);
  return moment;
}

double BetaBernoulli::Quantile(double q) const {
  SELFASSESS_CHECK(q >= 0.0 && q <= 1.0);
  return boost::math::quantile(Distribution(alpha_, beta_), q);
}

double BetaBernoulli::Cdf(double x) const {
  return boost::math::cdf(Distribution(alpha_, beta_), std::clamp(x, 0.0, 1.0));
}

double BetaBernoulli::Pdf(double x) const {
  if (x < 0.0 || x > 1.0) return 0.0;
  if ((x == 0.0 && alpha_ < 1.0) || (x == 1.0 && beta_ < 1.0)) return INFINITY;
  return boost::math::pdf(Distribution(alpha_, beta_), x);
}

double BetaBernoulli::ProbabilityAbove(double threshold) const {
  SELFASSESS_CHECK(threshold >= 0.0 && threshold <= 1.0);
  return boost::math::cdf(boost::math::complement(Distribution(alpha_, beta_), threshold));
}

Interval BetaBernoulli::CredibleInterval(double level) const {
  SELFASSESS_CHECK(level > 0.0 && level < 1.0);
  double tail = (1.0 - level) / 2.0;
  return {Quantile(tail), Quantile(1.0 - tail)};
}

Interval BetaBernoulli::HighestDensityInterval(double level) const {
  SELFASSESS_CHECK(level > 0.0 && level < 1.0);
  // The interval [Q(t), Q(t + level)] for t in [0, 1 - level]; its width is minimized
  // by golden-section search (convex in t for a unimodal density). The two end
  // positions are also tried, which are the answer for monotone and U-shaped ones.
  auto width = [&](double t) { return Quantile(t + level) - Quantile(t); };
  double best_t = GoldenSectionMinimum(width, 0.0, 1.0 - level, 80, 1e-12);
  double best_width = width(best_t);
  for (double t : {0.0, 1.0 - level}) {
    if (double w = width(t); w < best_width) {
      best_width = w;
      best_t = t;
    }
  }
  return {Quantile(best_t), Quantile(best_t + level)};
}

std::string BetaBernoulli::ToString() const {
  const NumberStyle six{.significant_digits = 6, .exponent_for_tiny = true};
  return fmt::format("Beta({}, {})", FormatNumber(alpha_, six), FormatNumber(beta_, six));
}

Result<void> ValidateLevel(double level, const std::string& what) {
  if (!std::isfinite(level) || level <= 0.0 || level >= 1.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: level {} must lie strictly between 0 and 1", what, level));
  }
  return Ok();
}

Result<void> ValidateProbability(double p, const std::string& what) {
  if (!std::isfinite(p) || p < 0.0 || p > 1.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: probability {} must lie between 0 and 1", what, p));
  }
  return Ok();
}

}  // namespace selfassess
