// The success estimate of an action by the back-off chain of DESIGN.md section 5:
// the signature's own model (its experience on its prior), else the composition of
// its steps, else Beta(1, 1) for a primitive with nothing known. Read-only over the
// library and the performance model; thread-compatible (const methods only).
#ifndef SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_
#define SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_

#include <optional>
#include <string>
#include <vector>

#include "estimators/success_estimate.h"
#include "model/action_library.h"
#include "model/beta_bernoulli.h"
#include "model/context.h"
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
  // Default 2. A script without an explicit prior uses the moment-matched Beta of its
  // composed steps as its prior, capped at this strength (pseudo-observations) so its
  // own experience soon dominates.
  double composed_prior_max_strength = 2.0;
  // Default 32. Deepest nesting of scripts expanded during composition.
  int max_depth = 32;

  [[nodiscard]] Result<void> Validate() const;
};

// The Beta prior of one signature and where it came from.
struct SignaturePrior {
  BetaBernoulli beta;
  EstimateSource source = EstimateSource::kDefault;  // kPrior, kComposed or kDefault
  std::string description;  // "library prior mean 0.9, strength 5"
};

class SuccessEstimator {
 public:
  // `library` and `model` must outlive the estimator.
  SuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                   EstimatorOptions options = {});

  // The success estimate of a ground action term (dance, raise(arms)) in `context`.
  // Errors: kNotFound for an action the library does not know; kInvalidArgument for a
  // term with variables; kUnsupported for control steps this version cannot compose;
  // kLimitExceeded when the steps nest deeper than max_depth or a script includes itself.
  [[nodiscard]] Result<SuccessEstimate> Estimate(const Term& action,
                                                 const Context& context = {}) const;

  // The prior of a signature: the library's explicit prior, else (for a script) the
  // composed Beta of its steps capped at composed_prior_max_strength, else Beta(1, 1).
  [[nodiscard]] Result<SignaturePrior> PriorOf(const Signature& signature) const;

  const EstimatorOptions& options() const { return options_; }
  const ActionLibrary& library() const { return library_; }
  const PerformanceModel& model() const { return model_; }

 private:
  // The signature's own Beta (prior + experience) when it has information of its own.
  struct OwnModel {
    BetaBernoulli beta;
    EstimateSource source;
    double n;
    std::string prior;
  };
  Result<std::optional<OwnModel>> OwnModelOf(const Signature& signature, const Context& context,
                                             int depth, std::vector<std::string>& stack) const;
  // Mean and second moment of the script's success, composed over its steps, with the
  // occurrences of one signature sharing one p. `n` sums the observations behind it.
  struct Moments {
    double mean = 1.0;
    double second = 1.0;
    double n = 0.0;
  };
  Result<Moments> ComposeSteps(const ScriptMatch& match, const Context& context, int depth,
                               std::vector<std::string>& stack) const;
  Result<SignaturePrior> PriorOf(const Signature& signature, int depth,
                                 std::vector<std::string>& stack) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  EstimatorOptions options_;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATOR_H_
