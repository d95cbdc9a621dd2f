#include "cli/store_observer.h"

#include <algorithm>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace selfassess::cli {
namespace {

GoalRecord ToRecord(const Goal& goal, int64_t mission_id) {
  GoalRecord record;
  record.mission_id = mission_id;
  record.goal = goal.target.ToString();
  record.priority = goal.priority;
  record.status = std::string(ToString(goal.status));
  record.submitted_s = goal.submitted_s;
  record.started_s = goal.started_s;
  record.ended_s = goal.ended_s;
  record.justification = goal.justification;
  return record;
}

std::optional<Outcome> OutcomeOf(const ExecutionNode& node) {
  if (node.kind != ExecutionNode::Kind::kAction || !node.ran) return std::nullopt;
  switch (node.status) {
    case ActionStatus::kSucceeded: return Outcome::kSuccess;
    case ActionStatus::kFailed: return Outcome::kFailure;
    case ActionStatus::kCanceled: return Outcome::kCanceled;
    default: return std::nullopt;
  }
}

}  // namespace

std::string ArgumentsJson(const ExecutionNode& node) {
  nlohmann::ordered_json arguments = nlohmann::ordered_json::object();
  if (node.script != nullptr) {
    for (const ArgumentSpec& arg : node.script->args) {
      auto it = node.arguments.find(arg.variable);
      if (it != node.arguments.end()) arguments[arg.variable] = it->second.ToString();
    }
  }
  return arguments.dump();
}

std::string ModelStateJson(const SuccessEstimate& estimate) {
  nlohmann::ordered_json state;
  state["source"] = std::string(ToString(estimate.source));
  state["prior"] = estimate.prior;
  state["n"] = estimate.n;
  state["alpha"] = estimate.alpha;
  state["beta"] = estimate.beta;
  state["exact"] = estimate.exact;
  if (!estimate.note.empty()) state["note"] = estimate.note;
  return state.dump();
}

void StoreObserver::Note(const Error& error, std::string_view what) {
  if (errors_.empty()) first_cause_ = error.message;
  errors_.push_back(fmt::format("{}: {}", what, error.message));
}

void StoreObserver::NoteLost(const Error& error, std::string_view what) {
  std::lock_guard lock(mutex_);
  ++other_events_lost_;
  Note(error, what);
}

std::string StoreObserver::LossSummary() const {
  std::lock_guard lock(mutex_);
  if (errors_.empty()) return "";
  std::vector<std::string> lost;
  if (executions_lost_ > 0) {
    const bool the_last = executions_lost_ == executions_ - first_execution_lost_;
    if (executions_lost_ == executions_) {
      lost.push_back(fmt::format("all {} of its executions", executions_));
    } else if (the_last) {
      lost.push_back(fmt::format("its last {} of {} executions", executions_lost_, executions_));
    } else {
      lost.push_back(fmt::format("{} of its {} executions", executions_lost_, executions_));
    }
  }
  if (other_events_lost_ > 0) {
    lost.push_back(fmt::format("{} {}event{} (goals, steps, predictions, snapshots)",
                               other_events_lost_, executions_lost_ > 0 ? "other " : "",
                               other_events_lost_ == 1 ? "" : "s"));
  }
  const int count = executions_lost_ + other_events_lost_;
  return fmt::format("{} {} not recorded: {}", fmt::join(lost, " and "),
                     count == 1 ? "was" : "were", first_cause_);
}

Result<void> EndObservedMission(ExperienceStore& store, const StoreObserver& observer,
                                int64_t mission_id) {
  const std::string lost = observer.LossSummary();
  if (lost.empty()) return store.EndMission(mission_id, MissionEnd::kCompleted);
  auto ended = store.EndMission(mission_id, MissionEnd::kInterrupted);
  return MakeError(ErrorCode::kDatabase,
                   fmt::format("mission {}: {}; {}", mission_id, lost,
                               ended ? "the mission is marked interrupted"
                                     : "it could not be closed either, and the next write "
                                       "to the database will mark it interrupted"));
}

StoreObserver::~StoreObserver() { Flush(); }

void StoreObserver::GroupCommits(std::chrono::milliseconds interval) {
  std::lock_guard lock(mutex_);
  grouping_ = true;
  interval_ = interval;
}

void StoreObserver::Checkpoint() {
  std::lock_guard lock(mutex_);
  if (batch_open_ && std::chrono::steady_clock::now() - batch_opened_ >= interval_) {
    CommitBatch();
  }
}

void StoreObserver::Flush() {
  std::lock_guard lock(mutex_);
  CommitBatch();
}

void StoreObserver::EnsureBatch() {
  if (!grouping_) return;
  // A batch holds the database's write lock: one that has run for the interval is
  // committed before the next event, so that other writers (a second robot's record,
  // say) never wait much longer than the interval, however long a goal runs.
  if (batch_open_ && std::chrono::steady_clock::now() - batch_opened_ >= interval_) {
    CommitBatch();
  }
  if (batch_open_) return;
  // When no batch can be opened (the database is locked by another writer, say), the
  // event is written on its own, and will meet the same error or succeed durably.
  if (!store_.BeginBatch()) return;
  batch_open_ = true;
  batch_opened_ = std::chrono::steady_clock::now();
  batch_executions_ = 0;
  batch_other_events_ = 0;
  batch_goals_.clear();
  batch_nodes_.clear();
}

void StoreObserver::Accepted(bool execution) {
  if (!batch_open_) return;
  if (!execution) {
    ++batch_other_events_;
  } else if (batch_executions_++ == 0) {
    batch_first_execution_ = executions_ - 1;
  }
}

void StoreObserver::CommitBatch() {
  if (!batch_open_) return;
  batch_open_ = false;
  auto committed = store_.CommitBatch();
  if (committed) return;
  if (batch_executions_ > 0) {
    if (executions_lost_ == 0 || batch_first_execution_ < first_execution_lost_) {
      first_execution_lost_ = batch_first_execution_;
    }
    executions_lost_ += batch_executions_;
  }
  other_events_lost_ += batch_other_events_;
  for (GoalId goal : batch_goals_) goal_ids_.erase(goal);
  for (const auto& node : batch_nodes_) node_ids_.erase(node);
  Note(committed.error(), fmt::format("committing {} event(s)",
                                      batch_executions_ + batch_other_events_));
}

int64_t StoreObserver::GoalRecordId(const Goal& goal) {
  auto it = goal_ids_.find(goal.id);
  return it == goal_ids_.end() ? 0 : it->second;
}

void StoreObserver::OnGoal(const Goal& goal) {
  std::lock_guard lock(mutex_);
  GoalRecord record = ToRecord(goal, mission_id_);
  EnsureBatch();
  auto it = goal_ids_.find(goal.id);
  if (it == goal_ids_.end()) {
    auto id = store_.InsertGoal(record);
    if (!id) {
      ++other_events_lost_;
      return Note(id.error(), fmt::format("recording goal {}", record.goal));
    }
    goal_ids_[goal.id] = *id;
    if (batch_open_) batch_goals_.push_back(goal.id);
    return Accepted(/*execution=*/false);
  }
  record.id = it->second;
  if (auto updated = store_.UpdateGoal(record); !updated) {
    ++other_events_lost_;
    return Note(updated.error(), fmt::format("updating goal {}", record.goal));
  }
  Accepted(/*execution=*/false);
}

void StoreObserver::OnNode(const Goal& goal, const ExecutionNode& node) {
  std::lock_guard lock(mutex_);
  int64_t goal_id = GoalRecordId(goal);
  if (goal_id == 0) {  // the goal itself could not be recorded (already noted)
    ++other_events_lost_;
    return;
  }
  NodeRecord record;
  record.goal_id = goal_id;
  record.kind = std::string(ToString(node.kind));
  record.signature = node.kind == ExecutionNode::Kind::kCondition
                         ? fmt::format("{}: {}", node.label, JoinTerms(node.conditions))
                         : node.action.ToString();
  if (node.kind == ExecutionNode::Kind::kControl) record.signature = node.action.name();
  record.arguments = ArgumentsJson(node);
  record.context = node.context;
  record.status = std::string(ToString(node.status));
  record.outcome = OutcomeOf(node);
  record.start_s = node.start_s;
  record.end_s = node.end_s;
  record.duration_s = node.duration_s();
  record.justification = node.justification.text;
  EnsureBatch();
  auto key = std::make_pair(goal.id, node.id);
  auto it = node_ids_.find(key);
  if (it == node_ids_.end()) {
    if (node.parent != kNoNode) {
      auto parent = node_ids_.find(std::make_pair(goal.id, node.parent));
      if (parent == node_ids_.end()) {  // the parent failed to record (noted)
        ++other_events_lost_;
        return;
      }
      record.parent_id = parent->second;
    }
    record.ordinal = node.ordinal;
    auto id = store_.InsertNode(record);
    if (!id) {
      ++other_events_lost_;
      return Note(id.error(), fmt::format("recording step {}", record.signature));
    }
    node_ids_[key] = *id;
    if (batch_open_) batch_nodes_.push_back(key);
    return Accepted(/*execution=*/false);
  }
  record.id = it->second;
  if (auto updated = store_.UpdateNode(record); !updated) {
    ++other_events_lost_;
    return Note(updated.error(), fmt::format("updating step {}", record.signature));
  }
  Accepted(/*execution=*/false);
}

void StoreObserver::OnPrediction(const Goal& goal, const ExecutionNode& node,
                                 const SuccessEstimate& prediction, double clock_s) {
  std::lock_guard lock(mutex_);
  PredictionRecord record;
  record.mission_id = mission_id_;
  if (int64_t goal_id = GoalRecordId(goal); goal_id != 0) record.goal_id = goal_id;
  if (auto it = node_ids_.find(std::make_pair(goal.id, node.id)); it != node_ids_.end()) {
    record.node_id = it->second;
  }
  record.signature = prediction.action;
  record.context = prediction.context;
  record.clock_s = clock_s;
  record.mean = prediction.mean;
  record.sd = prediction.sd;
  record.level = prediction.level;
  record.lower = prediction.interval.lower;
  record.upper = prediction.interval.upper;
  record.alpha = prediction.alpha;
  record.beta = prediction.beta;
  record.source = std::string(ToString(prediction.source));
  record.n = prediction.n;
  record.model_state = ModelStateJson(prediction);
  EnsureBatch();
  if (auto id = store_.RecordPrediction(record); !id) {
    ++other_events_lost_;
    return Note(id.error(), fmt::format("recording the prediction for {}", record.signature));
  }
  Accepted(/*execution=*/false);
}

void StoreObserver::OnExecution(const Goal& goal, const ExecutionNode& node,
                                const Observation& observation) {
  std::lock_guard lock(mutex_);
  ExecutionRecord record(observation);
  record.mission_id = mission_id_;
  if (auto it = node_ids_.find(std::make_pair(goal.id, node.id)); it != node_ids_.end()) {
    record.node_id = it->second;
  }
  EnsureBatch();
  ++executions_;
  if (auto id = store_.RecordExecution(record); !id) {
    if (executions_lost_++ == 0) first_execution_lost_ = executions_ - 1;
    return Note(id.error(),
                fmt::format("recording the execution of {}", observation.signature.key()));
  }
  Accepted(/*execution=*/true);
}

std::vector<std::string> StoreObserver::errors() const {
  std::lock_guard lock(mutex_);
  return errors_;
}

}  // namespace selfassess::cli
