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

void BindOptional(SQLite::Statement& statement, int index,
                  const std::optional<double>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind(index);
  }
}

void BindOptional(SQLite::Statement& statement, int index,
                  const std::optional<int64_t>& value) {
  if (value) {
    statement.bind(index, *value);
  } else {
    statement.bind(index);
  }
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
    insert.bind(1, signature.key());
    insert.bind(2, signature.action());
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
  insert.bind(1, signature_id);
  insert.bind(2, context_id);
  insert.bind(3, internal::OutcomeCode(execution.observation.outcome));
  BindOptional(insert, 4, execution.observation.duration_s);
  BindOptional(insert, 5, execution.mission_id);
  BindOptional(insert, 6, execution.node_id);
  insert.bind(7, recorded_at);
  insert.exec();
  return db.getLastInsertRowid();
}

// --- Missions ----------------------------------------------------------------------

Result<int64_t> SqliteExperienceStore::BeginMission(const MissionRecord& mission) {
  if (auto valid = mission.Validate(); !valid) return std::unexpected(valid.error());
  return impl_->Write("begin mission", [&]() -> Result<int64_t> {
    SQLite::Statement& insert = impl_->Statement(
        "INSERT INTO missions (kind, robot, library_path, context, seed, started_at) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    insert.bind(1, mission.kind);
    insert.bind(2, mission.robot);
    insert.bind(3, mission.library_path);
    insert.bind(4, mission.context.ToString());
    // A uint64 seed is stored bit for bit in SQLite's int64.
    BindOptional(insert, 5,
                 mission.seed
                     ? std::optional<int64_t>(static_cast<int64_t>(*mission.seed))
                     : std::nullopt);
    insert.bind(6, NowUtcTimestamp());
    insert.exec();
    return impl_->db.getLastInsertRowid();
  });
}

Result<void> SqliteExperienceStore::EndMission(int64_t mission_id) {
  return impl_->Write("end mission", [&]() -> Result<void> {
    SQLite::Statement& update =
        impl_->Statement("UPDATE missions SET ended_at = ? WHERE id = ?");
    update.bind(1, NowUtcTimestamp());
    update.bind(2, mission_id);
    if (update.exec() == 0) {
      return MakeError(
          ErrorCode::kNotFound,
          fmt::format("mission {} does not exist in '{}'", mission_id, impl_->path));
    }
    return Ok();
  });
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
    insert.bind(1, goal.mission_id);
    insert.bind(2, goal.goal);
    insert.bind(3, goal.priority);
    insert.bind(4, goal.status);
    insert.bind(5, goal.submitted_s);
    BindOptional(insert, 6, goal.started_s);
    BindOptional(insert, 7, goal.ended_s);
    insert.bind(8, goal.justification);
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
    update.bind(1, goal.priority);
    update.bind(2, goal.status);
    BindOptional(update, 3, goal.started_s);
    BindOptional(update, 4, goal.ended_s);
    update.bind(5, goal.justification);
    update.bind(6, goal.id);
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
    insert.bind(1, node.goal_id);
    BindOptional(insert, 2, node.parent_id);
    insert.bind(3, node.ordinal);
    insert.bind(4, node.kind);
    insert.bind(5, node.signature);
    insert.bind(6, StoredArguments(node));
    insert.bind(7, node.context.ToString());
    insert.bind(8, node.status);
    BindOptional(insert, 9,
                 node.outcome
                     ? std::optional<int64_t>(internal::OutcomeCode(*node.outcome))
                     : std::nullopt);
    BindOptional(insert, 10, node.start_s);
    BindOptional(insert, 11, node.end_s);
    BindOptional(insert, 12, node.duration_s);
    insert.bind(13, node.justification);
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
    update.bind(1, node.status);
    BindOptional(update, 2,
                 node.outcome
                     ? std::optional<int64_t>(internal::OutcomeCode(*node.outcome))
                     : std::nullopt);
    BindOptional(update, 3, node.start_s);
    BindOptional(update, 4, node.end_s);
    BindOptional(update, 5, node.duration_s);
    update.bind(6, node.justification);
    update.bind(7, StoredArguments(node));
    update.bind(8, node.context.ToString());
    update.bind(9, node.id);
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
    BindOptional(insert, 1, prediction.mission_id);
    BindOptional(insert, 2, prediction.goal_id);
    BindOptional(insert, 3, prediction.node_id);
    insert.bind(4, prediction.signature);
    insert.bind(5, prediction.context.ToString());
    insert.bind(6, prediction.clock_s);
    insert.bind(7, NowUtcTimestamp());
    insert.bind(8, prediction.mean);
    insert.bind(9, prediction.sd);
    insert.bind(10, prediction.level);
    insert.bind(11, prediction.lower);
    insert.bind(12, prediction.upper);
    insert.bind(13, prediction.alpha);
    insert.bind(14, prediction.beta);
    insert.bind(15, prediction.source);
    insert.bind(16, prediction.n);
    insert.bind(17, prediction.model_state);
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
      insert.bind(1, row.mission_id);
      insert.bind(2, row.phase);
      insert.bind(3, row.signature);
      insert.bind(4, row.context.ToString());
      insert.bind(5, row.mean);
      insert.bind(6, row.sd);
      insert.bind(7, row.lower);
      insert.bind(8, row.upper);
      insert.bind(9, row.level);
      insert.bind(10, row.alpha);
      insert.bind(11, row.beta);
      insert.bind(12, row.n);
      insert.bind(13, row.source);
      insert.exec();
    }
    return Ok();
  });
}

}  // namespace selfassess
