// Internal to the censored duration fit: the log posterior L(mu, tau) of a cell's
// log-durations under a normal-inverse-gamma prior, with its censored runs (formulas in
// estimators/censored_duration_fit.h), evaluated with or without its derivatives, and
// the normal survival function it is built on. Split from censored_duration_fit.cc,
// which finds the posterior's mode, lays its grid and integrates over it.
#ifndef SELFASSESS_ESTIMATORS_CENSORED_LOG_POSTERIOR_H_
#define SELFASSESS_ESTIMATORS_CENSORED_LOG_POSTERIOR_H_

#include <span>
#include <vector>

#include "estimators/censored_duration_fit.h"

namespace selfassess::internal {

inline constexpr double kLogSqrtTwoPi = 0.91893853320467274178;
inline constexpr double kSqrtHalf = 0.70710678118654752440;
// Above this z the survival function comes from its asymptotic series (erfc would
// underflow near z = 38); the series' first omitted term, 945 / z^10, is below 2e-12.
inline constexpr double kAsymptoticZ = 30.0;


struct SurvivalTerms {
  double log_q;  // log Q(z)
  double mills;  // lambda(z) = phi(z) / Q(z)
};

// Equal censored values with their count. Time-outs all stop at the same limit, so a
// cell's censored runs often share a few values: each distinct one costs one survival
// evaluation instead of one per run (the fit evaluates L some 4,000 times).
struct CensoredValue {
  double log_duration;
  double count;
};

// The cell's data in the form L needs.
struct PosteriorData {
  NormalInverseGamma prior;
  double n = 0.0;
  double xbar = 0.0;
  double squares = 0.0;  // S
  std::vector<CensoredValue> censored;  // distinct values, ascending
};

struct Evaluation {
  double value = 0.0;
  double d_mu = 0.0, d_tau = 0.0;
  double d_mu_mu = 0.0, d_mu_tau = 0.0, d_tau_tau = 0.0;
};

// log Q(z) and the inverse Mills ratio of the standard normal, accurate far in the
// tail (the asymptotic series above kAsymptoticZ).
SurvivalTerms NormalSurvival(double z);

// The sufficient statistics of the uncensored runs and the censored ones, sorted and
// merged into distinct values with their counts.
PosteriorData MakeData(const NormalInverseGamma& prior,
                       const LogDurationStats& uncensored,
                       std::span<const double> censored);

// L(mu, tau) and its derivatives (formulas in estimators/censored_duration_fit.h; Hessian entries use
// lambda'(z) = lambda (lambda - z)).
Evaluation Evaluate(const PosteriorData& data, double mu, double tau);

// log Q(z) alone: NormalSurvival's log_q without the inverse Mills ratio's exp.
double LogSurvival(double z);

// Evaluate(data, mu, tau).value without the derivatives, for the grid's weights and
// the rows' ends, which need only L: the same terms, summed in the same order.
double EvaluateValue(const PosteriorData& data, double mu, double tau);

}  // namespace selfassess::internal

#endif  // SELFASSESS_ESTIMATORS_CENSORED_LOG_POSTERIOR_H_
