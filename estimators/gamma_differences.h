// Internal to the empirical-Bayes fits: log-gamma and digamma, and their differences
// lgamma(x + d) - lgamma(x) and psi(x + d) - psi(x) computed without the cancellation of
// two huge, nearly equal values (the beta-binomial likelihood and its gradient are sums
// of such differences). Boost.Math without exceptions: a bad value comes back as NaN or
// inf, for the caller to check.
#ifndef SELFASSESS_ESTIMATORS_GAMMA_DIFFERENCES_H_
#define SELFASSESS_ESTIMATORS_GAMMA_DIFFERENCES_H_

namespace selfassess::internal {

double LogGamma(double x);
double Digamma(double x);
double Trigamma(double x);

// lgamma(x + d) - lgamma(x) for x > 0, d >= 0; from x = 12 on by the Stirling series
// (truncation error below 2e-14).
double LogGammaRatio(double x, double d);

// psi(x + d) - psi(x) for x > 0, d >= 0; from x = 12 on by the asymptotic series
// (truncation error below 3e-15).
double DigammaDifference(double x, double d);

}  // namespace selfassess::internal

#endif  // SELFASSESS_ESTIMATORS_GAMMA_DIFFERENCES_H_
