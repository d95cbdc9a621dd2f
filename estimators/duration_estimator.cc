#include "estimators/duration_estimator.h"

#include <fmt/format.h>

#include <algorithm>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/tools/minima.hpp>
#include <cmath>
#include <utility>

#include "model/number_format.h"

namespace selfassess {
namespace {

constexpr double kPi = 3.14159265358979323846;
// The standard normal quantiles of the 0.1 and 0.9 levels, used to read a log-normal's
// sd of log duration off an estimate's quantiles.
constexpr double kZ90 = 1.2815515655446004;
const std::vector<double> kComposeQuantiles = {0.1, 0.5, 0.9};

bool HasRuns(const LogDurationStats& uncensored, std::span<const double> censored) {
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
  double s =
      (low > 0.0 && high > low) ? (std::log(high) - std::log(low)) / (2.0 * kZ90) : 0.0;
  return {m, s};
}

// Appends `why` (when not empty) to the estimate's note.
void AddNote(DurationEstimate& estimate, const std::string& why) {
  if (why.empty()) return;
  estimate.note = estimate.note.empty() ? why : estimate.note + "; " + why;
}

// The cell asked for and its siblings: one feature's values, or every exact context.
struct ContextCells {
  const CellStats* cell = nullptr;  // nullptr when the context was never recorded
  std::vector<const CellStats*> siblings;
  std::string what;  // what the siblings are, for the notes: "floor values", "contexts"
};

ContextCells FindContextCells(const SignatureCells& cells, const Context& context) {
  ContextCells found;
  if (context.size() == 1) {
    const Feature& feature = context.features().front();
    auto it = cells.by_feature.find(feature);
    if (it != cells.by_feature.end()) found.cell = &it->second;
    for (const auto& [other, stats] : cells.by_feature) {
      if (other.name == feature.name) found.siblings.push_back(&stats);
    }
    found.what = fmt::format("{} values", feature.name);
  } else {
    auto it = cells.by_context.find(context);
    if (it != cells.by_context.end()) found.cell = &it->second;
    for (const auto& [other, stats] : cells.by_context) found.siblings.push_back(&stats);
    found.what = "contexts";
  }
  return found;
}

}  // namespace

Result<void> DurationOptions::Validate() const {
  for (double q : quantiles) {
    if (!std::isfinite(q) || q <= 0.0 || q >= 1.0) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("duration quantile {} must lie strictly between 0 and 1", q));
    }
  }
  if (within_s && (!std::isfinite(*within_s) || *within_s < 0.0)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("within {} s: must be finite and not negative", *within_s));
  }
  if (max_depth < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("max_depth {} must be at least 1", max_depth));
  }
  return censored_fit.Validate();
}

std::optional<double> FitBetweenCellSd(const std::vector<CellMean>& cells,
                                       double parent_mean, double within_variance) {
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

std::optional<CellMean> CensoredCellMean(const LogDurationStats& uncensored,
                                         std::span<const double> censored_log_durations,
                                         double sigma) {
  if (uncensored.count < 1.0 || !std::isfinite(sigma) || !(sigma > 0.0))
    return std::nullopt;
  const double n = uncensored.count;
  const double xbar = uncensored.sum / n;
  // l(mu) in units of 1 / sigma^2 where convenient; `information` is -l''(mu) sigma^2.
  struct Evaluation {
    double value = 0.0;
    double slope = 0.0;
    double information = 0.0;
  };
  auto evaluate = [&](double mu) {
    Evaluation e;
    const double residual = xbar - mu;
    e.value = -0.5 * n * residual * residual / (sigma * sigma);
    e.slope = n * residual / (sigma * sigma);
    e.information = n;
    for (double c : censored_log_durations) {
      const double z = (c - mu) / sigma;
      const double log_q = LogNormalSurvival(z);
      const double mills = std::exp(-0.5 * z * z - 0.5 * std::log(2.0 * kPi) - log_q);
      e.value += log_q;
      e.slope += mills / sigma;
      e.information += std::clamp(mills * (mills - z), 0.0, 1.0);
    }
    return e;
  };
  double mu = xbar;
  Evaluation at = evaluate(mu);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double step = at.slope * sigma * sigma / at.information;
    double t = 1.0;
    Evaluation next = evaluate(mu + step);
    while (!(next.value >= at.value) && t > 1e-12) {
      t *= 0.5;
      next = evaluate(mu + t * step);
    }
    if (!(next.value >= at.value)) break;
    mu += t * step;
    at = next;
    if (std::abs(t * step) < 1e-10 * sigma) break;
  }
  if (!std::isfinite(mu) || !std::isfinite(at.information)) return std::nullopt;
  return CellMean{mu, at.information};
}

DurationEstimator::DurationEstimator(const ActionLibrary& library,
                                     const PerformanceModel& model,
                                     DurationOptions options)
    : library_(library), model_(model), options_(std::move(options)) {}

Result<LogNormalDurationModel> DurationEstimator::PriorOf(
    const Signature& signature) const {
  auto match = library_.Find(signature.term());
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("unknown action '{}'", signature.key()));
  }
  const ActionScript& script = *match->script;
  if (script.duration_prior) {
    auto prior = LogNormalDurationModel::FromPrior(*script.duration_prior);
    if (!prior)
      return std::unexpected(prior.error().WithContext(script.location.ToString()));
    return prior;
  }
  if (!script.primitive && !options_.failures) {
    // A script's prior is its composed duration, weighted like one run.
    std::vector<std::string> stack;
    auto composed = Compose(*match, Context(), 0, stack);
    if (composed && *composed) {
      auto [m, s] = LogNormalOf(**composed);
      NormalInverseGamma parameters{m, 1.0, 2.0, std::max(s * s, 1e-4)};
      auto prior = LogNormalDurationModel::FromParameters(parameters);
      if (prior) return prior;
    }
  }
  return LogNormalDurationModel::WeakDefault();
}

const LogDurationStats& DurationEstimator::Uncensored(const CellStats& cell) const {
  return options_.failures ? cell.failure_log_durations : cell.success_log_durations;
}

std::span<const double> DurationEstimator::Censored(const CellStats& cell) const {
  // Only success durations are censored: a time-out says nothing about how long a
  // failure would have taken.
  if (options_.failures) return {};
  return cell.censored_log_durations;
}

Result<DurationEstimate> DurationEstimator::FromCell(const LogNormalDurationModel& prior,
                                                     const CellStats& cell,
                                                     EstimateSource source,
                                                     bool summaries) const {
  const LogDurationStats& uncensored = Uncensored(cell);
  const std::span<const double> censored = Censored(cell);
  auto estimate = memo_.GetOrCompute(prior, uncensored, censored, summaries ? 0 : 1, [&] {
    return summaries ? EstimateDuration(prior, uncensored, censored, options_.quantiles,
                                        options_.within_s, options_.censored_fit)
                     : EstimateDuration(prior, uncensored, censored, {}, std::nullopt,
                                        options_.censored_fit);
  });
  if (!estimate) return estimate;
  estimate->source = source;
  return estimate;
}

Result<DurationEstimate> DurationEstimator::PriorOnly(const SignaturePrior& prior) const {
  auto estimate = FromCell(prior.model, CellStats{}, prior.source);
  if (!estimate) return estimate;
  estimate->prior = prior.description;
  return estimate;
}

std::optional<LogNormalDurationModel> DurationEstimator::PooledPrior(
    const NormalInverseGamma& parent, const std::vector<const CellStats*>& siblings,
    std::size_t* cells_used) const {
  const double parent_mean = parent.mean;
  const double within_variance = std::max(parent.scale / (parent.shape - 1.0), 1e-6);
  const double parent_variance_mu = within_variance / parent.kappa;
  std::vector<CellMean> means;
  for (const CellStats* sibling : siblings) {
    auto mean = CensoredCellMean(Uncensored(*sibling), Censored(*sibling),
                                 std::sqrt(within_variance));
    if (mean) means.push_back(*mean);
  }
  if (cells_used != nullptr) *cells_used = means.size();
  auto tau = FitBetweenCellSd(means, parent_mean, within_variance);
  if (!tau) return std::nullopt;
  // Prior variance of mu_cell: tau^2 + Var[mu_parent]; its weight in runs therefore
  // never exceeds the parent's kappa (its effective number of runs).
  const double kappa =
      std::min(std::max(within_variance / (*tau * *tau + parent_variance_mu), 1e-3),
               std::max(parent.kappa, 1e-3));
  auto prior = LogNormalDurationModel::FromParameters(
      NormalInverseGamma{parent_mean, kappa, 2.0, within_variance});
  if (!prior) return std::nullopt;
  return *prior;
}

Result<DurationEstimator::SignaturePrior> DurationEstimator::BasePriorOf(
    const Signature& signature) const {
  auto model = PriorOf(signature);
  if (!model) return std::unexpected(model.error());
  auto match = library_.Find(signature.term());
  EstimateSource source = EstimateSource::kDefault;
  if (match && match->script->duration_prior) {
    source = EstimateSource::kPrior;
  } else if (!model->is_weak_default()) {
    source = EstimateSource::kComposed;
  }
  return SignaturePrior{*model, source, model->description(), ""};
}

Result<DurationEstimator::SignaturePrior> DurationEstimator::SignaturePriorOf(
    const Signature& signature, const SignaturePrior& base_prior) const {
  SignaturePrior base = base_prior;
  const LogNormalDurationModel* base_model = &base_prior.model;
  if (signature.arity() == 0) return base;
  // Level 3: the recorded signatures of the action with the same arity and runs.
  std::vector<const CellStats*> siblings;
  CellStats pooled;
  for (const Signature& sibling : model_.SignaturesOf(signature.action())) {
    if (sibling.arity() != signature.arity()) continue;
    const CellStats& total = model_.Find(sibling)->total;
    if (!HasRuns(Uncensored(total), Censored(total))) continue;
    siblings.push_back(&total);
    pooled.Merge(total);
  }
  if (siblings.size() < 2) return base;
  const std::string action = fmt::format("{}/{}", signature.action(), signature.arity());
  // Only its posterior's parameters are read: no quantiles.
  auto centre = FromCell(*base_model, pooled, EstimateSource::kAction, /*summaries=*/false);
  if (!centre) return std::unexpected(centre.error());
  if (centre->fit_failed) {
    base.note = fmt::format(
        "the censored fit over the signatures of {} failed, so its prior "
        "is not pooled towards them",
        action);
    return base;
  }
  std::size_t used = 0;
  auto prior = PooledPrior(centre->parameters, siblings, &used);
  if (!prior) {
    base.note = fmt::format(
        "fewer than two signatures of {} with completed runs: its prior "
        "is not pooled towards them",
        action);
    return base;
  }
  const NormalInverseGamma& p = prior->parameters();
  return SignaturePrior{
      *prior, EstimateSource::kAction,
      fmt::format(
          "pooled over {} signatures of {}: centred on their median {} s, weight {} "
          "runs fitted by empirical Bayes",
          used, action, WrittenNumber(std::exp(p.mean)), WrittenNumber(p.kappa)),
      ""};
}

double DurationEstimator::RunCount(const CellStats& cell) const {
  return Uncensored(cell).count + static_cast<double>(Censored(cell).size());
}

Result<std::optional<DurationEstimate>> DurationEstimator::PriorAlone(
    const SignaturePrior& prior, const std::string& why) const {
  auto estimate = PriorOnly(prior);
  if (!estimate) return std::unexpected(estimate.error());
  AddNote(*estimate, why);
  return std::optional<DurationEstimate>(std::move(*estimate));
}

Result<std::optional<DurationEstimate>> DurationEstimator::ParentLevel(
    const Signature& signature, const SignaturePrior& base, const SignaturePrior& prior,
    const std::string& failed) const {
  if (prior.source == EstimateSource::kAction) {
    return PriorAlone(
        prior, failed.empty() ? fmt::format("no runs of {} itself: its prior pooled over "
                                            "the signatures of {}",
                                            signature.key(), signature.action())
                              : failed + ": answered by the action level");
  }
  const CellStats* action = model_.FindAction(signature.action());
  const SignatureCells* own = model_.Find(signature);
  const double own_runs = own != nullptr ? RunCount(own->total) : 0.0;
  // The action's runs answer only when they hold more than the signature's own.
  if (signature.arity() > 0 && action != nullptr && RunCount(*action) > own_runs) {
    auto estimate = FromCell(base.model, *action, EstimateSource::kAction);
    if (!estimate) return std::unexpected(estimate.error());
    if (!estimate->fit_failed) {
      AddNote(*estimate, failed.empty()
                             ? fmt::format("no runs of {} itself: the runs of every {} "
                                           "signature",
                                           signature.key(), signature.action())
                             : failed + ": answered by the runs of every " +
                                   signature.action() + " signature");
      return std::optional<DurationEstimate>(std::move(*estimate));
    }
    const std::string why = fmt::format(
        "{}{}the censored fit of every {} signature's runs failed too: answered by the "
        "prior alone",
        failed, failed.empty() ? "" : "; ", signature.action());
    return PriorAlone(base, why);
  }
  if (failed.empty()) return std::optional<DurationEstimate>();
  return PriorAlone(base, failed + ": answered by the prior alone");
}

Result<std::optional<DurationEstimate>> DurationEstimator::ContextLevel(
    const SignatureCells& cells, const Context& context,
    DurationEstimate signature_level) const {
  auto fall_back = [&](const std::string& why) {
    AddNote(signature_level, why);
    return std::optional<DurationEstimate>(std::move(signature_level));
  };
  const ContextCells found = FindContextCells(cells, context);
  const CellStats* cell = found.cell;
  const std::string& what = found.what;
  if (cell == nullptr || !HasRuns(Uncensored(*cell), Censored(*cell))) {
    return fall_back(
        fmt::format("no runs in {}: answered without context", context.ToString()));
  }
  // Centred on the signature level's own posterior: the censored fit's moments when it
  // has censored runs, so that the slow, censored runs are not dropped here.
  std::size_t used = 0;
  auto cell_prior = PooledPrior(signature_level.parameters, found.siblings, &used);
  if (!cell_prior) {
    return fall_back(
        fmt::format("fewer than two {} with completed runs, so the context cell "
                    "equals the signature level",
                    what));
  }
  auto estimate = FromCell(*cell_prior, *cell, EstimateSource::kContext);
  if (!estimate) return std::unexpected(estimate.error());
  if (estimate->fit_failed) {
    return fall_back(
        "the context cell's censored fit failed: answered by the signature level");
  }
  const NormalInverseGamma& p = cell_prior->parameters();
  estimate->prior = fmt::format(
      "centred on the signature level (median {} s), weight {} runs "
      "fitted by empirical Bayes over {} {}",
      WrittenNumber(std::exp(p.mean)), WrittenNumber(p.kappa), used, what);
  return std::optional<DurationEstimate>(std::move(*estimate));
}

Result<std::shared_ptr<const DurationEstimator::Priors>> DurationEstimator::PriorsOf(
    const Signature& signature) const {
  const std::string& key = signature.key();
  {
    std::lock_guard lock(prior_cache_mutex_);
    if (prior_cache_version_ != model_.version()) {
      prior_cache_.clear();
      prior_cache_version_ = model_.version();
    }
    if (auto it = prior_cache_.find(key); it != prior_cache_.end()) return it->second;
  }
  auto base = BasePriorOf(signature);
  if (!base) return std::unexpected(base.error());
  auto pooled = SignaturePriorOf(signature, *base);
  if (!pooled) return std::unexpected(pooled.error());
  auto priors = std::make_shared<const Priors>(Priors{std::move(*base), std::move(*pooled)});
  std::lock_guard lock(prior_cache_mutex_);
  // Kept only when the model did not change while they were made.
  if (prior_cache_version_ == model_.version()) prior_cache_.insert_or_assign(key, priors);
  return priors;
}

Result<std::optional<DurationEstimate>> DurationEstimator::OwnEstimate(
    const Signature& signature, const Context& context) const {
  const SignatureCells* cells = model_.Find(signature);
  const bool has_runs =
      cells != nullptr && HasRuns(Uncensored(cells->total), Censored(cells->total));
  // Without runs and without arguments to pool over, there is no level of its own,
  // whatever its prior: that prior (for a script, the sum of its steps) is not built,
  // as the caller builds it next.
  if (!has_runs && signature.arity() == 0) return std::optional<DurationEstimate>();
  auto priors = PriorsOf(signature);
  if (!priors) return std::unexpected(priors.error());
  const SignaturePrior* base = &(*priors)->base;
  const SignaturePrior* prior = &(*priors)->pooled;
  if (!has_runs) return ParentLevel(signature, *base, *prior, "");
  auto signature_level = FromCell(prior->model, cells->total, EstimateSource::kSignature);
  if (!signature_level) return std::unexpected(signature_level.error());
  if (signature_level->fit_failed) {
    return ParentLevel(signature, *base, *prior,
                       fmt::format("the censored fit of {} failed ({})", signature.key(),
                                   signature_level->note));
  }
  signature_level->prior = prior->description;
  AddNote(*signature_level, prior->note);
  if (context.empty())
    return std::optional<DurationEstimate>(std::move(*signature_level));
  return ContextLevel(*cells, context, std::move(*signature_level));
}

Result<std::optional<DurationEstimate>> DurationEstimator::Compose(
    const ScriptMatch& match, const Context& context, int depth,
    std::vector<std::string>& stack) const {
  const std::string name =
      fmt::format("{}/{}", match.script->name, match.script->arity());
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
  DurationOptions inner_options = options_;  // the steps' estimates: what Compose reads
  inner_options.quantiles = kComposeQuantiles;
  inner_options.within_s.reset();
  const DurationEstimator inner(library_, model_, std::move(inner_options));
  for (const Step& step : match.script->steps) {
    // A control step's time depends on outcomes (retries, branches): the plan's.
    if (step.kind != Step::Kind::kAction) {
      stack.pop_back();
      return std::optional<DurationEstimate>();
    }
    auto step_estimate = inner.EstimateWithDepth(Substitute(step.action, match.bindings),
                                                 context, depth + 1, stack);
    if (!step_estimate || !*step_estimate) {
      stack.pop_back();
      return step_estimate;
    }
    const DurationEstimate& part = **step_estimate;
    auto [m, s] = LogNormalOf(part);
    double step_mean = std::exp(m + s * s / 2.0);
    mean += step_mean;
    variance += std::expm1(s * s) * step_mean * step_mean;
    n += part.n;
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
        *options_.within_s <= 0.0
            ? 0.0
            : StandardNormalCdf((std::log(*options_.within_s) - m) / std::max(s, 1e-12));
  }
  estimate.n = n;
  constexpr double kPointWeight = 1e6;  // a near-point NIG at the matched log-normal
  estimate.parameters = NormalInverseGamma{
      m, kPointWeight, kPointWeight, std::max(s_squared, 1e-12) * (kPointWeight - 1.0)};
  estimate.source = EstimateSource::kComposed;
  estimate.prior = "none of its own: the sum of its steps' durations";
  const std::size_t steps = match.script->steps.size();
  estimate.note =
      fmt::format("the sum of {} step{}, matched to a log-normal (Fenton–Wilkinson)",
                  steps, steps == 1 ? "" : "s");
  return std::optional<DurationEstimate>(std::move(estimate));
}

Result<std::optional<DurationEstimate>> DurationEstimator::EstimateWithDepth(
    const Term& action, const Context& context, int depth,
    std::vector<std::string>& stack) const {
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
    if (!composed || !*composed) return composed;
    estimate = std::move(**composed);
  } else {
    auto prior = PriorOf(*signature);
    if (!prior) return std::unexpected(prior.error());
    auto prior_only = EstimateDuration(*prior, LogDurationStats{}, {}, options_.quantiles,
                                       options_.within_s);
    if (!prior_only) return std::unexpected(prior_only.error());
    estimate = std::move(*prior_only);
    estimate.source =
        prior->is_weak_default() ? EstimateSource::kDefault : EstimateSource::kPrior;
  }
  estimate.action = action.ToString();
  estimate.context = context;
  return std::optional<DurationEstimate>(std::move(estimate));
}

Result<std::optional<DurationEstimate>> DurationEstimator::EstimateOwn(
    const Term& action, const Context& context) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  std::vector<std::string> stack;
  return EstimateWithDepth(action, context, 0, stack);
}

Result<DurationEstimate> DurationEstimator::Estimate(const Term& action,
                                                     const Context& context) const {
  auto estimate = EstimateOwn(action, context);
  if (!estimate) return std::unexpected(estimate.error());
  if (!*estimate) {
    return MakeError(ErrorCode::kUnsupported,
                     fmt::format("the duration of '{}' depends on its control steps: it is "
                                 "its plan's (plans/plan_assessor.h)",
                                 action.ToString()));
  }
  return std::move(**estimate);
}

}  // namespace selfassess
