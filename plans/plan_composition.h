// The composed prior of a script (estimators/composed_prior.h), computed over its plan:
// the script expanded through its steps and control steps (plans/plan_builder.h) in the
// empty context and without beliefs, every step on its own model where it has one, and
// the exact mean and second moment of the plan's success (plans/plan_exact.h). A
// sequence multiplies its steps, a repeated signature shares one p, an `if` with p:
// mixes its branches by its condition's learned probability; an `if` that only beliefs
// can decide, or a polynomial past the exact engine's limits, has no composition (the
// estimator then keeps a uniform prior and says why).
//
// The recursion this closes (a step's own prior may be a composition in turn) runs
// through the interface, one script deeper each time, and stops at the plan builder's
// max_depth. Each script's composition is computed once per model version and depth
// it is asked at.
#ifndef SELFASSESS_PLANS_PLAN_COMPOSITION_H_
#define SELFASSESS_PLANS_PLAN_COMPOSITION_H_

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>

#include "estimators/composed_prior.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/performance_model.h"
#include "plans/plan_builder.h"
#include "plans/plan_exact.h"

namespace selfassess {

class PlanComposition : public ComposedPrior {
 public:
  // `library`, `model`, `success` and `durations` must outlive it. `success` answers
  // the steps' own models: usually the estimator this composition is handed to (see
  // ComposingSuccessEstimator below); `durations` rank a `choose ... by: duration`.
  // `build.expand_root` is ignored (the script is always expanded: its prior is what
  // is asked).
  PlanComposition(const ActionLibrary& library, const PerformanceModel& model,
                  const SuccessEstimator& success, const StepDurations& durations,
                  PlanBuildOptions build = {}, ExactOptions exact = {});

  // See ComposedPrior::Compose. Errors: the plan builder's (kNotFound, kLimitExceeded,
  // kInvalidArgument) but for an `if` that needs beliefs, which is a composition that
  // cannot be made (why_not names the condition); the exact engine's.
  [[nodiscard]] Result<Composition> Compose(const Term& script, int depth) const override;

 private:
  Result<Composition> ComposeUncached(const Term& script, int depth) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  const SuccessEstimator& success_;
  const StepDurations& durations_;
  PlanBuildOptions build_;
  ExactOptions exact_;

  mutable std::mutex cache_mutex_;
  mutable std::uint64_t cache_version_ = 0;
  mutable std::map<std::pair<std::string, int>, Result<Composition>> cache_;
};

// A success estimator whose scripts' priors are composed over their plans: the
// estimator and the composition it asks, wired to each other. What callers outside
// estimators/ use (the plan assessor owns one). Not copyable or movable (the two refer
// to each other); thread-safe as its parts are.
class ComposingSuccessEstimator {
 public:
  // `library` and `model` must outlive it.
  ComposingSuccessEstimator(const ActionLibrary& library, const PerformanceModel& model,
                            EstimatorOptions options = {}, PlanBuildOptions build = {},
                            ExactOptions exact = {});
  ComposingSuccessEstimator(const ComposingSuccessEstimator&) = delete;
  ComposingSuccessEstimator& operator=(const ComposingSuccessEstimator&) = delete;

  const SuccessEstimator& estimator() const { return estimator_; }

 private:
  // The durations a composition's `choose ... by: duration` is ranked by: the default
  // duration estimator, for successful and failed attempts alike.
  DurationEstimator durations_;
  StepDurations step_durations_{durations_, durations_};
  PlanComposition composition_;  // refers to estimator_, constructed after it is named
  SuccessEstimator estimator_;
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_COMPOSITION_H_
