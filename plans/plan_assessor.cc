#include "plans/plan_assessor.h"

#include <fmt/format.h>

#include <algorithm>
#include <utility>

#include "model/number_format.h"
#include "plans/plan_duration.h"
#include "plans/root_conditions.h"

namespace selfassess {
namespace {

std::string Plural(std::size_t count, std::string_view noun) {
  return fmt::format("{} {}{}", count, noun, count == 1 ? "" : "s");
}

double Observations(const Plan& plan) {
  double n = 0.0;
  for (const PlanVariable& variable : plan.variables) n += variable.observations;
  return n;
}

// The number of top-level steps of a plan expanded at its root (1 for a plan that is
// not a sequence).
int TopLevelSteps(const Plan& plan) {
  const PlanNode& root = plan.nodes[plan.root];
  return root.kind == PlanNode::Kind::kSequence ? static_cast<int>(root.children.size())
                                                : 1;
}

}  // namespace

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
      success_(library, model, options_.success, options_.build, options_.exact),
      // With a deadline, P(done within it) of an action's own model comes with its
      // duration estimate.
      success_durations_(library, model,
                         [&] {
                           DurationOptions successes = options_.duration;
                           if (options_.monte_carlo.deadline_s) {
                             successes.within_s = options_.monte_carlo.deadline_s;
                           }
                           return successes;
                         }()),
      failure_durations_(library, model,
                         [&] {
                           DurationOptions failures = options_.duration;
                           failures.failures = true;
                           return failures;
                         }()),
      durations_{success_durations_, failure_durations_} {}

Result<PlanAssessment> PlanAssessor::Assess(const Term& action, const Context& context,
                                            const Hypotheses& hypotheses) const {
  if (auto valid = options_.Validate(); !valid) return std::unexpected(valid.error());
  RootConditions conditions;
  if (options_.check_conditions) {
    auto checked = CheckRootConditions(library_, beliefs_, action, hypotheses);
    if (!checked) return std::unexpected(checked.error());
    conditions = std::move(*checked);
  }
  if (conditions.failed) {
    return Finish(ConditionNotMet(action, context, *conditions.failed), action, context);
  }
  auto answer = AnswerFor(action, context, hypotheses);
  if (!answer) return std::unexpected(answer.error());
  PlanAssessment assessment = Finish(std::move(*answer), action, context);
  if (!conditions.undecided.empty()) {
    std::string& note = assessment.success.note;
    note +=
        fmt::format("{}not checked (no beliefs): the condition{} {}",
                    note.empty() ? "" : "; ", conditions.undecided.size() == 1 ? "" : "s",
                    JoinTerms(conditions.undecided, " and "));
  }
  return assessment;
}

Result<PlanAssessor::Answer> PlanAssessor::AnswerFor(const Term& action,
                                                     const Context& context,
                                                     const Hypotheses& hypotheses) const {
  auto own = success_estimator().EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  const bool primitive = library_.Find(action)->script->primitive;
  if (*own) {
    if (hypotheses.empty()) return OwnModel(**own, action, context);
    if (primitive) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("{} is a primitive: it has no steps to assume done, leave "
                      "out or decide",
                      action.ToString()));
    }
    return ScaledOwnModel(**own, action, context, hypotheses);
  }
  if (primitive) {
    // Its one-leaf plan is built only to check the hypotheses against it.
    if (!hypotheses.empty()) {
      auto plan = BuildPlan(action, context, hypotheses);
      if (!plan) return std::unexpected(plan.error());
    }
    return Default(action, context);
  }
  auto plan = BuildPlan(action, context, hypotheses);
  if (!plan) return std::unexpected(plan.error());
  if (hypotheses.only_completed()) {
    return CompletedSteps(*plan, action, context, hypotheses.completed);
  }
  return ComposedPlan(*plan, action, context);
}

PlanAssessment PlanAssessor::Finish(Answer answer, const Term& action,
                                    const Context& context) const {
  PlanAssessment assessment;
  assessment.success = ToEstimate(answer.success, action, context, options_.success);
  assessment.duration = std::move(answer.duration);
  assessment.success_within_deadline = answer.success_within_deadline;
  assessment.method = answer.method;
  assessment.simulation = std::move(answer.simulation);
  return assessment;
}

PlanAssessor::Answer PlanAssessor::ConditionNotMet(const Term& action,
                                                   const Context& context,
                                                   const Term& condition) const {
  // The executor would not start it (a pre-condition) or would stop it at once (an
  // operating condition): success is certainly 0, a point mass.
  Answer answer;
  answer.method = AssessmentMethod::kConditionNotMet;
  SuccessAnswer& success = answer.success;
  success.point_mass_at_zero = true;
  success.exact = true;
  success.source = EstimateSource::kComposed;
  success.prior = "none: a condition does not hold";
  success.note = fmt::format(
      "cannot succeed now: its condition {} does not hold (beliefs and assumptions); "
      "alpha, beta stand for a point mass at 0",
      condition.ToString());
  success.unmet_condition = condition.ToString();
  answer.duration.action = action.ToString();
  answer.duration.context = context;
  answer.duration.note = "no duration: it cannot succeed now";
  answer.duration.unmet_condition = success.unmet_condition;
  return answer;
}

Result<PlanAssessor::Answer> PlanAssessor::OwnModel(const SuccessEstimate& own,
                                                    const Term& action,
                                                    const Context& context) const {
  Answer answer;
  answer.success = SuccessAnswer::Estimated(own);
  answer.method = AssessmentMethod::kOwnModel;
  if (!options_.durations) return answer;
  const std::optional<double> deadline_s = options_.monte_carlo.deadline_s;
  auto duration = success_durations_.EstimateOwn(action, context);
  if (!duration) return std::unexpected(duration.error());
  if (*duration) {
    answer.duration = std::move(**duration);
    // Success and time taken as independent for an action's own model: the deadline's
    // P(done within) is the duration estimator's (its within_s, see the constructor).
    if (deadline_s && answer.duration.probability_within) {
      answer.success_within_deadline =
          MonteCarloFigure{own.mean * *answer.duration.probability_within, 0.0};
    }
    return answer;
  }
  // Its steps' time depends on control steps: the duration comes from its plan.
  auto plan = BuildPlan(action, context, {});
  if (!plan) return std::unexpected(plan.error());
  auto simulated = SimulatedDurations(*plan, action, context);
  if (!simulated) return std::unexpected(simulated.error());
  answer.duration = std::move(simulated->duration);
  answer.simulation = std::move(simulated->simulation);
  if (simulated->success_within_deadline) {
    answer.success_within_deadline = MonteCarloFigure{
        own.mean * answer.duration.probability_within.value_or(0.0), 0.0};
  }
  return answer;
}

Result<PlanAssessor::Answer> PlanAssessor::ScaledOwnModel(
    const SuccessEstimate& own, const Term& action, const Context& context,
    const Hypotheses& hypotheses) const {
  // Its log-risk scaled by the plan's composed effect of the hypotheses.
  auto full = BuildPlan(action, context, {});
  if (!full) return std::unexpected(full.error());
  auto changed = BuildPlan(action, context, hypotheses);
  if (!changed) return std::unexpected(changed.error());
  auto composed_full = ComposedSuccess(*full);
  if (!composed_full) return std::unexpected(composed_full.error());
  auto simulated = ComposedPlan(*changed, action, context);
  if (!simulated) return std::unexpected(simulated.error());
  double composed_changed = simulated->success.mean;  // exact, or sampled
  double mean = 0.0;
  if (hypotheses.only_completed()) {
    // As in situ after that many steps: the rest is C_n / C_k of the whole plan (the
    // steps done share unknowns with the rest, so their success says something of it).
    auto prefix = PrefixSuccess(*full, hypotheses.completed);
    if (!prefix) return std::unexpected(prefix.error());
    composed_changed = RemainingComposedSuccess(*composed_full, *prefix);
    mean = SuccessAfterSteps(own.mean, *composed_full, *prefix, TopLevelSteps(*full),
                             hypotheses.completed);
  } else {
    mean = ScaleByPlan(own.mean, composed_changed, *composed_full, 1.0);
  }
  Answer answer;
  answer.method = AssessmentMethod::kOwnModelScaledByPlan;
  answer.success = SuccessAnswer::OfMeanAndStrength(mean, own.alpha + own.beta);
  answer.success.source = own.source;
  answer.success.n = own.n;
  answer.success.prior = own.prior;
  answer.success.note = fmt::format(
      "what-if: its own model {} scaled by its plan's composed success {} -> {}",
      WrittenNumber(own.mean), WrittenNumber(*composed_full),
      WrittenNumber(composed_changed));
  answer.duration = std::move(simulated->duration);
  answer.simulation = std::move(simulated->simulation);
  return answer;
}

Result<PlanAssessor::Answer> PlanAssessor::Default(const Term& action,
                                                   const Context& context) const {
  Answer answer;
  answer.method = AssessmentMethod::kDefault;
  auto estimate = success_estimator().Estimate(action, context);
  if (!estimate) return std::unexpected(estimate.error());
  answer.success = SuccessAnswer::Estimated(std::move(*estimate));
  if (!options_.durations) return answer;
  auto duration = success_durations_.Estimate(action, context);
  if (!duration) return std::unexpected(duration.error());
  answer.duration = std::move(*duration);
  return answer;
}

Result<PlanAssessor::Answer> PlanAssessor::ComposedPlan(const Plan& plan,
                                                        const Term& action,
                                                        const Context& context) const {
  auto exact = ComputeExactSuccess(plan, options_.exact);
  if (!exact) return std::unexpected(exact.error());
  Answer answer;
  std::optional<MonteCarloResult> simulated;
  if (options_.durations || !exact->exact) {
    auto run = SimulatePlan(plan, WithMedian(options_.monte_carlo));
    if (!run) return std::unexpected(run.error());
    simulated = std::move(*run);
  }
  if (exact->exact) {
    answer.method = AssessmentMethod::kExactComposition;
    answer.success = SuccessAnswer::OfMoments(exact->mean, exact->variance());
    answer.success.note = fmt::format(
        "exact mean and variance over {} and {}; interval from the moment-matched Beta",
        Plural(plan.LeafCount(), "step"), Plural(plan.variables.size(), "unknown"));
  } else {
    answer.method = AssessmentMethod::kMonteCarlo;
    answer.success = SuccessAnswer::OfMoments(simulated->success.value,
                                              simulated->success_variance.value);
    answer.success.note = fmt::format(
        "Monte Carlo ({}: {} samples, standard error {}); interval from the "
        "moment-matched Beta",
        exact->reason, simulated->samples, WrittenNumber(simulated->success.standard_error));
  }
  answer.success.source = EstimateSource::kComposed;
  answer.success.n = Observations(plan);
  answer.success.prior = "none of its own: the composition of its plan";
  if (simulated && options_.durations) AddDurations(*simulated, action, context, answer);
  answer.simulation = std::move(simulated);
  return answer;
}

void PlanAssessor::AddDurations(const MonteCarloResult& simulated, const Term& action,
                                const Context& context, Answer& answer) const {
  answer.duration = DurationGivenSuccess(simulated, options_.monte_carlo);
  answer.duration.action = action.ToString();
  answer.duration.context = context;
  answer.success_within_deadline = simulated.success_within_deadline;
}

Result<PlanAssessor::Answer> PlanAssessor::SimulatedDurations(const Plan& plan,
                                                              const Term& action,
                                                              const Context& context) const {
  auto simulated = SimulatePlan(plan, WithMedian(options_.monte_carlo));
  if (!simulated) return std::unexpected(simulated.error());
  Answer answer;
  AddDurations(*simulated, action, context, answer);
  answer.simulation = std::move(*simulated);
  return answer;
}

Result<PlanAssessor::Answer> PlanAssessor::CompletedSteps(const Plan& plan,
                                                          const Term& action,
                                                          const Context& context,
                                                          int completed) const {
  // As in situ: P(rest | the first k done) = C_n / C_k of the whole plan, which
  // conditions the unknowns the steps done share with the rest. `plan` (built without
  // the steps done) gives the durations and the spread.
  auto answer = ComposedPlan(plan, action, context);
  if (!answer) return answer;
  auto full = BuildPlan(action, context, {});
  if (!full) return std::unexpected(full.error());
  auto composed_full = ComposedSuccess(*full);
  if (!composed_full) return std::unexpected(composed_full.error());
  auto prefix = PrefixSuccess(*full, completed);
  if (!prefix) return std::unexpected(prefix.error());
  SuccessAnswer rest = SuccessAnswer::OfMeanAndStrength(
      SuccessAfterSteps(std::nullopt, *composed_full, *prefix, TopLevelSteps(*full),
                        completed),
      answer->success.beta.strength());
  rest.source = answer->success.source;
  rest.n = answer->success.n;
  rest.prior = std::move(answer->success.prior);
  rest.note = fmt::format(
      "what-if {} steps done: the plan's composed success {} over that of those steps {} "
      "(as in situ); spread of the remaining steps' composition",
      completed, WrittenNumber(*composed_full), WrittenNumber(*prefix));
  answer->success = std::move(rest);
  return answer;
}

Result<Plan> PlanAssessor::BuildPlan(const Term& action, const Context& context,
                                     const Hypotheses& hypotheses) const {
  PlanBuildOptions build = options_.build;
  build.expand_root = true;
  PlanBuilder builder(library_, model_, beliefs_, success_estimator(), durations_,
                      build);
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

Result<double> PlanAssessor::PrefixSuccess(const Plan& plan, int steps) const {
  if (steps <= 0) return 1.0;
  const PlanNode& root = plan.nodes[plan.root];
  if (root.kind != PlanNode::Kind::kSequence) return ComposedSuccess(plan);
  Plan prefix = plan;
  PlanNode head = root;
  head.children.assign(
      root.children.begin(),
      root.children.begin() +
          std::min<std::size_t>(static_cast<std::size_t>(steps), root.children.size()));
  prefix.root = prefix.Add(std::move(head));
  return ComposedSuccess(prefix);
}

Result<InSituBaseline> PlanAssessor::Baseline(const Term& action,
                                              const Context& context) const {
  InSituBaseline baseline;
  auto apriori = Assess(action, context);
  if (!apriori) return std::unexpected(apriori.error());
  baseline.a_priori_mean = apriori->success.mean;
  baseline.a_priori_strength = apriori->success.alpha + apriori->success.beta;
  auto own = success_estimator().EstimateOwn(action, context);
  if (!own) return std::unexpected(own.error());
  baseline.own_model = own->has_value();
  auto plan = BuildPlan(action, context, {});
  if (!plan) return std::unexpected(plan.error());
  baseline.prefix_success.push_back(1.0);
  for (int k = 1; k <= TopLevelSteps(*plan); ++k) {
    auto composed = PrefixSuccess(*plan, k);
    if (!composed) return std::unexpected(composed.error());
    // Prefixes can only lose success; sampling noise must not make the answer fall.
    baseline.prefix_success.push_back(
        std::min(*composed, baseline.prefix_success.back()));
  }
  return baseline;
}

Result<PlanAssessment> PlanAssessor::AssessInSitu(const Term& action,
                                                  const Context& context,
                                                  const InSituBaseline& baseline,
                                                  const Progress& progress) const {
  if (baseline.prefix_success.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "an empty in situ baseline");
  }
  const int steps = baseline.steps();
  const int done = std::clamp(progress.completed, 0, steps);
  // The remaining plan: the steps still to run, the current one past its elapsed time.
  Hypotheses remaining;
  remaining.completed = done;
  remaining.current_elapsed_s = progress.elapsed_s;
  std::optional<Answer> rest;
  RunningFactor running;
  if (done < steps) {
    auto plan = BuildPlan(action, context, remaining);
    if (!plan) return std::unexpected(plan.error());
    auto assessed = ComposedPlan(*plan, action, context);
    if (!assessed) return std::unexpected(assessed.error());
    rest = std::move(*assessed);
    auto factor = RunningStepFactor(*plan, progress.elapsed_s, *rest);
    if (!factor) return std::unexpected(factor.error());
    running = std::move(*factor);
  }
  Answer answer;
  answer.method = baseline.own_model ? AssessmentMethod::kInSituOwnModel
                                     : AssessmentMethod::kInSituConditioned;
  answer.success =
      SuccessAnswer::OfMeanAndStrength(InSituSuccess(baseline, done, running.factor),
                                       std::max(baseline.a_priori_strength, 1e-3));
  answer.success.source =
      baseline.own_model ? EstimateSource::kPrior : EstimateSource::kComposed;
  answer.success.prior = fmt::format("a priori {} when the goal started",
                                     WrittenNumber(baseline.a_priori_mean));
  answer.success.note =
      fmt::format("in situ after {} of {} steps succeeded{}", done, steps, running.note);
  if (rest) {
    answer.duration = std::move(rest->duration);
    answer.duration.note = "the remaining time: " + answer.duration.note;
    answer.simulation = std::move(rest->simulation);
  } else {
    answer.duration.action = action.ToString();
    answer.duration.context = context;
    answer.duration.note = "every step is done";
  }
  return Finish(std::move(answer), action, context);
}

Result<PlanAssessor::RunningFactor> PlanAssessor::RunningStepFactor(const Plan& rest,
                                                                   double elapsed_s,
                                                                   Answer& answer) const {
  // P(the current step succeeds | it has run elapsed_s) / P(it succeeds): the factor by
  // which the time already spent changes the remaining composed success (Monte Carlo:
  // the sampler conditions the in-progress step's outcome on its survival).
  RunningFactor running;
  if (elapsed_s <= 0.0) return running;
  if (!answer.simulation) {  // success only: the conditioning still needs it
    auto sampled = SimulatePlan(rest, options_.monte_carlo);
    if (!sampled) return std::unexpected(sampled.error());
    answer.simulation = std::move(*sampled);
  }
  // The same plan with no time spent in the current step.
  Plan unconditioned = rest;
  for (PlanNode& node : unconditioned.nodes) node.elapsed_s = 0.0;
  auto before = ComposedSuccess(unconditioned);
  if (!before) return std::unexpected(before.error());
  if (*before > 0.0) {
    running.factor = answer.simulation->success.value / *before;
    running.note = fmt::format(
        "; the current step has run {} s: the rest succeeds {} times as often (Monte "
        "Carlo, standard error {})",
        WrittenNumber(elapsed_s), WrittenNumber(running.factor),
        WrittenNumber(answer.simulation->success.standard_error / *before));
  }
  return running;
}

Result<AlternativeRanking> PlanAssessor::RankAlternatives(const Step& choose,
                                                          const Bindings& bindings,
                                                          const Context& context) const {
  PlanBuilder builder(library_, model_, beliefs_, success_estimator(), durations_,
                      options_.build);
  return builder.RankAlternatives(choose, bindings, context);
}

}  // namespace selfassess
