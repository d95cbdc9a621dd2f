// Why a plan may fail: the step where most of its failures happen, and the step whose
// perfection would raise its success most ("Which step of X is most likely to fail?").
// Computed by PlanAssessor::Explain (plans/plan_assessor.h): the failure shares by
// Monte Carlo, the improvements exactly (plans/plan_exact.h, one variable pinned to 1).
#ifndef SELFASSESS_PLANS_PLAN_EXPLANATION_H_
#define SELFASSESS_PLANS_PLAN_EXPLANATION_H_

#include <optional>
#include <string>
#include <vector>

namespace selfassess {

// One step's part in a plan's risk.
struct StepRisk {
  std::string step;  // the step's label, "look(right)"
  int top_level_step = -1;
  double failure_share = 0.0;       // P(the plan fails at this step)
  double success_if_perfect = 0.0;  // the plan's success if this step always succeeded
};

// The explanation of an action's risk: its success, every action variable of its plan
// with its share of the failures (riskiest first), the riskiest, and the one whose
// improvement helps most. For an action with a model of its own (the dance's 0.9), the
// success is its own model's and the shares and improvements are scaled to it (the
// shares summing to 1 - success; an improvement spread by the in situ rule,
// P^(log C' / log C)); otherwise they are its plan's composition.
struct PlanExplanation {
  double success = 0.0;
  std::vector<StepRisk> steps;
  std::optional<StepRisk> most_likely_to_fail;
  // Unset when the plan's success has no exact answer (improvements are exact only).
  std::optional<StepRisk> best_improvement;
  std::string note;  // how the figures were computed, and any scaling
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_EXPLANATION_H_
