#include "estimators/success_estimator.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <utility>

#include <fmt/format.h>

namespace selfassess {
namespace {

// One unknown success probability of the composition and how often it occurs.
struct Factor {
  BetaBernoulli beta;
  int exponent = 0;
  double n = 0.0;
};
using Factors = std::map<std::string, Factor>;  // by signature key

std::string StackText(const std::vector<std::string>& stack, const std::string& last) {
  std::string text;
  for (const std::string& name : stack) text += name + " -> ";
  return text + last;
}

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
  return Ok();
}

SuccessEstimator::SuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                                   EstimatorOptions options)
    : library_(library), model_(model), options_(options) {}

Result<SignaturePrior> SuccessEstimator::PriorOf(const Signature& signature) const {
  std::vector<std::string> stack;
  return PriorOf(signature, 0, stack);
}

Result<SignaturePrior> SuccessEstimator::PriorOf(const Signature& signature, int depth,
                                                 std::vector<std::string>& stack) const {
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
                          fmt::format("library prior mean {}, strength {}", script.prior->mean,
                                      script.prior->strength)};
  }
  if (script.primitive) {
    return SignaturePrior{BetaBernoulli(), EstimateSource::kDefault,
                          "default prior Beta(1, 1) for a primitive"};
  }
  auto moments = ComposeSteps(*match, Context(), depth, stack);
  if (!moments) return std::unexpected(moments.error());
  double mean = std::clamp(moments->mean, 1e-12, 1.0 - 1e-12);
  double variance = std::max(moments->second - moments->mean * moments->mean, 0.0);
  BetaBernoulli composed = BetaBernoulli::MomentMatched(mean, variance);
  if (composed.strength() > options_.composed_prior_max_strength) {
    composed = *BetaBernoulli::FromMeanStrength(mean, options_.composed_prior_max_strength);
  }
  return SignaturePrior{composed, EstimateSource::kComposed,
                        fmt::format("composed from its steps, mean {:.5g}, strength capped at {}",
                                    mean, composed.strength())};
}

Result<std::optional<SuccessEstimator::OwnModel>> SuccessEstimator::OwnModelOf(
    const Signature& signature, const Context& context, int depth,
    std::vector<std::string>& stack) const {
  auto prior = PriorOf(signature, depth, stack);
  if (!prior) return std::unexpected(prior.error());
  const SignatureCells* cells = model_.Find(signature);
  if (!context.empty() && cells != nullptr) {
    const CellStats* cell = model_.FindCell(signature, context);
    if (cell != nullptr && cell->trials() > 0) {
      return OwnModel{prior->beta.Updated(cell->successes, cell->failures),
                      EstimateSource::kContext, cell->trials(), prior->description};
    }
  }
  if (cells != nullptr && cells->total.trials() > 0) {
    return OwnModel{prior->beta.Updated(cells->total.successes, cells->total.failures),
                    EstimateSource::kSignature, cells->total.trials(), prior->description};
  }
  if (prior->source == EstimateSource::kPrior) {
    return OwnModel{prior->beta, EstimateSource::kPrior, 0.0, prior->description};
  }
  return std::optional<OwnModel>();
}

Result<SuccessEstimator::Moments> SuccessEstimator::ComposeSteps(
    const ScriptMatch& match, const Context& context, int depth,
    std::vector<std::string>& stack) const {
  const std::string name = fmt::format("{}/{}", match.script->name, match.script->arity());
  if (std::find(stack.begin(), stack.end(), name) != stack.end()) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("script '{}' includes itself: {}", match.script->name,
                                 StackText(stack, name)));
  }
  if (depth >= options_.max_depth) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("steps of '{}' nest deeper than {} scripts: {}",
                                 match.script->name, options_.max_depth,
                                 StackText(stack, name)));
  }
  stack.push_back(name);
  Factors factors;
  // Collects the factors of one script's steps: a step with a model of its own is one
  // factor (its exponent counts its occurrences); a script without one is expanded.
  std::function<Result<void>(const ScriptMatch&, int)> collect =
      [&](const ScriptMatch& current, int current_depth) -> Result<void> {
    for (const Step& step : current.script->steps) {
      if (step.kind != Step::Kind::kAction) {
        return MakeError(ErrorCode::kUnsupported,
                         fmt::format("{}: the '{}' step of '{}' is not supported yet by the "
                                     "success estimator",
                                     step.location.ToString(), ToString(step.kind),
                                     current.script->name));
      }
      Term ground = Substitute(step.action, current.bindings);
      auto signature = Signature::FromTerm(ground);
      if (!signature) {
        return std::unexpected(signature.error().WithContext(step.location.ToString()));
      }
      auto own = OwnModelOf(*signature, context, current_depth + 1, stack);
      if (!own) return std::unexpected(own.error());
      Factor& factor = factors[signature->key()];
      if (*own) {
        factor.beta = (*own)->beta;
        factor.n = (*own)->n;
        ++factor.exponent;
        continue;
      }
      auto sub = library_.Find(ground);
      if (!sub) {
        return MakeError(ErrorCode::kNotFound,
                         fmt::format("{}: step '{}' names no action of the library",
                                     step.location.ToString(), ground.ToString()));
      }
      if (sub->script->primitive) {
        factor.beta = BetaBernoulli();  // level 5: nothing known
        ++factor.exponent;
        continue;
      }
      factors.erase(signature->key());
      const std::string sub_name = fmt::format("{}/{}", sub->script->name, sub->script->arity());
      if (std::find(stack.begin(), stack.end(), sub_name) != stack.end()) {
        return MakeError(ErrorCode::kLimitExceeded,
                         fmt::format("script '{}' includes itself: {}", sub->script->name,
                                     StackText(stack, sub_name)));
      }
      if (current_depth + 1 >= options_.max_depth) {
        return MakeError(ErrorCode::kLimitExceeded,
                         fmt::format("steps of '{}' nest deeper than {} scripts: {}",
                                     match.script->name, options_.max_depth,
                                     StackText(stack, sub_name)));
      }
      stack.push_back(sub_name);
      auto nested = collect(*sub, current_depth + 1);
      stack.pop_back();
      if (!nested) return nested;
    }
    return Ok();
  };
  auto collected = collect(match, depth);
  stack.pop_back();
  if (!collected) return std::unexpected(collected.error());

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

Result<SuccessEstimate> SuccessEstimator::Estimate(const Term& action,
                                                   const Context& context) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  auto signature = Signature::FromTerm(action);
  if (!signature) return std::unexpected(signature.error());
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
  SuccessEstimate estimate;
  estimate.action = action.ToString();
  estimate.context = context;
  std::vector<std::string> stack;
  auto own = OwnModelOf(*signature, context, 0, stack);
  if (!own) return std::unexpected(own.error());
  if (*own) {
    Summarize((*own)->beta, options_.level, options_.threshold, estimate);
    estimate.source = (*own)->source;
    estimate.n = (*own)->n;
    estimate.prior = (*own)->prior;
    estimate.exact = true;
    return estimate;
  }
  if (match->script->primitive) {
    Summarize(BetaBernoulli(), options_.level, options_.threshold, estimate);
    estimate.source = EstimateSource::kDefault;
    estimate.prior = "default prior Beta(1, 1) for a primitive";
    return estimate;
  }
  auto moments = ComposeSteps(*match, context, 0, stack);
  if (!moments) return std::unexpected(moments.error());
  double mean = std::clamp(moments->mean, 1e-12, 1.0 - 1e-12);
  double variance = std::max(moments->second - moments->mean * moments->mean, 0.0);
  Summarize(BetaBernoulli::MomentMatched(mean, variance), options_.level, options_.threshold,
            estimate);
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
