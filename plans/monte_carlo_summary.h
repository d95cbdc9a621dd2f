// Summaries of Monte Carlo samples for the plan engine (plan_monte_carlo.cc): moments
// combined block by block in block order, proportions, and quantiles with their SE.
#ifndef SELFASSESS_PLANS_MONTE_CARLO_SUMMARY_H_
#define SELFASSESS_PLANS_MONTE_CARLO_SUMMARY_H_

#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "plans/plan_monte_carlo.h"
#include "plans/random.h"  // SELFASSESS_HOT_INLINE

// Internal to plans/: included by plan_monte_carlo.cc and monte_carlo_summary.cc
// only. The standard errors are those written down at SimulatePlan.
namespace selfassess::internal {

// Sums of x - shift and its powers 2..4 (shift: the block's first value, for accuracy).
struct ShiftedSums {
  double shift = 0.0;
  double s1 = 0.0, s2 = 0.0, s3 = 0.0, s4 = 0.0;
  SELFASSESS_HOT_INLINE void Add(double x) {
    const double d = x - shift;
    const double d2 = d * d;
    s1 += d;
    s2 += d2;
    s3 += d2 * d;
    s4 += d2 * d2;
  }
};

// Count, mean and central moments M2..M4 (sums of powers of deviations), combined
// pairwise in block order (Chan, Golub & LeVeque 1979; Pebay 2008 for M3, M4).
struct Moments {
  double n = 0.0, mean = 0.0, m2 = 0.0, m3 = 0.0, m4 = 0.0;

  // Merges a block of `nb` values summed into `sums` (nothing when nb = 0).
  void Add(double nb, const ShiftedSums& sums);
  // The mean and s / sqrt(n).
  MonteCarloFigure Mean() const;
  // The sample variance and its SE sqrt((m4 - m2^2) / n) with the moments over n.
  MonteCarloFigure Variance() const;
};

// hits / n and its binomial SE sqrt(p (1 - p) / n). REQUIRES: n >= 1.
MonteCarloFigure Proportion(uint64_t hits, std::size_t n);

// The q-quantile of `durations` for each q of `levels`, in that order: linear
// interpolation at rank h = (n - 1) q, SE (x_(j+k) - x_(j-k)) / 2 with j = round(h),
// k = ceil(sqrt(n q (1 - q))), clamped to the sample. `durations` is reordered by the
// selection. REQUIRES: durations not empty; each q in (0, 1).
std::vector<std::pair<double, MonteCarloFigure>> Quantiles(
    std::span<double> durations, const std::vector<double>& levels);

}  // namespace selfassess::internal

#endif  // SELFASSESS_PLANS_MONTE_CARLO_SUMMARY_H_
