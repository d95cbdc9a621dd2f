#include "model/beta_bernoulli.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/normal.hpp>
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

// Above this many pseudo-observations on both sides Boost's incomplete beta and its
// inverse lose accuracy (P(p > 0.5) of Beta(5e14, 5e14) comes out 0.4875, of Beta(5e17,
// 5e17) -124.4) or give up (Beta(1e11, 1e12) throws); the normal limit is exact to
// well below printed precision there: the skewness is below 2 / sqrt(1e9) = 6e-5 and the
// sd below 1.6e-5, so a quantile moves by less than 1e-9.
constexpr double kNormalLimitAbove = 1e9;

// Runs a Boost evaluation; its result when it is finite and within [low, high], else
// `fallback()` (the normal limit). Boost throws on parameters it cannot handle (a
// numeric overflow of beta(a, b) for a ~ 1e-320, a series that does not converge); no
// exception leaves this file and no NaN is returned.
template <typename Evaluate, typename Fallback>
double Guarded(Evaluate evaluate, Fallback fallback, double low, double high) {
  try {
    const double value = evaluate();
    if (std::isfinite(value) && value >= low && value <= high) return value;
  } catch (const std::exception&) {
  }
  return fallback();
}

const boost::math::normal_distribution<double, DoublePolicy> kStandardNormal;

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
  // As mean (1 - mean) / (s + 1), which neither overflows nor underflows for any
  // finite positive alpha and beta (alpha beta / (s^2 (s + 1)) does from s ~ 1e102).
  const double s = alpha_ + beta_;
  return (alpha_ / s) * (beta_ / s) / (s + 1.0);
}

double BetaBernoulli::Sd() const { return std::sqrt(Variance()); }

double BetaBernoulli::RawMoment(int k) const {
  SELFASSESS_CHECK(k >= 0);
  double moment = 1.0;
  for (int j = 0; j < k; ++j) moment *= (alpha_ + j) / (alpha_ + beta_ + j);
  return moment;
}

bool BetaBernoulli::InNormalLimit() const {
  return std::min(alpha_, beta_) > kNormalLimitAbove;
}

double BetaBernoulli::NormalQuantile(double q) const {
  if (q <= 0.0) return 0.0;
  if (q >= 1.0) return 1.0;
  return std::clamp(Mean() + Sd() * boost::math::quantile(kStandardNormal, q), 0.0, 1.0);
}

double BetaBernoulli::NormalCdf(double x) const {
  const double sd = Sd();
  if (!(sd > 0.0)) return x >= Mean() ? 1.0 : 0.0;
  return boost::math::cdf(kStandardNormal, std::clamp((x - Mean()) / sd, -40.0, 40.0));
}

double BetaBernoulli::Quantile(double q) const {
  SELFASSESS_CHECK(q >= 0.0 && q <= 1.0);
  auto fallback = [&] { return NormalQuantile(q); };
  if (InNormalLimit()) return fallback();
  return Guarded([&] { return boost::math::quantile(Distribution(alpha_, beta_), q); },
                 fallback, 0.0, 1.0);
}

double BetaBernoulli::Cdf(double x) const {
  x = std::clamp(x, 0.0, 1.0);
  auto fallback = [&] { return NormalCdf(x); };
  if (InNormalLimit()) return fallback();
  return Guarded([&] { return boost::math::cdf(Distribution(alpha_, beta_), x); }, fallback,
                 0.0, 1.0);
}

double BetaBernoulli::Pdf(double x) const {
  if (x < 0.0 || x > 1.0) return 0.0;
  if ((x == 0.0 && alpha_ < 1.0) || (x == 1.0 && beta_ < 1.0)) return INFINITY;
  auto fallback = [&] {
    const double sd = Sd();
    if (!(sd > 0.0)) return x == Mean() ? INFINITY : 0.0;
    return boost::math::pdf(kStandardNormal, (x - Mean()) / sd) / sd;
  };
  if (InNormalLimit()) return fallback();
  return Guarded([&] { return boost::math::pdf(Distribution(alpha_, beta_), x); }, fallback,
                 0.0, INFINITY);
}

double BetaBernoulli::ProbabilityAbove(double threshold) const {
  SELFASSESS_CHECK(threshold >= 0.0 && threshold <= 1.0);
  auto fallback = [&] { return 1.0 - NormalCdf(threshold); };
  if (InNormalLimit()) return fallback();
  return Guarded(
      [&] {
        return boost::math::cdf(boost::math::complement(Distribution(alpha_, beta_), threshold));
      },
      fallback, 0.0, 1.0);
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
