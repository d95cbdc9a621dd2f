#include "model/beta_bernoulli.h"

#include <algorithm>
#include <cmath>
#include <exception>

#include <boost/math/distributions/beta.hpp>
#include <boost/math/distributions/normal.hpp>
#include <fmt/format.h>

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

namespace {

// g = log f of Beta(a, b) up to its constant, (a - 1) log x + (b - 1) log(1 - x), for
// a, b > 1: it rises from -inf at 0 to its top at the mode and falls to -inf at 1.
// The points where it equals a level c are found in logarithmic coordinates (y = log x
// below the mode, z = log(1 - x) above it), where g is smooth and nearly linear even
// when the point is 1e-40 from an end, so that Newton's method converges in a few steps.
struct LogKernel {
  double a1;  // a - 1
  double b1;  // b - 1

  double operator()(double x) const { return a1 * std::log(x) + b1 * std::log1p(-x); }
  // dg/dx.
  double Slope(double x) const { return a1 / x - b1 / (1.0 - x); }
  double Mode() const { return a1 / (a1 + b1); }

  // The x on the rising side (below the mode) with g(x) = c. REQUIRES: c <= g(mode).
  double RisingPoint(double c) const {
    // g(e^y) = a1 y + b1 log(1 - e^y), increasing in y up to log(mode).
    auto h = [&](double y) { return a1 * y + b1 * std::log1p(-std::exp(y)) - c; };
    auto dh = [&](double y) { return a1 - b1 * std::exp(y) / -std::expm1(y); };
    return std::exp(SolveIncreasing(h, dh, std::log(Mode()), c / a1));
  }
  // The x on the falling side (above the mode) with g(x) = c. REQUIRES: c <= g(mode).
  double FallingPoint(double c) const {
    // g(1 - e^z) = a1 log(1 - e^z) + b1 z, increasing in z up to log(1 - mode).
    auto h = [&](double z) { return a1 * std::log1p(-std::exp(z)) + b1 * z - c; };
    auto dh = [&](double z) { return b1 - a1 * std::exp(z) / -std::expm1(z); };
    return -std::expm1(SolveIncreasing(h, dh, std::log1p(-Mode()), c / b1));
  }

 private:
  // The root of h, increasing on (-inf, top] with h(top) >= 0, by Newton's method kept
  // in a bracket [lo, top]; `guess` (below the root: h there is at most the linear
  // term) starts it, and the bracket's lower end is found by doubling steps from it.
  template <typename H, typename DH>
  static double SolveIncreasing(H h, DH dh, double top, double guess) {
    double hi = top;
    double lo = std::min(guess, top);
    for (double width = 1.0; h(lo) > 0.0 && width < 1e300; width *= 2.0) lo = top - width;
    double y = lo;
    for (int i = 0; i < 200; ++i) {
      const double value = h(y);
      if (value == 0.0) return y;
      if (value < 0.0) {
        lo = y;
      } else {
        hi = y;
      }
      double next = y - value / dh(y);
      if (!(std::isfinite(next) && next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - y) <= 1e-15 * std::max(1.0, std::abs(y)) || hi - lo <= 0.0) {
        return next;
      }
      y = next;
    }
    return y;
  }
};

}  // namespace

Interval BetaBernoulli::HighestDensityInterval(double level) const {
  SELFASSESS_CHECK(level > 0.0 && level < 1.0);
  // Normal limit: symmetric, so the equal-tailed interval is the shortest.
  if (InNormalLimit()) return CredibleInterval(level);
  // Monotone densities: the interval touches the end where the density is highest.
  // Beta(1, 1), flat, has no single shortest interval: the central one is given.
  const bool a_low = alpha_ <= 1.0;
  const bool b_low = beta_ <= 1.0;
  if (alpha_ == 1.0 && beta_ == 1.0) return CredibleInterval(level);
  if (a_low && b_low) {  // U-shaped: the shorter of the two end intervals
    const Interval left{0.0, Quantile(level)};
    const Interval right{Quantile(1.0 - level), 1.0};
    return left.width() <= right.width() ? left : right;
  }
  if (a_low) return {0.0, Quantile(level)};        // falling from 0
  if (b_low) return {Quantile(1.0 - level), 1.0};  // rising to 1
  // Unimodal: the interval [l(c), u(c)] between the two points where log f equals c,
  // with mass M(c) = F(u) - F(l) = level. M falls from 1 (c = -inf) to 0 (c at the
  // top), with dM/dc = f (1 / g'(u) - 1 / g'(l)) (f the density at both ends, g =
  // log f): Newton's method on c, kept in a bracket. Each step costs two incomplete
  // beta functions and one density, where minimizing the width over quantiles cost
  // some 160 inverse incomplete betas, and the answer meets both equations to
  // rounding instead of to the tolerance of a search.
  const LogKernel kernel{alpha_ - 1.0, beta_ - 1.0};
  const double top = kernel(kernel.Mode());
  // Start at the density level of the equal-tailed interval's ends (the lower one).
  double c = std::min(kernel(std::max(Quantile((1.0 - level) / 2.0), 1e-300)), top);
  double lo = -INFINITY;  // M(lo) >= level
  double hi = top;        // M(hi) = 0 <= level
  double l = 0.0;
  double u = 1.0;
  for (int i = 0; i < 100; ++i) {
    l = kernel.RisingPoint(c);
    u = kernel.FallingPoint(c);
    if (!(std::isfinite(l) && std::isfinite(u))) break;  // answered below
    const double excess = Cdf(u) - Cdf(l) - level;
    if (excess == 0.0) break;
    if (excess > 0.0) {
      lo = c;
    } else {
      hi = c;
    }
    const double slope = Pdf(l) * (1.0 / kernel.Slope(u) - 1.0 / kernel.Slope(l));
    double next = c - excess / slope;
    if (!(std::isfinite(next) && next > lo && next < hi)) {
      next = std::isfinite(lo) ? 0.5 * (lo + hi) : hi - 2.0 * (std::abs(hi - c) + 1.0);
    }
    if (std::abs(next - c) <= 1e-15 * std::max(1.0, std::abs(c))) break;
    c = next;
  }
  if (!(std::isfinite(l) && std::isfinite(u) && 0.0 <= l && l <= u && u <= 1.0)) {
    return CredibleInterval(level);
  }
  return {l, u};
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
