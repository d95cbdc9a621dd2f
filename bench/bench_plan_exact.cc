// Exact composition of 10,000-node plans (target: <= 1 ms; the budget).
//   BM_ExactLongSequence: one sequence of 10,000 leaves over 50 signatures (each
//     signature's p raised to ~200: 50 independent monomial factors).
//   BM_ExactMixedPlan: ~10,000 nodes; after every `plain_per_control` plain steps one
//     control step (retry, uncertain if, repeat, retry of a sequence, in turn); retries
//     of a shared signature merge into one factor per signature. 9: one control step
//     in ten; 1 and 0: control-dense stress cases.
//   BM_ExactNestedRetries: retry 10 of [a, retry 10 of [a, a]] (degree 210), for scale.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "plans/plan_exact.h"

namespace selfassess {
namespace {

int AddVariable(Plan& plan, double alpha, double beta, PlanVariable::Kind kind) {
  PlanVariable variable;
  variable.kind = kind;
  variable.name = "v" + std::to_string(plan.variables.size());
  variable.beta = *BetaBernoulli::FromAlphaBeta(alpha, beta);
  return plan.AddVariable(variable);
}

PlanNodeId AddNode(Plan& plan, PlanNode::Kind kind, std::vector<PlanNodeId> children,
                   int count = 0) {
  PlanNode node;
  node.kind = kind;
  node.children = std::move(children);
  node.count = count;
  return plan.Add(node);
}

PlanNodeId AddLeaf(Plan& plan, int variable) {
  PlanNode node;
  node.kind = PlanNode::Kind::kLeaf;
  node.variable = variable;
  return plan.Add(node);
}

std::vector<int> SharedSignatures(Plan& plan, int count) {
  std::vector<int> shared;
  for (int i = 0; i < count; ++i) {
    shared.push_back(
        AddVariable(plan, 5.0 + i % 7, 1.0 + i % 3, PlanVariable::Kind::kAction));
  }
  return shared;
}

Plan LongSequence(int leaves, int signatures) {
  Plan plan;
  const std::vector<int> shared = SharedSignatures(plan, signatures);
  std::vector<PlanNodeId> children;
  for (int i = 0; i < leaves; ++i)
    children.push_back(AddLeaf(plan, shared[i % signatures]));
  plan.root = AddNode(plan, PlanNode::Kind::kSequence, children);
  return plan;
}

// Blocks of `plain` shared leaves and one control step, cycling through a retry 3 of
// a shared signature, an uncertain if (local condition and step, empty else), a
// repeat 4 of a shared signature and a retry 2 of a two-step local sequence.
Plan MixedPlan(int target_nodes, int signatures, int plain) {
  Plan plan;
  const std::vector<int> shared = SharedSignatures(plan, signatures);
  auto local = [&](PlanVariable::Kind kind) {
    return kind == PlanVariable::Kind::kAction ? AddVariable(plan, 8.0, 2.0, kind)
                                               : AddVariable(plan, 3.0, 7.0, kind);
  };
  std::vector<PlanNodeId> steps;
  for (int i = 0; plan.nodes.size() + 1 < static_cast<std::size_t>(target_nodes); ++i) {
    for (int j = 0; j < plain; ++j)
      steps.push_back(AddLeaf(plan, shared[(i * plain + j) % signatures]));
    const int signature = shared[(7 * i) % signatures];
    switch (i % 4) {
      case 0:
        steps.push_back(
            AddNode(plan, PlanNode::Kind::kRetry, {AddLeaf(plan, signature)}, 3));
        break;
      case 1: {
        PlanNodeId then_id = AddLeaf(plan, local(PlanVariable::Kind::kAction));
        PlanNodeId if_id =
            AddNode(plan, PlanNode::Kind::kIf,
                    {then_id, AddNode(plan, PlanNode::Kind::kSequence, {})});
        plan.nodes[if_id].condition = local(PlanVariable::Kind::kCondition);
        steps.push_back(if_id);
        break;
      }
      case 2:
        steps.push_back(
            AddNode(plan, PlanNode::Kind::kRepeat, {AddLeaf(plan, signature)}, 4));
        break;
      default: {
        PlanNodeId first = AddLeaf(plan, local(PlanVariable::Kind::kAction));
        PlanNodeId body =
            AddNode(plan, PlanNode::Kind::kSequence,
                    {first, AddLeaf(plan, local(PlanVariable::Kind::kAction))});
        steps.push_back(AddNode(plan, PlanNode::Kind::kRetry, {body}, 2));
      }
    }
  }
  plan.root = AddNode(plan, PlanNode::Kind::kSequence, steps);
  return plan;
}

// retry 10 of [a, retry 10 of [a, a]]: one signature, degree 210 (the tests' case).
Plan NestedRetries() {
  Plan plan;
  const int a = AddVariable(plan, 2.0, 3.0, PlanVariable::Kind::kAction);
  PlanNodeId inner_body =
      AddNode(plan, PlanNode::Kind::kSequence, {AddLeaf(plan, a), AddLeaf(plan, a)});
  PlanNodeId inner = AddNode(plan, PlanNode::Kind::kRetry, {inner_body}, 10);
  PlanNodeId outer_body =
      AddNode(plan, PlanNode::Kind::kSequence, {AddLeaf(plan, a), inner});
  plan.root = AddNode(plan, PlanNode::Kind::kRetry, {outer_body}, 10);
  return plan;
}

void Run(benchmark::State& state, const Plan& plan) {
  ExactSuccess last;
  for (auto _ : state) {
    Result<ExactSuccess> success = ComputeExactSuccess(plan);
    benchmark::DoNotOptimize(success);
    if (!success || !success->exact) {
      state.SkipWithError(success ? success->reason.c_str()
                                  : success.error().message.c_str());
      return;
    }
    last = *success;
  }
  state.counters["nodes"] = static_cast<double>(plan.nodes.size());
  state.counters["factors"] = static_cast<double>(last.factors);
  state.counters["terms"] = static_cast<double>(last.terms);
  state.counters["mean"] = last.mean;
}

void BM_ExactLongSequence(benchmark::State& state) {
  Run(state, LongSequence(static_cast<int>(state.range(0)), 50));
}
BENCHMARK(BM_ExactLongSequence)
    ->ArgName("leaves")
    ->Arg(10000)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

void BM_ExactMixedPlan(benchmark::State& state) {
  Run(state,
      MixedPlan(static_cast<int>(state.range(0)), 50, static_cast<int>(state.range(1))));
}
BENCHMARK(BM_ExactMixedPlan)
    ->ArgNames({"nodes", "plain_per_control"})
    ->Args({10000, 9})
    ->Args({10000, 1})
    ->Args({10000, 0})
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

void BM_ExactNestedRetries(benchmark::State& state) { Run(state, NestedRetries()); }
BENCHMARK(BM_ExactNestedRetries)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace selfassess

BENCHMARK_MAIN();
