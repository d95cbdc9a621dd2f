// The SQLite experience store: one database file (WAL journal, synchronous=FULL), one
// transaction per write or per batch of writes, a versioned schema (data/schema.h documents every table).
// SQLite stays behind a pimpl: this header includes no SQLite header.
#ifndef SELFASSESS_DATA_SQLITE_EXPERIENCE_STORE_H_
#define SELFASSESS_DATA_SQLITE_EXPERIENCE_STORE_H_

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "data/experience_store.h"
#include "data/records.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// How a SqliteExperienceStore opens its file.
struct SqliteStoreOptions {
  // Default 5000 ms. How long an operation waits for another connection's lock before
  // failing with kDatabase "locked". Longer rides out other writers; shorter reports a
  // stuck one sooner. 0 fails at once.
  int busy_timeout_ms = 5000;
  // Default false. Open the file without writing: no file is created, no migration is
  // applied (an older schema is refused), and every write fails with kDatabase.
  bool read_only = false;

  // Errors (kInvalidArgument) for a negative busy_timeout_ms.
  [[nodiscard]] Result<void> Validate() const;
};

class SqliteExperienceStore final : public ExperienceStore {
 public:
  using Options = SqliteStoreOptions;

  // Opens (creating it when missing, unless read-only) the database at `path` and
  // migrates it to the latest schema version. ":memory:" opens a private in-memory
  // database. Parent directories are never created. Errors:
  //   kInvalidArgument  options fail Validate();
  //   kIo               "cannot open database 'PATH': directory 'DIR' does not exist",
  //                     or the directory (or the file) is not a directory / not
  //                     writable, or (read-only) the file does not exist;
  //   kDatabase         the file is not a SQLite database ("'PATH' is not a selfassess
  //                     database: file is not a database"), or is another
  //                     application's database; its schema version is newer than this
  //                     code ("schema version 7 is newer than this selfassess (1)");
  //                     it is locked ("database 'PATH' is locked (busy for 5000 ms)").
  [[nodiscard]] static Result<std::unique_ptr<SqliteExperienceStore>> Open(
      const std::string& path, Options options = {});

  // The schema version this code writes (data/schema.h kSchemaVersion).
  static int LatestSchemaVersion();

  ~SqliteExperienceStore() override;
  SqliteExperienceStore(const SqliteExperienceStore&) = delete;
  SqliteExperienceStore& operator=(const SqliteExperienceStore&) = delete;

  // The schema version of the open database (LatestSchemaVersion() after a
  // read-write open).
  int SchemaVersion() const;
  // The path given to Open().
  const std::string& path() const;

  // ExperienceStore (data/experience_store.h states the contract). Every write is one
  // IMMEDIATE transaction, committed before the call returns; a write that cannot get
  // the lock within busy_timeout_ms fails with kDatabase "locked". Thread-safe: one
  // internal mutex serializes all calls.
  // A batch is one IMMEDIATE transaction, holding the database's write lock until it
  // is committed (other writers wait up to their busy timeout); each write inside it
  // is a SAVEPOINT, released when it succeeds and rolled back when it fails.
  [[nodiscard]] Result<void> BeginBatch() override;
  [[nodiscard]] Result<void> CommitBatch() override;
  [[nodiscard]] bool InBatch() override;

  [[nodiscard]] Result<int64_t> BeginMission(const MissionRecord& mission) override;
  [[nodiscard]] Result<void> EndMission(
      int64_t mission_id, MissionEnd end) override;
  [[nodiscard]] Result<MissionRecord> LoadMission(int64_t mission_id) override;
  [[nodiscard]] Result<MissionRecord> LatestMission() override;
  [[nodiscard]] Result<std::vector<MissionRecord>> Missions() override;

  [[nodiscard]] Result<int64_t> InsertGoal(const GoalRecord& goal) override;
  [[nodiscard]] Result<void> UpdateGoal(const GoalRecord& goal) override;
  [[nodiscard]] Result<std::vector<GoalRecord>> GoalsOf(int64_t mission_id) override;

  [[nodiscard]] Result<int64_t> InsertNode(const NodeRecord& node) override;
  [[nodiscard]] Result<void> UpdateNode(const NodeRecord& node) override;
  [[nodiscard]] Result<std::vector<NodeRecord>> NodesOf(int64_t goal_id) override;

  [[nodiscard]] Result<int64_t> RecordPrediction(
      const PredictionRecord& prediction) override;
  [[nodiscard]] Result<std::vector<PredictionRecord>> PredictionsOf(
      int64_t mission_id) override;

  [[nodiscard]] Result<int64_t> RecordExecution(
      const ExecutionRecord& execution) override;
  [[nodiscard]] Result<std::vector<int64_t>> RecordExecutions(
      std::span<const ExecutionRecord> executions) override;
  [[nodiscard]] Result<std::vector<ExecutionRecord>> ExecutionsOf(
      int64_t mission_id) override;
  [[nodiscard]] Result<void> ForEachExecution(
      const std::function<void(const Observation&)>& visit) override;
  // One scan of the executions table (integer columns only), aggregated per
  // (signature, context) cell before the model is built.
  [[nodiscard]] Result<PerformanceModel> RebuildModel() override;

  [[nodiscard]] Result<void> SaveModelSnapshot(
      std::span<const ModelSnapshotRow> rows) override;
  [[nodiscard]] Result<std::vector<ModelSnapshotRow>> ModelSnapshot(
      int64_t mission_id, std::string_view phase) override;

  // The private state; defined in data/sqlite_store_impl.h, internal to data/.
  struct Impl;

 private:
  explicit SqliteExperienceStore(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace selfassess

#endif  // SELFASSESS_DATA_SQLITE_EXPERIENCE_STORE_H_
