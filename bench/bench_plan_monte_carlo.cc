// Monte Carlo throughput (samples per second) of SimulatePlan on two representative
// plans, at one and two threads: the paper's dance (7 leaves over 5 variables, raise and
// lower occurring twice) and a conditional plan with an uncertain if, a retry and a
// repeat. `--write_plans=DIR` writes both plans as JSON (DIR/dance.json,
// DIR/retry_if.json) for bench/plan_simulation_numpy.py, the NumPy baseline of the
// same simulation; bench/compare_plan_monte_carlo.sh runs both and prints the ratios.
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "plans/plan_monte_carlo.h"

namespace selfassess {
namespace {

constexpr std::size_t kSamples = std::size_t{1} << 20;

// Posteriors after a few dozen runs: p and log-duration parameters both uncertain.
NormalInverseGamma Posterior(double median_s, double spread, double runs) {
  return {.mean = std::log(median_s),
          .kappa = runs + 1,
          .shape = 2 + runs / 2,
          .scale = spread * spread * (1 + runs / 2)};
}

class PlanMaker {
 public:
  int Action(std::string name, double alpha, double beta, double median_s) {
    PlanVariable variable;
    variable.name = std::move(name);
    variable.beta = BetaBernoulli::FromAlphaBeta(alpha, beta).value();
    variable.success_duration = Posterior(median_s, 0.25, 20);
    variable.failure_duration = Posterior(0.6 * median_s, 0.5, 3);
    return plan_.AddVariable(variable);
  }
  int Condition(std::string name, double alpha, double beta) {
    PlanVariable variable;
    variable.kind = PlanVariable::Kind::kCondition;
    variable.name = std::move(name);
    variable.beta = BetaBernoulli::FromAlphaBeta(alpha, beta).value();
    return plan_.AddVariable(variable);
  }
  PlanNodeId Add(PlanNode::Kind kind, std::vector<PlanNodeId> children, int count = 0) {
    PlanNode node;
    node.kind = kind;
    node.children = std::move(children);
    node.count = count;
    return plan_.root = plan_.Add(node);
  }
  PlanNodeId Leaf(int variable) {
    PlanNode node;
    node.kind = PlanNode::Kind::kLeaf;
    node.variable = variable;
    node.label = plan_.variables[variable].name;
    return plan_.Add(node);
  }
  Plan& plan() { return plan_; }

 private:
  Plan plan_;
};

Plan DancePlan() {
  PlanMaker maker;
  const int raise = maker.Action("raise(arms)", 19, 2, 1.0);
  const int lower = maker.Action("lower(arms)", 25, 1.5, 0.8);
  const int left = maker.Action("look(left)", 9, 1, 0.6);
  const int right = maker.Action("look(right)", 9.5, 0.5, 0.6);
  const int forward = maker.Action("look(forward)", 14, 1, 0.5);
  std::vector<PlanNodeId> steps;
  for (int variable : {raise, lower, left, right, forward, raise, lower}) {
    steps.push_back(maker.Leaf(variable));
  }
  maker.Add(PlanNode::Kind::kSequence, steps);
  return maker.plan();
}

Plan RetryIfPlan() {
  PlanMaker maker;
  const int look = maker.Action("look(left)", 9, 1, 0.6);
  const int blocked = maker.Condition("blocked(door)", 3, 7);
  const int push = maker.Action("push(door)", 6, 3, 2.0);
  const int open = maker.Action("open(door)", 12, 2, 3.0);
  const int grasp = maker.Action("grasp(cup)", 4, 2, 1.5);
  const int step = maker.Action("step(forward)", 40, 1, 0.7);
  const int walk = maker.Action("walk(through)", 20, 1, 4.0);
  const PlanNodeId branch =
      maker.Add(PlanNode::Kind::kIf, {maker.Leaf(push), maker.Leaf(open)});
  maker.plan().nodes[branch].condition = blocked;
  const PlanNodeId retry = maker.Add(PlanNode::Kind::kRetry, {maker.Leaf(grasp)}, 3);
  const PlanNodeId repeat = maker.Add(PlanNode::Kind::kRepeat, {maker.Leaf(step)}, 4);
  maker.Add(PlanNode::Kind::kSequence,
            {maker.Leaf(look), branch, retry, repeat, maker.Leaf(walk)});
  return maker.plan();
}

const Plan& BenchPlan(int index) {
  static const Plan dance = DancePlan();
  static const Plan retry_if = RetryIfPlan();
  return index == 0 ? dance : retry_if;
}

std::string NigJson(const NormalInverseGamma& nig) {
  return fmt::format(
      R"({{"mean": {:.17g}, "kappa": {:.17g}, "shape": {:.17g}, "scale": {:.17g}}})",
      nig.mean, nig.kappa, nig.shape, nig.scale);
}

std::string KindName(PlanNode::Kind kind) {
  switch (kind) {
    case PlanNode::Kind::kLeaf:
      return "leaf";
    case PlanNode::Kind::kSequence:
      return "sequence";
    case PlanNode::Kind::kIf:
      return "if";
    case PlanNode::Kind::kRetry:
      return "retry";
    case PlanNode::Kind::kRepeat:
      return "repeat";
    case PlanNode::Kind::kChoose:
      return "choose";
  }
  return "?";
}

// The plan as JSON, the format bench/plan_simulation_numpy.py reads.
std::string PlanJson(const Plan& plan, const std::string& name) {
  std::string json = fmt::format("{{\"name\": \"{}\", \"root\": {},\n \"variables\": [",
                                 name, plan.root);
  for (std::size_t v = 0; v < plan.variables.size(); ++v) {
    const PlanVariable& variable = plan.variables[v];
    json += fmt::format(
        "{}\n  {{\"name\": \"{}\", \"kind\": \"{}\", \"alpha\": {:.17g}, \"beta\": "
        "{:.17g}, "
        "\"success\": {}, \"failure\": {}}}",
        v == 0 ? "" : ",", variable.name,
        variable.kind == PlanVariable::Kind::kAction ? "action" : "condition",
        variable.beta.alpha(), variable.beta.beta(), NigJson(variable.success_duration),
        NigJson(variable.failure_duration));
  }
  json += "],\n \"nodes\": [";
  for (std::size_t id = 0; id < plan.nodes.size(); ++id) {
    const PlanNode& node = plan.nodes[id];
    json += fmt::format(
        "{}\n  {{\"kind\": \"{}\", \"variable\": {}, \"condition\": {}, \"decided\": {}, "
        "\"children\": [{}], \"count\": {}, \"chosen\": {}, \"elapsed_s\": {:.17g}}}",
        id == 0 ? "" : ",", KindName(node.kind), node.variable, node.condition,
        node.decided ? (*node.decided ? "true" : "false") : "null",
        fmt::join(node.children, ", "), node.count, node.chosen, node.elapsed_s);
  }
  return json + "]}\n";
}

void BM_SimulatePlan(benchmark::State& state) {
  const Plan& plan = BenchPlan(static_cast<int>(state.range(0)));
  MonteCarloOptions options;
  options.samples = kSamples;
  options.threads = static_cast<int>(state.range(1));
  options.deadline_s = 10.0;
  double success = 0.0;
  for (auto _ : state) {
    auto result = SimulatePlan(plan, options);
    if (!result) {
      state.SkipWithError(result.error().message.c_str());
      return;
    }
    success = result->success.value;
    benchmark::DoNotOptimize(result);
    ++options.seed;
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kSamples));
  state.counters["success"] = success;
}
BENCHMARK(BM_SimulatePlan)
    ->ArgNames({"plan", "threads"})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Args({1, 1})
    ->Args({1, 2})
    ->UseRealTime()
    ->Repetitions(7)
    ->ReportAggregatesOnly(true)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace selfassess

int main(int argc, char** argv) {
  constexpr const char* kWritePlans = "--write_plans=";
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], kWritePlans, std::strlen(kWritePlans)) == 0) {
      const std::string directory = argv[i] + std::strlen(kWritePlans);
      for (const auto& [index, name] :
           {std::pair{0, "dance"}, std::pair{1, "retry_if"}}) {
        std::ofstream out(directory + "/" + name + ".json");
        out << selfassess::PlanJson(selfassess::BenchPlan(index), name);
        if (!out) {
          fmt::print(stderr, "cannot write {}/{}.json\n", directory, name);
          return 1;
        }
      }
      return 0;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
