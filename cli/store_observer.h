// The bridge from the goal manager to the experience store: an ExecutionObserver that
// writes every goal, node, prediction and execution of a mission to the store as it
// happens (one transaction per event), so a crash loses nothing already reported.
#ifndef SELFASSESS_CLI_STORE_OBSERVER_H_
#define SELFASSESS_CLI_STORE_OBSERVER_H_

#include <chrono>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "data/experience_store.h"
#include "goalmgr/observer.h"

namespace selfassess::cli {

// How long the events of a run that shows nothing until its end (a played chat
// script, a simulated mission) may wait for their commit: a crash loses at most this
// much of its work, none of it shown yet; in exchange one fsync covers many events.
inline constexpr std::chrono::milliseconds kGroupCommitInterval{50};

class StoreObserver final : public ExecutionObserver {
 public:
  // `store` must outlive the observer; events are filed under `mission_id`.
  StoreObserver(ExperienceStore& store, int64_t mission_id)
      : store_(store), mission_id_(mission_id) {}
  // Commits a batch still open (Flush), so that the store is never left inside one by
  // a caller that returned early.
  ~StoreObserver() override;
  StoreObserver(const StoreObserver&) = delete;
  StoreObserver& operator=(const StoreObserver&) = delete;

  void OnGoal(const Goal& goal) override;
  void OnNode(const Goal& goal, const ExecutionNode& node) override;
  void OnPrediction(const Goal& goal, const ExecutionNode& node,
                    const SuccessEstimate& prediction, double clock_s) override;
  void OnExecution(const Goal& goal, const ExecutionNode& node,
                   const Observation& observation) override;

  // Group commit, for a played chat script or a simulated mission (their results are
  // printed only at the end, so nothing is acknowledged in between): from now on the events go into
  // batches of the store (ExperienceStore::BeginBatch), one opened by the first event
  // after a commit. The first event after `interval` has passed since the batch was
  // opened commits it first (so the write lock is never held much longer), and so
  // does Checkpoint() between events; Flush() commits it at once (grouping goes on). A batch
  // that the store loses counts all its events as not recorded (LossSummary), and
  // the goals and steps it had inserted are forgotten, so that no later update is
  // written to a row that no longer exists. One fsync per batch instead of one per
  // event: a script of 1,000 "Please dance." lines went from 16 s to 0.45 s on disk.
  void GroupCommits(std::chrono::milliseconds interval);
  void Checkpoint();
  void Flush();

  // The store errors met so far, one line each (empty when every write succeeded).
  std::vector<std::string> errors() const;
  // Counts a write of the mission made outside the observer (the after-mission model
  // snapshot, say) that failed, as one lost event.
  void NoteLost(const Error& error, std::string_view what);

  // What the store did not record, in one phrase: "its last 12 of 40 executions and 3
  // other events (goals, steps, predictions, snapshots) were not recorded: CAUSE", the
  // cause being the first error. "" when nothing was lost.
  std::string LossSummary() const;

 private:
  void Note(const Error& error, std::string_view what);
  int64_t GoalRecordId(const Goal& goal);
  // REQUIRES: mutex_ held. Opens a batch when grouping and none is open.
  void EnsureBatch();
  // REQUIRES: mutex_ held. Commits the open batch, if any; on failure counts its
  // events as lost.
  void CommitBatch();
  // REQUIRES: mutex_ held. Counts one event the store accepted (inside a batch, it is
  // kept only if the batch commits).
  void Accepted(bool execution);

  ExperienceStore& store_;
  const int64_t mission_id_;
  mutable std::mutex mutex_;
  std::map<GoalId, int64_t> goal_ids_;
  std::map<std::pair<GoalId, NodeId>, int64_t> node_ids_;
  std::vector<std::string> errors_;
  std::string first_cause_;       // the message of the first failed write
  int executions_ = 0;            // executions offered to the store
  int executions_lost_ = 0;       // ...of which not recorded
  int first_execution_lost_ = 0;  // index (from 0) of the first one not recorded
  int other_events_lost_ = 0;     // goals, steps, predictions, snapshots not recorded

  // Group commit (GroupCommits): the interval, and the open batch's state.
  bool grouping_ = false;
  std::chrono::milliseconds interval_{0};
  bool batch_open_ = false;
  std::chrono::steady_clock::time_point batch_opened_;
  int batch_executions_ = 0;         // executions accepted in the open batch
  int batch_first_execution_ = 0;    // index (from 0) of the first of them
  int batch_other_events_ = 0;       // other events accepted in the open batch
  std::vector<GoalId> batch_goals_;  // goals and nodes the open batch inserted
  std::vector<std::pair<GoalId, NodeId>> batch_nodes_;
};

// Ends mission `mission_id`, whose events `observer` recorded: as completed when every
// one was recorded, else as interrupted (its record is incomplete). Errors (kDatabase)
// when events were lost, saying what was not recorded, why, and whether the mission
// could be marked interrupted ("...; the mission is marked interrupted") or not
// ("...; it could not be closed either, and the next write to the database will mark
// it interrupted"); the store's error when only the end itself failed.
[[nodiscard]] Result<void> EndObservedMission(ExperienceStore& store,
                                              const StoreObserver& observer,
                                              int64_t mission_id);

// JSON object text of the script-argument bindings of a node: {"part":"arms"}.
std::string ArgumentsJson(const ExecutionNode& node);
// JSON text of what stood behind an estimate (source, prior, counts, Beta).
std::string ModelStateJson(const SuccessEstimate& estimate);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_STORE_OBSERVER_H_
