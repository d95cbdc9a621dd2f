// PlanAssessor::Explain (declared in plans/plan_assessor.h, its result in
// plans/plan_explanation.h).
#include "plans/plan_explanation.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "model/number_format.h"
#include "plans/in_situ.h"
#include "plans/plan_assessor.h"

namespace selfassess {
namespace {

// Every action variable of `plan` that a leaf uses, in variable order, with its risk:
// labelled by its first leaf, its share of the simulated failures summed over its
// leaves (`failure_share`: per node).
std::vector<std::pair<int, StepRisk>> RisksOf(const Plan& plan,
                                              const std::vector<double>& failure_share) {
  std::vector<StepRisk> risks(plan.variables.size());
  std::vector<bool> seen(plan.variables.size(), false);
  for (std::size_t id = 0; id < plan.nodes.size(); ++id) {
    const PlanNode& node = plan.nodes[id];
    if (node.kind != PlanNode::Kind::kLeaf) continue;
    StepRisk& risk = risks[node.variable];
    if (!seen[node.variable]) {
      risk.step = node.label;
      risk.top_level_step = node.top_level_step;
      seen[node.variable] = true;
    }
    if (id < failure_share.size()) risk.failure_share += failure_share[id];
  }
  std::vector<std::pair<int, StepRisk>> steps;
  for (std::size_t v = 0; v < plan.variables.size(); ++v) {
    if (seen[v] && plan.variables[v].kind == PlanVariable::Kind::kAction) {
      steps.emplace_back(static_cast<int>(v), risks[v]);
    }
  }
  return steps;
}

}  // namespace

Result<PlanExplanation> PlanAssessor::Explain(const Term& action,
                                              const Context& context) const {
  auto plan = BuildPlan(action, context, {});
  if (!plan) return std::unexpected(plan.error());
  auto exact = ComputeExactSuccess(*plan, options_.exact);
  if (!exact) return std::unexpected(exact.error());
  auto simulated = SimulatePlan(*plan, options_.monte_carlo);
  if (!simulated) return std::unexpected(simulated.error());
  PlanExplanation explanation;
  explanation.success = exact->exact ? exact->mean : simulated->success.value;
  for (auto& [variable, risk] : RisksOf(*plan, simulated->failure_share)) {
    if (exact->exact) {
      auto pinned = ComputeExactSuccessWith(*plan, variable, 1.0, options_.exact);
      if (pinned && pinned->exact) risk.success_if_perfect = pinned->mean;
    }
    explanation.steps.push_back(std::move(risk));
  }
  // An action with a model of its own (the dance's 0.9) fails with its own probability,
  // not its steps' composition: the failure shares are scaled to it, and a step's
  // improvement is spread by the rule of in situ answers, P^(log C' / log C).
  auto own = success_estimator().EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  std::string scaled;
  if (*own) {
    const double own_mean = (*own)->mean;
    const double composed_failure = 1.0 - simulated->success.value;  // the shares' sum
    for (StepRisk& risk : explanation.steps) {
      if (composed_failure > 0.0)
        risk.failure_share *= (1.0 - own_mean) / composed_failure;
      if (exact->exact) {
        risk.success_if_perfect =
            ScaleByPlan(own_mean, risk.success_if_perfect, explanation.success, 1.0);
      }
    }
    scaled =
        fmt::format("; scaled to its own model's P(success) {} (its steps alone: {})",
                    WrittenNumber(own_mean), WrittenNumber(explanation.success));
    explanation.success = own_mean;
  }
  std::sort(explanation.steps.begin(), explanation.steps.end(),
            [](const StepRisk& a, const StepRisk& b) {
              return a.failure_share > b.failure_share;
            });
  if (!explanation.steps.empty())
    explanation.most_likely_to_fail = explanation.steps.front();
  // Improvements are exact figures; without the exact engine there are none (every
  // success_if_perfect would be 0 and the first step would win by default).
  if (exact->exact) {
    for (const StepRisk& risk : explanation.steps) {
      if (!explanation.best_improvement ||
          risk.success_if_perfect > explanation.best_improvement->success_if_perfect) {
        explanation.best_improvement = risk;
      }
    }
  }
  explanation.note = exact->exact
                         ? fmt::format(
                               "failure shares by Monte Carlo ({} samples); "
                               "improvements exact{}",
                               simulated->samples, scaled)
                         : fmt::format("by Monte Carlo ({} samples); {}{}",
                                       simulated->samples, exact->reason, scaled);
  return explanation;
}

}  // namespace selfassess
