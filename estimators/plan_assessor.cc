#include "estimators/plan_assessor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>

namespace selfassess {
namespace {

std::string Num(double value) { return fmt::format("{:.5g}", value); }

// P' = P^(log C / log C0): the own model's log-risk spread by the plan's composed risk.
double ScaleByPlan(double own_mean, double composed_now, double composed_full, double share_if_riskless) {
  if (composed_now <= 0.0) return 0.0;
  double exponent = share_if_riskless;
  if (composed_full < 1.0 - 1e-12 && composed_full > 0.0) {
    exponent = std::log(composed_now) / std::log(composed_full);
  }
  exponent = std::max(exponent, 0.0);
  return std::pow(std::clamp(own_mean, 0.0, 1.0), exponent);
}

}  // namespace

MonteCarloOptions WithMedian(MonteCarloOptions options) {
  if (std::none_of(options.quantiles.begin(), options.quantiles.end(),
                   [](double q) { return q == 0.5; })) {
    options.quantiles.push_back(0.5);
  }
  return options;
}

DurationEstimate DurationGivenSuccess(const MonteCarloResult& simulated,
                                      const MonteCarloOptions& asked) {
  DurationEstimate duration;
  const auto requested = [&](double q) {
    return std::find(asked.quantiles.begin(), asked.quantiles.end(), q) !=
           asked.quantiles.end();
  };
  duration.mean_s = simulated.success_duration_mean_s.value;
  for (const auto& [q, figure] : simulated.success_duration_quantiles_s) {
    if (q == 0.5) duration.median_s = figure.value;
    if (requested(q)) duration.quantiles.emplace_back(q, figure.value);
  }
  const double successes = simulated.success.value * static_cast<double>(simulated.samples);
  if (simulated.within_deadline) {
    duration.within_s = asked.deadline_s;
    // P(done within T | success), as for an action's own model.
    duration.probability_within =
        successes > 0.0 && simulated.success_within_deadline
            ? std::min(simulated.success_within_deadline->value / simulated.success.value, 1.0)
            : 0.0;
  }
  duration.n = 0.0;
  duration.source = EstimateSource::kComposed;
  duration.prior = "none of its own: the simulated plan";
  std::string all_runs;
  for (const auto& [q, figure] : simulated.duration_quantiles_s) {
    if (q == 0.5) all_runs = fmt::format("median {} s", Num(figure.value));
  }
  if (simulated.within_deadline) {
    all_runs += fmt::format("{}P(done within {} s) {}", all_runs.empty() ? "" : ", ",
                            Num(*asked.deadline_s), Num(simulated.within_deadline->value));
  }
  if (simulated.success_within_deadline) {
    all_runs += fmt::format(", P(succeeded and done within {} s) {}", Num(*asked.deadline_s),
                            Num(simulated.success_within_deadline->value));
  }
  if (successes > 0.0) {
    duration.note = fmt::format(
        "Monte Carlo over the plan: the time given success ({} of {} samples succeeded; "
        "the mean's standard error {} s); all runs, a failure ending the plan early: {}",
        Num(successes), simulated.samples,
        Num(simulated.success_duration_mean_s.standard_error), all_runs);
  } else {
    duration.note = fmt::format(
        "Monte Carlo over the plan: no sample succeeded, so no time given success; all "
        "runs, a failure ending the plan early: {}",
        all_runs);
  }
  return duration;
}

std::string_view ToString(CompareBy by) {
  switch (by) {
    case CompareBy::kSuccess: return "success";
    case CompareBy::kDuration: return "duration";
    case CompareBy::kDeadline: return "deadline";
  }
  return "success";
}

Result<void> AssessorOptions::Validate() const {
  if (auto ok = success.Validate(); !ok) return ok;
  if (auto ok = duration.Validate(); !ok) return ok;
  if (auto ok = build.Validate(); !ok) return ok;
  if (auto ok = exact.Validate(); !ok) return ok;
  return monte_carlo.Validate();
}

PlanAssessor::PlanAssessor(const ActionLibrary& library, const PerformanceModel& model,
                           const BeliefStore* beliefs, AssessorOptions options)
    : library_(library),
      model_(model),
      beliefs_(beliefs),
      options_(std::move(options)),
      success_(library, model, options_.success),
      success_durations_(library, model, options_.duration),
      failure_durations_(library, model, [&] {
        DurationOptions failures = options_.duration;
        failures.failures = true;
        return failures;
      }()) {}

Result<Plan> PlanAssessor::BuildPlan(const Term& action, const Context& context,
                                     const Hypotheses& hypotheses, bool expand_root) const {
  PlanBuildOptions build = options_.build;
  build.expand_root = expand_root;
  PlanBuilder builder(library_, model_, beliefs_, success_, success_durations_,
                      failure_durations_, build);
  return builder.Build(action, context, hypotheses);
}

Result<double> PlanAssessor::ComposedSuccess(const Plan& plan) const {
  auto exact = ComputeExactSuccess(plan, options_.exact);
  if (!exact) return std::unexpected(exact.error());
  if (exact->exact) return exact->mean;
  auto simulated = SimulatePlan(plan, options_.monte_carlo);
  if (!simulated) return std::unexpected(simulated.error());
  return simulated->success.value;
}

bool PlanAssessor::OnlyCompleted(const Hypotheses& hypotheses) {
  return hypotheses.completed > 0 && hypotheses.assume_true.empty() &&
         hypotheses.assume_false.empty() && hypotheses.removed.empty() &&
         hypotheses.current_elapsed_s == 0.0;
}

Result<double> PlanAssessor::PrefixSuccess(const Plan& plan, int steps) const {
  if (steps <= 0) return 1.0;
  const PlanNode& root = plan.nodes[plan.root];
  if (root.kind != PlanNode::Kind::kSequence) return ComposedSuccess(plan);
  Plan prefix = plan;
  PlanNode head = root;
  head.children.assign(root.children.begin(),
                       root.children.begin() +
                           std::min<std::size_t>(static_cast<std::size_t>(steps),
                                                 root.children.size()));
  prefix.root = prefix.Add(std::move(head));
  return ComposedSuccess(prefix);
}

Result<PlanAssessment> PlanAssessor::AssessPlan(const Plan& plan, const Term& action,
                                                const Context& context) const {
  PlanAssessment assessment;
  auto exact = ComputeExactSuccess(plan, options_.exact);
  if (!exact) return std::unexpected(exact.error());
  if (!options_.durations && exact->exact) {
    const double clamped = std::clamp(exact->mean, 1e-12, 1.0 - 1e-12);
    BetaBernoulli beta = BetaBernoulli::MomentMatched(clamped, std::max(exact->variance(), 0.0));
    SuccessEstimate& success = assessment.success;
    success.action = action.ToString();
    success.context = context;
    Summarize(beta, options_.success.level, options_.success.threshold,
              options_.success.highest_density, success);
    success.mean = exact->mean;
    success.sd = std::sqrt(std::max(exact->variance(), 0.0));
    success.source = EstimateSource::kComposed;
    success.exact = false;
    for (const PlanVariable& variable : plan.variables) success.n += variable.observations;
    success.prior = "none of its own: the composition of its plan";
    success.note = "exact mean and variance; interval from the moment-matched Beta";
    assessment.method = "exact composition";
    return assessment;
  }
  auto simulated = SimulatePlan(plan, WithMedian(options_.monte_carlo));
  if (!simulated) return std::unexpected(simulated.error());

  SuccessEstimate& success = assessment.success;
  success.action = action.ToString();
  success.context = context;
  success.level = options_.success.level;
  success.source = EstimateSource::kComposed;
  success.exact = false;
  const std::size_t unknowns = plan.variables.size();
  for (const PlanVariable& variable : plan.variables) success.n += variable.observations;
  double mean = 0.0;
  double variance = 0.0;
  if (exact->exact) {
    mean = exact->mean;
    variance = exact->variance();
    assessment.method = "exact composition";
    const std::size_t leaves = plan.LeafCount();
    success.note = fmt::format("exact mean and variance over {} step{} and {} unknown{}; "
                               "interval from the moment-matched Beta",
                               leaves, leaves == 1 ? "" : "s", unknowns,
                               unknowns == 1 ? "" : "s");
  } else {
    mean = simulated->success.value;
    variance = simulated->success_variance.value;
    assessment.method = "Monte Carlo";
    assessment.monte_carlo = true;
    success.note = fmt::format("Monte Carlo ({}: {} samples, standard error {}); {}",
                               exact->reason, simulated->samples,
                               Num(simulated->success.standard_error),
                               "interval from the moment-matched Beta");
  }
  const double clamped = std::clamp(mean, 1e-12, 1.0 - 1e-12);
  BetaBernoulli beta = BetaBernoulli::MomentMatched(clamped, std::max(variance, 0.0));
  success.mean = mean;
  success.sd = std::sqrt(std::max(variance, 0.0));
  success.interval = beta.CredibleInterval(success.level);
  success.hdi = options_.success.highest_density ? beta.HighestDensityInterval(success.level)
                                                 : success.interval;
  success.alpha = beta.alpha();
  success.beta = beta.beta();
  success.threshold = options_.success.threshold;
  if (success.threshold) success.probability_above = beta.ProbabilityAbove(*success.threshold);
  success.prior = "none of its own: the composition of its plan";

  assessment.duration = DurationGivenSuccess(*simulated, options_.monte_carlo);
  assessment.duration.action = action.ToString();
  assessment.duration.context = context;
  assessment.success_within_deadline = simulated->success_within_deadline;
  assessment.monte_carlo = true;
  assessment.simulation = std::move(*simulated);
  return assessment;
}

Result<RootConditions> PlanAssessor::CheckRootConditions(const Term& action,
                                                         const Hypotheses& hypotheses) const {
  RootConditions result;
  auto match = library_.Find(action);
  if (!match) return result;  // the estimators name the unknown action
  for (const std::vector<Term>* list : {&match->script->pre, &match->script->operating}) {
    for (const Term& condition : *list) {
      result.conditions.push_back(Substitute(condition, match->bindings));
    }
  }
  if (result.conditions.empty()) return result;
  for (const Term& condition : result.conditions) {
    std::optional<bool> holds;
    if (std::find(hypotheses.assume_false.begin(), hypotheses.assume_false.end(), condition) !=
        hypotheses.assume_false.end()) {
      holds = false;
    } else if (std::find(hypotheses.assume_true.begin(), hypotheses.assume_true.end(),
                         condition) != hypotheses.assume_true.end()) {
      holds = true;
    } else if (beliefs_ != nullptr) {
      auto decided = HoldsUnder(*beliefs_, hypotheses, {condition});
      if (!decided) return std::unexpected(decided.error());
      holds = *decided;
    }
    if (!holds) {
      result.undecided.push_back(condition);
    } else if (!*holds) {
      result.failed = condition;
      return result;
    }
  }
  return result;
}

Result<PlanAssessment> PlanAssessor::Assess(const Term& action, const Context& context,
                                            const Hypotheses& hypotheses) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  if (!options_.check_conditions) return AssessIgnoringConditions(action, context, hypotheses);
  auto conditions = CheckRootConditions(action, hypotheses);
  if (!conditions) return std::unexpected(conditions.error());
  if (conditions->failed) {
    // The executor would not start it (a pre-condition) or would stop it at once (an
    // operating condition): success is certainly 0, a point mass.
    PlanAssessment assessment;
    SuccessEstimate& success = assessment.success;
    success.action = action.ToString();
    success.context = context;
    success.level = options_.success.level;
    success.threshold = options_.success.threshold;
    success.alpha = 1e-9;
    success.beta = 1.0;
    success.mean = 0.0;
    success.sd = 0.0;
    success.interval = {0.0, 0.0};
    success.hdi = {0.0, 0.0};
    if (success.threshold) success.probability_above = 0.0;
    success.exact = true;
    success.source = EstimateSource::kComposed;
    success.prior = "none: a condition does not hold";
    success.note = fmt::format(
        "cannot succeed now: its condition {} does not hold (beliefs and assumptions); "
        "alpha, beta stand for a point mass at 0",
        conditions->failed->ToString());
    assessment.duration.action = action.ToString();
    assessment.duration.context = context;
    assessment.duration.note = "no duration: it cannot succeed now";
    success.unmet_condition = conditions->failed->ToString();
    assessment.duration.unmet_condition = success.unmet_condition;
    assessment.method = "condition not met";
    return assessment;
  }
  auto assessed = AssessIgnoringConditions(action, context, hypotheses);
  if (assessed && !conditions->undecided.empty()) {
    std::string& note = assessed->success.note;
    note += fmt::format("{}not checked (no beliefs): the condition{} {}", note.empty() ? "" : "; ",
                        conditions->undecided.size() == 1 ? "" : "s",
                        JoinTerms(conditions->undecided, " and "));
  }
  return assessed;
}

Result<PlanAssessment> PlanAssessor::AssessIgnoringConditions(
    const Term& action, const Context& context, const Hypotheses& hypotheses) const {
  auto own = success_.EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  const bool primitive = library_.Find(action)->script->primitive;
  if (!*own) {
    auto plan = BuildPlan(action, context, hypotheses, /*expand_root=*/false);
    if (!plan) return std::unexpected(plan.error());
    if (primitive || plan->nodes[plan->root].kind == PlanNode::Kind::kLeaf) {
      // A primitive with nothing known: Beta(1, 1), durations from its own estimator.
      PlanAssessment assessment;
      auto estimate = success_.Estimate(action, context);
      if (!estimate) return std::unexpected(estimate.error());
      assessment.success = *estimate;
      auto duration = success_durations_.Estimate(action, context);
      if (!duration) return std::unexpected(duration.error());
      assessment.duration = *duration;
      assessment.method = "default";
      return assessment;
    }
    auto assessed = AssessPlan(*plan, action, context);
    if (!assessed || !OnlyCompleted(hypotheses)) return assessed;
    // As in situ: P(rest | the first k done) = C_n / C_k of the whole plan, which
    // conditions the unknowns the steps done share with the rest.
    auto full = BuildPlan(action, context, {}, /*expand_root=*/false);
    if (!full) return std::unexpected(full.error());
    auto composed_full = ComposedSuccess(*full);
    if (!composed_full) return std::unexpected(composed_full.error());
    auto prefix = PrefixSuccess(*full, hypotheses.completed);
    if (!prefix) return std::unexpected(prefix.error());
    const double mean = *prefix > 0.0 ? std::min(*composed_full / *prefix, 1.0) : 0.0;
    SuccessEstimate& success = assessed->success;
    const double strength = success.alpha + success.beta;
    BetaBernoulli beta =
        *BetaBernoulli::FromMeanStrength(std::clamp(mean, 1e-9, 1.0 - 1e-9), strength);
    Summarize(beta, options_.success.level, options_.success.threshold,
              options_.success.highest_density, success);
    success.mean = mean;
    success.exact = false;
    success.note = fmt::format(
        "what-if {} steps done: the plan's composed success {} over that of those steps {} "
        "(as in situ); spread of the remaining steps' composition",
        hypotheses.completed, Num(*composed_full), Num(*prefix));
    return assessed;
  }
  PlanAssessment assessment;
  assessment.success = **own;
  assessment.method = "own model";
  if (hypotheses.empty()) {
    auto duration = success_durations_.Estimate(action, context);
    if (duration) {
      assessment.duration = *duration;
      if (options_.monte_carlo.deadline_s) {
        // Success and time taken as independent for an action's own model.
        DurationOptions within = options_.duration;
        within.within_s = options_.monte_carlo.deadline_s;
        auto timed = DurationEstimator(library_, model_, within).Estimate(action, context);
        if (timed && timed->probability_within) {
          assessment.duration.within_s = within.within_s;
          assessment.duration.probability_within = timed->probability_within;
          assessment.success_within_deadline =
              MonteCarloFigure{assessment.success.mean * *timed->probability_within, 0.0};
        }
      }
      return assessment;
    }
    if (duration.error().code != ErrorCode::kUnsupported || primitive) {
      return std::unexpected(duration.error());
    }
    // Control steps: the duration comes from simulating the plan.
    auto plan = BuildPlan(action, context, hypotheses, /*expand_root=*/true);
    if (!plan) return std::unexpected(plan.error());
    auto simulated = AssessPlan(*plan, action, context);
    if (!simulated) return std::unexpected(simulated.error());
    assessment.duration = simulated->duration;
    assessment.simulation = simulated->simulation;
    assessment.monte_carlo = true;
    if (simulated->success_within_deadline) {
      assessment.success_within_deadline = MonteCarloFigure{
          assessment.success.mean * simulated->duration.probability_within.value_or(0.0), 0.0};
    }
    return assessment;
  }
  // A what-if on an action with its own model: its log-risk scaled by the plan.
  if (primitive) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{} is a primitive: it has no steps to assume done, leave "
                                 "out or decide",
                                 action.ToString()));
  }
  auto full = BuildPlan(action, context, {}, /*expand_root=*/true);
  if (!full) return std::unexpected(full.error());
  auto changed = BuildPlan(action, context, hypotheses, /*expand_root=*/true);
  if (!changed) return std::unexpected(changed.error());
  auto composed_full = ComposedSuccess(*full);
  if (!composed_full) return std::unexpected(composed_full.error());
  double composed_changed = 0.0;
  double share_if_riskless = 1.0;
  if (!OnlyCompleted(hypotheses)) {
    auto composed = ComposedSuccess(*changed);
    if (!composed) return std::unexpected(composed.error());
    composed_changed = *composed;
  } else {
    // As in situ after that many steps: the rest is C_n / C_k of the whole plan (the
    // steps done share unknowns with the rest, so their success says something of it).
    auto prefix = PrefixSuccess(*full, hypotheses.completed);
    if (!prefix) return std::unexpected(prefix.error());
    composed_changed = *prefix > 0.0 ? std::min(*composed_full / *prefix, 1.0) : 0.0;
    const PlanNode& root = full->nodes[full->root];
    const int steps = root.kind == PlanNode::Kind::kSequence
                          ? static_cast<int>(root.children.size())
                          : 1;
    share_if_riskless = static_cast<double>(std::max(steps - hypotheses.completed, 0)) / steps;
  }
  const double mean = ScaleByPlan(assessment.success.mean, composed_changed, *composed_full,
                                  share_if_riskless);
  const double strength = assessment.success.alpha + assessment.success.beta;
  BetaBernoulli beta = *BetaBernoulli::FromMeanStrength(std::clamp(mean, 1e-9, 1.0 - 1e-9), strength);
  Summarize(beta, options_.success.level, options_.success.threshold,
            options_.success.highest_density, assessment.success);
  assessment.success.mean = mean;
  assessment.success.exact = false;
  assessment.success.note =
      fmt::format("what-if: its own model {} scaled by its plan's composed success {} -> {}",
                  Num((*own)->mean), Num(*composed_full), Num(composed_changed));
  assessment.method = "own model scaled by the plan";
  auto simulated = AssessPlan(*changed, action, context);
  if (!simulated) return std::unexpected(simulated.error());
  assessment.duration = simulated->duration;
  assessment.simulation = simulated->simulation;
  assessment.monte_carlo = true;
  return assessment;
}

Result<InSituBaseline> PlanAssessor::Baseline(const Term& action, const Context& context) const {
  InSituBaseline baseline;
  auto apriori = Assess(action, context);
  if (!apriori) return std::unexpected(apriori.error());
  baseline.a_priori_mean = apriori->success.mean;
  baseline.a_priori_strength = apriori->success.alpha + apriori->success.beta;
  auto own = success_.EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  baseline.own_model = own->has_value();
  auto plan = BuildPlan(action, context, {}, /*expand_root=*/true);
  if (!plan) return std::unexpected(plan.error());
  baseline.prefix_success.push_back(1.0);
  const PlanNode& root = plan->nodes[plan->root];
  if (root.kind != PlanNode::Kind::kSequence) {
    auto composed = ComposedSuccess(*plan);
    if (!composed) return std::unexpected(composed.error());
    baseline.prefix_success.push_back(*composed);
    return baseline;
  }
  for (std::size_t k = 1; k <= root.children.size(); ++k) {
    auto composed = PrefixSuccess(*plan, static_cast<int>(k));
    if (!composed) return std::unexpected(composed.error());
    // Prefixes can only lose success; sampling noise must not make the answer fall.
    baseline.prefix_success.push_back(std::min(*composed, baseline.prefix_success.back()));
  }
  return baseline;
}

Result<PlanAssessment> PlanAssessor::AssessInSitu(const Term& action, const Context& context,
                                                  const InSituBaseline& baseline,
                                                  const Progress& progress) const {
  if (baseline.prefix_success.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "an empty in situ baseline");
  }
  const int steps = static_cast<int>(baseline.prefix_success.size()) - 1;
  const int done = std::clamp(progress.completed, 0, steps);
  const double composed_full = baseline.prefix_success.back();
  const double composed_done = baseline.prefix_success[done];
  // The remaining plan: the steps still to run, the current one past its elapsed time.
  Hypotheses remaining;
  remaining.completed = done;
  remaining.current_elapsed_s = progress.elapsed_s;
  std::optional<PlanAssessment> simulated;
  // P(the current step succeeds | it has run elapsed_s) / P(it succeeds): the factor by
  // which the time already spent changes the remaining composed success (Monte Carlo:
  // the sampler conditions the in-progress step's outcome on its survival).
  double running_factor = 1.0;
  std::string running_note;
  if (done < steps) {
    auto plan = BuildPlan(action, context, remaining, /*expand_root=*/true);
    if (!plan) return std::unexpected(plan.error());
    if (plan->nodes[plan->root].kind == PlanNode::Kind::kLeaf) {
      plan->nodes[plan->root].elapsed_s = progress.elapsed_s;
    }
    auto assessed = AssessPlan(*plan, action, context);
    if (!assessed) return std::unexpected(assessed.error());
    simulated = std::move(*assessed);
    if (progress.elapsed_s > 0.0) {
      if (!simulated->simulation) {  // success only: the conditioning still needs it
        auto sampled = SimulatePlan(*plan, options_.monte_carlo);
        if (!sampled) return std::unexpected(sampled.error());
        simulated->simulation = std::move(*sampled);
      }
      Hypotheses fresh = remaining;
      fresh.current_elapsed_s = 0.0;
      auto unconditioned = BuildPlan(action, context, fresh, /*expand_root=*/true);
      if (!unconditioned) return std::unexpected(unconditioned.error());
      auto before = ComposedSuccess(*unconditioned);
      if (!before) return std::unexpected(before.error());
      if (*before > 0.0) {
        running_factor = simulated->simulation->success.value / *before;
        running_note = fmt::format(
            "; the current step has run {} s: the rest succeeds {} times as often (Monte "
            "Carlo, standard error {})",
            Num(progress.elapsed_s), Num(running_factor),
            Num(simulated->simulation->success.standard_error / *before));
      }
    }
  }
  // The composed success of the steps still to run: C0 / C_done, times the factor.
  double rest = composed_done > 0.0 ? composed_full / composed_done : 0.0;
  rest = std::clamp(rest * running_factor, 0.0, 1.0);
  double mean = 0.0;
  if (baseline.own_model) {
    // Remaining composed risk against the whole plan's C0.
    const double share = steps > 0 ? static_cast<double>(steps - done) / steps : 0.0;
    mean = ScaleByPlan(baseline.a_priori_mean, rest, composed_full, share);
  } else {
    mean = rest;
  }
  PlanAssessment assessment;
  SuccessEstimate& success = assessment.success;
  BetaBernoulli beta = *BetaBernoulli::FromMeanStrength(std::clamp(mean, 1e-9, 1.0 - 1e-9),
                                                        std::max(baseline.a_priori_strength, 1e-3));
  success.action = action.ToString();
  success.context = context;
  Summarize(beta, options_.success.level, options_.success.threshold,
            options_.success.highest_density, success);
  success.mean = mean;
  success.exact = false;
  success.source = baseline.own_model ? EstimateSource::kPrior : EstimateSource::kComposed;
  success.prior = fmt::format("a priori {} when the goal started", Num(baseline.a_priori_mean));
  success.note =
      fmt::format("in situ after {} of {} steps succeeded{}", done, steps, running_note);
  assessment.method = baseline.own_model ? "in situ: own model spread over its steps"
                                         : "in situ: conditioned on the steps done";
  if (simulated) {
    assessment.duration = simulated->duration;
    assessment.duration.note = "the remaining time: " + assessment.duration.note;
    assessment.simulation = simulated->simulation;
    assessment.monte_carlo = true;
  } else {
    assessment.duration.action = action.ToString();
    assessment.duration.context = context;
    assessment.duration.note = "every step is done";
  }
  return assessment;
}

Result<PlanExplanation> PlanAssessor::Explain(const Term& action, const Context& context) const {
  auto plan = BuildPlan(action, context, {}, /*expand_root=*/true);
  if (!plan) return std::unexpected(plan.error());
  PlanExplanation explanation;
  auto exact = ComputeExactSuccess(*plan, options_.exact);
  if (!exact) return std::unexpected(exact.error());
  auto simulated = SimulatePlan(*plan, options_.monte_carlo);
  if (!simulated) return std::unexpected(simulated.error());
  explanation.success = exact->exact ? exact->mean : simulated->success.value;
  std::vector<StepRisk> risks(plan->variables.size());
  std::vector<bool> seen(plan->variables.size(), false);
  for (std::size_t id = 0; id < plan->nodes.size(); ++id) {
    const PlanNode& node = plan->nodes[id];
    if (node.kind != PlanNode::Kind::kLeaf) continue;
    StepRisk& risk = risks[node.variable];
    if (!seen[node.variable]) {
      risk.step = node.label;
      risk.top_level_step = node.top_level_step;
      seen[node.variable] = true;
    }
    if (id < simulated->failure_share.size()) risk.failure_share += simulated->failure_share[id];
  }
  for (std::size_t v = 0; v < plan->variables.size(); ++v) {
    if (!seen[v] || plan->variables[v].kind != PlanVariable::Kind::kAction) continue;
    StepRisk risk = risks[v];
    if (exact->exact) {
      auto pinned = ComputeExactSuccessWith(*plan, static_cast<int>(v), 1.0, options_.exact);
      if (pinned && pinned->exact) risk.success_if_perfect = pinned->mean;
    }
    explanation.steps.push_back(risk);
  }
  // An action with a model of its own (the dance's 0.9) fails with its own probability,
  // not its steps' composition: the failure shares are scaled to it, and a step's
  // improvement is spread by the rule of in situ answers, P^(log C' / log C).
  auto own = success_.EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  std::string scaled;
  if (*own) {
    const double own_mean = (*own)->mean;
    const double composed_failure = 1.0 - simulated->success.value;  // the shares' sum
    for (StepRisk& risk : explanation.steps) {
      if (composed_failure > 0.0) risk.failure_share *= (1.0 - own_mean) / composed_failure;
      if (exact->exact) {
        risk.success_if_perfect =
            ScaleByPlan(own_mean, risk.success_if_perfect, explanation.success, 1.0);
      }
    }
    scaled = fmt::format("; scaled to its own model's P(success) {} (its steps alone: {})",
                         Num(own_mean), Num(explanation.success));
    explanation.success = own_mean;
  }
  std::sort(explanation.steps.begin(), explanation.steps.end(),
            [](const StepRisk& a, const StepRisk& b) { return a.failure_share > b.failure_share; });
  if (!explanation.steps.empty()) explanation.most_likely_to_fail = explanation.steps.front();
  // Improvements are exact figures; without the exact engine there are none (every
  // success_if_perfect would be 0 and the first step would win by default).
  for (const StepRisk& risk : explanation.steps) {
    if (!exact->exact) break;
    if (!explanation.best_improvement ||
        risk.success_if_perfect > explanation.best_improvement->success_if_perfect) {
      explanation.best_improvement = risk;
    }
  }
  explanation.note = exact->exact
                         ? fmt::format("failure shares by Monte Carlo ({} samples); "
                                       "improvements exact{}",
                                       simulated->samples, scaled)
                         : fmt::format("by Monte Carlo ({} samples); {}{}", simulated->samples,
                                       exact->reason, scaled);
  return explanation;
}

Result<Comparison> PlanAssessor::Compare(const Term& first, const Term& second, CompareBy by,
                                         std::optional<double> deadline_s,
                                         const Context& context) const {
  if (by == CompareBy::kDeadline && (!deadline_s || !std::isfinite(*deadline_s) || *deadline_s < 0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "a comparison by deadline needs a finite, non-negative deadline in seconds");
  }
  AssessorOptions options = options_;
  if (by == CompareBy::kDeadline) options.monte_carlo.deadline_s = deadline_s;
  PlanAssessor assessor(library_, model_, beliefs_, options);
  Comparison comparison;
  comparison.by = by;
  comparison.deadline_s = deadline_s;
  auto a = assessor.Assess(first, context);
  if (!a) return std::unexpected(a.error());
  auto b = assessor.Assess(second, context);
  if (!b) return std::unexpected(b.error());
  comparison.first = std::move(*a);
  comparison.second = std::move(*b);
  auto value = [&](const PlanAssessment& assessment) {
    switch (by) {
      case CompareBy::kSuccess: return assessment.success.mean;
      case CompareBy::kDuration:
        // The median given success; a plan that cannot succeed has none and loses.
        return assessment.duration.quantiles.empty() && assessment.duration.median_s <= 0.0
                   ? std::numeric_limits<double>::infinity()
                   : assessment.duration.median_s;
      case CompareBy::kDeadline:
        return assessment.success_within_deadline ? assessment.success_within_deadline->value : 0.0;
    }
    return 0.0;
  };
  comparison.first_value = value(comparison.first);
  comparison.second_value = value(comparison.second);
  const bool lower_is_better = by == CompareBy::kDuration;
  comparison.better = (lower_is_better ? comparison.second_value < comparison.first_value
                                       : comparison.second_value > comparison.first_value)
                          ? 1
                          : 0;
  switch (by) {
    case CompareBy::kSuccess:
      comparison.reason = fmt::format("P(success) {} vs {}", Num(comparison.first_value),
                                      Num(comparison.second_value));
      break;
    case CompareBy::kDuration:
      comparison.reason = fmt::format("median duration given success {} s vs {} s",
                                      Num(comparison.first_value), Num(comparison.second_value));
      break;
    case CompareBy::kDeadline:
      comparison.reason = fmt::format("P(success within {} s) {} vs {}", Num(*deadline_s),
                                      Num(comparison.first_value), Num(comparison.second_value));
      break;
  }
  return comparison;
}

Result<AlternativeRanking> PlanAssessor::RankAlternatives(const Step& choose,
                                                          const Bindings& bindings,
                                                          const Context& context) const {
  PlanBuilder builder(library_, model_, beliefs_, success_, success_durations_,
                      failure_durations_, options_.build);
  return builder.RankAlternatives(choose, bindings, context);
}

}  // namespace selfassess
