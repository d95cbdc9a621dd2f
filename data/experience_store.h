// The experience store: the durable truth behind self-assessment. Missions, goals,
// execution-tree nodes, predictions, execution outcomes and model snapshots are written
// as they happen; the performance model is rebuilt from the recorded executions.
// This is the seam: the CLI uses it, tests may fake it; SqliteExperienceStore
// (data/sqlite_experience_store.h) is the real one.
#ifndef SELFASSESS_DATA_EXPERIENCE_STORE_H_
#define SELFASSESS_DATA_EXPERIENCE_STORE_H_

#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "data/records.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// Contract shared by every implementation:
// - Every write is atomic and durable: when it returns Ok the data is committed (a
//   crash right after loses nothing); when it returns an error nothing was changed.
//   Inside a batch (BeginBatch), durable means once the batch is committed.
// - Bad records fail with kInvalidArgument (see the records' Validate()); a reference
//   to a mission, goal or node that does not exist fails with kNotFound; failures of
//   the storage itself (corrupt, locked, full) with kDatabase.
// - Ids are assigned by the store, increase in insertion order and are never reused.
// - Wall-clock fields (started_at, ended_at, made_at, recorded_at) are written by the
//   store; values passed in are ignored.
// - Thread-safe: every method may be called from any thread.
class ExperienceStore {
 public:
  virtual ~ExperienceStore() = default;

  // --- Batches --------------------------------------------------------------------

  // Groups the writes that follow, from any thread, into one transaction until
  // CommitBatch: for a caller that acknowledges its work only at known points (a
  // played chat script prints its transcript at the end), one commit (one fsync) per
  // batch instead of one per write. Inside a batch each write is still atomic (one
  // that fails changes nothing and the batch goes on), but none is durable, or
  // visible to another connection, before CommitBatch returns Ok. When a write fails
  // in a way that takes the whole transaction with it (a full disk), the batch is
  // lost: every later write of it fails at once with that cause, and CommitBatch
  // errors. A store destroyed with a batch open rolls it back, as a crash would.
  // Missions are begun and ended outside batches. Errors: kFailedPrecondition when a
  // batch is open already; kDatabase when the store cannot write.
  [[nodiscard]] virtual Result<void> BeginBatch() = 0;
  // Commits the open batch. Ok when every write of it that returned Ok is durable;
  // kDatabase when the batch was lost or its commit failed (then none of its writes
  // is kept, and no batch is open any more); kFailedPrecondition when none is open.
  [[nodiscard]] virtual Result<void> CommitBatch() = 0;
  // Whether a batch is open.
  [[nodiscard]] virtual bool InBatch() = 0;

  // --- Missions -------------------------------------------------------------------

  // Starts a mission; stamps started_at. Returns the new mission id. The mission is
  // this store's until EndMission: if the store (or its program) goes away first, the
  // next write to the database, by any program, closes it as interrupted. Neither
  // this nor EndMission may be called inside a batch (kFailedPrecondition).
  [[nodiscard]] virtual Result<int64_t> BeginMission(const MissionRecord& mission) = 0;
  // Stamps ended_at of mission `mission_id` and records how it ended (kInterrupted
  // for a mission whose events could not all be recorded); a mission already closed
  // as interrupted stays interrupted. kNotFound when there is no such mission.
  [[nodiscard]] virtual Result<void> EndMission(
      int64_t mission_id, MissionEnd end) = 0;
  // The mission with this id, or kNotFound.
  [[nodiscard]] virtual Result<MissionRecord> LoadMission(int64_t mission_id) = 0;
  // The mission with the highest id, or kNotFound when the store has none.
  [[nodiscard]] virtual Result<MissionRecord> LatestMission() = 0;
  // Every mission, by increasing id.
  [[nodiscard]] virtual Result<std::vector<MissionRecord>> Missions() = 0;

  // --- Goals ----------------------------------------------------------------------

  // Adds a goal to mission goal.mission_id (kNotFound when it does not exist).
  [[nodiscard]] virtual Result<int64_t> InsertGoal(const GoalRecord& goal) = 0;
  // Rewrites the mutable fields of goal `goal.id`: priority, status, started_s,
  // ended_s and justification (the rest is ignored). kNotFound for an unknown id.
  [[nodiscard]] virtual Result<void> UpdateGoal(const GoalRecord& goal) = 0;
  // The goals of a mission by increasing id; empty for an unknown mission.
  [[nodiscard]] virtual Result<std::vector<GoalRecord>> GoalsOf(int64_t mission_id) = 0;

  // --- Execution-tree nodes -------------------------------------------------------

  // Adds a node to goal node.goal_id; its parent, when given, must exist.
  [[nodiscard]] virtual Result<int64_t> InsertNode(const NodeRecord& node) = 0;
  // Rewrites the mutable fields of node `node.id`: status, outcome, start_s, end_s,
  // duration_s, justification, arguments and context. kNotFound for an unknown id.
  [[nodiscard]] virtual Result<void> UpdateNode(const NodeRecord& node) = 0;
  // The nodes of a goal by increasing id (parents before children); empty for an
  // unknown goal.
  [[nodiscard]] virtual Result<std::vector<NodeRecord>> NodesOf(int64_t goal_id) = 0;

  // --- Predictions ----------------------------------------------------------------

  // Records a prediction; stamps made_at. Returns its id.
  [[nodiscard]] virtual Result<int64_t> RecordPrediction(
      const PredictionRecord& prediction) = 0;
  // The predictions of a mission by increasing id.
  [[nodiscard]] virtual Result<std::vector<PredictionRecord>> PredictionsOf(
      int64_t mission_id) = 0;

  // --- Executions -----------------------------------------------------------------

  // Records one execution outcome; stamps recorded_at. Returns its id. A bad
  // observation (Observation::Validate) fails with kInvalidArgument.
  [[nodiscard]] virtual Result<int64_t> RecordExecution(
      const ExecutionRecord& execution) = 0;
  // Records many executions in one transaction: either all are written (ids returned
  // in the same order) or, when any one is bad, none.
  [[nodiscard]] virtual Result<std::vector<int64_t>> RecordExecutions(
      std::span<const ExecutionRecord> executions) = 0;
  // The executions recorded during a mission, by increasing id.
  [[nodiscard]] virtual Result<std::vector<ExecutionRecord>> ExecutionsOf(
      int64_t mission_id) = 0;
  // Calls `visit` with every recorded execution, by increasing id. `visit` must not
  // call back into this store (it runs under the store's lock). An exception thrown by
  // `visit` ends the scan and is returned as kInternal.
  [[nodiscard]] virtual Result<void> ForEachExecution(
      const std::function<void(const Observation&)>& visit) = 0;
  // A PerformanceModel holding every recorded execution, as if each had been passed
  // to PerformanceModel::Record (sums of logarithms may differ in the last bits and
  // censored durations may come in another order).
  [[nodiscard]] virtual Result<PerformanceModel> RebuildModel() = 0;

  // --- Model snapshots ------------------------------------------------------------

  // Saves cells of the model as they stood before or after a mission, in one
  // transaction. A row with the same (mission, phase, signature, context) as a saved
  // one replaces it.
  [[nodiscard]] virtual Result<void> SaveModelSnapshot(
      std::span<const ModelSnapshotRow> rows) = 0;
  // The snapshot rows of (mission, phase), sorted by signature then context.
  [[nodiscard]] virtual Result<std::vector<ModelSnapshotRow>> ModelSnapshot(
      int64_t mission_id, std::string_view phase) = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_DATA_EXPERIENCE_STORE_H_
