#include "estimators/success_estimator.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "model/number_format.h"


namespace selfassess {
namespace {

double Logit(double p) {
  p = std::clamp(p, 1e-9, 1.0 - 1e-9);
  return std::log(p / (1.0 - p));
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
  if (!(logistic_base_sd > 0.0) || !(logistic_coefficient_sd > 0.0) ||
      !std::isfinite(logistic_base_sd) || !std::isfinite(logistic_coefficient_sd)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "the logistic model's prior sds must be positive and finite");
  }
  return pooling.Validate();
}

SuccessEstimator::SuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                                   EstimatorOptions options, const ComposedPrior* composition)
    : library_(library),
      model_(model),
      options_(std::move(options)),
      composition_(composition),
      options_valid_(options_.Validate()) {}

void SuccessEstimator::ClearCachesIfStale() const {
  if (cache_version_ == model_.version()) return;
  concentration_cache_.clear();
  logistic_cache_.clear();
  prior_cache_.clear();
  cache_version_ = model_.version();
}

std::uint64_t SuccessEstimator::summary_hits() const {
  std::lock_guard lock(cache_mutex_);
  return summary_hits_;
}

std::uint64_t SuccessEstimator::prior_hits() const {
  std::lock_guard lock(cache_mutex_);
  return prior_hits_;
}

void SuccessEstimator::SummarizeRemembered(const BetaBernoulli& beta, bool highest_density,
                                           SuccessEstimate& estimate) const {
  const std::tuple<std::uint64_t, std::uint64_t, bool> key{
      std::bit_cast<std::uint64_t>(beta.alpha()), std::bit_cast<std::uint64_t>(beta.beta()),
      highest_density};
  {
    std::lock_guard lock(cache_mutex_);
    if (auto it = summary_cache_.find(key); it != summary_cache_.end()) {
      ++summary_hits_;
      const Summary& summary = it->second;
      estimate.mean = summary.mean;
      estimate.sd = summary.sd;
      estimate.level = options_.level;
      estimate.interval = summary.interval;
      estimate.hdi = summary.hdi;
      estimate.alpha = beta.alpha();
      estimate.beta = beta.beta();
      estimate.threshold = options_.threshold;
      estimate.probability_above = summary.probability_above;
      return;
    }
  }
  Summarize(beta, options_.level, options_.threshold, highest_density, estimate);
  std::lock_guard lock(cache_mutex_);
  if (summary_cache_.size() >= kMaxSummaries) summary_cache_.clear();
  summary_cache_.insert_or_assign(key, Summary{estimate.mean, estimate.sd, estimate.interval,
                                               estimate.hdi, estimate.probability_above});
}

std::optional<ConcentrationFit> SuccessEstimator::CachedConcentration(
    const std::string& key, const std::vector<BinomialCounts>& cells, double mean) const {
  std::string full_key = fmt::format("{}@{:.17g}", key, mean);
  std::lock_guard lock(cache_mutex_);
  ClearCachesIfStale();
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
  ClearCachesIfStale();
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
  return PriorOf(signature, 0);
}

std::vector<BinomialCounts> SuccessEstimator::SiblingsWithRuns(const Signature& signature) const {
  std::vector<BinomialCounts> siblings;
  if (signature.arity() == 0) return siblings;
  for (const Signature& sibling : model_.SignaturesOf(signature.action())) {
    if (sibling.arity() != signature.arity()) continue;
    const CellStats& total = model_.Find(sibling)->total;
    if (total.trials() <= 0.0) continue;
    siblings.push_back({total.successes, total.failures});
  }
  return siblings;
}

Result<SignaturePrior> SuccessEstimator::BasePriorOf(const ScriptMatch& match, int depth) const {
  const ActionScript& script = *match.script;
  if (script.primitive) {
    return SignaturePrior{BetaBernoulli(), EstimateSource::kDefault,
                          "default prior Beta(1, 1) for a primitive", 0.0, ""};
  }
  if (composition_ == nullptr) {
    return SignaturePrior{BetaBernoulli(), EstimateSource::kDefault,
                          "uniform prior Beta(1, 1): no composition of its steps was given",
                          0.0, ""};
  }
  auto composed = composition_->Compose(Substitute(script.Head(), match.bindings), depth);
  if (!composed) return std::unexpected(composed.error());
  if (!composed->moments) {
    return SignaturePrior{BetaBernoulli(), EstimateSource::kDefault,
                          fmt::format("uniform prior Beta(1, 1): its plan has no exact "
                                      "composition without beliefs ({})",
                                      composed->why_not),
                          0.0, ""};
  }
  const ComposedMoments& moments = *composed->moments;
  const double mean = std::clamp(moments.mean, 1e-12, 1.0 - 1e-12);
  const double variance = std::max(moments.second_moment - moments.mean * moments.mean, 0.0);
  BetaBernoulli beta = BetaBernoulli::MomentMatched(mean, variance);
  if (beta.strength() > options_.composed_prior_max_strength) {
    beta = *BetaBernoulli::FromMeanStrength(mean, options_.composed_prior_max_strength);
  }
  return SignaturePrior{beta, EstimateSource::kComposed,
                        fmt::format("composed from its steps, mean {}, strength {}", WrittenNumber(mean),
                                    WrittenNumber(beta.strength())),
                        0.0, ""};
}

Result<SignaturePrior> SuccessEstimator::PriorOf(const Signature& signature, int depth) const {
  // A prior depends on the library, the model and (through the composition of a
  // script's steps, made without beliefs) on nothing else: kept for the model's version.
  std::pair<std::string, int> key{signature.key(), depth};
  {
    std::lock_guard lock(cache_mutex_);
    ClearCachesIfStale();
    if (auto it = prior_cache_.find(key); it != prior_cache_.end()) {
      ++prior_hits_;
      return it->second;
    }
  }
  const std::uint64_t version = model_.version();
  auto prior = MakePriorOf(signature, depth);
  if (!prior) return prior;
  std::lock_guard lock(cache_mutex_);
  ClearCachesIfStale();
  if (cache_version_ == version) prior_cache_.insert_or_assign(std::move(key), *prior);
  return prior;
}

Result<SignaturePrior> SuccessEstimator::MakePriorOf(const Signature& signature,
                                                     int depth) const {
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
                                      WrittenNumber(script.prior->mean), WrittenNumber(script.prior->strength)),
                          0.0, ""};
  }
  if (depth > options_.max_depth) {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("the priors of '{}' nest deeper than {} scripts",
                                 signature.key(), options_.max_depth));
  }
  // The base prior: the composition of a script's steps (capped), or Beta(1, 1). A
  // script without a composition keeps the uniform prior, unpooled.
  auto base = BasePriorOf(*match, depth);
  if (!base || (!script.primitive && base->source == EstimateSource::kDefault)) return base;
  // Level 3: centred on the action pooled over its arguments, concentration by
  // empirical Bayes over the sibling signatures that have data.
  std::vector<BinomialCounts> siblings = SiblingsWithRuns(signature);
  if (siblings.size() < 2) return base;
  double successes = 0.0;
  double trials = 0.0;
  for (const BinomialCounts& sibling : siblings) {
    successes += sibling.successes;
    trials += sibling.successes + sibling.failures;
  }
  const double mean = (base->beta.alpha() + successes) / (base->beta.strength() + trials);
  auto fit = CachedConcentration(fmt::format("args:{}/{}", signature.action(), signature.arity()),
                                 siblings, mean);
  if (!fit || !fit->converged) {
    base->note = fmt::format("pooling over the arguments of {} did not converge{}; its own "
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
                  siblings.size(), signature.action(), signature.arity(), WrittenNumber(mean),
                  WrittenNumber(fit->concentration)),
      trials, ""};
}

Result<std::optional<SuccessEstimator::Level>> SuccessEstimator::SignatureLevel(
    const Signature& signature, int depth) const {
  const SignatureCells* cells = model_.Find(signature);
  const bool has_runs = cells != nullptr && cells->total.trials() > 0;
  // Without runs of its own the signature has a model only by an explicit prior or by
  // pooling over at least two siblings with runs: otherwise its prior (which may be a
  // costly composition) is not needed here.
  if (!has_runs && SiblingsWithRuns(signature).size() < 2) {
    auto match = library_.Find(signature.term());
    if (match && !match->script->prior) return std::optional<Level>();
  }
  auto prior = PriorOf(signature, depth);
  if (!prior) return std::unexpected(prior.error());
  if (has_runs) {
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

SuccessEstimator::Level SuccessEstimator::FallBack(Level parent, std::string why) {
  parent.note = parent.note.empty() ? why : parent.note + "; " + why;
  return parent;
}

SuccessEstimator::Level SuccessEstimator::ContextLevel(const Signature& signature,
                                                       const Context& context,
                                                       Level parent) const {
  const SignatureCells* cells = model_.Find(signature);
  if (cells == nullptr) {
    return FallBack(std::move(parent),
                    fmt::format("no experience of {} in any context", signature.key()));
  }
  if (context.size() == 1 && !context.HasNumeric()) {
    return FeatureCellLevel(signature, context.features().front(), *cells,
                            std::move(parent));
  }
  // Several features, or a numeric one: the logistic context model.
  return LogisticLevel(signature, context, *cells, std::move(parent));
}

SuccessEstimator::Level SuccessEstimator::FeatureCellLevel(const Signature& signature,
                                                           const Feature& feature,
                                                           const SignatureCells& cells,
                                                           Level parent) const {
  const double parent_mean = parent.beta.Mean();
  auto cell = cells.by_feature.find(feature);
  if (cell == cells.by_feature.end() || cell->second.trials() <= 0.0) {
    return FallBack(std::move(parent),
                    fmt::format("no experience with {}: answered without context",
                                feature.ToString()));
  }
  std::vector<BinomialCounts> siblings;
  for (const auto& [other, stats] : cells.by_feature) {
    if (other.name == feature.name && stats.trials() > 0.0) {
      siblings.push_back({stats.successes, stats.failures});
    }
  }
  if (siblings.size() < 2) {
    return FallBack(std::move(parent),
                    fmt::format("{} is the only {} value seen, so the context cell "
                                "equals the signature level",
                                feature.value.ToString(), feature.name));
  }
  auto fit = CachedConcentration(
      fmt::format("context:{}:{}", signature.key(), feature.name), siblings, parent_mean);
  if (!fit || !fit->converged) {
    return FallBack(std::move(parent),
                    fmt::format("pooling over {} values did not converge{}: answered by "
                                "the signature level",
                                feature.name, fit ? " (" + fit->message + ")" : ""));
  }
  auto prior = BetaBernoulli::FromMeanStrength(parent_mean, fit->concentration);
  if (!prior) return FallBack(std::move(parent), "the pooled prior is degenerate");
  Level level;
  level.beta = prior->Updated(cell->second.successes, cell->second.failures);
  level.source = EstimateSource::kContext;
  level.n = cell->second.trials();
  level.prior = fmt::format(
      "centred on the signature level (mean {}), concentration {} "
      "fitted by empirical Bayes over {} {} values",
      WrittenNumber(parent_mean), WrittenNumber(fit->concentration), siblings.size(),
      feature.name);
  return level;
}

SuccessEstimator::Level SuccessEstimator::LogisticLevel(const Signature& signature,
                                                        const Context& context,
                                                        const SignatureCells& cells,
                                                        Level parent) const {
  const double parent_mean = parent.beta.Mean();
  std::vector<ContextCounts> data;
  bool has_features = false;
  for (const auto& [recorded, stats] : cells.by_context) {
    if (stats.trials() <= 0.0) continue;
    has_features = has_features || !recorded.empty();
    data.push_back({recorded, stats.successes, stats.failures});
  }
  if (!has_features) {
    return FallBack(
        std::move(parent),
        fmt::format("{} was never recorded with context features", signature.key()));
  }
  auto fitted = CachedLogistic("logistic:" + signature.key(), data, Logit(parent_mean));
  if (!fitted) {
    return FallBack(std::move(parent),
                    fmt::format("the logistic context model cannot be fitted ({}): "
                                "answered by the signature level",
                                fitted.error().message));
  }
  const std::shared_ptr<const LogisticContextModel>& model = *fitted;
  if (!model->converged()) {
    return FallBack(
        std::move(parent),
        fmt::format("the logistic context fit did not converge ({}): answered "
                    "by the signature level",
                    model->message()));
  }
  LogisticContextModel::Prediction prediction = model->Predict(context, options_.level);
  auto beta = BetaBernoulli::FromAlphaBeta(prediction.alpha, prediction.beta);
  if (!beta || !std::isfinite(prediction.mean)) {
    return FallBack(std::move(parent), "the logistic prediction is degenerate");
  }
  Level level;
  level.beta = *beta;
  level.source = EstimateSource::kLogistic;
  level.n = model->observations();
  level.exact = false;
  level.logistic = prediction;
  level.prior = fmt::format(
      "logistic model over {} contexts, intercept centred on the "
      "signature's log-odds {}",
      data.size(), WrittenNumber(Logit(parent_mean)));
  if (prediction.extrapolated) {
    level.note =
        "the context holds a feature or value never seen with this action: its "
        "effect is the prior's";
  }
  return level;
}

Result<std::optional<SuccessEstimator::Level>> SuccessEstimator::OwnLevel(
    const Signature& signature, const Context& context, int depth) const {
  auto level = SignatureLevel(signature, depth);
  if (!level || !*level) return level;
  if (context.empty()) return level;
  return std::optional<Level>(ContextLevel(signature, context, std::move(**level)));
}

Result<ScriptMatch> SuccessEstimator::Resolve(const Term& action) const {
  if (!options_valid_) return std::unexpected(options_valid_.error());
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
  SummarizeRemembered(level.beta, options_.highest_density && !level.logistic, estimate);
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
    const Term& action, const Context& context, int depth) const {
  auto match = Resolve(action);
  if (!match) return std::unexpected(match.error());
  auto own = OwnLevel(Signature(action), context, depth);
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
  auto own = EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  if (*own) return std::move(**own);
  // No model of its own: its prior, with nothing pooled (or it would have one).
  auto prior = PriorOf(Signature(action));
  if (!prior) return std::unexpected(prior.error());
  SuccessEstimate estimate;
  estimate.action = action.ToString();
  estimate.context = context;
  SummarizeRemembered(prior->beta, options_.highest_density, estimate);
  estimate.source = prior->source;
  estimate.prior = prior->description;
  estimate.note = prior->note;
  estimate.exact = prior->source != EstimateSource::kComposed;
  return estimate;
}

}  // namespace selfassess
