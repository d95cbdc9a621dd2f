// The summary of a duration distribution that callers see: mean, median, quantiles
// and P(done within t) of the NEXT run's duration, with the observations and prior
// behind it. Built from one cell's statistics by the closed form or the censored fit.
#ifndef SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_H_
#define SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_H_

#include <array>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "estimators/censored_duration_fit.h"
#include "estimators/success_estimate.h"
#include "model/context.h"
#include "model/duration_model.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// The quantile levels reported by default (query --json: "0.1", "0.5", "0.9").
inline constexpr std::array<double, 3> kDefaultDurationQuantiles = {0.1, 0.5, 0.9};

struct DurationEstimate {
  std::string action;     // set by the caller: the action as asked, "raise(arms)"
  Context context;        // set by the caller
  double mean_s = 0.0;    // see LogNormalDurationModel::MeanS for what "mean" means
  double median_s = 0.0;  // predictive median
  // (q, seconds) for each requested level, in the order requested.
  std::vector<std::pair<double, double>> quantiles;
  std::optional<double> within_s;            // when asked: t
  std::optional<double> probability_within;  // P(next duration <= t)
  double n = 0.0;                            // uncensored observations behind it
  // Right-censored observations (time-outs, cancellations) included.
  double censored = 0.0;
  // Which back-off level answered. EstimateDuration sets kContext when there is any
  // observation, else kPrior (library prior) or kDefault (weak default); the caller
  // walking the back-off chain overwrites it with the level it used.
  EstimateSource source = EstimateSource::kDefault;
  bool censored_fit = false;  // true when the censored likelihood was fitted
  bool fit_failed = false;    // true when the censored fit failed and the closed form
                              // without the censored runs answered instead (see note)
  // The prior's description: "library duration_prior median 1.27 s, spread 0.3".
  std::string prior;
  // Anything the user should know: "censored likelihood fitted: 3 censored runs ...",
  // or why the fit failed and that the closed form without the censored runs answered.
  std::string note;
  // Set when a pre- or operating condition of the action does not hold now: it cannot
  // succeed, so there is no duration (quantiles empty).
  std::optional<std::string> unmet_condition;
  // The Normal–Inverse-Gamma over (mu, sigma^2) of log duration behind the estimate,
  // for Monte Carlo over plans: the posterior in closed form; for a censored fit, the
  // NIG matching its posterior mean of mu, E[sigma^2] and Var[mu] (shape a = 2 + n/2
  // with n the runs behind it); for a composed estimate, a near-point NIG at its
  // Fenton–Wilkinson log-normal.
  NormalInverseGamma parameters;
};

// The estimate of a cell's next duration under `prior` (the prior itself, not a model
// already updated with this cell): the conjugate closed form of
// LogNormalDurationModel when nothing is censored, otherwise the censored fit of
// estimators/censored_duration_fit.h. When that fit fails, the closed form without
// the censored runs answers, with fit_failed set and a note saying so; a caller that
// prefers the parent level of the back-off chain can check fit_failed. Never NaN.
// `quantile_levels` may be empty (no quantiles); pass kDefaultDurationQuantiles for the
// defaults. Errors (kInvalidArgument): a quantile level not strictly between 0 and 1,
// a NaN or negative within_s, non-finite statistics or censored values, invalid
// fit_options; each names the value. Thread-safe (pure function).
[[nodiscard]] Result<DurationEstimate> EstimateDuration(
    const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
    std::span<const double> censored_log_durations,
    std::span<const double> quantile_levels, std::optional<double> within_s,
    const CensoredFitOptions& fit_options = {});

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_H_
