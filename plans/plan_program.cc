#include "plans/plan_program.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace selfassess::internal {
namespace {

constexpr std::size_t kMaxInstructions = std::size_t{1} << 20;
constexpr int kMaxDepth = 10000;

class Compiler {
 public:
  explicit Compiler(const Plan& plan) : plan_(plan) {}

  Result<void> Compile() {
    // Shared nodes expand at every use: bound the size first, without emitting.
    std::vector<std::size_t> memo(plan_.nodes.size(), kUnknown);
    if (Size(plan_.root, memo, 0) > kMaxInstructions) return TooLarge();
    const int fail = NewLabel();
    if (auto emitted = Emit(plan_.root, fail, 0); !emitted) return emitted;
    program_.code.push_back({.op = Op::kSucceed});
    Bind(fail);
    program_.code.push_back({.op = Op::kFail});
    if (program_.code.size() > kMaxInstructions) return TooLarge();
    std::vector<uint64_t> runs_memo(plan_.nodes.size(), kUnknownRuns);
    program_.max_leaf_runs = LeafRuns(plan_.root, runs_memo);
    for (Instruction& instruction : program_.code) {
      if (instruction.target >= 0) instruction.target = label_pc_[instruction.target];
      if (instruction.fail_target >= 0) {
        instruction.fail_target = label_pc_[instruction.fail_target];
      }
    }
    int depth = 0;
    for (const ProbabilityInstruction& instruction : program_.probability) {
      const ProbabilityOp op = instruction.op;
      depth += op == ProbabilityOp::kPush || op == ProbabilityOp::kOne ||
                       op == ProbabilityOp::kPushInProgress
                   ? 1
               : op == ProbabilityOp::kMultiply || op == ProbabilityOp::kMix ? -1
                                                                             : 0;
      program_.stack_depth = std::max(program_.stack_depth, depth);
    }
    return Ok();
  }

  PlanProgram program_;  // what Compile fills in

 private:
  static constexpr uint64_t kMaxRuns = uint64_t{1} << 62;
  static constexpr uint64_t kUnknownRuns = ~uint64_t{0};
  static uint64_t SaturatingAdd(uint64_t a, uint64_t b) {
    return std::min(a + b, kMaxRuns);
  }
  static uint64_t SaturatingMultiply(uint64_t a, uint64_t b) {
    if (a == 0 || b == 0) return 0;
    return a > kMaxRuns / b ? kMaxRuns : std::min(a * b, kMaxRuns);
  }
  // The most leaf runs one execution of node `id` can take. Called after Emit, which
  // bounds the depth (each memoised value is at most kMaxRuns, so sums cannot wrap).
  uint64_t LeafRuns(PlanNodeId id, std::vector<uint64_t>& memo) const {
    if (memo[id] != kUnknownRuns) return memo[id];
    const PlanNode& node = plan_.nodes[id];
    const auto child = [&](std::size_t index) {
      return LeafRuns(node.children[index], memo);
    };
    uint64_t runs = 0;
    switch (node.kind) {
      case PlanNode::Kind::kLeaf:
        runs = 1;
        break;
      case PlanNode::Kind::kSequence:
        for (std::size_t i = 0; i < node.children.size(); ++i)
          runs = SaturatingAdd(runs, child(i));
        break;
      case PlanNode::Kind::kChoose:
        runs = child(static_cast<std::size_t>(node.chosen));
        break;
      case PlanNode::Kind::kIf:
        runs = node.decided ? child(*node.decided ? 0 : 1) : std::max(child(0), child(1));
        break;
      case PlanNode::Kind::kRetry:
      case PlanNode::Kind::kRepeat:
        runs =
            SaturatingMultiply(static_cast<uint64_t>(std::max(node.count, 0)), child(0));
        break;
    }
    return memo[id] = runs;
  }

  static std::unexpected<Error> TooLarge() {
    return MakeError(ErrorCode::kLimitExceeded,
                     fmt::format("the plan compiles to more than {} instructions (shared "
                                 "nodes expand at every use)",
                                 kMaxInstructions));
  }
  static constexpr std::size_t kUnknown = ~std::size_t{0};
  // The instructions Emit writes for node `id` (saturating at kMaxInstructions + 1).
  std::size_t Size(PlanNodeId id, std::vector<std::size_t>& memo, int depth) const {
    if (memo[id] != kUnknown) return memo[id];
    if (depth > kMaxDepth) return kMaxInstructions + 1;  // Emit reports the depth
    const PlanNode& node = plan_.nodes[id];
    const auto child = [&](std::size_t index) {
      return Size(node.children[index], memo, depth + 1);
    };
    std::size_t size = 0;
    switch (node.kind) {
      case PlanNode::Kind::kLeaf:
        size = 1;
        break;
      case PlanNode::Kind::kSequence:
        for (std::size_t i = 0; i < node.children.size(); ++i) size += child(i);
        break;
      case PlanNode::Kind::kChoose:
        size = child(static_cast<std::size_t>(node.chosen));
        break;
      case PlanNode::Kind::kIf:
        size = node.decided ? child(*node.decided ? 0 : 1) : 2 + child(0) + child(1);
        break;
      case PlanNode::Kind::kRetry:
        size = child(0) + (node.count == 1 ? 0 : 3);
        break;
      case PlanNode::Kind::kRepeat:
        size = node.count == 0 ? 0 : child(0) + (node.count == 1 ? 0 : 2);
        break;
    }
    return memo[id] = std::min(size, kMaxInstructions + 1);
  }
  int NewLabel() {
    label_pc_.push_back(-1);
    return static_cast<int>(label_pc_.size() - 1);
  }
  void Bind(int label) { label_pc_[label] = static_cast<int>(program_.code.size()); }
  void Probability(ProbabilityOp op, int variable = -1, int count = 0) {
    program_.probability.push_back({op, variable, count});
  }

  // Emits node `id` (and what it contains), `fail` the label a failure jumps to and
  // `depth` its nesting; one function per kind of node below.
  Result<void> Emit(PlanNodeId id, int fail, int depth) {
    if (depth > kMaxDepth) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("the plan nests deeper than {} nodes", kMaxDepth));
    }
    if (program_.code.size() > kMaxInstructions) return TooLarge();
    const PlanNode& node = plan_.nodes[id];
    switch (node.kind) {
      case PlanNode::Kind::kLeaf: return EmitLeaf(id, node, fail);
      case PlanNode::Kind::kSequence: return EmitSequence(node, fail, depth);
      case PlanNode::Kind::kChoose:
        return Emit(node.children[static_cast<std::size_t>(node.chosen)], fail, depth + 1);
      case PlanNode::Kind::kIf: return EmitIf(id, node, fail, depth);
      case PlanNode::Kind::kRetry: return EmitRetry(node, fail, depth);
      case PlanNode::Kind::kRepeat: return EmitRepeat(node, fail, depth);
    }
    return Invalid(id, "unknown node kind");
  }

  static std::unexpected<Error> Invalid(PlanNodeId id, std::string what) {
    return MakeError(ErrorCode::kInvalidArgument, fmt::format("plan node {}: {}", id, what));
  }

  Result<void> EmitLeaf(PlanNodeId id, const PlanNode& node, int fail) {
    const PlanVariable& variable = plan_.variables[node.variable];
    if (variable.kind != PlanVariable::Kind::kAction) {
      return Invalid(id, fmt::format("leaf of condition variable '{}'", variable.name));
    }
    if (!std::isfinite(node.elapsed_s) || node.elapsed_s < 0.0) {
      return Invalid(id, fmt::format("elapsed_s {} must be finite and >= 0", node.elapsed_s));
    }
    Instruction leaf{.op = Op::kLeaf, .variable = node.variable, .node = id, .target = fail};
    if (node.elapsed_s > 0.0) {
      leaf.op = Op::kLeafInProgress;
      leaf.slot = program_.in_progress_slots++;
      leaf.elapsed_s = node.elapsed_s;
      leaf.log_elapsed = std::log(node.elapsed_s);
      program_.code.push_back(leaf);
      program_.probability.push_back({.op = ProbabilityOp::kPushInProgress,
                                      .variable = node.variable,
                                      .slot = leaf.slot,
                                      .log_elapsed = leaf.log_elapsed});
      return Ok();
    }
    program_.code.push_back(leaf);
    Probability(ProbabilityOp::kPush, node.variable);
    return Ok();
  }

  Result<void> EmitSequence(const PlanNode& node, int fail, int depth) {
    if (node.children.empty()) Probability(ProbabilityOp::kOne);
    for (std::size_t i = 0; i < node.children.size(); ++i) {
      const std::size_t before = program_.probability.size();
      if (auto emitted = Emit(node.children[i], fail, depth + 1); !emitted) return emitted;
      if (i == 0) continue;
      if (program_.probability.size() == before + 1 &&
          program_.probability.back().op == ProbabilityOp::kPush) {
        program_.probability.back().op = ProbabilityOp::kMultiplyBy;  // fuse a leaf's push
      } else {
        Probability(ProbabilityOp::kMultiply);
      }
    }
    return Ok();
  }

  Result<void> EmitIf(PlanNodeId id, const PlanNode& node, int fail, int depth) {
    if (node.decided) return Emit(node.children[*node.decided ? 0 : 1], fail, depth + 1);
    const PlanVariable& condition = plan_.variables[node.condition];
    if (condition.kind != PlanVariable::Kind::kCondition) {
      return Invalid(id, fmt::format("if on action variable '{}'", condition.name));
    }
    const int otherwise = NewLabel();
    const int end = NewLabel();
    program_.code.push_back(
        {.op = Op::kBranch, .variable = node.condition, .target = otherwise});
    if (auto emitted = Emit(node.children[0], fail, depth + 1); !emitted) return emitted;
    program_.code.push_back({.op = Op::kJump, .target = end});
    Bind(otherwise);
    if (auto emitted = Emit(node.children[1], fail, depth + 1); !emitted) return emitted;
    Bind(end);
    Probability(ProbabilityOp::kMix, node.condition);
    return Ok();
  }

  Result<void> EmitRetry(const PlanNode& node, int fail, int depth) {
    if (node.count == 1) return Emit(node.children[0], fail, depth + 1);
    const int slot = program_.counter_slots++;
    const int body = NewLabel();
    const int handler = NewLabel();
    const int end = NewLabel();
    program_.code.push_back({.op = Op::kSetCounter, .slot = slot, .count = node.count});
    Bind(body);
    if (auto emitted = Emit(node.children[0], handler, depth + 1); !emitted) return emitted;
    program_.code.push_back({.op = Op::kJump, .target = end});
    Bind(handler);
    program_.code.push_back(
        {.op = Op::kRetryFailed, .slot = slot, .target = body, .fail_target = fail});
    Bind(end);
    Probability(ProbabilityOp::kRetry, -1, node.count);
    return Ok();
  }

  Result<void> EmitRepeat(const PlanNode& node, int fail, int depth) {
    if (node.count == 0) {
      Probability(ProbabilityOp::kOne);
      return Ok();
    }
    if (node.count == 1) return Emit(node.children[0], fail, depth + 1);
    const int slot = program_.counter_slots++;
    const int body = NewLabel();
    program_.code.push_back({.op = Op::kSetCounter, .slot = slot, .count = node.count});
    Bind(body);
    if (auto emitted = Emit(node.children[0], fail, depth + 1); !emitted) return emitted;
    program_.code.push_back({.op = Op::kLoop, .slot = slot, .target = body});
    Probability(ProbabilityOp::kPower, -1, node.count);
    return Ok();
  }

  const Plan& plan_;
  std::vector<int> label_pc_;
};

}  // namespace

Result<PlanProgram> CompilePlan(const Plan& plan) {
  Compiler compiler(plan);
  if (auto compiled = compiler.Compile(); !compiled)
    return std::unexpected(compiled.error());
  return std::move(compiler.program_);
}

}  // namespace selfassess::internal
