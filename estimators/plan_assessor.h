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

  [[nodiscard]] Result<void> Validate() const;
};

struct PlanAssessment {
  SuccessEstimate success;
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
  double success = 0.0;                   // the plan's composed success
  std::vector<StepRisk> steps;            // every action variable, riskiest first
  std::optional<StepRisk> most_likely_to_fail;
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
};

class PlanAssessor {
 public:
  // Everything must outlive the assessor. `beliefs` decides `if`s without p: (may be
  // null when none are needed).
  PlanAssessor(const ActionLibrary& library, const PerformanceModel& model,
               const BeliefStore* beliefs, AssessorOptions options = {});

  // A priori (or under `hypotheses`) success and duration of a ground action or plan.
  // Errors: those of the estimators and the plan builder (bad input is
  // kInvalidArgument / kNotFound / kLimitExceeded, nothing changes).
  [[nodiscard]] Result<PlanAssessment> Assess(const Term& action, const Context& context,
                                              const Hypotheses& hypotheses = {}) const;

  // The baseline to freeze when a goal for `action` starts.
  [[nodiscard]] Result<InSituBaseline> Baseline(const Term& action, const Context& context) const;
  // In situ: the probability that the running goal succeeds given `progress` (from the
  // frozen baseline) and the distribution of its remaining time (Monte Carlo over the
  // steps still to run, the current one conditioned on its elapsed time).
  [[nodiscard]] Result<PlanAssessment> AssessInSitu(const Term& action, const Context& context,
                                                    const InSituBaseline& baseline,
                                                    const Progress& progress) const;

  // The step most likely to fail and the step whose improvement would raise the
  // plan's success most.
  [[nodiscard]] Result<PlanExplanation> Explain(const Term& action, const Context& context) const;

  // Which of two actions or plans is better by success, by duration, or by P(success
  // within a deadline). By duration compares the medians: the typical time, since
  // with an unknown log-duration variance the predictive time has no finite mean.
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
  Result<Plan> BuildPlan(const Term& action, const Context& context, const Hypotheses& hypotheses,
                         bool expand_root) const;
  // Success (exact or sampled) and durations (sampled) of a built plan.
  Result<PlanAssessment> AssessPlan(const Plan& plan, const Term& action,
                                    const Context& context) const;
  Result<double> ComposedSuccess(const Plan& plan) const;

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
