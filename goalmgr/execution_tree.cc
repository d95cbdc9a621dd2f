#include "goalmgr/execution_tree.h"

#include <utility>

#include <fmt/format.h>

#include "model/enum_names.h"

namespace selfassess {
constexpr EnumNames<ActionStatus, 7> kStatusNames{
    "action status", "pending|checking-preconditions|running|paused|succeeded|failed|canceled"};
constexpr EnumNames<Justification::Reason, 12> kReasonNames{
    "justification",
    "none|succeeded|precondition-failed|operating-condition-failed|postcondition-failed|"
    "step-failed|primitive-failed|canceled|not-run|unsupported|condition-false|"
    "condition-error"};
constexpr EnumNames<ExecutionNode::Kind, 3> kNodeKindNames{"node kind",
                                                           "action|condition|control"};

std::string_view ToString(ActionStatus status) { return kStatusNames.Name(status); }

Result<ActionStatus> ParseActionStatus(std::string_view text) {
  return kStatusNames.Parse(text);
}

std::string_view ToString(Justification::Reason reason) { return kReasonNames.Name(reason); }

std::string_view ToString(ExecutionNode::Kind kind) { return kNodeKindNames.Name(kind); }

bool IsTerminal(ActionStatus status) {
  return status == ActionStatus::kSucceeded || status == ActionStatus::kFailed ||
         status == ActionStatus::kCanceled;
}

Justification Because(Justification::Reason reason, std::string text,
                      std::optional<Term> condition, std::optional<int> step) {
  return Justification{reason, std::move(condition), step, std::move(text)};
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
