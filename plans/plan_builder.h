// The plan builder: expands an action into a Plan (plans/plan.h). Each step uses
// its own model when the back-off chain has one (context, logistic, signature, pooled
// action, or an explicit prior) and becomes a leaf; a script without one is expanded
// through its steps and control steps. An `if` without `p:` is decided by the beliefs
// now (as the executor will decide it); one with `p:` gets a condition variable: its
// learned probability in that context, with `p:` as the prior mean. A `choose` picks
// its alternative now, by success (exact) or by median duration (Monte Carlo).
#ifndef SELFASSESS_PLANS_PLAN_BUILDER_H_
#define SELFASSESS_PLANS_PLAN_BUILDER_H_

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "estimators/duration_estimator.h"
#include "plans/plan.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/context.h"
#include "model/library_limits.h"
#include "model/error.h"
#include "model/hypotheses.h"
#include "model/performance_model.h"
#include "model/term.h"

namespace selfassess {

// How a `choose` step's alternatives compare now: the figure that decides, per
// alternative (by success: P(success), exact or sampled; by duration: the median
// seconds given success, sampled; +infinity for an alternative that never succeeded
// in the simulation), and the one taken (the best; the first on ties).
struct AlternativeRanking {
  ChooseBy by = ChooseBy::kSuccess;
  std::vector<double> figures;
  int chosen = 0;
};

struct PlanBuildOptions {
  // Default 32 (kMaxScriptDepth, which the library loader enforces). Deepest nesting
  // of scripts; deeper is kLimitExceeded.
  int max_depth = kMaxScriptDepth;
  // Default 200000. Most plan nodes; more is kLimitExceeded.
  std::size_t max_nodes = 200000;
  // Default 2. Prior strength (pseudo-observations) of an `if`'s p: for its condition.
  double condition_prior_strength = 2.0;
  // Default false. Expand the root through its steps even when it has its own model:
  // what the plan assessor, in situ answers, explanations and what-ifs take apart, and
  // a script's composed prior (plans/plan_composition.h).
  bool expand_root = false;
  // Default 0. Scripts already being expanded around this plan (a plan built for the
  // composed prior or the durations of a step of another plan); they count against
  // max_depth, here and in the success estimator's priors.
  int outer_depth = 0;

  [[nodiscard]] Result<void> Validate() const;
};

// The estimators of the durations of one attempt of a step, successful and failed.
struct StepDurations {
  const DurationEstimator& success;
  const DurationEstimator& failure;
};

class PlanBuilder {
 public:
  // Everything must outlive the builder. `beliefs` may be null: then every `if`
  // without p: and without a hypothesis is an error (it cannot be decided).
  // `durations` give every variable its duration parameters (a `choose ... by:
  // duration` is ranked by them even in a plan whose success alone is wanted).
  PlanBuilder(const ActionLibrary& library, const PerformanceModel& model,
              const BeliefStore* beliefs, const SuccessEstimator& success,
              const StepDurations& durations, PlanBuildOptions options = {});

  // Builds the plan of a ground action in `context` under `hypotheses`. Errors:
  // kNotFound (unknown action, or a step naming one), kInvalidArgument (a term with
  // variables, bad options, a removed step or completed count naming nothing),
  // kLimitExceeded (too deep, too large), kFailedPrecondition (an `if` that cannot be
  // decided: no beliefs given).
  [[nodiscard]] Result<Plan> Build(const Term& action, const Context& context,
                                   const Hypotheses& hypotheses = {}) const;

  // The alternative a `choose` step would take now (by success or duration) with the
  // figures behind it, as Build decides it inside a plan. Errors as Build,
  // kInvalidArgument for a step that is not a choose.
  [[nodiscard]] Result<AlternativeRanking> RankAlternatives(const Step& choose,
                                                            const Bindings& bindings,
                                                            const Context& context) const;

  // The condition variable's Beta for a conjunction in a context: Beta(p s, (1-p) s)
  // with s = condition_prior_strength, updated by the recorded observations of the
  // condition (under ConditionSignature, model/signature.h).
  BetaBernoulli ConditionBeta(const std::vector<Term>& conditions, double prior_mean,
                              const Context& context) const;

 private:
  class Expansion;
  const ActionLibrary& library_;
  const PerformanceModel& model_;
  const BeliefStore* beliefs_;
  const SuccessEstimator& success_;
  const StepDurations& durations_;
  PlanBuildOptions options_;
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_BUILDER_H_
