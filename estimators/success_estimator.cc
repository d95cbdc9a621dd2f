#include "estimators/success_estimator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "estimators/duration_estimator.h"
#include "estimators/plan_builder.h"
#include "estimators/plan_exact.h"

namespace selfassess {
namespace {

// One unknown success probability of a composition and how often it occurs.
struct Factor {
  BetaBernoulli beta;
  int exponent = 0;
  double n = 0.0;
};

std::string StackText(const std::vector<std::string>& stack, const std::string& last) {
  std::string text;
  for (const std::string& name : stack) text += name + " -> ";
  return text + last;
}

std::string ScriptKey(const ActionScript& script) {
  return fmt::format("{}/{}", script.name, script.arity());
}

double Logit(double p) {
  p = std::clamp(p, 1e-9, 1.0 - 1e-9);
  return std::log(p / (1.0 - p));
}

std::string Num(double value) { return fmt::format("{:.5g}", value); }

}  // namespace

Result<void> EstimatorOptions::Validate() const {
  if (auto ok = ValidateLevel(level, "estimator level"); !ok) return ok;
  if (threshold) {
    if (auto ok = ValidateProbability(*threshold, "estimator threshold"); !ok) return ok;
  }
  if (!std::isfinite(composed_prior_max_strength) || composed_prior_max_strength <= 0.0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("composed_prior_max_strength {} must be positive",
                                 composed_prior_max_strength));
  }
  if (max_depth < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("max_depth {} must be at least 1", max_depth));
  }
  if (!(logistic_base_sd > 0.0) || !(logistic_coefficient_sd > 0.0) ||
      !std::isfinite(logistic_base_sd) || !std::isfinite(logistic_coefficient_sd)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "the logistic model's prior sds must be positive and finite");
  }
  return pooling.Validate();
}

SuccessEstimator::SuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                                   EstimatorOptions options)
    : library_(library), model_(model), options_(std::move(options)) {}

std::optional<ConcentrationFit> SuccessEstimator::CachedConcentration(
    const std::string& key, const std::vector<BinomialCounts>& cells, double mean) const {
  std::string full_key = fmt::format("{}@{:.17g}", key, mean);
  std::lock_guard lock(cache_mutex_);
  if (cache_version_ != model_.version()) {
    concentration_cache_.clear();
    logistic_cache_.clear();
    cache_version_ = model_.version();
  }
  auto it = concentration_cache_.find(full_key);
  if (it != concentration_cache_.end()) return it->second;
  auto fit = FitConcentration(cells, mean, options_.pooling);
  std::optional<ConcentrationFit> result;
  if (fit) result = *fit;
  concentration_cache_[full_key] = result;
  return result;
}

Result<std::shared_ptr<const LogisticContextModel>> SuccessEstimator::CachedLogistic(
    const std::string& key, const std::vector<ContextCounts>& data,
    double base_log_odds) const {
  std::string full_key = fmt::format("{}@{:.17g}", key, base_log_odds);
  std::lock_guard lock(cache_mutex_);
  if (cache_version_ != model_.version()) {
    concentration_cache_.clear();
    logistic_cache_.clear();
    cache_version_ = model_.version();
  }
  auto it = logistic_cache_.find(full_key);
  if (it != logistic_cache_.end()) return it->second;
  LogisticOptions options;
  options.base_log_odds_mean = base_log_odds;
  options.base_log_odds_sd = options_.logistic_base_sd;
  options.coefficient_sd = options_.logistic_coefficient_sd;
  auto fit = LogisticContextModel::Fit(data, options);
  Result<std::shared_ptr<const LogisticContextModel>> model =
      fit ? Result<std::shared_ptr<const LogisticContextModel>>(
                std::make_shared<const LogisticContextModel>(std::move(*fit)))
          : std::unexpected(fit.error());
  logistic_cache_.insert_or_assign(full_key, model);
  return model;
}

Result<SignaturePrior> SuccessEstimator::PriorOf(const Signature& signature) const {
  Stack stack;
  return PriorOf(signature, 0, stack);
}

Result<SignaturePrior> SuccessEstimator::PriorOf(const Signature& signature, int depth,
                                                 Stack& stack) const {
  auto match = library_.Find(signature.term());
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("unknown action '{}': the library has no action {}/{}",
                                 signature.key(), signature.action(), signature.arity()));
  }
  const ActionScript& script = *match->script;
  if (script.prior) {
    auto beta = BetaBernoulli::FromMeanStrength(script.prior->mean, script.prior->strength);
    if (!beta) return std::unexpected(beta.error().WithContext(script.location.ToString()));
    return SignaturePrior{*beta, EstimateSource::kPrior,
                          fmt::format("library prior mean {}, strength {}",
                                      Num(script.prior->mean), Num(script.prior->strength)),
                          0.0, ""};
  }
  // The base prior: the composition of a script's steps (capped), or Beta(1, 1).
  SignaturePrior base{BetaBernoulli(), EstimateSource::kDefault,
                      "default prior Beta(1, 1) for a primitive", 0.0, ""};
  if (!script.primitive) {
    auto moments = ComposeSteps(*match, Context(), depth, stack);
    if (!moments && moments.error().code == ErrorCode::kUnsupported) {
      // Control steps: composed through the script's plan when it has an exact answer
      // without beliefs; else this level's prior for the script is uniform.
      moments = ComposePlan(*match);
      if (!moments) {
        base = SignaturePrior{BetaBernoulli(), EstimateSource::kDefault,
                              fmt::format("uniform prior Beta(1, 1): its plan has no exact "
                                          "composition without beliefs ({})",
                                          moments.error().message),
                              0.0, ""};
        return base;
      }
    }
    if (!moments) return std::unexpected(moments.error());
    double mean = std::clamp(moments->mean, 1e-12, 1.0 - 1e-12);
    double variance = std::max(moments->second - moments->mean * moments->mean, 0.0);
    BetaBernoulli composed = BetaBernoulli::MomentMatched(mean, variance);
    if (composed.strength() > options_.composed_prior_max_strength) {
      composed = *BetaBernoulli::FromMeanStrength(mean, options_.composed_prior_max_strength);
    }
    base = SignaturePrior{composed, EstimateSource::kComposed,
                          fmt::format("composed from its steps, mean {}, strength {}",
                                      Num(mean), Num(composed.strength())),
                          0.0, ""};
  }
  // Level 3: centred on the action pooled over its arguments, concentration by
  // empirical Bayes over the sibling signatures that have data.
  if (signature.arity() == 0) return base;
  std::vector<BinomialCounts> siblings;
  double successes = 0.0;
  double trials = 0.0;
  for (const Signature& sibling : model_.SignaturesOf(signature.action())) {
    if (sibling.arity() != signature.arity()) continue;
    const CellStats& total = model_.Find(sibling)->total;
    if (total.trials() <= 0.0) continue;
    siblings.push_back({total.successes, total.failures});
    successes += total.successes;
    trials += total.trials();
  }
  if (siblings.size() < 2) return base;
  const double mean = (base.beta.alpha() + successes) / (base.beta.strength() + trials);
  auto fit = CachedConcentration(fmt::format("args:{}/{}", signature.action(), signature.arity()),
                                 siblings, mean);
  if (!fit || !fit->converged) {
    base.note = fmt::format("pooling over the arguments of {} did not converge{}; its own "
                            "prior is used",
                            signature.action(), fit ? " (" + fit->message + ")" : "");
    return base;
  }
  auto pooled = BetaBernoulli::FromMeanStrength(mean, fit->concentration);
  if (!pooled) return base;
  return SignaturePrior{
      *pooled, EstimateSource::kAction,
      fmt::format("pooled over {} signatures of {}/{}: mean {}, concentration {} (empirical "
                  "Bayes)",
                  siblings.size(), signature.action(), signature.arity(), Num(mean),
                  Num(fit->concentration)),
      trials, ""};
}

Result<std::optional<SuccessEstimator::Level>> SuccessEstimator::SignatureLevel(
    const Signature& signature, int depth, Stack& stack) const {
  auto prior = PriorOf(signature, depth, stack);
  if (!prior) return std::unexpected(prior.error());
  const SignatureCells* cells = model_.Find(signature);
  if (cells != nullptr && cells->total.trials() > 0) {
    Level level;
    level.beta = prior->beta.Updated(cells->total.successes, cells->total.failures);
    level.source = EstimateSource::kSignature;
    level.n = cells->total.trials();
    level.prior = prior->description;
    level.note = prior->note;
    return std::optional<Level>(std::move(level));
  }
  if (prior->source == EstimateSource::kPrior || prior->source == EstimateSource::kAction) {
    Level level;
    level.beta = prior->beta;
    level.source = prior->source;
    level.n = prior->n;
    level.prior = prior->description;
    return std::optional<Level>(std::move(level));
  }
  return std::optional<Level>();
}

SuccessEstimator::Level SuccessEstimator::ContextLevel(const Signature& signature,
                                                       const Context& context,
                                                       Level parent) const {
  const SignatureCells* cells = model_.Find(signature);
  auto fall_back = [&](std::string why) {
    parent.note = parent.note.empty() ? why : parent.note + "; " + why;
    return parent;
  };
  if (cells == nullptr) {
    return fall_back(fmt::format("no experience of {} in any context", signature.key()));
  }
  const double parent_mean = parent.beta.Mean();
  if (context.size() == 1 && !context.HasNumeric()) {
    const Feature& feature = context.features().front();
    auto cell = cells->by_feature.find(feature);
    if (cell == cells->by_feature.end() || cell->second.trials() <= 0.0) {
      return fall_back(fmt::format("no experience with {}: answered without context",
                                   feature.ToString()));
    }
    std::vector<BinomialCounts> siblings;
    for (const auto& [other, stats] : cells->by_feature) {
      if (other.name == feature.name && stats.trials() > 0.0) {
        siblings.push_back({stats.successes, stats.failures});
      }
    }
    if (siblings.size() < 2) {
      return fall_back(fmt::format("{} is the only {} value seen, so the context cell "
                                   "equals the signature level",
                                   feature.value.ToString(), feature.name));
    }
    auto fit = CachedConcentration(fmt::format("context:{}:{}", signature.key(), feature.name),
                                   siblings, parent_mean);
    if (!fit || !fit->converged) {
      return fall_back(fmt::format("pooling over {} values did not converge{}: answered by "
                                   "the signature level",
                                   feature.name, fit ? " (" + fit->message + ")" : ""));
    }
    auto prior = BetaBernoulli::FromMeanStrength(parent_mean, fit->concentration);
    if (!prior) return fall_back("the pooled prior is degenerate");
    Level level;
    level.beta = prior->Updated(cell->second.successes, cell->second.failures);
    level.source = EstimateSource::kContext;
    level.n = cell->second.trials();
    level.prior = fmt::format("centred on the signature level (mean {}), concentration {} "
                              "fitted by empirical Bayes over {} {} values",
                              Num(parent_mean), Num(fit->concentration), siblings.size(),
                              feature.name);
    return level;
  }
  // Several features, or a numeric one: the logistic context model.
  std::vector<ContextCounts> data;
  bool has_features = false;
  for (const auto& [recorded, stats] : cells->by_context) {
    if (stats.trials() <= 0.0) continue;
    has_features = has_features || !recorded.empty();
    data.push_back({recorded, stats.successes, stats.failures});
  }
  if (!has_features) {
    return fall_back(fmt::format("{} was never recorded with context features",
                                 signature.key()));
  }
  auto fitted = CachedLogistic("logistic:" + signature.key(), data, Logit(parent_mean));
  if (!fitted) {
    return fall_back(fmt::format("the logistic context model cannot be fitted ({}): "
                                 "answered by the signature level",
                                 fitted.error().message));
  }
  const std::shared_ptr<const LogisticContextModel>& model = *fitted;
  if (!model->converged()) {
    return fall_back(fmt::format("the logistic context fit did not converge ({}): answered "
                                 "by the signature level",
                                 model->message()));
  }
  LogisticContextModel::Prediction prediction = model->Predict(context, options_.level);
  auto beta = BetaBernoulli::FromAlphaBeta(prediction.alpha, prediction.beta);
  if (!beta || !std::isfinite(prediction.mean)) {
    return fall_back("the logistic prediction is degenerate");
  }
  Level level;
  level.beta = *beta;
  level.source = EstimateSource::kLogistic;
  level.n = model->observations();
  level.exact = false;
  level.logistic = prediction;
  level.prior = fmt::format("logistic model over {} contexts, intercept centred on the "
                            "signature's log-odds {}",
                            data.size(), Num(Logit(parent_mean)));
  if (prediction.extrapolated) {
    level.note = "the context holds a feature or value never seen with this action: its "
                 "effect is the prior's";
  }
  return level;
}

Result<std::optional<SuccessEstimator::Level>> SuccessEstimator::OwnLevel(
    const Signature& signature, const Context& context, int depth, Stack& stack) const {
  auto level = SignatureLevel(signature, depth, stack);
  if (!level || !*level) return level;
  if (context.empty()) return level;
  return std::optional<Level>(ContextLevel(signature, context, std::move(**level)));
}

Result<SuccessEstimator::Moments> SuccessEstimator::ComposePlan(const ScriptMatch& match) const {
  const DurationEstimator durations(library_, model_);  // for the builder; unused here
  PlanBuildOptions build;
  build.expand_root = true;  // its own model is what this prior is for
  PlanBuilder builder(library_, model_, /*beliefs=*/nullptr, *this, durations, durations,
                      build);
  auto plan = builder.Build(Substitute(match.script->Head(), match.bindings), Context());
  if (!plan) return std::unexpected(plan.error());
  auto exact = ComputeExactSuccess(*plan);
  if (!exact) return std::unexpected(exact.error());
  if (!exact->exact) return MakeError(ErrorCode::kUnsupported, exact->reason);
  Moments moments;
  moments.mean = exact->mean;
  moments.second = exact->second_moment;
  for (const PlanVariable& variable : plan->variables) moments.n += variable.observations;
  return moments;
}

Result<SuccessEstimator::Moments> SuccessEstimator::ComposeSteps(const ScriptMatch& match,
                                                                 const Context& context,
                                                                 int depth,
                                                                 Stack& stack) const {
  std::map<std::string, Factor> factors;  // by signature key
  // Collects the factors of one script's steps: a step with a model of its own is one
  // factor (its exponent counts its occurrences); a script without one is expanded.
  std::function<Result<void>(const ScriptMatch&, int)> collect =
      [&](const ScriptMatch& current, int current_depth) -> Result<void> {
    const std::string name = ScriptKey(*current.script);
    if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("script '{}' includes itself: {}", current.script->name,
                                   StackText(stack, name)));
    }
    if (current_depth >= options_.max_depth) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("steps of '{}' nest deeper than {} scripts: {}",
                                   match.script->name, options_.max_depth,
                                   StackText(stack, name)));
    }
    stack.push_back(name);
    for (const Step& step : current.script->steps) {
      if (step.kind != Step::Kind::kAction) {
        stack.pop_back();
        return MakeError(ErrorCode::kUnsupported,
                         fmt::format("{}: the '{}' step of '{}' is not supported yet by the "
                                     "success estimator",
                                     step.location.ToString(), ToString(step.kind),
                                     current.script->name));
      }
      Term ground = Substitute(step.action, current.bindings);
      auto signature = Signature::FromTerm(ground);
      if (!signature) {
        stack.pop_back();
        return std::unexpected(signature.error().WithContext(step.location.ToString()));
      }
      auto own = OwnLevel(*signature, context, current_depth + 1, stack);
      if (!own) {
        stack.pop_back();
        return std::unexpected(own.error());
      }
      if (*own) {
        Factor& factor = factors[signature->key()];
        factor.beta = (*own)->beta;
        factor.n = (*own)->n;
        ++factor.exponent;
        continue;
      }
      auto sub = library_.Find(ground);
      if (!sub) {
        stack.pop_back();
        return MakeError(ErrorCode::kNotFound,
                         fmt::format("{}: step '{}' names no action of the library",
                                     step.location.ToString(), ground.ToString()));
      }
      if (sub->script->primitive) {
        Factor& factor = factors[signature->key()];
        factor.beta = BetaBernoulli();  // level 5: nothing known
        ++factor.exponent;
        continue;
      }
      if (auto nested = collect(*sub, current_depth + 1); !nested) {
        stack.pop_back();
        return nested;
      }
    }
    stack.pop_back();
    return Ok();
  };
  if (auto collected = collect(match, depth); !collected) {
    return std::unexpected(collected.error());
  }
  // Distinct signatures are independent, occurrences of one share p:
  //   E[prod p_i^k_i] = prod E[p_i^k_i],  E[(prod p_i^k_i)^2] = prod E[p_i^(2 k_i)].
  Moments moments;
  for (const auto& [key, factor] : factors) {
    moments.mean *= factor.beta.RawMoment(factor.exponent);
    moments.second *= factor.beta.RawMoment(2 * factor.exponent);
    moments.n += factor.n;
  }
  return moments;
}

Result<ScriptMatch> SuccessEstimator::Resolve(const Term& action) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  if (auto signature = Signature::FromTerm(action); !signature) {
    return std::unexpected(signature.error());
  }
  auto match = library_.Find(action);
  if (!match) {
    return MakeError(ErrorCode::kNotFound,
                     library_.HasActionNamed(action.name())
                         ? fmt::format("unknown action '{}': no script of the library takes "
                                       "these arguments",
                                       action.ToString())
                         : fmt::format("unknown action '{}': the library has no action '{}'",
                                       action.ToString(), action.name()));
  }
  return *match;
}

void SuccessEstimator::Fill(const Level& level, SuccessEstimate& estimate) const {
  // The logistic level replaces the Beta's highest-density interval: not searched.
  Summarize(level.beta, options_.level, options_.threshold,
            options_.highest_density && !level.logistic, estimate);
  if (level.logistic) {
    // The logistic model's own posterior gives mean, sd and the exact interval; the
    // Beta is its moment match.
    estimate.mean = level.logistic->mean;
    estimate.sd = level.logistic->sd;
    estimate.interval = level.logistic->interval;
    // The highest-density interval of the same posterior, not of the Beta's.
    estimate.hdi = options_.highest_density
                       ? LogitNormalHighestDensity(level.logistic->linear_mean,
                                                   level.logistic->linear_sd, options_.level)
                       : estimate.interval;
    if (options_.threshold) {
      // P(σ(η) > t) = P(η > logit t) under the Laplace posterior of η.
      double z = (Logit(*options_.threshold) - level.logistic->linear_mean) /
                 std::max(level.logistic->linear_sd, 1e-12);
      estimate.probability_above = 0.5 * std::erfc(z / std::sqrt(2.0));
    }
  }
  estimate.source = level.source;
  estimate.n = level.n;
  estimate.prior = level.prior;
  estimate.note = level.note;
  estimate.exact = level.exact;
}

Result<std::optional<SuccessEstimate>> SuccessEstimator::EstimateOwn(
    const Term& action, const Context& context) const {
  auto match = Resolve(action);
  if (!match) return std::unexpected(match.error());
  Stack stack;
  auto own = OwnLevel(Signature(action), context, 0, stack);
  if (!own) return std::unexpected(own.error());
  if (!*own) return std::optional<SuccessEstimate>();
  SuccessEstimate estimate;
  estimate.action = action.ToString();
  estimate.context = context;
  Fill(**own, estimate);
  return std::optional<SuccessEstimate>(std::move(estimate));
}

Result<SuccessEstimate> SuccessEstimator::Estimate(const Term& action,
                                                   const Context& context) const {
  auto match = Resolve(action);
  if (!match) return std::unexpected(match.error());
  SuccessEstimate estimate;
  estimate.action = action.ToString();
  estimate.context = context;
  Stack stack;
  auto own = OwnLevel(Signature(action), context, 0, stack);
  if (!own) return std::unexpected(own.error());
  if (*own) {
    Fill(**own, estimate);
    return estimate;
  }
  if (match->script->primitive) {
    Summarize(BetaBernoulli(), options_.level, options_.threshold,
              options_.highest_density, estimate);
    estimate.source = EstimateSource::kDefault;
    estimate.prior = "default prior Beta(1, 1) for a primitive";
    return estimate;
  }
  auto moments = ComposeSteps(*match, context, 0, stack);
  if (!moments) return std::unexpected(moments.error());
  double mean = std::clamp(moments->mean, 1e-12, 1.0 - 1e-12);
  double variance = std::max(moments->second - moments->mean * moments->mean, 0.0);
  Summarize(BetaBernoulli::MomentMatched(mean, variance), options_.level,
            options_.threshold, options_.highest_density, estimate);
  estimate.mean = moments->mean;
  estimate.sd = std::sqrt(variance);
  estimate.source = EstimateSource::kComposed;
  estimate.exact = false;
  estimate.n = moments->n;
  estimate.prior = "none of its own: the product of its steps' distributions";
  estimate.note = "mean and variance exact; interval from the moment-matched Beta";
  return estimate;
}

}  // namespace selfassess
