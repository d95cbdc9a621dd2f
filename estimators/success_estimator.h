// The success estimate of an action by the back-off chain of DESIGN.md section 5:
//   1. context   the signature's cell for the one feature asked (floor=carpet), with a
//                prior centred on the signature level and a concentration fitted by
//                empirical Bayes over that feature's other values;
//      logistic  several features at once (or a numeric one): a Bayesian logistic model
//                of the signature over every context it has seen;
//   2. signature its own experience over all contexts, on its prior;
//   3. action    pooled over the arguments: a signature's prior is centred on its action
//                (raise(?part)), with a concentration fitted over the sibling signatures;
//   prior        the library's explicit `prior:`, honoured exactly;
//   composed     a script's prior without one: its steps' composition, capped in
//                strength, handed in through estimators/composed_prior.h (plans/ builds
//                and composes the plan; this estimator never does);
//   default      a primitive with nothing known: Beta(1, 1).
// The answer for a whole script without a model of its own (the composition of its
// plan, exact or sampled) is the plan assessor's (plans/plan_assessor.h). A fit that
// does not converge falls back to the parent level and says so in `note`.
// Read-only over the library and the model; thread-safe (fits are cached under a lock
// and invalidated when the model changes).
#ifndef SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_
#define SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "estimators/composed_prior.h"
#include "estimators/empirical_bayes.h"
#include "estimators/logistic_context.h"
#include "estimators/success_estimate.h"
#include "model/action_library.h"
#include "model/beta_bernoulli.h"
#include "model/context.h"
#include "model/library_limits.h"
#include "model/error.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"

namespace selfassess {

struct EstimatorOptions {
  // Default 0.9. Credible level of every interval reported.
  double level = 0.9;
  // Default none. When set, estimates also report P(p > threshold).
  std::optional<double> threshold;
  // Default true. The highest-density interval costs over a hundred quantile
  // evaluations (about 80 us against 10 us for the rest of a query); callers on a hot
  // path that only need the equal-tailed interval turn it off.
  bool highest_density = true;
  // Default 2. A script without an explicit prior uses the moment-matched Beta of its
  // composed steps as its prior, capped at this strength (pseudo-observations) so its
  // own experience soon dominates.
  double composed_prior_max_strength = 2.0;
  // Default 32 (kMaxScriptDepth, which the library loader enforces). Deepest nesting
  // of scripts whose priors are asked for one another (a script's composed prior needs
  // its steps' models, whose priors may be composed in turn); deeper is
  // kLimitExceeded.
  int max_depth = kMaxScriptDepth;
  // Hyperprior and limits of the empirical-Bayes concentration fits (levels 1 and 3).
  EmpiricalBayesOptions pooling;
  // Default 1.5 and 1.0. Prior sds of the logistic context model's intercept (around
  // the signature's log-odds) and of each feature coefficient.
  double logistic_base_sd = 1.5;
  double logistic_coefficient_sd = 1.0;

  [[nodiscard]] Result<void> Validate() const;
};

// The Beta prior of one signature and where it came from.
struct SignaturePrior {
  BetaBernoulli beta;
  EstimateSource source = EstimateSource::kDefault;  // kPrior, kAction, kComposed, kDefault
  std::string description;  // "library prior mean 0.9, strength 5"
  double n = 0.0;           // observations behind a pooled prior
  std::string note;         // why pooling was not used, when it was not
};

class SuccessEstimator {
 public:
  // `library`, `model` and `composition` must outlive the estimator. `composition`
  // gives the composed prior of a script without an explicit one; null, such a
  // script's prior is Beta(1, 1) (its note says why).
  SuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                   EstimatorOptions options = {}, const ComposedPrior* composition = nullptr);

  // The success estimate of a ground action term (dance, raise(arms)) in `context`:
  // its own model (EstimateOwn) when the chain has one, else its prior (PriorOf: for a
  // primitive Beta(1, 1), source kDefault; for a script its composed prior, source
  // kComposed). Errors: kNotFound for an action the library does not know;
  // kInvalidArgument for a term with variables or invalid options; kLimitExceeded when
  // priors nest deeper than max_depth; the composition's errors.
  [[nodiscard]] Result<SuccessEstimate> Estimate(const Term& action,
                                                 const Context& context = {}) const;

  // The estimate of a ground action when the chain has information of its own for it
  // (levels 1-3, or an explicit prior); nullopt when it has none (a script's answer is
  // then its plan's, a primitive's Beta(1, 1)). `depth`: how many scripts deep the
  // question is asked (the plan builder passes its nesting, so that priors composed
  // inside priors stop at max_depth). Errors as Estimate().
  [[nodiscard]] Result<std::optional<SuccessEstimate>> EstimateOwn(
      const Term& action, const Context& context = {}, int depth = 0) const;

  // The prior of a signature: the library's explicit prior; else its base prior (a
  // script's composed Beta capped at composed_prior_max_strength, a primitive's
  // Beta(1, 1)), pooled (level 3) towards its action when sibling signatures of the
  // action have data; a script without a composition keeps Beta(1, 1), unpooled.
  [[nodiscard]] Result<SignaturePrior> PriorOf(const Signature& signature) const;

  const EstimatorOptions& options() const { return options_; }
  const ActionLibrary& library() const { return library_; }
  const PerformanceModel& model() const { return model_; }
  // How many Beta summaries and signature priors were served from the caches (tests).
  std::uint64_t summary_hits() const;
  std::uint64_t prior_hits() const;

 private:
  // A Beta with its provenance: one level of the chain.
  struct Level {
    BetaBernoulli beta;
    EstimateSource source = EstimateSource::kDefault;
    double n = 0.0;
    std::string prior;
    std::string note;
    bool exact = true;
    // Set by the logistic level, whose interval comes from its own posterior.
    std::optional<LogisticContextModel::Prediction> logistic;
  };
  // PriorOf, from prior_cache_ when it was made for the model's version.
  Result<SignaturePrior> PriorOf(const Signature& signature, int depth) const;
  // PriorOf without the cache.
  Result<SignaturePrior> MakePriorOf(const Signature& signature, int depth) const;
  // The prior a script or primitive has before pooling: its composition (a script
  // with a composition given) or Beta(1, 1).
  Result<SignaturePrior> BasePriorOf(const ScriptMatch& match, int depth) const;
  // The sibling signatures of `signature` (same action and arity) that have runs.
  std::vector<BinomialCounts> SiblingsWithRuns(const Signature& signature) const;
  // Levels 2 and 3 (and an explicit prior alone); nullopt when the signature has no
  // information of its own.
  Result<std::optional<Level>> SignatureLevel(const Signature& signature, int depth) const;
  // Level 1 given the signature's level (`parent`): a context cell or the logistic
  // model, else `parent` with a note saying why.
  Level ContextLevel(const Signature& signature, const Context& context, Level parent) const;
  // ContextLevel for one categorical feature: its cell, on a prior centred on `parent`
  // with a concentration fitted by empirical Bayes over the feature's values seen.
  Level FeatureCellLevel(const Signature& signature, const Feature& feature,
                         const SignatureCells& cells, Level parent) const;
  // ContextLevel for several features or a numeric one: the logistic context model
  // over every context recorded, its intercept centred on `parent`'s log-odds.
  Level LogisticLevel(const Signature& signature, const Context& context,
                      const SignatureCells& cells, Level parent) const;
  // `parent` with `why` appended to its note: the answer when a level cannot answer.
  static Level FallBack(Level parent, std::string why);
  // The first level of the chain with information for (signature, context), or nullopt.
  Result<std::optional<Level>> OwnLevel(const Signature& signature, const Context& context,
                                        int depth) const;
  // Fills the summary fields of `estimate` from a level.
  void Fill(const Level& level, SuccessEstimate& estimate) const;
  // Summarize (estimators/success_estimate.h) with the estimator's level and
  // threshold, remembered by the Beta's exact parameters: its quantiles and
  // highest-density interval are searches (two inverse incomplete betas, some ten
  // incomplete betas), and a cell's Beta changes only when its data do, so the key
  // cannot go stale.
  void SummarizeRemembered(const BetaBernoulli& beta, bool highest_density,
                           SuccessEstimate& estimate) const;
  Result<ScriptMatch> Resolve(const Term& action) const;
  // Empties the fit caches when the model has changed since they were filled.
  // REQUIRES: cache_mutex_.
  void ClearCachesIfStale() const;
  // Cached fits (keyed by what they pool), recomputed when the model changes.
  std::optional<ConcentrationFit> CachedConcentration(const std::string& key,
                                                      const std::vector<BinomialCounts>& cells,
                                                      double mean) const;
  // The fit, or why it could not be made (an error of LogisticContextModel::Fit).
  Result<std::shared_ptr<const LogisticContextModel>> CachedLogistic(
      const std::string& key, const std::vector<ContextCounts>& data,
      double base_log_odds) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  EstimatorOptions options_;
  const ComposedPrior* composition_;
  // options_.Validate(), decided once: the options never change.
  Result<void> options_valid_;

  mutable std::mutex cache_mutex_;
  mutable std::uint64_t cache_version_ = 0;
  mutable std::map<std::string, std::optional<ConcentrationFit>> concentration_cache_;
  mutable std::map<std::string, Result<std::shared_ptr<const LogisticContextModel>>>
      logistic_cache_;
  // PriorOf's answers by (signature key, depth), for cache_version_.
  mutable std::map<std::pair<std::string, int>, SignaturePrior> prior_cache_;
  // SummarizeRemembered's answers by the bits of (alpha, beta) and whether the
  // highest-density interval was searched; emptied when it holds kMaxSummaries.
  struct Summary {
    double mean, sd;
    Interval interval, hdi;
    std::optional<double> probability_above;
  };
  static constexpr std::size_t kMaxSummaries = 1024;
  mutable std::map<std::tuple<std::uint64_t, std::uint64_t, bool>, Summary> summary_cache_;
  mutable std::uint64_t summary_hits_ = 0;
  mutable std::uint64_t prior_hits_ = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_
