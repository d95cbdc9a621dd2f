// The Beta-Bernoulli success model: p ~ Beta(alpha, beta), each attempt succeeds with
// probability p. Conjugate update: s successes and f failures give
// Beta(alpha + s, beta + f). Summaries (mean, variance, quantiles, intervals) are exact,
// through Boost.Math's beta distribution (kept out of this header), for any finite
// positive alpha and beta: with both above 1e9 through the normal limit (exact to well
// below printed precision there), and never an exception or a NaN from Boost.
#ifndef SELFASSESS_MODEL_BETA_BERNOULLI_H_
#define SELFASSESS_MODEL_BETA_BERNOULLI_H_

#include <string>

#include "model/error.h"

namespace selfassess {

// A closed interval [lower, upper].
struct Interval {
  double lower = 0.0;
  double upper = 0.0;
  double width() const { return upper - lower; }
  bool Contains(double x) const { return lower <= x && x <= upper; }
};

class BetaBernoulli {
 public:
  // Beta(1, 1): uniform, mean 0.5 (the paper's assumption for an unknown primitive).
  BetaBernoulli() = default;

  // Errors (kInvalidArgument) unless alpha > 0 and beta > 0, both finite.
  [[nodiscard]] static Result<BetaBernoulli> FromAlphaBeta(double alpha, double beta);
  // alpha = mean * strength, beta = (1 - mean) * strength. Errors unless
  // 0 < mean < 1 and strength > 0, finite.
  [[nodiscard]] static Result<BetaBernoulli> FromMeanStrength(double mean, double strength);
  // The Beta with this mean and variance (method of moments):
  //   strength = mean (1 - mean) / variance - 1.
  // A variance at or above mean (1 - mean) (no Beta has it) is clamped so that the
  // strength is at least `min_strength`; strength is capped at `max_strength`.
  // REQUIRES: 0 < mean < 1, variance >= 0.
  static BetaBernoulli MomentMatched(double mean, double variance, double min_strength = 1e-3,
                                     double max_strength = 1e12);

  double alpha() const { return alpha_; }
  double beta() const { return beta_; }
  // alpha + beta: the prior's weight in pseudo-observations.
  double strength() const { return alpha_ + beta_; }

  // Conjugate update with (possibly fractional) counts. REQUIRES: counts >= 0.
  void Update(double successes, double failures);
  BetaBernoulli Updated(double successes, double failures) const;

  // E[p] = alpha / (alpha + beta); also the predictive probability of the next success.
  double Mean() const;
  // Var[p] = alpha beta / ((alpha + beta)^2 (alpha + beta + 1)).
  double Variance() const;
  double Sd() const;
  // E[p^k] = prod_{j<k} (alpha + j) / (alpha + beta + j), for integer k >= 0.
  double RawMoment(int k) const;
  // The q-quantile of p. REQUIRES: 0 <= q <= 1.
  double Quantile(double q) const;
  double Cdf(double x) const;
  double Pdf(double x) const;
  // P(p > threshold). REQUIRES: 0 <= threshold <= 1.
  double ProbabilityAbove(double threshold) const;
  // Equal-tailed credible interval [Q((1-level)/2), Q((1+level)/2)].
  // REQUIRES: 0 < level < 1.
  Interval CredibleInterval(double level) const;
  // The shortest interval holding `level` of the mass (the HDI for a unimodal Beta; for
  // monotone or U-shaped densities the shortest such interval, which touches 0 or 1).
  // REQUIRES: 0 < level < 1.
  Interval HighestDensityInterval(double level) const;

  // "Beta(5.5, 0.5)".
  std::string ToString() const;

 private:
  BetaBernoulli(double alpha, double beta) : alpha_(alpha), beta_(beta) {}
  // True when both alpha and beta exceed 1e9: the summaries then use the normal limit
  // with the exact mean and sd (Boost's incomplete beta loses accuracy there).
  bool InNormalLimit() const;
  double NormalQuantile(double q) const;
  double NormalCdf(double x) const;
  double alpha_ = 1.0;
  double beta_ = 1.0;
};

// Checks 0 < level < 1 and finite; the error names `what` ("--level 1.5: ...").
[[nodiscard]] Result<void> ValidateLevel(double level, const std::string& what);
// Checks 0 <= p <= 1 and finite.
[[nodiscard]] Result<void> ValidateProbability(double p, const std::string& what);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_BETA_BERNOULLI_H_
