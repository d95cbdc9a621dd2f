// The duration of a simulated plan as callers see it: "how long will it take" is
// answered by the runs that succeed (a run that fails ends early, so the time over all
// runs would reward plans that fail fast), with the all-runs figures named in the note.
#ifndef SELFASSESS_PLANS_PLAN_DURATION_H_
#define SELFASSESS_PLANS_PLAN_DURATION_H_

#include "estimators/duration_estimate.h"
#include "plans/plan_monte_carlo.h"

namespace selfassess {

// `options` with the quantile 0.5 added when it is not among options.quantiles (the
// median of a plan's duration must be the median, whatever quantiles are asked).
MonteCarloOptions WithMedian(MonteCarloOptions options);

// The duration of a simulated plan: mean, median and the quantiles of `asked` over the
// samples that succeeded, P(done within the deadline | success), source kComposed, and
// a note that gives the all-runs figures (the median over all runs, P(done within T),
// P(succeeded and done within T)). No quantiles and median 0 when no sample succeeded.
// REQUIRES: `simulated` ran with WithMedian(asked).
DurationEstimate DurationGivenSuccess(const MonteCarloResult& simulated,
                                      const MonteCarloOptions& asked);

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_DURATION_H_
