// GoalExecutor's condition checks (goalmgr/goal_executor.h): the check nodes of pre-,
// operating and post-conditions and of an `if`, the operating conditions watched
// between steps, and the failure post-conditions of a script that fails.
#include <fmt/format.h>

#include "goalmgr/goal_executor.h"

namespace selfassess {

bool GoalExecutor::WatchOperatingConditions() {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    // Ids and copies, never references into the tree: the check below adds a node,
    // which may move every node.
    const NodeId id = frames_[i].node;
    const ActionScript* script = tree_.node(id).script;
    if (frames_[i].kind != Frame::Kind::kScript || script == nullptr ||
        script->operating.empty()) {
      continue;
    }
    auto holds = env_.beliefs->HoldsAll(script->operating, tree_.node(id).arguments);
    if (holds && *holds) continue;
    const std::string violated_action = tree_.node(id).action.ToString();
    std::optional<Term> failing =
        CheckConditions(id, ConditionCheck::kOperating, script->operating);
    const std::string what = failing ? failing->ToString() : JoinTerms(script->operating);
    StopByOperatingCondition(i, failing, what, violated_action);
    return false;
  }
  return true;
}

void GoalExecutor::StopByOperatingCondition(std::size_t outer,
                                            const std::optional<Term>& failing,
                                            const std::string& what,
                                            const std::string& violated_action) {
  const std::string not_run = "it never ran because an operating condition failed";
  // The frames inside the violated one (scripts, control steps, groups) end with it,
  // innermost first; an interrupted script gets its failure post-conditions as in
  // Finish(). A control step's runner goes with its frame (it holds nothing else).
  while (frames_.size() > outer + 1) {
    Frame inner = std::move(frames_.back());
    frames_.pop_back();
    SkipRemaining(inner, not_run);
    ExecutionNode& inner_node = tree_.node(inner.node);
    inner_node.status = ActionStatus::kFailed;
    inner_node.end_s = env_.clock->NowS();
    inner_node.justification =
        Because(Justification::Reason::kOperatingConditionFailed,
                fmt::format("the operating condition {} of {} stopped holding", what,
                            violated_action),
                failing);
    ApplyFailurePostConditions(inner.node);
    if (tree_.node(inner.node).kind == ExecutionNode::Kind::kAction) {
      Record(inner.node, Outcome::kFailure);
    }
    NotifyNode(inner.node);
  }
  Frame violated = std::move(frames_.back());
  frames_.pop_back();
  SkipRemaining(violated, not_run);
  Finish(
      violated.node, ActionStatus::kFailed,
      Because(Justification::Reason::kOperatingConditionFailed,
              fmt::format("the operating condition {} stopped holding", what), failing));
}

NodeId GoalExecutor::AddCheck(NodeId parent, ConditionCheck kind,
                              const std::vector<Term>& conditions) {
  ExecutionNode check;
  check.kind = ExecutionNode::Kind::kCondition;
  const std::string label(ToString(kind));
  check.label = label;
  check.arguments = tree_.node(parent).arguments;
  for (const Term& condition : conditions) {
    check.conditions.push_back(Substitute(condition, check.arguments));
  }
  check.action = Term::Compound(label, {});
  check.context = tree_.node(parent).context;
  check.start_s = env_.clock->NowS();
  check.end_s = check.start_s;
  return tree_.Add(std::move(check), parent);
}

std::optional<Term> GoalExecutor::SettleCheck(NodeId check_id, ConditionCheck kind,
                                              const Result<std::optional<Term>>& failing) {
  ExecutionNode& node = tree_.node(check_id);
  std::optional<Term> result;
  if (!failing) {
    result = node.conditions.front();
    node.status = ActionStatus::kFailed;
    node.justification =
        Because(Justification::Reason::kConditionError,
                "the check could not be evaluated: " + failing.error().message, result);
  } else if (failing->has_value()) {
    result = **failing;
    node.status = ActionStatus::kFailed;
    node.justification = Because(
        FailureReason(kind), fmt::format("{} does not hold", result->ToString()), result);
  } else {
    node.status = ActionStatus::kSucceeded;
    node.justification =
        Because(Justification::Reason::kSucceeded,
                fmt::format("{} held", JoinTerms(node.conditions, " and ")));
  }
  NotifyNode(check_id);
  return result;
}

std::optional<Term> GoalExecutor::CheckConditions(NodeId parent, ConditionCheck kind,
                                                  const std::vector<Term>& conditions) {
  if (conditions.empty()) return std::nullopt;
  const NodeId id = AddCheck(parent, kind, conditions);
  return SettleCheck(id, kind,
                     env_.beliefs->FirstFailing(conditions, tree_.node(id).arguments));
}

void GoalExecutor::ApplyFailurePostConditions(NodeId id) {
  ExecutionNode& node = tree_.node(id);
  if (node.script == nullptr) return;
  // A failure to apply them is noted in the justification, never fatal.
  if (auto applied = env_.beliefs->Apply(node.script->fail_post, node.arguments);
      !applied) {
    node.justification.text +=
        "; its failure post-conditions could not be applied: " + applied.error().message;
  }
}

}  // namespace selfassess
