#include "plans/plan.h"

#include <fmt/format.h>

namespace selfassess {

PlanNodeId Plan::Add(PlanNode node) {
  nodes.push_back(std::move(node));
  return static_cast<PlanNodeId>(nodes.size() - 1);
}

int Plan::AddVariable(PlanVariable variable) {
  variables.push_back(std::move(variable));
  return static_cast<int>(variables.size() - 1);
}

Result<void> Plan::Validate() const {
  auto fail = [](PlanNodeId id, std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("plan node {}: {}", id, what));
  };
  if (root < 0 || root >= static_cast<PlanNodeId>(nodes.size())) {
    return MakeError(ErrorCode::kInvalidArgument, "the plan has no root");
  }
  // Children must have larger ids than their parent when built by the builder, but a
  // hand-built plan may not; check reachability without cycles by an explicit walk.
  std::vector<int> state(nodes.size(), 0);  // 0 new, 1 on the path, 2 done
  std::vector<std::pair<PlanNodeId, std::size_t>> stack = {{root, 0}};
  state[root] = 1;
  while (!stack.empty()) {
    auto& [id, next] = stack.back();
    const PlanNode& node = nodes[id];
    if (next == 0) {
      switch (node.kind) {
        case PlanNode::Kind::kLeaf:
          if (node.variable < 0 || node.variable >= static_cast<int>(variables.size())) {
            return fail(id, "a leaf without a variable");
          }
          if (!node.children.empty()) return fail(id, "a leaf with children");
          break;
        case PlanNode::Kind::kSequence:
          break;
        case PlanNode::Kind::kIf:
          if (node.children.size() != 2) return fail(id, "an if needs a then and an else");
          if (!node.decided &&
              (node.condition < 0 || node.condition >= static_cast<int>(variables.size()))) {
            return fail(id, "an undecided if without a condition variable");
          }
          break;
        case PlanNode::Kind::kRetry:
          if (node.children.size() != 1) return fail(id, "a retry needs one body");
          if (node.count < 1) return fail(id, fmt::format("retry attempts {} < 1", node.count));
          break;
        case PlanNode::Kind::kRepeat:
          if (node.children.size() != 1) return fail(id, "a repeat needs one body");
          if (node.count < 0) return fail(id, fmt::format("repeat times {} < 0", node.count));
          break;
        case PlanNode::Kind::kChoose:
          if (node.children.empty()) return fail(id, "a choose without alternatives");
          if (node.chosen < 0 || node.chosen >= static_cast<int>(node.children.size())) {
            return fail(id, fmt::format("chosen alternative {} out of range", node.chosen));
          }
          break;
      }
    }
    // The children in a local loop (the cursor and the sizes in registers), leaving it
    // only to descend into a child that has children of its own.
    const PlanNodeId node_count = static_cast<PlanNodeId>(nodes.size());
    const int variable_count = static_cast<int>(variables.size());
    bool descended = false;
    std::size_t cursor = next;
    while (cursor < node.children.size()) {
      const PlanNodeId child = node.children[cursor++];
      if (child < 0 || child >= node_count) {
        return fail(id, fmt::format("child {} does not exist", child));
      }
      if (state[child] == 1) return fail(id, fmt::format("a cycle through node {}", child));
      if (state[child] == 2) continue;
      const PlanNode& child_node = nodes[child];
      // A leaf child is checked here rather than pushed: it has no children to walk,
      // and in a plan of mostly leaves the push and pop were most of the walk's time.
      if (child_node.kind == PlanNode::Kind::kLeaf) {
        if (child_node.variable < 0 || child_node.variable >= variable_count) {
          return fail(child, "a leaf without a variable");
        }
        if (!child_node.children.empty()) return fail(child, "a leaf with children");
        state[child] = 2;
        continue;
      }
      next = cursor;
      state[child] = 1;
      stack.emplace_back(child, 0);  // invalidates `next`: the loop ends here
      descended = true;
      break;
    }
    if (descended) continue;
    state[id] = 2;
    stack.pop_back();
  }
  return Ok();
}

std::size_t Plan::LeafCount() const {
  std::size_t leaves = 0;
  std::vector<PlanNodeId> stack = {root};
  while (!stack.empty()) {
    PlanNodeId id = stack.back();
    stack.pop_back();
    if (id < 0 || id >= static_cast<PlanNodeId>(nodes.size())) continue;
    const PlanNode& node = nodes[id];
    if (node.kind == PlanNode::Kind::kLeaf) ++leaves;
    for (PlanNodeId child : node.children) stack.push_back(child);
  }
  return leaves;
}

}  // namespace selfassess
