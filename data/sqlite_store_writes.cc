// SqliteExperienceStore: every write, each one IMMEDIATE transaction (Impl::Write),
// and the insert-or-get of the signatures and contexts lookup tables.
#include <set>
#include <string>
#include <vector>

#include "data/schema.h"
#include "data/sqlite_experience_store.h"
#include "data/sqlite_store_impl.h"
#include "data/timestamp.h"

namespace selfassess {
namespace {

// Binds one value to parameter `index`: an unset optional as NULL.
template <typename T>
void BindOne(SQLite::Statement& statement, int index, const T& value) {
  statement.bind(index, value);
}
template <typename T>
void BindOne(SQLite::Statement& statement, int index, const std::optional<T>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind(index);
  }
}

// Binds `values` to the statement's parameters 1, 2, ... in order.
template <typename... Values>
void BindAll(SQLite::Statement& statement, const Values&... values) {
  int index = 0;
  (BindOne(statement, ++index, values), ...);
}

// A uint64 seed stored bit for bit in SQLite's int64, NULL when unset.
std::optional<int64_t> SeedColumn(const std::optional<uint64_t>& seed) {
  if (!seed) return std::nullopt;
  return static_cast<int64_t>(*seed);
}

// An outcome as the store keeps it (internal::OutcomeCode), NULL when unset.
std::optional<int64_t> OutcomeColumn(const std::optional<Outcome>& outcome) {
  if (!outcome) return std::nullopt;
  return internal::OutcomeCode(*outcome);
}

Error Invalid(std::string message) {
  return Error{ErrorCode::kInvalidArgument, std::move(message)};
}

constexpr const char* kInsertExecutionSql =
    "INSERT INTO executions (signature_id, context_id, outcome, duration_s, mission_id, "
    "node_id, recorded_at) VALUES (?, ?, ?, ?, ?, ?, ?)";

}  // namespace

// --- Lookup tables -----------------------------------------------------------------

int64_t SqliteExperienceStore::Impl::SignatureId(const Signature& signature) {
  if (auto it = signature_ids.find(signature.key()); it != signature_ids.end()) {
    return it->second;
  }
  int64_t id = 0;
  SQLite::Statement& select = Statement("SELECT id FROM signatures WHERE key = ?");
  select.bind(1, signature.key());
  if (select.executeStep()) {
    id = select.getColumn(0).getInt64();
    select.tryReset();
  } else {
    SQLite::Statement& insert =
        Statement("INSERT INTO signatures (key, action) VALUES (?, ?)");
    BindAll(insert, signature.key(), signature.action());
    insert.exec();
    id = db.getLastInsertRowid();
    new_signatures.emplace_back(signature.key(), id);
  }
  signature_ids.emplace(signature.key(), id);
  signatures_by_id.emplace(id, signature);
  return id;
}

int64_t SqliteExperienceStore::Impl::ContextId(const Context& context) {
  std::string key = context.ToString();
  if (auto it = context_ids.find(key); it != context_ids.end()) return it->second;
  int64_t id = 0;
  SQLite::Statement& select = Statement("SELECT id FROM contexts WHERE key = ?");
  select.bind(1, key);
  if (select.executeStep()) {
    id = select.getColumn(0).getInt64();
    select.tryReset();
  } else {
    SQLite::Statement& insert = Statement("INSERT INTO contexts (key) VALUES (?)");
    insert.bind(1, key);
    insert.exec();
    id = db.getLastInsertRowid();
    new_contexts.emplace_back(key, id);
  }
  context_ids.emplace(key, id);
  contexts_by_id.emplace(id, context);
  return id;
}

// kNotFound unless row `id` exists in `table` (one of our table names).
Result<void> SqliteExperienceStore::Impl::CheckExists(std::string_view table,
                                                      std::string_view what, int64_t id) {
  SQLite::Statement& select =
      Statement(fmt::format("SELECT 1 FROM {} WHERE id = ?", table));
  select.bind(1, id);
  const bool found = select.executeStep();
  select.tryReset();
  if (!found) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("{} {} does not exist in '{}'", what, id, path));
  }
  return Ok();
}

Result<void> SqliteExperienceStore::Impl::CheckExists(std::string_view table,
                                                      std::string_view what,
                                                      const std::optional<int64_t>& id) {
  return id ? CheckExists(table, what, *id) : Ok();
}

int64_t SqliteExperienceStore::Impl::InsertExecution(SQLite::Statement& insert,
                                                     const ExecutionRecord& execution,
                                                     const std::string& recorded_at) {
  const int64_t signature_id = SignatureId(execution.observation.signature);
  const int64_t context_id = ContextId(execution.observation.context);
  insert.tryReset();
  BindAll(insert, signature_id, context_id,
          internal::OutcomeCode(execution.observation.outcome),
          execution.observation.duration_s, execution.mission_id, execution.node_id,
          recorded_at);
  insert.exec();
  return db.getLastInsertRowid();
}

// --- Batches -----------------------------------------------------------------------

Result<void> SqliteExperienceStore::BeginBatch() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (impl_->options.read_only) {
    return MakeError(ErrorCode::kDatabase,
                     fmt::format("database '{}' is open read-only: cannot begin a batch",
                                 impl_->path));
  }
  if (impl_->batch_open) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("database '{}': a batch is open already", impl_->path));
  }
  return impl_->Unlocked("begin a batch", [&]() -> Result<void> {
    impl_->OpenBatch();
    return Ok();
  });
}

Result<void> SqliteExperienceStore::CommitBatch() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  if (!impl_->batch_open) {
    return MakeError(ErrorCode::kFailedPrecondition,
                     fmt::format("database '{}': no batch is open to commit", impl_->path));
  }
  if (impl_->batch_lost) {
    Error error{ErrorCode::kDatabase,
                fmt::format("database '{}': the batch was lost, none of its {} write(s) is "
                            "kept: {}",
                            impl_->path, impl_->batch_writes, impl_->batch_lost->message)};
    impl_->CloseBatch(/*kept=*/false);
    return std::unexpected(std::move(error));
  }
  const int64_t writes = impl_->batch_writes;
  auto committed = impl_->Unlocked("commit a batch", [&]() -> Result<void> {
    impl_->db.exec("COMMIT");
    return Ok();
  });
  if (committed) {
    impl_->CloseBatch(/*kept=*/true);
    return Ok();
  }
  // A commit that failed leaves no batch: whatever SQLite kept open is rolled back.
  if (!impl_->TransactionGone()) impl_->db.tryExec("ROLLBACK");
  impl_->CloseBatch(/*kept=*/false);
  return MakeError(ErrorCode::kDatabase,
                   fmt::format("{}; none of the batch's {} write(s) is kept",
                               committed.error().message, writes));
}

bool SqliteExperienceStore::InBatch() {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->batch_open;
}

// --- Missions ----------------------------------------------------------------------

Result<int64_t> SqliteExperienceStore::BeginMission(const MissionRecord& mission) {
  if (auto valid = mission.Validate(); !valid) return std::unexpected(valid.error());
  int64_t locked = 0;
  auto begun = impl_->Write("begin mission", [&]() -> Result<int64_t> {
    SQLite::Statement& insert = impl_->Statement(
        "INSERT INTO missions (kind, robot, library_path, context, seed, started_at) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    BindAll(insert, mission.kind, mission.robot, mission.library_path,
            mission.context.ToString(), SeedColumn(mission.seed), NowUtcTimestamp());
    insert.exec();
    const int64_t id = impl_->db.getLastInsertRowid();
    // Locked before the commit: no other writer can see the mission open and unowned.
    if (auto held = impl_->owner_locks->Hold(id); !held) return std::unexpected(held.error());
    locked = id;
    return id;
  }, Impl::Batching::kRefused);
  if (!begun && locked != 0) impl_->owner_locks->Release(locked);  // not committed
  return begun;
}

Result<void> SqliteExperienceStore::EndMission(int64_t mission_id, MissionEnd end) {
  auto ended = impl_->Write("end mission", [&]() -> Result<void> {
    // A mission already closed as interrupted stays so: its record is incomplete.
    SQLite::Statement& update = impl_->Statement(
        "UPDATE missions SET ended_at = ?, end_status = CASE WHEN end_status = "
        "'interrupted' THEN 'interrupted' ELSE ? END WHERE id = ?");
    BindAll(update, NowUtcTimestamp(), std::string(ToString(end)), mission_id);
    if (update.exec() == 0) {
      return MakeError(
          ErrorCode::kNotFound,
          fmt::format("mission {} does not exist in '{}'", mission_id, impl_->path));
    }
    return Ok();
  }, Impl::Batching::kRefused);
  if (ended) impl_->owner_locks->Release(mission_id);  // after the commit
  return ended;
}

// --- Goals -------------------------------------------------------------------------

Result<int64_t> SqliteExperienceStore::InsertGoal(const GoalRecord& goal) {
  if (auto valid = goal.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("insert goal", [&]() -> Result<int64_t> {
    if (auto ok = impl_->CheckExists("missions", "mission", goal.mission_id); !ok) {
      return std::unexpected(ok.error());
    }
    SQLite::Statement& insert = impl_->Statement(
        "INSERT INTO goals (mission_id, goal, priority, status, submitted_s, started_s, "
        "ended_s, justification) VALUES (?, ?, ?, ?, ?, ?, ?, ?)");
    BindAll(insert, goal.mission_id, goal.goal, goal.priority, goal.status,
            goal.submitted_s, goal.started_s, goal.ended_s, goal.justification);
    insert.exec();
    return impl_->db.getLastInsertRowid();
  });
}

Result<void> SqliteExperienceStore::UpdateGoal(const GoalRecord& goal) {
  // Only the mutable fields need to be valid: the goal text is not rewritten.
  GoalRecord checked = goal;
  if (checked.goal.empty()) checked.goal = fmt::format("#{}", goal.id);
  if (auto valid = checked.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("update goal", [&]() -> Result<void> {
    SQLite::Statement& update = impl_->Statement(
        "UPDATE goals SET priority = ?, status = ?, started_s = ?, ended_s = ?, "
        "justification = ? WHERE id = ?");
    BindAll(update, goal.priority, goal.status, goal.started_s, goal.ended_s,
            goal.justification, goal.id);
    if (update.exec() == 0) {
      return MakeError(ErrorCode::kNotFound, fmt::format("goal {} does not exist in '{}'",
                                                         goal.id, impl_->path));
    }
    return Ok();
  });
}

// --- Nodes -------------------------------------------------------------------------

namespace {
std::string StoredArguments(const NodeRecord& node) {
  return node.arguments.empty() ? std::string("{}") : node.arguments;
}
}  // namespace

Result<int64_t> SqliteExperienceStore::InsertNode(const NodeRecord& node) {
  if (auto valid = node.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("insert node", [&]() -> Result<int64_t> {
    if (auto ok = impl_->CheckExists("goals", "goal", node.goal_id); !ok) {
      return std::unexpected(ok.error());
    }
    if (node.parent_id) {
      SQLite::Statement& parent =
          impl_->Statement("SELECT goal_id FROM nodes WHERE id = ?");
      parent.bind(1, *node.parent_id);
      if (!parent.executeStep()) {
        return MakeError(ErrorCode::kNotFound,
                         fmt::format("parent node {} does not exist in '{}'",
                                     *node.parent_id, impl_->path));
      }
      const int64_t parent_goal = parent.getColumn(0).getInt64();
      parent.tryReset();
      if (parent_goal != node.goal_id) {
        return std::unexpected(Invalid(
            fmt::format("node '{}': parent node {} belongs to goal {}, not to goal {}",
                        node.signature, *node.parent_id, parent_goal, node.goal_id)));
      }
    }
    SQLite::Statement& insert = impl_->Statement(
        "INSERT INTO nodes (goal_id, parent_id, ordinal, kind, signature, arguments, "
        "context, status, outcome, start_s, end_s, duration_s, justification) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    BindAll(insert, node.goal_id, node.parent_id, node.ordinal, node.kind, node.signature,
            StoredArguments(node), node.context.ToString(), node.status,
            OutcomeColumn(node.outcome), node.start_s, node.end_s, node.duration_s,
            node.justification);
    insert.exec();
    return impl_->db.getLastInsertRowid();
  });
}

Result<void> SqliteExperienceStore::UpdateNode(const NodeRecord& node) {
  // Only the mutable fields need to be valid: kind and signature are not rewritten.
  NodeRecord checked = node;
  if (checked.signature.empty()) checked.signature = fmt::format("#{}", node.id);
  if (!IsNodeKind(checked.kind)) checked.kind = "action";
  if (auto valid = checked.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("update node", [&]() -> Result<void> {
    SQLite::Statement& update = impl_->Statement(
        "UPDATE nodes SET status = ?, outcome = ?, start_s = ?, end_s = ?, duration_s = "
        "?, "
        "justification = ?, arguments = ?, context = ? WHERE id = ?");
    BindAll(update, node.status, OutcomeColumn(node.outcome), node.start_s, node.end_s,
            node.duration_s, node.justification, StoredArguments(node),
            node.context.ToString(), node.id);
    if (update.exec() == 0) {
      return MakeError(ErrorCode::kNotFound, fmt::format("node {} does not exist in '{}'",
                                                         node.id, impl_->path));
    }
    return Ok();
  });
}

// --- Predictions -------------------------------------------------------------------

Result<int64_t> SqliteExperienceStore::RecordPrediction(
    const PredictionRecord& prediction) {
  if (auto valid = prediction.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("record prediction", [&]() -> Result<int64_t> {
    for (auto ok : {impl_->CheckExists("missions", "mission", prediction.mission_id),
                    impl_->CheckExists("goals", "goal", prediction.goal_id),
                    impl_->CheckExists("nodes", "node", prediction.node_id)}) {
      if (!ok) return std::unexpected(ok.error());
    }
    SQLite::Statement& insert = impl_->Statement(
        "INSERT INTO predictions (mission_id, goal_id, node_id, signature, context, "
        "clock_s, "
        "made_at, mean, sd, level, lower, upper, alpha, beta, source, n, model_state) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    BindAll(insert, prediction.mission_id, prediction.goal_id, prediction.node_id,
            prediction.signature, prediction.context.ToString(), prediction.clock_s,
            NowUtcTimestamp(), prediction.mean, prediction.sd, prediction.level,
            prediction.lower, prediction.upper, prediction.alpha, prediction.beta,
            prediction.source, prediction.n, prediction.model_state);
    insert.exec();
    return impl_->db.getLastInsertRowid();
  });
}

// --- Executions --------------------------------------------------------------------

Result<int64_t> SqliteExperienceStore::RecordExecution(const ExecutionRecord& execution) {
  if (auto valid = execution.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("record execution", [&]() -> Result<int64_t> {
    if (auto ok = impl_->CheckExists("missions", "mission", execution.mission_id); !ok) {
      return std::unexpected(ok.error());
    }
    if (auto ok = impl_->CheckExists("nodes", "node", execution.node_id); !ok) {
      return std::unexpected(ok.error());
    }
    SQLite::Statement& insert = impl_->Statement(kInsertExecutionSql);
    return impl_->InsertExecution(insert, execution, NowUtcTimestamp());
  });
}

Result<std::vector<int64_t>> SqliteExperienceStore::RecordExecutions(
    std::span<const ExecutionRecord> executions) {
  for (std::size_t i = 0; i < executions.size(); ++i) {
    if (auto valid = executions[i].Validate(); !valid) {
      return std::unexpected(valid.error().WithContext(
          fmt::format("execution {} of {}", i + 1, executions.size())));
    }
  }
  if (executions.empty()) return std::vector<int64_t>{};
  return impl_->Write("record executions", [&]() -> Result<std::vector<int64_t>> {
    std::set<int64_t> missions;
    std::set<int64_t> nodes;
    for (const ExecutionRecord& execution : executions) {
      if (execution.mission_id && missions.insert(*execution.mission_id).second) {
        if (auto ok = impl_->CheckExists("missions", "mission", *execution.mission_id);
            !ok) {
          return std::unexpected(ok.error());
        }
      }
      if (execution.node_id && nodes.insert(*execution.node_id).second) {
        if (auto ok = impl_->CheckExists("nodes", "node", *execution.node_id); !ok) {
          return std::unexpected(ok.error());
        }
      }
    }
    const std::string recorded_at = NowUtcTimestamp();
    SQLite::Statement& insert = impl_->Statement(kInsertExecutionSql);
    std::vector<int64_t> ids;
    ids.reserve(executions.size());
    for (const ExecutionRecord& execution : executions) {
      ids.push_back(impl_->InsertExecution(insert, execution, recorded_at));
    }
    return ids;
  });
}

// --- Model snapshots ---------------------------------------------------------------

Result<void> SqliteExperienceStore::SaveModelSnapshot(
    std::span<const ModelSnapshotRow> rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (auto valid = rows[i].Validate(); !valid) {
      return std::unexpected(valid.error().WithContext(
          fmt::format("snapshot row {} of {}", i + 1, rows.size())));
    }
  }
  if (rows.empty()) return Ok();
  return impl_->Write("save model snapshot", [&]() -> Result<void> {
    std::set<int64_t> missions;
    for (const ModelSnapshotRow& row : rows) {
      if (missions.insert(row.mission_id).second) {
        if (auto ok = impl_->CheckExists("missions", "mission", row.mission_id); !ok) {
          return ok;
        }
      }
    }
    SQLite::Statement& insert = impl_->Statement(
        "INSERT OR REPLACE INTO model_snapshots (mission_id, phase, signature, context, "
        "mean, "
        "sd, lower, upper, level, alpha, beta, n, source) "
        "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
    for (const ModelSnapshotRow& row : rows) {
      insert.tryReset();
      BindAll(insert, row.mission_id, row.phase, row.signature, row.context.ToString(),
              row.mean, row.sd, row.lower, row.upper, row.level, row.alpha, row.beta,
              row.n, row.source);
      insert.exec();
    }
    return Ok();
  });
}

}  // namespace selfassess
