// Golden-section search for the minimum of a unimodal function on an interval, used by
// the logit-normal highest-density interval (estimators/logistic_context.cc).
// Header-only: a template over the function.
#ifndef SELFASSESS_MODEL_GOLDEN_SECTION_H_
#define SELFASSESS_MODEL_GOLDEN_SECTION_H_

#include <cmath>

namespace selfassess {

// The argument in [lo, hi] where `f` is least, assuming f unimodal there: `iterations`
// shrinking steps by the golden ratio (each keeps 0.618 of the bracket), stopping early
// once the bracket is narrower than `tolerance`. Returns the bracket's midpoint.
template <typename F>
double GoldenSectionMinimum(F&& f, double lo, double hi, int iterations, double tolerance) {
  const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
  double x1 = hi - ratio * (hi - lo);
  double x2 = lo + ratio * (hi - lo);
  double f1 = f(x1);
  double f2 = f(x2);
  for (int i = 0; i < iterations && hi - lo > tolerance; ++i) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - ratio * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + ratio * (hi - lo);
      f2 = f(x2);
    }
  }
  return 0.5 * (lo + hi);
}

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_GOLDEN_SECTION_H_
