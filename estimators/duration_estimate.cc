#include "estimators/duration_estimate.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace selfassess {
namespace {

// Fills the summaries from either posterior (both expose the same predictive API).
template <typename Posterior>
void SummarizePredictive(const Posterior& posterior,
                         std::span<const double> quantile_levels,
                         std::optional<double> within_s, DurationEstimate& estimate) {
  estimate.mean_s = posterior.MeanS();
  estimate.quantiles.clear();
  for (double q : quantile_levels) {
    estimate.quantiles.emplace_back(q, posterior.PredictiveQuantileS(q));
  }
  // The censored median is the 0.5 quantile, a search over the whole grid: reused when
  // it was asked for (the default levels include it).
  const auto asked = std::find_if(estimate.quantiles.begin(), estimate.quantiles.end(),
                                  [](const auto& quantile) { return quantile.first == 0.5; });
  if (std::is_same_v<Posterior, CensoredDurationPosterior> &&
      asked != estimate.quantiles.end()) {
    estimate.median_s = asked->second;
  } else {
    estimate.median_s = posterior.PredictiveMedianS();
  }
  estimate.within_s = within_s;
  estimate.probability_within.reset();
  if (within_s) estimate.probability_within = posterior.ProbabilityWithinS(*within_s);
}

bool HasNaN(const DurationEstimate& estimate) {
  if (std::isnan(estimate.mean_s) || std::isnan(estimate.median_s)) return true;
  for (const auto& [q, seconds] : estimate.quantiles) {
    if (std::isnan(seconds)) return true;
  }
  return estimate.probability_within && std::isnan(*estimate.probability_within);
}

// Errors (kInvalidArgument) for EstimateDuration's arguments, each naming the value.
Result<void> ValidateArguments(const LogDurationStats& uncensored,
                               std::span<const double> censored_log_durations,
                               std::span<const double> quantile_levels,
                               std::optional<double> within_s,
                               const CensoredFitOptions& fit_options) {
  for (double q : quantile_levels) {
    if (!(q > 0.0 && q < 1.0)) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("duration quantile level {}: must lie strictly between 0 "
                      "and 1",
                      q));
    }
  }
  if (within_s && (std::isnan(*within_s) || *within_s < 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("duration within_s {}: must be a non-negative number of "
                                 "seconds",
                                 *within_s));
  }
  if (!std::isfinite(uncensored.count) || uncensored.count < 0.0 ||
      !std::isfinite(uncensored.sum) || !std::isfinite(uncensored.sum_squares)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("log-duration statistics (count {}, sum {}, sum of squares "
                    "{}): must be finite with a non-negative count",
                    uncensored.count, uncensored.sum, uncensored.sum_squares));
  }
  for (double c : censored_log_durations) {
    if (!std::isfinite(c)) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("censored log duration {}: must be finite", c));
    }
  }
  return fit_options.Validate();
}

// Fills `estimate` from the censored fit and returns true; false when the fit fails or
// gives a NaN summary, with the reason in estimate.note (the summaries may then be
// partly filled: the caller overwrites them). REQUIRES: censored runs.
bool FromCensoredFit(const LogNormalDurationModel& prior,
                     const LogDurationStats& uncensored,
                     std::span<const double> censored_log_durations,
                     std::span<const double> quantile_levels,
                     std::optional<double> within_s,
                     const CensoredFitOptions& fit_options, DurationEstimate& estimate) {
  auto fit = CensoredDurationPosterior::Fit(prior, uncensored, censored_log_durations,
                                            fit_options);
  if (!fit) {
    estimate.note = fit.error().message;
    return false;
  }
  SummarizePredictive(*fit, quantile_levels, within_s, estimate);
  estimate.censored_fit = true;
  const double runs =
      uncensored.count + static_cast<double>(censored_log_durations.size());
  const double shape = 2.0 + runs / 2.0;
  const double sigma_squared = std::max(fit->PosteriorMeanSigmaSquared(), 1e-12);
  estimate.parameters = NormalInverseGamma{
      fit->PosteriorMeanMu(), sigma_squared / std::max(fit->PosteriorVarianceMu(), 1e-12),
      shape, sigma_squared * (shape - 1.0)};
  const std::size_t count = censored_log_durations.size();
  estimate.note = fmt::format(
      "censored likelihood fitted: {} censored run{} (time-outs, cancellations) "
      "taken as "
      "lower bounds",
      count, count == 1 ? "" : "s");
  if (uncensored.count <= 0.0) {
    estimate.note +=
        "; every run was censored, so the estimate leans on the prior's spread";
  }
  if (!HasNaN(estimate)) return true;
  estimate.note = "censored fit gave a NaN summary";
  return false;
}

}  // namespace

Result<DurationEstimate> EstimateDuration(const LogNormalDurationModel& prior,
                                          const LogDurationStats& uncensored,
                                          std::span<const double> censored_log_durations,
                                          std::span<const double> quantile_levels,
                                          std::optional<double> within_s,
                                          const CensoredFitOptions& fit_options) {
  if (auto valid = ValidateArguments(uncensored, censored_log_durations, quantile_levels,
                                     within_s, fit_options);
      !valid) {
    return std::unexpected(valid.error());
  }

  DurationEstimate estimate;
  estimate.n = uncensored.count;
  estimate.censored = static_cast<double>(censored_log_durations.size());
  estimate.prior = prior.description();
  if (estimate.n + estimate.censored > 0.0) {
    estimate.source = EstimateSource::kContext;
  } else {
    estimate.source =
        prior.is_weak_default() ? EstimateSource::kDefault : EstimateSource::kPrior;
  }

  if (!censored_log_durations.empty()) {
    if (FromCensoredFit(prior, uncensored, censored_log_durations, quantile_levels,
                        within_s, fit_options, estimate)) {
      return estimate;
    }
    // Fallback: the closed form without the censored runs, which is biased towards
    // shorter durations (the censored runs are the slow ones); the note says so.
    estimate.censored_fit = false;
    estimate.fit_failed = true;
    estimate.note = fmt::format(
        "{}; closed form without the {} censored run{} (biased short)", estimate.note,
        censored_log_durations.size(), censored_log_durations.size() == 1 ? "" : "s");
  }
  const LogNormalDurationModel posterior = prior.Updated(uncensored);
  SummarizePredictive(posterior, quantile_levels, within_s, estimate);
  estimate.parameters = posterior.parameters();
  if (HasNaN(estimate)) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("duration estimate under {} is NaN", prior.description()));
  }
  return estimate;
}

}  // namespace selfassess
