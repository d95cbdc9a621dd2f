#include "plans/plan_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include <fmt/format.h>

#include "plans/plan_exact.h"
#include "plans/plan_monte_carlo.h"

namespace selfassess {
namespace {

bool OwnSource(EstimateSource source) {
  return source == EstimateSource::kContext || source == EstimateSource::kLogistic ||
         source == EstimateSource::kSignature || source == EstimateSource::kAction ||
         source == EstimateSource::kPrior;
}

bool Contains(const std::vector<Term>& terms, const Term& term) {
  return std::find(terms.begin(), terms.end(), term) != terms.end();
}

}  // namespace

Result<void> PlanBuildOptions::Validate() const {
  if (max_depth < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("plan max_depth {} must be at least 1", max_depth));
  }
  if (max_nodes < 1) return MakeError(ErrorCode::kInvalidArgument, "plan max_nodes must be >= 1");
  if (outer_depth < 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("plan outer_depth {} must not be negative", outer_depth));
  }
  if (!(condition_prior_strength > 0.0) || !std::isfinite(condition_prior_strength)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("condition_prior_strength {} must be positive",
                                 condition_prior_strength));
  }
  return Ok();
}

BetaBernoulli PlanBuilder::ConditionBeta(const std::vector<Term>& conditions, double prior_mean,
                                         const Context& context) const {
  double mean = std::clamp(prior_mean, 1e-3, 1.0 - 1e-3);
  BetaBernoulli beta = *BetaBernoulli::FromMeanStrength(mean, options_.condition_prior_strength);
  auto signature = Signature::FromTerm(ConditionSignature(conditions));
  if (!signature) return beta;
  const SignatureCells* cells = model_.Find(*signature);
  if (cells == nullptr) return beta;
  // The condition's own observations in exactly this context when there are any, else
  // all of them.
  const CellStats* cell = &cells->total;
  if (!context.empty()) {
    if (const CellStats* exact = model_.FindCell(*signature, context); exact && exact->trials() > 0) {
      cell = exact;
    }
  }
  return beta.Updated(cell->successes, cell->failures);
}

PlanBuilder::PlanBuilder(const ActionLibrary& library, const PerformanceModel& model,
                         const BeliefStore* beliefs, const SuccessEstimator& success,
                         const StepDurations& durations, PlanBuildOptions options)
    : library_(library),
      model_(model),
      beliefs_(beliefs),
      success_(success),
      durations_(durations),
      options_(options) {}

// The state of one Build(): the plan so far, its variables by name, the stack of
// scripts being expanded.
class PlanBuilder::Expansion {
 public:
  Expansion(const PlanBuilder& builder, const Context& context, const Hypotheses& hypotheses)
      : builder_(builder), context_(context), hypotheses_(hypotheses) {}

  Result<AlternativeRanking> RunChoose(const Step& choose, const Bindings& bindings) {
    auto node = ExpandStep(choose, bindings, 0, -1);
    if (!node) return std::unexpected(node.error());
    // The alternatives (and any choose inside them) are expanded before the step itself
    // is ranked, so the last ranking is this step's.
    return last_ranking_;
  }

  Result<Plan> Run(const Term& action) {
    auto root = ExpandAction(action, 0, -1, /*is_root=*/true);
    if (!root) return std::unexpected(root.error());
    plan_.root = *root;
    // A primitive's plan is its one leaf, which is then the step in progress.
    if (plan_.nodes[*root].kind == PlanNode::Kind::kLeaf &&
        hypotheses_.current_elapsed_s > 0.0) {
      MarkInProgress(*root, hypotheses_.current_elapsed_s);
    }
    if (hypotheses_.completed > 0 && completed_seen_ < hypotheses_.completed) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("{} completed steps assumed, but {} has {} top-level steps",
                                   hypotheses_.completed, action.ToString(), completed_seen_));
    }
    for (const Term& removed : hypotheses_.removed) {
      if (!Contains(removed_seen_, removed)) {
        return MakeError(ErrorCode::kInvalidArgument,
                         fmt::format("no step {} in {} to leave out", removed.ToString(),
                                     action.ToString()));
      }
    }
    if (auto valid = plan_.Validate(); !valid) return std::unexpected(valid.error());
    return std::move(plan_);
  }

 private:
  Result<PlanNodeId> Add(PlanNode node) {
    if (plan_.nodes.size() >= builder_.options_.max_nodes) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("the plan has more than {} nodes (max_nodes)",
                                   builder_.options_.max_nodes));
    }
    return plan_.Add(std::move(node));
  }

  // The variable of a ground action, made once and shared by its occurrences.
  Result<int> VariableFor(const Term& action, const std::optional<SuccessEstimate>& own,
                          int depth) {
    const std::string key = action.ToString();
    if (auto it = variables_.find(key); it != variables_.end()) return it->second;
    PlanVariable variable;
    variable.kind = PlanVariable::Kind::kAction;
    variable.name = key;
    if (own) {
      variable.beta = own->distribution();
      variable.source = std::string(ToString(own->source));
      variable.observations = own->n;
    } else {
      variable.source = std::string(ToString(EstimateSource::kDefault));
    }
    auto durations = DurationsOf(action, depth);
    if (!durations) return std::unexpected(durations.error());
    variable.success_duration = durations->first;
    variable.failure_duration = durations->second;
    int index = plan_.AddVariable(std::move(variable));
    variables_[key] = index;
    return index;
  }

  // The log-normal fitted to simulated quantiles 0.1, 0.5, 0.9 as a near-point NIG
  // (as the duration estimator gives a composed estimate): mu = log median,
  // sigma = log(q90 / q10) / (2 z_0.9).
  static NormalInverseGamma NearPoint(
      const std::vector<std::pair<double, MonteCarloFigure>>& quantiles) {
    constexpr double kZ90 = 1.2815515655446004;
    constexpr double kHuge = 1e6;
    const double low = std::max(quantiles[0].second.value, 1e-6);
    const double median = std::max(quantiles[1].second.value, 1e-6);
    const double high = std::max(quantiles[2].second.value, low);
    const double sigma = std::max(std::log(high / low) / (2.0 * kZ90), 1e-3);
    return {.mean = std::log(median),
            .kappa = kHuge,
            .shape = kHuge,
            .scale = sigma * sigma * (kHuge - 1.0)};
  }

  // The success and failure duration parameters of one attempt of `action`: its
  // duration estimators' when they have an answer (a failure estimate that cannot be
  // made stands in with the success one); for a script whose steps' time depends on
  // control steps (no runs, no duration_prior), SimulatedDurations.
  Result<std::pair<NormalInverseGamma, NormalInverseGamma>> DurationsOf(const Term& action,
                                                                        int depth) {
    auto success = builder_.durations_.success.EstimateOwn(action, context_);
    if (!success) return std::unexpected(success.error());
    if (!*success) return SimulatedDurations(action, depth);
    auto failure = builder_.durations_.failure.Estimate(action, context_);
    return std::pair{(*success)->parameters,
                     failure ? failure->parameters : (*success)->parameters};
  }

  // The durations of a script whose time depends on its control steps: its own plan
  // (expanded whatever its success model) simulated, fitted given success and given
  // failure (all runs for an outcome no sample had).
  Result<std::pair<NormalInverseGamma, NormalInverseGamma>> SimulatedDurations(
      const Term& action, int depth) {
    PlanBuildOptions options = builder_.options_;
    options.expand_root = true;
    options.outer_depth = builder_.options_.outer_depth + depth;
    PlanBuilder sub(builder_.library_, builder_.model_, builder_.beliefs_, builder_.success_,
                    builder_.durations_, options);
    auto plan = sub.Build(action, context_);
    if (!plan) return std::unexpected(plan.error());
    MonteCarloOptions sampling;
    sampling.samples = 4000;
    sampling.threads = 1;
    sampling.quantiles = {0.1, 0.5, 0.9};
    auto simulated = SimulatePlan(*plan, sampling);
    if (!simulated) return std::unexpected(simulated.error());
    const auto& all = simulated->duration_quantiles_s;
    const auto& success = simulated->success_duration_quantiles_s;
    // Failure quantiles are not kept apart; all runs stand in for them.
    return std::pair{NearPoint(success.empty() ? all : success), NearPoint(all)};
  }

  Result<PlanNodeId> ExpandAction(const Term& action, int local_depth, int top_step,
                                  bool is_root) {
    // The nesting counted against max_depth: this plan's and the plans around it.
    const int depth = builder_.options_.outer_depth + local_depth;
    if (depth > builder_.options_.max_depth) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("the plan nests deeper than {} scripts at {}",
                                   builder_.options_.max_depth, action.ToString()));
    }
    auto match = builder_.library_.Find(action);
    if (!match) {
      return MakeError(ErrorCode::kNotFound,
                       fmt::format("unknown action '{}' in the plan", action.ToString()));
    }
    // A root expanded whatever its model is not asked for one (a composed prior, in
    // situ answers, explanations and what-ifs build such plans).
    const bool force_expand =
        is_root && builder_.options_.expand_root && !match->script->primitive;
    std::optional<SuccessEstimate> own;
    if (!force_expand) {
      auto estimated = builder_.success_.EstimateOwn(action, context_, depth);
      if (!estimated) return std::unexpected(estimated.error());
      if (estimated->has_value() && OwnSource((*estimated)->source)) own = std::move(*estimated);
    }
    const bool expand = !match->script->primitive && (force_expand || !own);
    if (!expand) {
      auto variable = VariableFor(action, own, depth);
      if (!variable) return std::unexpected(variable.error());
      PlanNode leaf;
      leaf.kind = PlanNode::Kind::kLeaf;
      leaf.variable = *variable;
      leaf.label = action.ToString();
      leaf.top_level_step = top_step;
      return Add(std::move(leaf));
    }
    const std::string name = fmt::format("{}/{}", match->script->name, match->script->arity());
    if (Contains(stack_, Term::Constant(name))) {
      return MakeError(ErrorCode::kLimitExceeded,
                       fmt::format("script '{}' includes itself", match->script->name));
    }
    stack_.push_back(Term::Constant(name));
    auto sequence = ExpandSteps(match->script->steps, match->bindings, local_depth + 1,
                                top_step, /*top_level=*/is_root, action.ToString());
    stack_.pop_back();
    return sequence;
  }

  // The step that has been running for `elapsed_s`: the first leaf it runs is in
  // progress (both branches' first leaves for an if, the chosen alternative's for a
  // choose; only one of them runs).
  void MarkInProgress(PlanNodeId id, double elapsed_s) {
    PlanNode& node = plan_.nodes[id];
    switch (node.kind) {
      case PlanNode::Kind::kLeaf:
        node.elapsed_s = elapsed_s;
        return;
      case PlanNode::Kind::kSequence:
        if (!node.children.empty()) MarkInProgress(node.children.front(), elapsed_s);
        return;
      case PlanNode::Kind::kIf:
        if (node.decided) {
          MarkInProgress(node.children[*node.decided ? 0 : 1], elapsed_s);
        } else {
          for (PlanNodeId child : node.children) MarkInProgress(child, elapsed_s);
        }
        return;
      case PlanNode::Kind::kRetry:
      case PlanNode::Kind::kRepeat:
        if (node.count > 0) MarkInProgress(node.children.front(), elapsed_s);
        return;
      case PlanNode::Kind::kChoose:
        MarkInProgress(node.children[node.chosen], elapsed_s);
        return;
    }
  }

  Result<PlanNodeId> Sequence(std::vector<PlanNodeId> children, std::string label, int top_step) {
    PlanNode node;
    node.kind = PlanNode::Kind::kSequence;
    node.children = std::move(children);
    node.label = std::move(label);
    node.top_level_step = top_step;
    return Add(std::move(node));
  }

  Result<PlanNodeId> ExpandSteps(const std::vector<Step>& steps, const Bindings& bindings,
                                 int depth, int top_step, bool top_level, std::string label) {
    std::vector<PlanNodeId> children;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const int step_index = top_level ? static_cast<int>(i) : top_step;
      if (top_level) {
        completed_seen_ = static_cast<int>(steps.size());
        if (static_cast<int>(i) < hypotheses_.completed) continue;  // already done
      }
      auto child = ExpandStep(steps[i], bindings, depth, step_index);
      if (!child) return std::unexpected(child.error());
      if (*child == kNoPlanNode) continue;  // a removed step
      if (top_level && static_cast<int>(i) == hypotheses_.completed &&
          hypotheses_.current_elapsed_s > 0.0) {
        MarkInProgress(*child, hypotheses_.current_elapsed_s);
      }
      children.push_back(*child);
    }
    return Sequence(std::move(children), std::move(label), top_step);
  }

  // Decides a conjunction by hypotheses, then beliefs; nullopt when neither decides.
  Result<std::optional<bool>> Decide(const std::vector<Term>& conditions, bool observed) {
    bool all_true = true;
    for (const Term& condition : conditions) {
      if (Contains(hypotheses_.assume_false, condition)) return std::optional<bool>(false);
      if (!Contains(hypotheses_.assume_true, condition)) all_true = false;
    }
    if (all_true) return std::optional<bool>(true);
    if (observed) return std::optional<bool>();
    if (builder_.beliefs_ == nullptr) {
      return MakeError(ErrorCode::kFailedPrecondition,
                       fmt::format("the condition {} is decided by beliefs, and none were given",
                                   JoinTerms(conditions, " and ")));
    }
    auto holds = HoldsUnder(*builder_.beliefs_, hypotheses_, conditions);
    if (!holds) return std::unexpected(holds.error());
    return std::optional<bool>(*holds);
  }

  Result<PlanNodeId> ExpandStep(const Step& step, const Bindings& bindings, int depth,
                                int top_step) {
    switch (step.kind) {
      case Step::Kind::kAction: {
        Term ground = Substitute(step.action, bindings);
        if (Contains(hypotheses_.removed, ground)) {
          removed_seen_.push_back(ground);
          return kNoPlanNode;
        }
        return ExpandAction(ground, depth, top_step, /*is_root=*/false);
      }
      case Step::Kind::kIf: {
        std::vector<Term> conditions;
        for (const Term& condition : step.conditions) {
          conditions.push_back(Substitute(condition, bindings));
        }
        auto decided = Decide(conditions, step.p.has_value());
        if (!decided) return std::unexpected(decided.error());
        PlanNode node;
        node.kind = PlanNode::Kind::kIf;
        node.label = "if " + JoinTerms(conditions, " and ");
        node.top_level_step = top_step;
        node.decided = *decided;
        if (!*decided) {
          const std::string key = "condition:" + ConditionSignature(conditions).ToString();
          auto it = variables_.find(key);
          if (it == variables_.end()) {
            PlanVariable variable;
            variable.kind = PlanVariable::Kind::kCondition;
            variable.name = ConditionSignature(conditions).ToString();
            variable.beta = builder_.ConditionBeta(conditions, *step.p, context_);
            variable.source = "condition";
            variable.observations =
                std::max(variable.beta.strength() - builder_.options_.condition_prior_strength, 0.0);
            it = variables_.emplace(key, plan_.AddVariable(std::move(variable))).first;
          }
          node.condition = it->second;
        }
        auto then_branch = ExpandSteps(step.then_steps, bindings, depth, top_step, false, "then");
        if (!then_branch) return then_branch;
        auto else_branch = ExpandSteps(step.else_steps, bindings, depth, top_step, false, "else");
        if (!else_branch) return else_branch;
        node.children = {*then_branch, *else_branch};
        return Add(std::move(node));
      }
      case Step::Kind::kRetry:
      case Step::Kind::kRepeat: {
        const bool retry = step.kind == Step::Kind::kRetry;
        auto body = ExpandSteps(step.body, bindings, depth, top_step, false, "body");
        if (!body) return body;
        PlanNode node;
        node.kind = retry ? PlanNode::Kind::kRetry : PlanNode::Kind::kRepeat;
        node.count = retry ? step.attempts : step.times;
        node.children = {*body};
        node.label = fmt::format("{} {}", retry ? "retry" : "repeat", node.count);
        node.top_level_step = top_step;
        return Add(std::move(node));
      }
      case Step::Kind::kChoose: {
        PlanNode node;
        node.kind = PlanNode::Kind::kChoose;
        node.by = step.by;
        node.label = fmt::format("choose by {}", ToString(step.by));
        node.top_level_step = top_step;
        for (std::size_t i = 0; i < step.alternatives.size(); ++i) {
          auto alternative = ExpandSteps(step.alternatives[i], bindings, depth, top_step, false,
                                         fmt::format("alternative {}", i + 1));
          if (!alternative) return alternative;
          node.children.push_back(*alternative);
        }
        auto ranking = Rank(node);
        if (!ranking) return std::unexpected(ranking.error());
        node.chosen = ranking->chosen;
        last_ranking_ = std::move(*ranking);
        return Add(std::move(node));
      }
    }
    return MakeError(ErrorCode::kInternal, "unknown step kind");
  }

  // The alternative the assessment prefers: highest exact success, or lowest median
  // duration (a seeded Monte Carlo estimate); the first on ties.
  Result<AlternativeRanking> Rank(const PlanNode& node) {
    AlternativeRanking ranking;
    ranking.by = node.by;
    MonteCarloOptions sampling;
    sampling.samples = 4000;
    sampling.threads = 1;
    sampling.quantiles = {0.5};
    for (std::size_t i = 0; i < node.children.size(); ++i) {
      Plan sub = plan_;
      sub.root = node.children[i];
      double figure = 0.0;
      if (node.by == ChooseBy::kSuccess) {
        auto exact = ComputeExactSuccess(sub);
        if (!exact) return std::unexpected(exact.error());
        if (exact->exact) {
          figure = exact->mean;
        } else {
          auto simulated = SimulatePlan(sub, sampling);
          if (!simulated) return std::unexpected(simulated.error());
          figure = simulated->success.value;
        }
      } else {
        // The median given success, not over all runs (a failing alternative ends
        // early and would look fast), and the median, not the mean: with an unknown
        // log-duration variance the predictive time has no finite mean, and the sample
        // mean of a weakly known step is dominated by its tail. An alternative that
        // never succeeds in the simulation ranks last.
        auto simulated = SimulatePlan(sub, sampling);
        if (!simulated) return std::unexpected(simulated.error());
        figure = simulated->success_duration_quantiles_s.empty()
                     ? std::numeric_limits<double>::infinity()
                     : simulated->success_duration_quantiles_s.front().second.value;
      }
      if (i > 0) {
        const double best = ranking.figures[ranking.chosen];
        const bool better = node.by == ChooseBy::kSuccess ? figure > best : figure < best;
        if (better) ranking.chosen = static_cast<int>(i);  // strict: ties go to the first
      }
      ranking.figures.push_back(figure);
    }
    return ranking;
  }

  const PlanBuilder& builder_;
  const Context& context_;
  const Hypotheses& hypotheses_;
  Plan plan_;
  std::map<std::string, int> variables_;
  std::vector<Term> stack_;
  std::vector<Term> removed_seen_;
  int completed_seen_ = 0;
  AlternativeRanking last_ranking_;  // of the choose step expanded last
};

Result<AlternativeRanking> PlanBuilder::RankAlternatives(const Step& choose,
                                                         const Bindings& bindings,
                                                         const Context& context) const {
  if (choose.kind != Step::Kind::kChoose) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: not a choose step", choose.location.ToString()));
  }
  Hypotheses none;
  Expansion expansion(*this, context, none);
  return expansion.RunChoose(choose, bindings);
}

Result<Plan> PlanBuilder::Build(const Term& action, const Context& context,
                                const Hypotheses& hypotheses) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  if (!action.IsGround()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("'{}' has unbound variables", action.ToString()));
  }
  if (hypotheses.completed < 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--completed {} must not be negative", hypotheses.completed));
  }
  Expansion expansion(*this, context, hypotheses);
  return expansion.Run(action);
}

}  // namespace selfassess
