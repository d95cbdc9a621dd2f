// `if: [CONDITIONS], then: STEPS, else: STEPS` (p: optional): decides its conjunction
// when execution reaches it and runs the branch it decided, as its own children.
//
//   - if: [far(person)]      if ─┬─ if (check)   far(person) held (observed by the robot)
//     p: 0.4                     └─ walk(closer)
//     then: [walk(closer)]
//
// An `if` with p: is observed when every condition is ground and the robot can observe
// each one (Robot::Observe): the observation is recorded like an action's outcome
// (under ConditionSignature, model/signature.h) and the beliefs brought in line with
// it. Otherwise — no p:, or the robot cannot observe — the beliefs decide. The check
// node succeeds when the conjunction held, fails with kConditionFalse when not (the
// else branch runs), and fails with kConditionError when the beliefs cannot evaluate
// it (the if fails too). With no branch to run the node succeeds at once.
#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "goalmgr/control/control_runner.h"
#include "goalmgr/control/runners.h"
#include "model/signature.h"

namespace selfassess {
namespace {

// Brings the beliefs in line with an observed truth value: a condition that held is
// asserted, one that did not is retracted (for not(P) the other way round: P is retracted
// when not(P) held, asserted when it did not). A fact derived by a rule is not removed by
// retracting it.
Result<void> ApplyObserved(BeliefStore& beliefs, const Term& condition, bool held) {
  const bool negated = condition.kind() == Term::Kind::kCompound &&
                       condition.name() == "not" && condition.arity() == 1;
  const Term& fact = negated ? condition.args().front() : condition;
  if (held != negated) return beliefs.Assert(fact);
  beliefs.Retract(fact);
  return Ok();
}

// Each condition's observed value, when the robot can observe every one of them;
// empty otherwise (some condition not ground, or not observable).
std::vector<bool> ObserveAll(Robot& robot, const std::vector<Term>& conditions) {
  std::vector<bool> observed;
  if (!std::all_of(conditions.begin(), conditions.end(),
                   [](const Term& condition) { return condition.IsGround(); })) {
    return observed;
  }
  for (const Term& condition : conditions) {
    std::optional<bool> value = robot.Observe(condition);
    if (!value) return {};
    observed.push_back(*value);
  }
  return observed;
}

class IfRunner : public ControlRunner {
 public:
  void Start(ControlHost& host, NodeId node) override;

 private:
  // Decides the conjunction under a check node added to `node`; whether it held, and in
  // `why` how it was decided. nullopt when the beliefs could not evaluate it.
  std::optional<bool> Decide(ControlHost& host, NodeId node, std::string& why);
};

void IfRunner::Start(ControlHost& host, NodeId node) {
  std::string why;
  std::optional<bool> held = Decide(host, node, why);
  if (!held) {
    host.End(node, ActionStatus::kFailed,
             Because(Justification::Reason::kConditionError, why));
    return;
  }
  const Step& step = *host.execution_tree().node(node).step;
  const std::vector<Step>& branch = *held ? step.then_steps : step.else_steps;
  if (branch.empty()) {
    host.End(node, ActionStatus::kSucceeded,
             Because(Justification::Reason::kSucceeded,
                     why + ", and there is no else branch"));
    return;
  }
  why += *held ? ", so the then branch ran" : ", so the else branch ran";
  host.RunBranch(node, branch, std::move(why));
}

std::optional<bool> IfRunner::Decide(ControlHost& host, NodeId node, std::string& why) {
  const Step& step = *host.execution_tree().node(node).step;
  const Bindings bindings = host.execution_tree().node(node).arguments;
  const NodeId check_id = host.AddCheck(node, ConditionCheck::kIf, step.conditions);
  const std::vector<Term> conditions =
      host.execution_tree().node(check_id).conditions;  // substituted
  const std::string conjunction = JoinTerms(conditions, " and ");

  // A `p:` condition is observed when the robot can observe every conjunct.
  const std::vector<bool> observed =
      step.p ? ObserveAll(host.robot(), conditions) : std::vector<bool>();
  bool held = false;
  std::optional<Term> deciding;
  std::string how;
  std::string notes;
  if (!observed.empty()) {
    held =
        std::all_of(observed.begin(), observed.end(), [](bool value) { return value; });
    for (std::size_t i = 0; i < conditions.size(); ++i) {
      if (!observed[i] && !deciding) deciding = conditions[i];
      if (auto applied = ApplyObserved(host.beliefs(), conditions[i], observed[i]);
          !applied) {
        notes += fmt::format("; {} could not be applied to the beliefs: {}",
                             conditions[i].ToString(), applied.error().message);
      }
    }
    how = "observed by the robot";
  } else {
    auto holds = host.beliefs().HoldsAll(step.conditions, bindings);
    if (!holds) {
      host.SettleCheck(check_id, ConditionCheck::kIf, std::unexpected(holds.error()));  // a kConditionError
      why = fmt::format("the condition {} could not be evaluated: {}", conjunction,
                        holds.error().message);
      return std::nullopt;
    }
    held = *holds;
    if (!held) {
      auto failing = host.beliefs().FirstFailing(step.conditions, bindings);
      if (failing && failing->has_value()) deciding = **failing;
    }
    how = step.p ? "by the beliefs: the robot could not observe it" : "by the beliefs";
  }
  why = fmt::format("{} {} ({})", conjunction, held ? "held" : "did not hold", how);
  ExecutionNode& check = host.execution_tree().node(check_id);
  check.status = held ? ActionStatus::kSucceeded : ActionStatus::kFailed;
  check.justification = Because(
      held ? Justification::Reason::kSucceeded : FailureReason(ConditionCheck::kIf),
      why + notes, deciding);
  host.NotifyNode(check_id);
  if (!observed.empty())
    host.RecordCondition(check_id, ConditionSignature(conditions), held);
  return held;
}

}  // namespace

std::unique_ptr<ControlRunner> MakeIfRunner() { return std::make_unique<IfRunner>(); }

}  // namespace selfassess
