#include "goalmgr/execution_tree.h"

#include <utility>

#include <fmt/format.h>

namespace selfassess {

std::string_view ToString(ActionStatus status) {
  switch (status) {
    case ActionStatus::kPending: return "pending";
    case ActionStatus::kCheckingPreconditions: return "checking-preconditions";
    case ActionStatus::kRunning: return "running";
    case ActionStatus::kPaused: return "paused";
    case ActionStatus::kSucceeded: return "succeeded";
    case ActionStatus::kFailed: return "failed";
    case ActionStatus::kCanceled: return "canceled";
  }
  return "pending";
}

Result<ActionStatus> ParseActionStatus(std::string_view text) {
  for (ActionStatus status :
       {ActionStatus::kPending, ActionStatus::kCheckingPreconditions, ActionStatus::kRunning,
        ActionStatus::kPaused, ActionStatus::kSucceeded, ActionStatus::kFailed,
        ActionStatus::kCanceled}) {
    if (ToString(status) == text) return status;
  }
  return MakeError(ErrorCode::kParse, fmt::format("unknown action status '{}'", text));
}

bool IsTerminal(ActionStatus status) {
  return status == ActionStatus::kSucceeded || status == ActionStatus::kFailed ||
         status == ActionStatus::kCanceled;
}

std::string_view ToString(Justification::Reason reason) {
  switch (reason) {
    case Justification::Reason::kNone: return "none";
    case Justification::Reason::kSucceeded: return "succeeded";
    case Justification::Reason::kPreconditionFailed: return "precondition-failed";
    case Justification::Reason::kOperatingConditionFailed: return "operating-condition-failed";
    case Justification::Reason::kPostconditionFailed: return "postcondition-failed";
    case Justification::Reason::kStepFailed: return "step-failed";
    case Justification::Reason::kPrimitiveFailed: return "primitive-failed";
    case Justification::Reason::kCanceled: return "canceled";
    case Justification::Reason::kNotRun: return "not-run";
    case Justification::Reason::kUnsupported: return "unsupported";
    case Justification::Reason::kConditionFalse: return "condition-false";
    case Justification::Reason::kConditionError: return "condition-error";
  }
  return "none";
}

Justification Because(Justification::Reason reason, std::string text,
                      std::optional<Term> condition, std::optional<int> step) {
  return Justification{reason, std::move(condition), step, std::move(text)};
}

std::string_view ToString(ExecutionNode::Kind kind) {
  switch (kind) {
    case ExecutionNode::Kind::kAction: return "action";
    case ExecutionNode::Kind::kCondition: return "condition";
    case ExecutionNode::Kind::kControl: return "control";
  }
  return "action";
}

NodeId ExecutionTree::Add(ExecutionNode node, NodeId parent) {
  SELFASSESS_CHECK(parent == kNoNode || (parent >= 0 && parent < static_cast<NodeId>(size())));
  node.id = static_cast<NodeId>(nodes_.size());
  node.parent = parent;
  node.depth = parent == kNoNode ? 0 : nodes_[parent].depth + 1;
  node.ordinal = parent == kNoNode ? 0 : static_cast<int>(nodes_[parent].children.size());
  nodes_.push_back(std::move(node));
  if (parent != kNoNode) nodes_[parent].children.push_back(nodes_.back().id);
  return nodes_.back().id;
}

ExecutionNode& ExecutionTree::node(NodeId id) {
  SELFASSESS_CHECK(id >= 0 && id < static_cast<NodeId>(nodes_.size()));
  return nodes_[id];
}

const ExecutionNode& ExecutionTree::node(NodeId id) const {
  SELFASSESS_CHECK(id >= 0 && id < static_cast<NodeId>(nodes_.size()));
  return nodes_[id];
}

std::vector<NodeId> ExecutionTree::StepChildren(NodeId id) const {
  std::vector<NodeId> steps;
  for (NodeId child : node(id).children) {
    if (nodes_[child].kind != ExecutionNode::Kind::kCondition) steps.push_back(child);
  }
  return steps;
}

}  // namespace selfassess
