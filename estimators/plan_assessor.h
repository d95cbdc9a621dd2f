// The plan assessor: success and duration distributions for whole plans, a priori,
// under what-if hypotheses and in situ, with explanations and comparisons. It answers
// from the action's own model when the back-off chain has one, else from its plan:
// exactly (mean and variance of the success polynomial, estimators/plan_exact.h) when
// the plan allows, else by Monte Carlo (estimators/plan_monte_carlo.h), and always by
// Monte Carlo for durations, saying which in `method`.
//
// A script with its own model and also steps (the dance: an explicit prior of 0.9 over
// seven steps) answers what-ifs and in situ questions by one rule: its log-risk
// L = -log P is spread over its steps in proportion to their composed log-risk. With
// C the composed success of the steps still to run (or of the plan under the
// hypotheses) and C0 that of the whole plan, P' = P^(log C / log C0). It equals the a
// priori answer before the first step (C = C0), rises to 1 as steps succeed (C -> 1,
// never falling since C only grows), and scales a what-if by its composed effect.
// A plan without a model of its own conditions exactly: P(rest | done) = C0 / C_done.
#ifndef SELFASSESS_ESTIMATORS_PLAN_ASSESSOR_H_
#define SELFASSESS_ESTIMATORS_PLAN_ASSESSOR_H_

#include <optional>
#include <string>
#include <vector>

#include "estimators/duration_estimator.h"
#include "estimators/plan.h"
#include "estimators/plan_builder.h"
#include "estimators/plan_exact.h"
#include "estimators/plan_monte_carlo.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/performance_model.h"

namespace selfassess {

struct AssessorOptions {
  EstimatorOptions success;
  DurationOptions duration;     // quantiles and P(done within) of single actions
  PlanBuildOptions build;
  ExactOptions exact;
  MonteCarloOptions monte_carlo;  // samples, seed, threads, quantiles, deadline
  // Default true. False: success only; a plan is simulated only when its success has
  // no exact answer (predictions made before every step need no durations).
  bool durations = true;
  // Default true: the asked action's pre- and operating conditions are decided against
  // the beliefs, and one that does not hold makes its success 0 (what it can do now).
  // False: they are not checked (what it knows: model snapshots, which compare one
  // model with another, not the moment's posture).
  bool check_conditions = true;

  [[nodiscard]] Result<void> Validate() const;
};

struct PlanAssessment {
  SuccessEstimate success;
  // "How long will it take": for a plan, the time of the runs that succeed (as an
  // action's own model counts its successful runs), its probability_within P(done
  // within T | success); the figures over all runs, failures included, are in
  // `simulation` and named in duration.note.
  DurationEstimate duration;
  // P(succeeded and done within the deadline), when a deadline was set (Monte Carlo).
  std::optional<MonteCarloFigure> success_within_deadline;
  // How the success answer was computed: "own model", "exact composition",
  // "Monte Carlo (100000 samples)", "own model scaled by the plan" (what-if, in situ).
  std::string method;
  bool monte_carlo = false;  // some figure came from sampling
  std::optional<MonteCarloResult> simulation;
};

// What the executor has done so far in a running goal.
struct Progress {
  int completed = 0;       // top-level steps finished successfully
  double elapsed_s = 0.0;  // seconds the current top-level step has been running
};

// Frozen at the start of a goal so that in situ answers are coherent: the a priori
// success and the composed success of each prefix of its top-level steps.
struct InSituBaseline {
  double a_priori_mean = 1.0;
  double a_priori_strength = 2.0;       // alpha + beta of the a priori estimate
  bool own_model = false;               // the goal's action has a model of its own
  std::vector<double> prefix_success;   // C_0 = 1, C_1, ..., C_n
};

// One step's part in a plan's risk.
struct StepRisk {
  std::string step;               // the step's label, "look(right)"
  int top_level_step = -1;
  double failure_share = 0.0;     // P(the plan fails at this step)
  double success_if_perfect = 0.0;  // the plan's success if this step always succeeded
};

struct PlanExplanation {
  // The action's success: its own model's when it has one (the shares and
  // improvements are then scaled to it), else its plan's composition.
  double success = 0.0;
  std::vector<StepRisk> steps;            // every action variable, riskiest first
  std::optional<StepRisk> most_likely_to_fail;
  // Unset when the plan's success has no exact answer (improvements are exact only).
  std::optional<StepRisk> best_improvement;
  std::string note;
};

enum class CompareBy { kSuccess, kDuration, kDeadline };
std::string_view ToString(CompareBy by);

struct Comparison {
  CompareBy by = CompareBy::kSuccess;
  std::optional<double> deadline_s;
  PlanAssessment first;
  PlanAssessment second;
  int better = 0;       // 0: first, 1: second
  double first_value = 0.0;   // the compared figure of each
  double second_value = 0.0;
  std::string reason;   // "P(success) 0.9 vs 0.5", "median duration 7.3 s vs 12 s"

  // The same figure (an action compared with itself, say): `better` names no winner.
  bool tie() const { return first_value == second_value; }
};

// `options` with the quantile 0.5 added when it is not among options.quantiles (the
// median of a plan's duration must be the median, whatever quantiles are asked).
MonteCarloOptions WithMedian(MonteCarloOptions options);

// The duration of a simulated plan as callers see it: mean, median and the quantiles
// of `asked` over the samples that succeeded, P(done within the deadline | success),
// source kComposed, and a note that gives the all-runs figures (the median over all
// runs, P(done within T), P(succeeded and done within T)). No quantiles and median 0
// when no sample succeeded. REQUIRES: `simulated` ran with WithMedian(asked).
DurationEstimate DurationGivenSuccess(const MonteCarloResult& simulated,
                                      const MonteCarloOptions& asked);

// The root action's pre- and operating conditions, decided now.
struct RootConditions {
  std::vector<Term> conditions;  // pre then operating, bound
  std::optional<Term> failed;    // the first one that does not hold
  std::vector<Term> undecided;   // those no belief store or hypothesis decides
};

class PlanAssessor {
 public:
  // Everything must outlive the assessor. `beliefs` decides `if`s without p: (may be
  // null when none are needed).
  PlanAssessor(const ActionLibrary& library, const PerformanceModel& model,
               const BeliefStore* beliefs, AssessorOptions options = {});

  // A priori (or under `hypotheses`) success and duration of a ground action or plan.
  // The action's own pre- and operating conditions are decided first against the
  // beliefs with the hypotheses applied (assume_true asserted, assume_false
  // retracted): one that does not hold means it cannot succeed now (method "condition
  // not met", mean, sd and interval 0, alpha = 1e-9 and beta = 1 standing for the point
  // mass so that distribution() stays valid, no duration, a note naming it); all
  // holding add nothing; without beliefs they are undecided, assessed as if they held,
  // and the note says so. The conditions of the steps inside are not decided: they
  // depend on the effects of earlier steps, which the plan does not simulate, and the
  // executor checks them when it gets there. Post-conditions are effects, certain
  // given success. Errors: those of the estimators and the plan builder (bad input is
  // kInvalidArgument / kNotFound / kLimitExceeded, nothing changes).
  [[nodiscard]] Result<PlanAssessment> Assess(const Term& action, const Context& context,
                                              const Hypotheses& hypotheses = {}) const;

  // The baseline to freeze when a goal for `action` starts.
  [[nodiscard]] Result<InSituBaseline> Baseline(const Term& action, const Context& context) const;
  // In situ: the probability that the running goal succeeds given `progress` (from the
  // frozen baseline) and the distribution of its remaining time given success (Monte
  // Carlo over the steps still to run, the current one conditioned on its elapsed
  // time). With elapsed_s > 0 the remaining composed success C_n / C_k is multiplied by
  // S_e / S_0, S_e the simulated success of the rest with the current step's outcome
  // conditioned on its survival (plan_monte_carlo.h) and S_0 its success without; the
  // factor carries Monte Carlo error, given in the note. Approximation: when the
  // current top-level step is composite (a retry of several steps, a sub-script), all
  // its elapsed time is charged to its first leaf (every first leaf of an uncertain
  // if), as if that leaf had been running all along; the executor's progress does not
  // say which leaf runs now.  Pre- and operating conditions are not re-checked here
  // (the steps' effects change the beliefs while the goal runs).
  [[nodiscard]] Result<PlanAssessment> AssessInSitu(const Term& action, const Context& context,
                                                    const InSituBaseline& baseline,
                                                    const Progress& progress) const;

  // The step most likely to fail and the step whose improvement would raise the
  // plan's success most.
  [[nodiscard]] Result<PlanExplanation> Explain(const Term& action, const Context& context) const;

  // Which of two actions or plans is better by success, by duration, or by P(success
  // within a deadline). By duration compares the medians given success: the typical
  // time of a run that does the job (a run that fails early is short and must not
  // win), and the median since with an unknown log-duration variance the predictive
  // time has no finite mean; a plan that never succeeds in the simulation loses.
  [[nodiscard]] Result<Comparison> Compare(const Term& first, const Term& second, CompareBy by,
                                           std::optional<double> deadline_s,
                                           const Context& context) const;

  // The alternatives of a `choose` step as the assessment ranks them now, under the
  // beliefs (for the executor: it takes ranking.chosen).
  [[nodiscard]] Result<AlternativeRanking> RankAlternatives(const Step& choose,
                                                            const Bindings& bindings,
                                                            const Context& context) const;

  const AssessorOptions& options() const { return options_; }

 private:
  Result<RootConditions> CheckRootConditions(const Term& action,
                                             const Hypotheses& hypotheses) const;
  Result<PlanAssessment> AssessIgnoringConditions(const Term& action, const Context& context,
                                                  const Hypotheses& hypotheses) const;
  Result<Plan> BuildPlan(const Term& action, const Context& context, const Hypotheses& hypotheses,
                         bool expand_root) const;
  // Success (exact or sampled) and durations (sampled) of a built plan.
  Result<PlanAssessment> AssessPlan(const Plan& plan, const Term& action,
                                    const Context& context) const;
  Result<double> ComposedSuccess(const Plan& plan) const;
  // C_k: the composed success of the first `steps` top-level steps of `plan`.
  Result<double> PrefixSuccess(const Plan& plan, int steps) const;
  // Hypotheses that only assume the first steps done: answered by C_n / C_k, as in situ.
  static bool OnlyCompleted(const Hypotheses& hypotheses);

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  const BeliefStore* beliefs_;
  AssessorOptions options_;
  SuccessEstimator success_;
  DurationEstimator success_durations_;
  DurationEstimator failure_durations_;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_PLAN_ASSESSOR_H_
