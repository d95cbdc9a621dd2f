// The plan assessor: success and duration distributions for whole plans, a priori,
// under what-if hypotheses and in situ, with explanations and comparisons.
//
// Assess picks one answer mode and says which in PlanAssessment::method:
//   condition not met   the action's own pre- or operating condition fails now: 0;
//   own model           the back-off chain has a model of the action itself (an
//                       explicit prior, experience, pooled experience of its arguments);
//                       durations from its duration model, or by simulating its plan
//                       when its steps' time depends on control steps;
//   own model scaled    a what-if on an action with its own model: its log-risk scaled
//     by the plan       by the plan's composed effect (plans/in_situ.h);
//   default             a primitive with nothing known: Beta(1, 1);
//   exact composition / the plan's composition (plans/plan.h): exactly (mean and
//     Monte Carlo       variance of the success polynomial, plans/plan_exact.h) when the
//                       plan allows, else by Monte Carlo (plans/plan_monte_carlo.h);
//                       durations always by Monte Carlo; "as if the first k steps were
//                       done" conditions the composition as in situ (C_n / C_k).
// AssessInSitu answers a running goal by the rules of plans/in_situ.h. Explain
// (plans/plan_explanation.h) and Compare (plans/plan_comparison.h) build on Assess.
#ifndef SELFASSESS_PLANS_PLAN_ASSESSOR_H_
#define SELFASSESS_PLANS_PLAN_ASSESSOR_H_

#include <optional>
#include <vector>

#include "estimators/duration_estimator.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/hypotheses.h"
#include "model/performance_model.h"
#include "plans/assessment.h"
#include "plans/in_situ.h"
#include "plans/plan.h"
#include "plans/plan_builder.h"
#include "plans/plan_comparison.h"
#include "plans/plan_composition.h"
#include "plans/plan_exact.h"
#include "plans/plan_explanation.h"
#include "plans/plan_monte_carlo.h"

namespace selfassess {

struct AssessorOptions {
  EstimatorOptions success;
  DurationOptions duration;  // quantiles and P(done within) of single actions
  PlanBuildOptions build;
  ExactOptions exact;
  MonteCarloOptions monte_carlo;  // samples, seed, threads, quantiles, deadline
  // Default true. False: success only, no duration; a plan is simulated only when its
  // success has no exact answer (predictions made before every step need no durations).
  bool durations = true;
  // Default true: the asked action's pre- and operating conditions are decided against
  // the beliefs, and one that does not hold makes its success 0 (what it can do now).
  // False: they are not checked (what it knows: model snapshots, which compare one
  // model with another, not the moment's posture).
  bool check_conditions = true;

  // The first error of the parts' Validate().
  [[nodiscard]] Result<void> Validate() const;
};

class PlanAssessor {
 public:
  // Everything must outlive the assessor. `beliefs` decides `if`s without p: (may be
  // null when none are needed). Thread-safe for a model and beliefs not written
  // meanwhile; its fit caches are kept until the model changes.
  PlanAssessor(const ActionLibrary& library, const PerformanceModel& model,
               const BeliefStore* beliefs, AssessorOptions options = {});
  PlanAssessor(const PlanAssessor&) = delete;
  PlanAssessor& operator=(const PlanAssessor&) = delete;

  // A priori (or under `hypotheses`) success and duration of a ground action or plan.
  // The action's own pre- and operating conditions are decided first against the
  // beliefs with the hypotheses applied (assume_true asserted, assume_false
  // retracted): one that does not hold means it cannot succeed now (method
  // kConditionNotMet, a point mass at 0, no duration, a note naming it); all holding
  // add nothing; without beliefs they are undecided, assessed as if they held, and the
  // note says so. The conditions of the steps inside are not decided: they depend on
  // the effects of earlier steps, which the plan does not simulate, and the executor
  // checks them when it gets there. Post-conditions are effects, certain given
  // success. Errors: those of the estimators and the plan builder (bad input is
  // kInvalidArgument / kNotFound / kLimitExceeded, nothing changes); kInvalidArgument
  // for hypotheses about the steps of a primitive.
  [[nodiscard]] Result<PlanAssessment> Assess(const Term& action, const Context& context,
                                              const Hypotheses& hypotheses = {}) const;

  // The baseline to freeze when a goal for `action` starts. Errors as Assess.
  [[nodiscard]] Result<InSituBaseline> Baseline(const Term& action,
                                                const Context& context) const;

  // In situ: the probability that the running goal succeeds given `progress` (from the
  // frozen baseline, InSituSuccess of plans/in_situ.h) and the distribution of its
  // remaining time given success (Monte Carlo over the steps still to run, the current
  // one conditioned on its elapsed time). With elapsed_s > 0 the rest's composed
  // success is multiplied by S_e / S_0, S_e the simulated success of the rest with the
  // current step's outcome conditioned on its survival (plans/plan_monte_carlo.h) and
  // S_0 its success without; the factor carries Monte Carlo error, given in the note.
  // Approximation: when the current top-level step is composite (a retry of several
  // steps, a sub-script), all its elapsed time is charged to its first leaf (every
  // first leaf of an uncertain if), as if that leaf had been running all along; the
  // executor's progress does not say which leaf runs now. Pre- and operating
  // conditions are not re-checked here (the steps' effects change the beliefs while
  // the goal runs). Errors: kInvalidArgument for an empty baseline; Assess's.
  [[nodiscard]] Result<PlanAssessment> AssessInSitu(const Term& action,
                                                    const Context& context,
                                                    const InSituBaseline& baseline,
                                                    const Progress& progress) const;

  // The step most likely to fail and the step whose improvement would raise the
  // plan's success most (plans/plan_explanation.h). Errors as Assess.
  [[nodiscard]] Result<PlanExplanation> Explain(const Term& action,
                                                const Context& context) const;

  // Which of two actions or plans is better by success, by duration, or by P(success
  // within a deadline) (plans/plan_comparison.h). Errors as Assess, and
  // kInvalidArgument for a comparison by deadline without a finite, non-negative one.
  [[nodiscard]] Result<Comparison> Compare(const Term& first, const Term& second,
                                           CompareBy by, std::optional<double> deadline_s,
                                           const Context& context) const;

  // The alternatives of a `choose` step as the assessment ranks them now, under the
  // beliefs (for the executor: it takes ranking.chosen).
  [[nodiscard]] Result<AlternativeRanking> RankAlternatives(const Step& choose,
                                                            const Bindings& bindings,
                                                            const Context& context) const;

  const AssessorOptions& options() const { return options_; }
  const SuccessEstimator& success_estimator() const { return success_.estimator(); }

 private:
  // One answer mode's result, before its success is summarized (ToEstimate).
  struct Answer {
    SuccessAnswer success;
    AssessmentMethod method = AssessmentMethod::kOwnModel;
    DurationEstimate duration;
    std::optional<MonteCarloFigure> success_within_deadline;
    std::optional<MonteCarloResult> simulation;
  };

  // Assess without the root's conditions: picks the answer mode.
  Result<Answer> AnswerFor(const Term& action, const Context& context,
                           const Hypotheses& hypotheses) const;
  // The answer modes (see the file comment).
  Answer ConditionNotMet(const Term& action, const Context& context,
                         const Term& condition) const;
  Result<Answer> OwnModel(const SuccessEstimate& own, const Term& action,
                          const Context& context) const;
  Result<Answer> ScaledOwnModel(const SuccessEstimate& own, const Term& action,
                                const Context& context,
                                const Hypotheses& hypotheses) const;
  Result<Answer> Default(const Term& action, const Context& context) const;
  Result<Answer> ComposedPlan(const Plan& plan, const Term& action,
                              const Context& context) const;
  // The plan's durations (given success) and P(succeeded within the deadline) by Monte
  // Carlo, for an answer whose success comes from elsewhere.
  Result<Answer> SimulatedDurations(const Plan& plan, const Term& action,
                                    const Context& context) const;
  // The duration and P(succeeded within the deadline) of a simulated plan into `answer`.
  void AddDurations(const MonteCarloResult& simulated, const Term& action,
                    const Context& context, Answer& answer) const;
  Result<Answer> CompletedSteps(const Plan& plan, const Term& action,
                                const Context& context, int completed) const;
  // The summarized assessment of an answer.
  PlanAssessment Finish(Answer answer, const Term& action, const Context& context) const;

  // The plan of `action` under `hypotheses`, expanded at its root whatever its model
  // (a root without one is expanded anyway; one with its own model is what in situ
  // answers, explanations and what-ifs take apart).
  Result<Plan> BuildPlan(const Term& action, const Context& context,
                         const Hypotheses& hypotheses) const;
  // The plan's success, exact where possible, else sampled.
  Result<double> ComposedSuccess(const Plan& plan) const;
  // C_k: the composed success of the first `steps` top-level steps of `plan`.
  Result<double> PrefixSuccess(const Plan& plan, int steps) const;
  // The factor by which the `elapsed_s` the current step has run changes the rest's
  // success, and the note that says so. `answer` is the rest's assessment (`rest` its
  // plan, the current step marked in progress), simulated here when it was not.
  struct RunningFactor {
    double factor = 1.0;
    std::string note;
  };
  Result<RunningFactor> RunningStepFactor(const Plan& rest, double elapsed_s,
                                          Answer& answer) const;

  const ActionLibrary& library_;
  const PerformanceModel& model_;
  const BeliefStore* beliefs_;
  AssessorOptions options_;
  ComposingSuccessEstimator success_;
  DurationEstimator success_durations_;
  DurationEstimator failure_durations_;
  StepDurations durations_;
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_ASSESSOR_H_
