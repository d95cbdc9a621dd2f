#include "estimators/duration_estimator.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/tools/minima.hpp>
#include <fmt/format.h>

namespace selfassess {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The standard normal quantiles of the 0.1 and 0.9 levels, used to read a log-normal's
// sd of log duration off an estimate's quantiles.
constexpr double kZ90 = 1.2815515655446004;
const std::vector<double> kComposeQuantiles = {0.1, 0.5, 0.9};

std::string Num(double value) { return fmt::format("{:.4g}", value); }

bool HasRuns(const LogDurationStats& uncensored, const std::vector<double>& censored) {
  return uncensored.count > 0.0 || !censored.empty();
}

double StandardNormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

// The log-normal (m, s) behind an estimate: m from the median, s from the 10-90% range.
std::pair<double, double> LogNormalOf(const DurationEstimate& estimate) {
  double low = 0.0;
  double high = 0.0;
  for (const auto& [q, seconds] : estimate.quantiles) {
    if (std::fabs(q - 0.1) < 1e-12) low = seconds;
    if (std::fabs(q - 0.9) < 1e-12) high = seconds;
  }
  double m = std::log(std::max(estimate.median_s, 1e-9));
  double s = (low > 0.0 && high > low) ? (std::log(high) - std::log(low)) / (2.0 * kZ90) : 0.0;
  return {m, s};
}

}  // namespace

Result<void> DurationOptions::Validate() const {
  for (double q : quantiles) {
    if (!std::isfinite(q) || q <= 0.0 || q >= 1.0) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("duration quantile {} must lie strictly between 0 and 1", q));
    }
  }
  if (within_s && (!std::isfinite(*within_s) || *within_s < 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("within {} s: must be finite and not negative", *within_s));
  }
  if (max_depth < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("max_depth {} must be at least 1", max_depth));
  }
  return Ok();
}

std::optional<double> FitBetweenCellSd(const std::vector<CellMean>& cells, double parent_mean,
                                       double within_variance) {
  std::size_t used = 0;
  for (const CellMean& cell : cells) used += cell.count >= 1.0 ? 1 : 0;
  if (used < 2) return std::nullopt;
  // Negative log marginal likelihood of the cell means as a function of log tau.
  auto negative_log_likelihood = [&](double log_tau) {
    double tau_squared = std::exp(2.0 * log_tau);
    double total = 0.0;
    for (const CellMean& cell : cells) {
      if (cell.count < 1.0) continue;
      double variance = tau_squared + within_variance / cell.count;
      double residual = cell.mean - parent_mean;
      total += 0.5 * (std::log(2.0 * kPi * variance) + residual * residual / variance);
    }
    return total;
  };
  auto [log_tau, value] = boost::math::tools::brent_find_minima(
      negative_log_likelihood, std::log(1e-4), std::log(10.0), 40);
  (void)value;
  return std::exp(log_tau);
}

DurationEstimator::DurationEstimator(const ActionLibrary& library, const PerformanceModel& model,
                                     DurationOptions options)
    : library_(library), model_(model), options_(std::move(options)) {}

Result<LogNormalDurationModel> DurationEstimator::PriorOf(const Signature& signature) const {
  auto match = library_.Find(signature.term());
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("unknown action '{}'", signature.key()));
  }
  const ActionScript& script = *match->script;
  if (script.duration_prior) {
    auto prior = LogNormalDurationModel::FromPrior(*script.duration_prior);
    if (!prior) return std::unexpected(prior.error().WithContext(script.location.ToString()));
    return prior;
  }
  if (!script.primitive && !options_.failures) {
    // A script's prior is its composed duration, weighted like one run.
    std::vector<std::string> stack;
    auto composed = Compose(*match, Context(), 0, stack);
    if (composed) {
      auto [m, s] = LogNormalOf(*composed);
      NormalInverseGamma parameters{m, 1.0, 2.0, std::max(s * s, 1e-4)};
      auto prior = LogNormalDurationModel::FromParameters(parameters);
      if (prior) return prior;
    }
  }
  return LogNormalDurationModel::WeakDefault();
}

Result<std::optional<DurationEstimate>> DurationEstimator::OwnEstimate(
    const Signature& signature, const Context& context) const {
  auto prior = PriorOf(signature);
  if (!prior) return std::unexpected(prior.error());
  const bool failures = options_.failures;
  static const std::vector<double> kNoCensored;
  auto uncensored_of = [&](const CellStats& cell) -> const LogDurationStats& {
    return failures ? cell.failure_log_durations : cell.success_log_durations;
  };
  auto censored_of = [&](const CellStats& cell) -> const std::vector<double>& {
    return failures ? kNoCensored : cell.censored_log_durations;
  };
  auto estimate_from = [&](const LogNormalDurationModel& model, const CellStats& cell,
                           EstimateSource source) -> Result<DurationEstimate> {
    auto estimate = EstimateDuration(model, uncensored_of(cell), censored_of(cell),
                                     options_.quantiles, options_.within_s);
    if (!estimate) return estimate;
    estimate->source = source;
    return estimate;
  };

  const SignatureCells* cells = model_.Find(signature);
  if (cells == nullptr || !HasRuns(uncensored_of(cells->total), censored_of(cells->total))) {
    // Level 3: the runs of the whole action.
    const CellStats* action = model_.FindAction(signature.action());
    if (signature.arity() > 0 && action != nullptr &&
        HasRuns(uncensored_of(*action), censored_of(*action))) {
      auto estimate = estimate_from(*prior, *action, EstimateSource::kAction);
      if (!estimate) return std::unexpected(estimate.error());
      estimate->note = fmt::format("no runs of {} itself: the runs of every {} signature",
                                   signature.key(), signature.action());
      return std::optional<DurationEstimate>(std::move(*estimate));
    }
    return std::optional<DurationEstimate>();
  }
  auto signature_level = estimate_from(*prior, cells->total, EstimateSource::kSignature);
  if (!signature_level) return std::unexpected(signature_level.error());
  if (context.empty()) return std::optional<DurationEstimate>(std::move(*signature_level));

  auto fall_back = [&](std::string why) {
    signature_level->note =
        signature_level->note.empty() ? why : signature_level->note + "; " + why;
    return std::optional<DurationEstimate>(std::move(*signature_level));
  };
  // The cell asked for and its siblings: one feature's values, or every exact context.
  const CellStats* cell = nullptr;
  std::vector<const CellStats*> siblings;
  std::string what;
  if (context.size() == 1) {
    const Feature& feature = context.features().front();
    auto it = cells->by_feature.find(feature);
    if (it != cells->by_feature.end()) cell = &it->second;
    for (const auto& [other, stats] : cells->by_feature) {
      if (other.name == feature.name) siblings.push_back(&stats);
    }
    what = fmt::format("{} values", feature.name);
  } else {
    auto it = cells->by_context.find(context);
    if (it != cells->by_context.end()) cell = &it->second;
    for (const auto& [other, stats] : cells->by_context) siblings.push_back(&stats);
    what = "contexts";
  }
  if (cell == nullptr || !HasRuns(uncensored_of(*cell), censored_of(*cell))) {
    return fall_back(fmt::format("no runs in {}: answered without context", context.ToString()));
  }
  LogNormalDurationModel parent = prior->Updated(uncensored_of(cells->total));
  const double parent_mean = parent.PosteriorMeanMu();
  const double within_variance = parent.PosteriorMeanSigmaSquared();
  std::vector<CellMean> means;
  for (const CellStats* sibling : siblings) {
    const LogDurationStats& stats = uncensored_of(*sibling);
    if (stats.count >= 1.0) means.push_back({stats.sum / stats.count, stats.count});
  }
  auto tau = FitBetweenCellSd(means, parent_mean, within_variance);
  if (!tau) {
    return fall_back(fmt::format("fewer than two {} with runs, so the context cell equals the "
                                 "signature level",
                                 what));
  }
  const double kappa = std::clamp(within_variance / (*tau * *tau), 1e-3, 1e4);
  auto cell_prior = LogNormalDurationModel::FromParameters(
      NormalInverseGamma{parent_mean, kappa, 2.0, std::max(within_variance, 1e-6)});
  if (!cell_prior) return fall_back("the pooled prior is degenerate");
  auto estimate = estimate_from(*cell_prior, *cell, EstimateSource::kContext);
  if (!estimate || estimate->fit_failed) {
    return fall_back("the context cell's censored fit failed: answered by the signature level");
  }
  estimate->prior = fmt::format("centred on the signature level (median {} s), weight {} runs "
                                "fitted by empirical Bayes over {} {}",
                                Num(std::exp(parent_mean)), Num(kappa), means.size(), what);
  return std::optional<DurationEstimate>(std::move(*estimate));
}

Result<DurationEstimate> DurationEstimator::Compose(const ScriptMatch& match,
                                                    const Context& context, int depth,
                                                    std::vector<std::string>& stack) const {
  const std::string name = fmt::format("{}/{}", match.script->name, match.script->arity());
  if (std::find(stack.begin(), stack.end(), name) != stack.end() ||
      depth >= options_.max_depth) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("steps of '{}' nest deeper than {} scripts or include "
                                 "themselves",
                                 match.script->name, options_.max_depth));
  }
  stack.push_back(name);
  double mean = 0.0;
  double variance = 0.0;
  double n = 0.0;
  for (const Step& step : match.script->steps) {
    if (step.kind != Step::Kind::kAction) {
      stack.pop_back();
      return MakeError(ErrorCode::kUnsupported,
                       fmt::format("{}: the '{}' step of '{}' needs the plan estimator",
                                   step.location.ToString(), ToString(step.kind),
                                   match.script->name));
    }
    DurationEstimator inner(library_, model_, DurationOptions{kComposeQuantiles, std::nullopt,
                                                              options_.failures,
                                                              options_.max_depth});
    auto part = inner.EstimateWithDepth(Substitute(step.action, match.bindings), context,
                                        depth + 1, stack);
    if (!part) {
      stack.pop_back();
      return std::unexpected(part.error());
    }
    auto [m, s] = LogNormalOf(*part);
    double step_mean = std::exp(m + s * s / 2.0);
    mean += step_mean;
    variance += std::expm1(s * s) * step_mean * step_mean;
    n += part->n;
  }
  stack.pop_back();
  // Fenton–Wilkinson: the log-normal with the sum's mean and variance.
  DurationEstimate estimate;
  mean = std::max(mean, 1e-9);
  const double s_squared = std::log1p(variance / (mean * mean));
  const double m = std::log(mean) - s_squared / 2.0;
  const double s = std::sqrt(s_squared);
  const boost::math::normal_distribution<double> standard_normal(0.0, 1.0);
  auto quantile = [&](double q) {
    return std::exp(m + s * boost::math::quantile(standard_normal, q));
  };
  estimate.mean_s = mean;
  estimate.median_s = std::exp(m);
  for (double q : options_.quantiles) estimate.quantiles.emplace_back(q, quantile(q));
  if (options_.within_s) {
    estimate.within_s = options_.within_s;
    estimate.probability_within =
        *options_.within_s <= 0.0 ? 0.0
                                  : StandardNormalCdf((std::log(*options_.within_s) - m) /
                                                      std::max(s, 1e-12));
  }
  estimate.n = n;
  constexpr double kPointWeight = 1e6;  // a near-point NIG at the matched log-normal
  estimate.parameters =
      NormalInverseGamma{m, kPointWeight, kPointWeight, std::max(s_squared, 1e-12) * (kPointWeight - 1.0)};
  estimate.source = EstimateSource::kComposed;
  estimate.prior = "none of its own: the sum of its steps' durations";
  const std::size_t steps = match.script->steps.size();
  estimate.note = fmt::format("the sum of {} step{}, matched to a log-normal (Fenton–Wilkinson)",
                              steps, steps == 1 ? "" : "s");
  return estimate;
}

Result<DurationEstimate> DurationEstimator::EstimateWithDepth(const Term& action,
                                                              const Context& context, int depth,
                                                              std::vector<std::string>& stack)
    const {
  auto signature = Signature::FromTerm(action);
  if (!signature) return std::unexpected(signature.error());
  auto match = library_.Find(action);
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("unknown action '{}': the library has no such action",
                                 action.ToString()));
  }
  auto own = OwnEstimate(*signature, context);
  if (!own) return std::unexpected(own.error());
  DurationEstimate estimate;
  if (*own) {
    estimate = std::move(**own);
  } else if (!match->script->primitive && !match->script->duration_prior) {
    auto composed = Compose(*match, context, depth, stack);
    if (!composed) return composed;
    estimate = std::move(*composed);
  } else {
    auto prior = PriorOf(*signature);
    if (!prior) return std::unexpected(prior.error());
    auto prior_only =
        EstimateDuration(*prior, LogDurationStats{}, {}, options_.quantiles, options_.within_s);
    if (!prior_only) return prior_only;
    estimate = std::move(*prior_only);
    estimate.source = prior->is_weak_default() ? EstimateSource::kDefault : EstimateSource::kPrior;
  }
  estimate.action = action.ToString();
  estimate.context = context;
  return estimate;
}

Result<DurationEstimate> DurationEstimator::Estimate(const Term& action,
                                                     const Context& context) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  std::vector<std::string> stack;
  return EstimateWithDepth(action, context, 0, stack);
}

}  // namespace selfassess
