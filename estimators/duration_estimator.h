// The duration estimate of an action by the same back-off chain as success:
//   1. context   the cell of the one feature asked (or of the exact context when
//                several are asked), with a prior centred on the signature level's
//                posterior and a pooling strength fitted by empirical Bayes over the
//                sibling cells;
//   2. signature its own runs over all contexts, on its prior; when sibling signatures
//                of its action have runs, that prior is centred on the action level
//                with a strength fitted by empirical Bayes over the signatures;
//   3. action    a signature without runs of its own: that pooled prior, or (with only
//                one other signature recorded) the runs of its action on its prior;
//   4. composed  a script's steps: the sum of their durations (Fenton–Wilkinson:
//                a log-normal with the sum's mean and variance); steps with control
//                steps have no such sum (EstimateOwn says so): their plan's Monte Carlo
//                gives it;
//   prior / default: the library's duration_prior alone, else a weak default.
// Successful and failed runs are kept apart (Options::failures); time-outs and
// cancellations are right-censored success durations, always included. A censored fit
// that fails falls back to the parent level (context -> signature -> action -> prior),
// which `source` reports and `note` explains; no estimate is NaN.
#ifndef SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_
#define SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "estimators/censored_duration_fit.h"
#include "estimators/duration_estimate.h"
#include "estimators/duration_estimate_memo.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/library_limits.h"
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
  // Default 32 (kMaxScriptDepth, which the library loader enforces). Deepest nesting
  // of scripts expanded during composition.
  int max_depth = kMaxScriptDepth;
  // Iterations and grid of every censored fit (estimators/censored_duration_fit.h).
  CensoredFitOptions censored_fit;

  [[nodiscard]] Result<void> Validate() const;
};

// The normal-normal empirical-Bayes pooling of cell means: cell means of log duration
// xbar_c ~ Normal(parent_mean, tau^2 + sigma^2 / n_c), with sigma^2 the parent's
// E[sigma^2]; tau maximizes that marginal likelihood (Brent's method on log tau over
// [1e-4, 10]). Cells with count < 1 are ignored. Returns tau, or nullopt with fewer
// than two cells.
struct CellMean {
  double mean = 0.0;   // xbar_c, log seconds
  double count = 0.0;  // n_c: runs, or the effective runs of a censored cell
};
std::optional<double> FitBetweenCellSd(const std::vector<CellMean>& cells,
                                       double parent_mean, double within_variance);

// The censoring-aware mean of one cell for FitBetweenCellSd: the maximum-likelihood mu
// of log duration with sigma fixed (at the parent's), from the uncensored runs and the
// right-censored c_j,
//   l(mu) = -n (xbar - mu)^2 / (2 sigma^2) + sum_j log Q((c_j - mu) / sigma),
// concave in mu (Newton with backtracking from xbar), and as count its Fisher
// information in runs, n + sum_j lambda(z_j) (lambda(z_j) - z_j), lambda the inverse
// Mills ratio: a censored run counts as less than one run. Without censored runs it
// is {xbar, n}. Returns nullopt with fewer than one uncensored run (the likelihood of
// censored runs alone has no maximum) or a sigma that is not positive and finite.
std::optional<CellMean> CensoredCellMean(const LogDurationStats& uncensored,
                                         std::span<const double> censored_log_durations,
                                         double sigma);

// Thread-safe over a model not written meanwhile. Long-lived: every cell's estimate
// (a censored fit costs milliseconds) is remembered by its inputs
// (DurationEstimateMemo) and each signature's pooled prior until the model's version
// changes, so a question asked again refits nothing whose data did not change.
class DurationEstimator {
 public:
  // `library` and `model` must outlive the estimator.
  DurationEstimator(const ActionLibrary& library, const PerformanceModel& model,
                    DurationOptions options = {});

  // The duration estimate of a ground action in `context`, when this chain can give
  // one: nullopt for a script without runs or duration_prior of its own whose steps
  // (or those of a sub-script composed in turn) include control steps, whose time
  // depends on outcomes: that duration is its plan's (plans/plan_assessor.h). Errors:
  // kNotFound for an unknown action; kInvalidArgument for a term with variables or bad
  // options; kLimitExceeded for composition deeper than max_depth.
  [[nodiscard]] Result<std::optional<DurationEstimate>> EstimateOwn(
      const Term& action, const Context& context = {}) const;

  // EstimateOwn for a caller that needs an answer: its errors, and kUnsupported where
  // EstimateOwn has none.
  [[nodiscard]] Result<DurationEstimate> Estimate(const Term& action,
                                                  const Context& context = {}) const;

  // The base prior duration model of a signature: FromPrior(duration_prior), else (a
  // script) its composed duration weighted like one run, else the weak default; not
  // the pooled prior of level 2. Errors (kInvalidArgument) for a bad duration_prior,
  // naming it.
  [[nodiscard]] Result<LogNormalDurationModel> PriorOf(const Signature& signature) const;

  const DurationOptions& options() const { return options_; }
  // The memo of cell estimates (its hit and miss counts, for tests).
  const DurationEstimateMemo& memo() const { return memo_; }

 private:
  // A signature's prior with its provenance.
  struct SignaturePrior {
    LogNormalDurationModel model;
    // kPrior, kComposed or kDefault for the base prior; kAction when pooled.
    EstimateSource source = EstimateSource::kDefault;
    // "pooled over 3 signatures of look/1: centred on their median 0.5 s, ...".
    std::string description;
    // Why pooling was not used, when it was tried and was not.
    std::string note;
  };
  // The pooled prior of one cell among its siblings, centred on `parent` (a posterior):
  //   mu_cell | sigma^2 ~ Normal(E[mu_parent], sigma^2 / kappa),
  //   kappa = E[sigma^2] / (tau^2 + Var[mu_parent]), in [1e-3, kappa_parent],
  // sigma^2 ~ InvGamma(2, E[sigma^2]) (E[sigma^2] the parent's, weighed like 4 runs),
  // tau fitted by FitBetweenCellSd over the siblings' CensoredCellMean. The prior
  // variance of mu_cell is the between-cell spread plus the parent's own uncertainty,
  // so the prior is never worth more runs than the parent has. nullopt with fewer
  // than two siblings with an uncensored run; *cells_used receives how many were used.
  std::optional<LogNormalDurationModel> PooledPrior(
      const NormalInverseGamma& parent, const std::vector<const CellStats*>& siblings,
      std::size_t* cells_used) const;
  // PriorOf with its source (kPrior, kComposed or kDefault).
  Result<SignaturePrior> BasePriorOf(const Signature& signature) const;
  // `base` or, for a signature with arguments whose action has at least two recorded
  // signatures of its arity with runs, the prior pooled towards the action's posterior
  // (`base` updated with all their runs), source kAction.
  Result<SignaturePrior> SignaturePriorOf(const Signature& signature,
                                          const SignaturePrior& base) const;
  // The next-duration estimate of `cell` under `prior` (uncensored and censored runs of
  // the kind asked), with `source` set; from the memo when these inputs were seen.
  // Without `summaries` only the parameters, mean and median are meaningful (no
  // quantiles, no P(within)): what a parent level used as a centre needs.
  Result<DurationEstimate> FromCell(const LogNormalDurationModel& prior,
                                    const CellStats& cell, EstimateSource source,
                                    bool summaries = true) const;
  // The estimate of a signature's prior alone, with its source.
  Result<DurationEstimate> PriorOnly(const SignaturePrior& prior) const;
  const LogDurationStats& Uncensored(const CellStats& cell) const;
  std::span<const double> Censored(const CellStats& cell) const;
  Result<std::optional<DurationEstimate>> OwnEstimate(const Signature& signature,
                                                      const Context& context) const;
  // OwnEstimate's levels. The parent of the signature level: the action (`prior` when
  // it is pooled over the action, else the runs of every signature of the action on
  // `base`), else `base` alone. `failed` says why the signature level did not answer,
  // for the note; empty when the signature has no runs, and then nullopt rather than
  // the prior alone.
  Result<std::optional<DurationEstimate>> ParentLevel(const Signature& signature,
                                                      const SignaturePrior& base,
                                                      const SignaturePrior& prior,
                                                      const std::string& failed) const;
  // The context level below `signature_level` (the estimate from the signature's
  // `cells`): the cell of `context` on a prior pooled over its siblings, else
  // `signature_level` with a note saying why.
  Result<std::optional<DurationEstimate>> ContextLevel(
      const SignatureCells& cells, const Context& context,
      DurationEstimate signature_level) const;
  // The estimate of `prior` alone, with `why` added to its note.
  Result<std::optional<DurationEstimate>> PriorAlone(const SignaturePrior& prior,
                                                     const std::string& why) const;
  // The runs of the kind asked in `cell`, uncensored and censored.
  double RunCount(const CellStats& cell) const;
  // The Fenton–Wilkinson sum of a script's steps; nullopt at a control step.
  Result<std::optional<DurationEstimate>> Compose(const ScriptMatch& match,
                                                  const Context& context, int depth,
                                                  std::vector<std::string>& stack) const;
  Result<std::optional<DurationEstimate>> EstimateWithDepth(
      const Term& action, const Context& context, int depth,
      std::vector<std::string>& stack) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  DurationOptions options_;
  DurationEstimateMemo memo_;
  // SignaturePriorOf's answers by signature key, for the model's version
  // prior_cache_version_ (a sibling's new run changes the pooled prior).
  mutable std::mutex prior_cache_mutex_;
  mutable std::uint64_t prior_cache_version_ = 0;
  struct Priors {
    SignaturePrior base;    // BasePriorOf
    SignaturePrior pooled;  // SignaturePriorOf(base)
  };
  // BasePriorOf and SignaturePriorOf of `signature`, from prior_cache_ when the model's
  // version has not changed since they were made.
  Result<std::shared_ptr<const Priors>> PriorsOf(const Signature& signature) const;
  mutable std::map<std::string, std::shared_ptr<const Priors>, std::less<>> prior_cache_;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_DURATION_ESTIMATOR_H_
