// GoalManager's introspection (goalmgr/goal_manager.h): copies of goals and trees, the
// current / previous / next step of a goal (paper section 3.4.2), and the snapshots a
// question of self-assessment reads, each taken under the manager's lock.
#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "goalmgr/goal_manager.h"

namespace selfassess {

std::optional<Goal> GoalManager::GetGoal(GoalId id) const {
  std::lock_guard lock(mutex_);
  const Entry* entry = FindEntry(id);
  if (entry == nullptr) return std::nullopt;
  return *entry->goal;
}

std::vector<Goal> GoalManager::ActiveGoals() const {
  std::lock_guard lock(mutex_);
  std::vector<Goal> goals;
  for (const Entry& entry : active_) goals.push_back(*entry.goal);
  return goals;
}

std::vector<Goal> GoalManager::PastGoals() const {
  std::lock_guard lock(mutex_);
  std::vector<Goal> goals;
  for (const Entry& entry : past_) goals.push_back(*entry.goal);
  return goals;
}

std::optional<GoalId> GoalManager::CurrentGoal() const {
  std::lock_guard lock(mutex_);
  if (const Entry* running = RunningEntry()) {
    return running->goal->id;
  }
  std::optional<GoalId> current;
  double latest = -std::numeric_limits<double>::infinity();
  for (const Entry& entry : active_) {
    const Goal& goal = *entry.goal;
    if (goal.status != GoalStatus::kSuspended) continue;
    double started = goal.started_s.value_or(goal.submitted_s);
    if (started >= latest) {
      latest = started;
      current = goal.id;
    }
  }
  return current;
}

std::optional<GoalId> GoalManager::FindGoal(const Term& target) const {
  std::lock_guard lock(mutex_);
  auto matches = [&](const Goal& goal) {
    Bindings a;
    Bindings b;
    return Unify(goal.target, target, a) || Unify(goal.action, target, b);
  };
  // A goal that has started and not ended (running or suspended) first, newest first as
  // in RunningEntryFor; then one still waiting to start; then the one that ended last.
  for (bool started : {true, false}) {
    for (auto it = active_.rbegin(); it != active_.rend(); ++it) {
      if (it->goal->started_s.has_value() == started && matches(*it->goal)) {
        return it->goal->id;
      }
    }
  }
  for (auto it = past_.rbegin(); it != past_.rend(); ++it) {
    if (matches(*it->goal)) return it->goal->id;
  }
  return std::nullopt;
}

Result<ExecutionTree> GoalManager::TreeOf(GoalId id) const {
  std::lock_guard lock(mutex_);
  const Entry* entry = FindEntry(id);
  if (entry == nullptr)
    return MakeError(ErrorCode::kNotFound, fmt::format("no goal {}", id));
  return entry->executor->tree();
}

Result<std::optional<StepInfo>> GoalManager::StepOf(StepLocation location,
                                                    GoalId id) const {
  std::lock_guard lock(mutex_);
  const Entry* entry = FindEntry(id);
  if (entry == nullptr)
    return MakeError(ErrorCode::kNotFound, fmt::format("no goal {}", id));
  const ExecutionTree& tree = entry->executor->tree();
  const ExecutionNode& root = tree.node(tree.root());
  std::vector<NodeId> steps = tree.StepChildren(root.id);
  if (root.script != nullptr && root.script->primitive) steps = {root.id};
  auto info = [&](NodeId node_id) {
    const ExecutionNode& node = tree.node(node_id);
    return StepInfo{node.id,        node.action, node.script,
                    node.arguments, node.status, node.justification};
  };
  std::optional<std::size_t> current;
  if (!IsTerminal(entry->goal->status)) {
    for (std::size_t i = 0; i < steps.size(); ++i) {
      if (!IsTerminal(tree.node(steps[i]).status)) {
        current = i;
        break;
      }
    }
  }
  switch (location) {
    case StepLocation::kCurrent:
      if (current) return std::optional<StepInfo>(info(steps[*current]));
      return std::optional<StepInfo>();
    case StepLocation::kPrevious:
      if (current) {
        if (*current == 0) return std::optional<StepInfo>();
        return std::optional<StepInfo>(info(steps[*current - 1]));
      }
      for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
        if (tree.node(*it).ran) return std::optional<StepInfo>(info(*it));
      }
      return std::optional<StepInfo>();
    case StepLocation::kNext:
      if (current && *current + 1 < steps.size()) {
        return std::optional<StepInfo>(info(steps[*current + 1]));
      }
      return std::optional<StepInfo>();
  }
  return std::optional<StepInfo>();
}

const GoalManager::Entry* GoalManager::RunningEntryFor(const Term& action) const {
  for (auto it = active_.rbegin(); it != active_.rend(); ++it) {
    const Goal& goal = *it->goal;
    if (!goal.started_s || IsTerminal(goal.status) || !it->baseline) continue;
    Bindings target;
    Bindings chosen;
    if (Unify(goal.target, action, target) || Unify(goal.action, action, chosen))
      return &*it;
  }
  return nullptr;
}

RunningGoalSnapshot GoalManager::SnapshotOf(const Entry& entry) const {
  const ExecutionTree& tree = entry.executor->tree();
  const ExecutionNode& root = tree.node(tree.root());
  std::vector<NodeId> steps = tree.StepChildren(root.id);
  if (root.script != nullptr && root.script->primitive) steps = {root.id};
  RunningGoalSnapshot snapshot;
  snapshot.id = entry.goal->id;
  snapshot.target = entry.goal->target;
  snapshot.action = entry.goal->action;
  snapshot.context = root.context;
  snapshot.baseline = *entry.baseline;
  for (NodeId id : steps) {
    const ExecutionNode& step = tree.node(id);
    if (step.status == ActionStatus::kSucceeded) {
      ++snapshot.progress.completed;
      continue;
    }
    if (step.status == ActionStatus::kRunning && step.start_s) {
      snapshot.progress.elapsed_s = std::max(clock_.NowS() - *step.start_s, 0.0);
    }
    break;
  }
  return snapshot;
}

Result<ManagerSnapshot> GoalManager::Snapshot(const SnapshotRequest& request) const {
  std::lock_guard lock(mutex_);
  ManagerSnapshot snapshot;
  if (request.goal) {
    const Entry* entry = FindEntry(*request.goal);
    if (entry == nullptr) {
      return MakeError(ErrorCode::kNotFound, fmt::format("no goal {}", *request.goal));
    }
    if (!entry->goal->started_s || IsTerminal(entry->goal->status) || !entry->baseline) {
      return MakeError(
          ErrorCode::kFailedPrecondition,
          fmt::format("goal {} ({}) is not running: {}", *request.goal,
                      entry->goal->target.ToString(), ToString(entry->goal->status)));
    }
    snapshot.running = SnapshotOf(*entry);
  } else if (request.running_for) {
    if (const Entry* running = RunningEntryFor(*request.running_for)) {
      snapshot.running = SnapshotOf(*running);
    }
  }
  snapshot.context = environment_.robot->CurrentContext();
  snapshot.beliefs = beliefs_;
  snapshot.model_version = model_.version();
  if (request.model_version != model_.version()) snapshot.model = model_;
  return snapshot;
}

Context GoalManager::CurrentContext() const {
  std::lock_guard lock(mutex_);
  return environment_.robot->CurrentContext();
}

BeliefStore GoalManager::Beliefs() const {
  std::lock_guard lock(mutex_);
  return beliefs_;
}

}  // namespace selfassess
