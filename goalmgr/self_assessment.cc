#include "goalmgr/self_assessment.h"

#include <utility>

namespace selfassess {
namespace {

// The request of a question about `action`: in situ when a goal for it runs, unless an
// explicit context asks about a new attempt.
SnapshotRequest AboutAction(const Term& action, const std::optional<Context>& context) {
  SnapshotRequest request;
  if (!context) request.running_for = action;
  return request;
}

}  // namespace

SelfAssessment::SelfAssessment(const GoalManager& manager)
    : manager_(manager), options_(manager.assessor_options()) {}

Result<ManagerSnapshot> SelfAssessment::Refresh(SnapshotRequest request) {
  request.model_version = model_version_;
  auto snapshot = manager_.Snapshot(request);
  if (!snapshot) return snapshot;
  if (snapshot->model) {
    // The assessors refer to model_: their caches see the new version and refit.
    model_ = std::move(*snapshot->model);
    snapshot->model.reset();
    model_version_ = snapshot->model_version;
  }
  beliefs_ = snapshot->beliefs;
  return snapshot;
}

const PlanAssessor& SelfAssessment::AssessorFor(bool durations,
                                                std::optional<double> level,
                                                std::optional<double> deadline_s) {
  const double asked_level = level.value_or(options_.success.level);
  AssessorKey key{durations, asked_level, deadline_s};
  auto it = assessors_.find(key);
  if (it == assessors_.end()) {
    AssessorOptions options = options_;
    options.durations = durations;
    options.success.level = asked_level;
    if (deadline_s) options.monte_carlo.deadline_s = deadline_s;
    it = assessors_
             .emplace(key, std::make_unique<PlanAssessor>(manager_.library(), model_,
                                                          &beliefs_, std::move(options)))
             .first;
  }
  return *it->second;
}

Result<PlanAssessment> SelfAssessment::InSitu(const RunningGoalSnapshot& running,
                                              std::optional<double> level) {
  return AssessorFor(/*durations=*/true, level)
      .AssessInSitu(running.action, running.context, running.baseline, running.progress);
}

Result<SuccessEstimate> SelfAssessment::Assess(const Term& action,
                                               std::optional<Context> context,
                                               std::optional<double> level) {
  std::lock_guard lock(mutex_);
  auto snapshot = Refresh(AboutAction(action, context));
  if (!snapshot) return std::unexpected(snapshot.error());
  if (snapshot->running) {
    auto in_situ = InSitu(*snapshot->running, level);
    if (!in_situ) return std::unexpected(in_situ.error());
    return std::move(in_situ->success);
  }
  auto assessment = AssessorFor(/*durations=*/false, level)
                        .Assess(action, context ? *context : snapshot->context);
  if (!assessment) return std::unexpected(assessment.error());
  return std::move(assessment->success);
}

Result<DurationEstimate> SelfAssessment::AssessDuration(const Term& action,
                                                        std::optional<Context> context) {
  std::lock_guard lock(mutex_);
  auto snapshot = Refresh(AboutAction(action, context));
  if (!snapshot) return std::unexpected(snapshot.error());
  if (snapshot->running) {
    auto in_situ = InSitu(*snapshot->running, std::nullopt);
    if (!in_situ) return std::unexpected(in_situ.error());
    return std::move(in_situ->duration);
  }
  auto assessment = AssessorFor(/*durations=*/true)
                        .Assess(action, context ? *context : snapshot->context);
  if (!assessment) return std::unexpected(assessment.error());
  return std::move(assessment->duration);
}

Result<PlanExplanation> SelfAssessment::Explain(const Term& action) {
  std::lock_guard lock(mutex_);
  auto snapshot = Refresh({});
  if (!snapshot) return std::unexpected(snapshot.error());
  return AssessorFor(/*durations=*/true).Explain(action, snapshot->context);
}

Result<Comparison> SelfAssessment::Compare(const Term& first, const Term& second,
                                           CompareBy by,
                                           std::optional<double> deadline_s) {
  std::lock_guard lock(mutex_);
  auto snapshot = Refresh({});
  if (!snapshot) return std::unexpected(snapshot.error());
  const std::optional<double> deadline =
      by == CompareBy::kDeadline ? deadline_s : std::nullopt;
  return AssessorFor(/*durations=*/true, std::nullopt, deadline)
      .Compare(first, second, by, deadline_s, snapshot->context);
}

Result<PlanAssessment> SelfAssessment::AssessInSitu(GoalId id) {
  std::lock_guard lock(mutex_);
  SnapshotRequest request;
  request.goal = id;
  auto snapshot = Refresh(std::move(request));
  if (!snapshot) return std::unexpected(snapshot.error());
  return InSitu(*snapshot->running, std::nullopt);
}

}  // namespace selfassess
