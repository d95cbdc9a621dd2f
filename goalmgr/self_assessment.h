// The robot's self-assessment: the facade the dialogue and the command line ask "how
// likely, how sure, how long, which step, which is better" — a priori, and in situ
// while a goal runs. It answers from the goal manager's snapshots (GoalManager::
// Snapshot: the robot's context, a copy of its beliefs, a copy of the performance
// model when it has changed, the running goal's frozen baseline and progress), copied
// under the manager's lock in one go; every computation, Monte Carlo included, runs
// outside that lock, so a question never holds up the robot.
//
// The assessors are long-lived: one per kind of question (success alone; with
// durations; per credible level and deadline asked), over its own copy of the model,
// so that fit caches survive between questions and are refitted only when the model
// has changed.
#ifndef SELFASSESS_GOALMGR_SELF_ASSESSMENT_H_
#define SELFASSESS_GOALMGR_SELF_ASSESSMENT_H_

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <tuple>

#include "goalmgr/goal.h"
#include "goalmgr/goal_manager.h"
#include "model/belief_store.h"
#include "model/context.h"
#include "model/performance_model.h"
#include "model/term.h"
#include "plans/plan_assessor.h"

namespace selfassess {

class SelfAssessment {
 public:
  // `manager` (and its library) must outlive this. Answers use the manager's assessor
  // options (GoalManager::assessor_options()).
  explicit SelfAssessment(const GoalManager& manager);
  SelfAssessment(const SelfAssessment&) = delete;
  SelfAssessment& operator=(const SelfAssessment&) = delete;

  // The success estimate of `action` now: in situ while a goal for it runs or is
  // suspended (conditioned on the steps done, in the context the goal started in;
  // plans/in_situ.h gives the rule), else a priori for a new attempt in the robot's
  // current context. `level` sets the credible interval's level either way (default:
  // the estimator's). An explicit `context` always asks about a new attempt in that
  // context: the answer is a priori even while a goal for `action` runs (its frozen
  // baseline belongs to the context it started in), so Assess(action, Context()) is
  // the a priori estimate in the empty context whatever runs. Errors: the assessor's.
  [[nodiscard]] Result<SuccessEstimate> Assess(
      const Term& action, std::optional<Context> context = std::nullopt,
      std::optional<double> level = std::nullopt);
  // The duration of `action`: while a goal for it runs, the remaining time; else, or
  // with an explicit `context` (as for Assess), a priori (successful runs).
  [[nodiscard]] Result<DurationEstimate> AssessDuration(
      const Term& action, std::optional<Context> context = std::nullopt);
  // The step of `action`'s plan most likely to fail, and the one whose improvement
  // would raise its success most (a priori, in the robot's current context).
  [[nodiscard]] Result<PlanExplanation> Explain(const Term& action);
  // Which of two actions is better, by success, by median duration, or by P(success
  // within `deadline_s`), in the robot's current context.
  [[nodiscard]] Result<Comparison> Compare(
      const Term& first, const Term& second, CompareBy by,
      std::optional<double> deadline_s = std::nullopt);
  // The in situ assessment of a goal that has started and not ended. Errors:
  // kNotFound, kFailedPrecondition when it has not started or has ended.
  [[nodiscard]] Result<PlanAssessment> AssessInSitu(GoalId id);

 private:
  // What distinguishes the assessors kept: durations wanted, credible level, deadline.
  using AssessorKey = std::tuple<bool, double, std::optional<double>>;

  // The manager's snapshot, the model copied into model_ when it changed, the beliefs
  // into beliefs_. Errors: Snapshot's. REQUIRES: mutex_.
  Result<ManagerSnapshot> Refresh(SnapshotRequest request);
  // The long-lived assessor of one kind of question. REQUIRES: mutex_.
  const PlanAssessor& AssessorFor(bool durations,
                                  std::optional<double> level = std::nullopt,
                                  std::optional<double> deadline_s = std::nullopt);
  // The in situ assessment of a running goal's snapshot. REQUIRES: mutex_.
  Result<PlanAssessment> InSitu(const RunningGoalSnapshot& running,
                                std::optional<double> level);

  const GoalManager& manager_;
  const AssessorOptions options_;

  // Questions are serialized: they share the copies below. Never held with the
  // manager's lock but inside Snapshot.
  std::mutex mutex_;
  PerformanceModel model_;
  std::optional<std::uint64_t> model_version_;  // of the manager's model copied
  BeliefStore beliefs_;
  std::map<AssessorKey, std::unique_ptr<PlanAssessor>> assessors_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_SELF_ASSESSMENT_H_
