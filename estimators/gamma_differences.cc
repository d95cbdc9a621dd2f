#include "estimators/gamma_differences.h"

#include <boost/math/policies/policy.hpp>
#include <boost/math/special_functions/digamma.hpp>
#include <boost/math/special_functions/gamma.hpp>
#include <boost/math/special_functions/trigamma.hpp>
#include <cmath>

namespace selfassess::internal {
namespace {

// Boost.Math without exceptions (a bad value comes back as NaN/inf and is checked here)
// and without the silent promotion of double to long double, which costs 3x in the
// inner loop and buys nothing at the accuracy this fit needs.
using NoThrowPolicy = boost::math::policies::policy<
    boost::math::policies::promote_double<false>,
    boost::math::policies::domain_error<boost::math::policies::ignore_error>,
    boost::math::policies::pole_error<boost::math::policies::ignore_error>,
    boost::math::policies::overflow_error<boost::math::policies::ignore_error>,
    boost::math::policies::evaluation_error<boost::math::policies::ignore_error>>;

// From this argument on, the differences below use the Stirling series; its truncation
// error at x = 12 is below 2e-14 (lgamma, first omitted term 691/(360360 x^11)) and
// 3e-15 (digamma, 691/(32760 x^12)).
constexpr double kAsymptoticFrom = 12.0;

// The Stirling correction lgamma(z) - [(z - 1/2) log z - z + log(2π)/2].
double StirlingCorrection(double z) {
  const double r = 1.0 / z;
  const double r2 = r * r;
  return r * (1.0 / 12.0 - r2 * (1.0 / 360.0 - r2 * (1.0 / 1260.0 -
                                                     r2 * (1.0 / 1680.0 - r2 / 1188.0))));
}

// The asymptotic tail of digamma: ψ(z) - [log z - 1/(2z)].
double DigammaTail(double z) {
  const double r2 = 1.0 / (z * z);
  return -r2 * (1.0 / 12.0 - r2 * (1.0 / 120.0 -
                                   r2 * (1.0 / 252.0 - r2 * (1.0 / 240.0 - r2 / 132.0))));
}

}  // namespace

double LogGamma(double x) { return boost::math::lgamma(x, NoThrowPolicy()); }
double Digamma(double x) { return boost::math::digamma(x, NoThrowPolicy()); }
double Trigamma(double x) { return boost::math::trigamma(x, NoThrowPolicy()); }

// lgamma(x + d) - lgamma(x) for x > 0, d >= 0. For large x the two lgammas are huge and
// nearly equal; the Stirling form
//   (x - 1/2) log1p(d/x) + d (log(x+d) - 1) + S(x+d) - S(x)
// has no such cancellation.
double LogGammaRatio(double x, double d) {
  if (d == 0.0) return 0.0;
  if (x >= kAsymptoticFrom) {
    const double y = x + d;
    return (x - 0.5) * std::log1p(d / x) + d * (std::log(y) - 1.0) +
           StirlingCorrection(y) - StirlingCorrection(x);
  }
  return LogGamma(x + d) - LogGamma(x);
}

// ψ(x + d) - ψ(x) for x > 0, d >= 0; for large x
//   log1p(d/x) + d / (2x(x+d)) + T(x+d) - T(x).
double DigammaDifference(double x, double d) {
  if (d == 0.0) return 0.0;
  if (x >= kAsymptoticFrom) {
    const double y = x + d;
    return std::log1p(d / x) + d / (2.0 * x * y) + DigammaTail(y) - DigammaTail(x);
  }
  return Digamma(x + d) - Digamma(x);
}

}  // namespace selfassess::internal
