// The duration estimate of an action by the same back-off chain as success:
//   1. context   the cell of the one feature asked (or of the exact context when
//                several are asked), with a prior centred on the signature level and a
//                pooling strength fitted by empirical Bayes over the sibling cells;
//   2. signature its own runs over all contexts, on its prior;
//   3. action    the runs of every signature of its action;
//   4. composed  a script's steps: the sum of their durations (Fenton–Wilkinson:
//                a log-normal with the sum's mean and variance);
//   prior / default: the library's duration_prior alone, else a weak default.
// Successful and failed runs are kept apart (Options::failures); time-outs and
// cancellations are right-censored success durations, always included.
#ifndef SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_
#define SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_

#include <optional>
#include <string>
#include <vector>

#include "estimators/duration_estimate.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/duration_model.h"
#include "model/error.h"
#include "model/performance_model.h"
#include "model/signature.h"
#include "model/term.h"

namespace selfassess {

struct DurationOptions {
  // Default 0.1, 0.5, 0.9. Quantile levels reported, each in (0, 1).
  std::vector<double> quantiles = {kDefaultDurationQuantiles.begin(),
                                   kDefaultDurationQuantiles.end()};
  // Default none. When set, P(done within this many seconds) is reported.
  std::optional<double> within_s;
  // Default false. True: the durations of failed runs instead of successful ones.
  bool failures = false;
  // Default 32. Deepest nesting of scripts expanded during composition.
  int max_depth = 32;

  [[nodiscard]] Result<void> Validate() const;
};

// The normal-normal empirical-Bayes pooling of cell means: cell means of log duration
// xbar_c ~ Normal(parent_mean, tau^2 + sigma^2 / n_c), with sigma^2 the parent's
// E[sigma^2]; tau maximizes that marginal likelihood (Brent's method on log tau).
// Returns tau, or nullopt with fewer than two cells.
struct CellMean {
  double mean = 0.0;   // xbar_c, log seconds
  double count = 0.0;  // n_c uncensored runs
};
std::optional<double> FitBetweenCellSd(const std::vector<CellMean>& cells, double parent_mean,
                                       double within_variance);

class DurationEstimator {
 public:
  // `library` and `model` must outlive the estimator.
  DurationEstimator(const ActionLibrary& library, const PerformanceModel& model,
                    DurationOptions options = {});

  // The duration estimate of a ground action in `context`. Errors: kNotFound for an
  // unknown action; kInvalidArgument for a term with variables or bad options;
  // kUnsupported for control steps (the plan estimator composes those);
  // kLimitExceeded for composition deeper than max_depth.
  [[nodiscard]] Result<DurationEstimate> Estimate(const Term& action,
                                                  const Context& context = {}) const;

  // The prior duration model of a signature: FromPrior(duration_prior), else the weak
  // default. Errors (kInvalidArgument) for a bad duration_prior, naming it.
  [[nodiscard]] Result<LogNormalDurationModel> PriorOf(const Signature& signature) const;

  const DurationOptions& options() const { return options_; }

 private:
  Result<std::optional<DurationEstimate>> OwnEstimate(const Signature& signature,
                                                      const Context& context) const;
  Result<DurationEstimate> Compose(const ScriptMatch& match, const Context& context,
                                   int depth, std::vector<std::string>& stack) const;
  Result<DurationEstimate> EstimateWithDepth(const Term& action, const Context& context,
                                             int depth, std::vector<std::string>& stack) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  DurationOptions options_;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_
