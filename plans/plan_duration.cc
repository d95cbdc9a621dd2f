#include "plans/plan_duration.h"

#include <fmt/format.h>

#include <algorithm>
#include <string>

#include "model/number_format.h"

namespace selfassess {

MonteCarloOptions WithMedian(MonteCarloOptions options) {
  if (std::none_of(options.quantiles.begin(), options.quantiles.end(),
                   [](double q) { return q == 0.5; })) {
    options.quantiles.push_back(0.5);
  }
  return options;
}

DurationEstimate DurationGivenSuccess(const MonteCarloResult& simulated,
                                      const MonteCarloOptions& asked) {
  DurationEstimate duration;
  const auto requested = [&](double q) {
    return std::find(asked.quantiles.begin(), asked.quantiles.end(), q) !=
           asked.quantiles.end();
  };
  duration.mean_s = simulated.success_duration_mean_s.value;
  for (const auto& [q, figure] : simulated.success_duration_quantiles_s) {
    if (q == 0.5) duration.median_s = figure.value;
    if (requested(q)) duration.quantiles.emplace_back(q, figure.value);
  }
  const double successes =
      simulated.success.value * static_cast<double>(simulated.samples);
  if (simulated.within_deadline) {
    duration.within_s = asked.deadline_s;
    // P(done within T | success), as for an action's own model.
    duration.probability_within =
        successes > 0.0 && simulated.success_within_deadline
            ? std::min(simulated.success_within_deadline->value / simulated.success.value,
                       1.0)
            : 0.0;
  }
  duration.n = 0.0;
  duration.source = EstimateSource::kComposed;
  duration.prior = "none of its own: the simulated plan";
  std::string all_runs;
  for (const auto& [q, figure] : simulated.duration_quantiles_s) {
    if (q == 0.5) all_runs = fmt::format("median {} s", WrittenNumber(figure.value));
  }
  if (simulated.within_deadline) {
    all_runs += fmt::format("{}P(done within {} s) {}", all_runs.empty() ? "" : ", ",
                            WrittenNumber(*asked.deadline_s),
                            WrittenNumber(simulated.within_deadline->value));
  }
  if (simulated.success_within_deadline) {
    all_runs += fmt::format(", P(succeeded and done within {} s) {}",
                            WrittenNumber(*asked.deadline_s),
                            WrittenNumber(simulated.success_within_deadline->value));
  }
  if (successes > 0.0) {
    duration.note = fmt::format(
        "Monte Carlo over the plan: the time given success ({} of {} samples succeeded; "
        "the mean's standard error {} s); all runs, a failure ending the plan early: {}",
        WrittenNumber(successes), simulated.samples,
        WrittenNumber(simulated.success_duration_mean_s.standard_error), all_runs);
  } else {
    duration.note = fmt::format(
        "Monte Carlo over the plan: no sample succeeded, so no time given success; all "
        "runs, a failure ending the plan early: {}",
        all_runs);
  }
  return duration;
}

}  // namespace selfassess
