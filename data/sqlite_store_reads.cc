// SqliteExperienceStore: the readers of missions, goals, nodes, predictions,
// executions and model snapshots, and the lookup-table caches they share.
#include <string>
#include <vector>

#include "data/schema.h"
#include "data/sqlite_experience_store.h"
#include "data/sqlite_store_impl.h"

namespace selfassess {
namespace {

std::optional<double> OptionalDouble(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getDouble();
}

std::optional<int64_t> OptionalInt64(const SQLite::Column& column) {
  if (column.isNull()) return std::nullopt;
  return column.getInt64();
}

}  // namespace

// --- Lookup tables -----------------------------------------------------------------

Result<const Signature*> SqliteExperienceStore::Impl::SignatureById(int64_t id) {
  if (auto it = signatures_by_id.find(id); it != signatures_by_id.end())
    return &it->second;
  SQLite::Statement& select = Statement("SELECT key FROM signatures WHERE id = ?");
  select.bind(1, id);
  if (!select.executeStep()) {
    return std::unexpected(
        DatabaseError("read signature", fmt::format("no signature with id {}", id)));
  }
  const std::string key = select.getColumn(0).getString();
  select.tryReset();
  auto signature = Signature::Parse(key);
  if (!signature) {
    return std::unexpected(DatabaseError(
        "read signature", fmt::format("stored signature {} '{}' does not parse: {}", id,
                                      key, signature.error().message)));
  }
  signature_ids.emplace(key, id);
  return &signatures_by_id.emplace(id, std::move(*signature)).first->second;
}

Result<const Context*> SqliteExperienceStore::Impl::ContextById(int64_t id) {
  if (auto it = contexts_by_id.find(id); it != contexts_by_id.end()) return &it->second;
  SQLite::Statement& select = Statement("SELECT key FROM contexts WHERE id = ?");
  select.bind(1, id);
  if (!select.executeStep()) {
    return std::unexpected(
        DatabaseError("read context", fmt::format("no context with id {}", id)));
  }
  const std::string key = select.getColumn(0).getString();
  select.tryReset();
  auto context = Context::ParseCanonical(key);
  if (!context) {
    return std::unexpected(DatabaseError(
        "read context", fmt::format("stored context {} '{}' does not parse: {}", id, key,
                                    context.error().message)));
  }
  context_ids.emplace(key, id);
  return &contexts_by_id.emplace(id, std::move(*context)).first->second;
}

Result<void> SqliteExperienceStore::Impl::LoadLookupTables() {
  SQLite::Statement& signatures = Statement("SELECT id FROM signatures");
  std::vector<int64_t> ids;
  while (signatures.executeStep()) ids.push_back(signatures.getColumn(0).getInt64());
  for (int64_t id : ids) {
    if (auto signature = SignatureById(id); !signature)
      return std::unexpected(signature.error());
  }
  ids.clear();
  SQLite::Statement& contexts = Statement("SELECT id FROM contexts");
  while (contexts.executeStep()) ids.push_back(contexts.getColumn(0).getInt64());
  for (int64_t id : ids) {
    if (auto context = ContextById(id); !context) return std::unexpected(context.error());
  }
  return Ok();
}

namespace {

// Parses a stored context column; a failure means the file was changed behind our back.
Result<Context> StoredContext(const SqliteExperienceStore::Impl& impl,
                              std::string_view table, int64_t id,
                              const std::string& text) {
  auto context = Context::ParseCanonical(text);
  if (!context) {
    return std::unexpected(
        impl.DatabaseError(fmt::format("read {}", table),
                           fmt::format("row {} has a context '{}' that does not "
                                       "parse: {}",
                                       id, text, context.error().message)));
  }
  return context;
}

constexpr const char* kMissionColumns =
    "SELECT id, kind, robot, library_path, context, seed, started_at, ended_at, "
    "end_status FROM missions";

Result<MissionRecord> ReadMission(const SqliteExperienceStore::Impl& impl,
                                  SQLite::Statement& row) {
  MissionRecord mission;
  mission.id = row.getColumn(0).getInt64();
  mission.kind = row.getColumn(1).getString();
  mission.robot = row.getColumn(2).getString();
  mission.library_path = row.getColumn(3).getString();
  auto context =
      StoredContext(impl, "missions", mission.id, row.getColumn(4).getString());
  if (!context) return std::unexpected(context.error());
  mission.context = std::move(*context);
  if (auto seed = OptionalInt64(row.getColumn(5)))
    mission.seed = static_cast<uint64_t>(*seed);
  mission.started_at = row.getColumn(6).getString();
  if (!row.getColumn(7).isNull()) mission.ended_at = row.getColumn(7).getString();
  if (!row.getColumn(8).isNull()) {
    auto end = ParseMissionEnd(row.getColumn(8).getString());
    if (!end) {
      return std::unexpected(impl.DatabaseError(
          "read missions", fmt::format("mission {}: {}", mission.id, end.error().message)));
    }
    mission.end = *end;
  }
  return mission;
}

}  // namespace

// --- Missions ----------------------------------------------------------------------

Result<MissionRecord> SqliteExperienceStore::LoadMission(int64_t mission_id) {
  return impl_->Guard("load mission", [&]() -> Result<MissionRecord> {
    SQLite::Statement& select =
        impl_->Statement(std::string(kMissionColumns) + " WHERE id = ?");
    select.bind(1, mission_id);
    if (!select.executeStep()) {
      return MakeError(
          ErrorCode::kNotFound,
          fmt::format("mission {} does not exist in '{}'", mission_id, impl_->path));
    }
    return ReadMission(*impl_, select);
  });
}

Result<MissionRecord> SqliteExperienceStore::LatestMission() {
  return impl_->Guard("load latest mission", [&]() -> Result<MissionRecord> {
    SQLite::Statement& select =
        impl_->Statement(std::string(kMissionColumns) + " ORDER BY id DESC LIMIT 1");
    if (!select.executeStep()) {
      return MakeError(ErrorCode::kNotFound,
                       fmt::format("no mission is recorded in '{}'", impl_->path));
    }
    return ReadMission(*impl_, select);
  });
}

Result<std::vector<MissionRecord>> SqliteExperienceStore::Missions() {
  return impl_->Guard("list missions", [&]() -> Result<std::vector<MissionRecord>> {
    SQLite::Statement& select =
        impl_->Statement(std::string(kMissionColumns) + " ORDER BY id");
    std::vector<MissionRecord> missions;
    while (select.executeStep()) {
      auto mission = ReadMission(*impl_, select);
      if (!mission) return std::unexpected(mission.error());
      missions.push_back(std::move(*mission));
    }
    return missions;
  });
}

// --- Goals and nodes ---------------------------------------------------------------

Result<std::vector<GoalRecord>> SqliteExperienceStore::GoalsOf(int64_t mission_id) {
  return impl_->Guard("read goals", [&]() -> Result<std::vector<GoalRecord>> {
    SQLite::Statement& select = impl_->Statement(
        "SELECT id, mission_id, goal, priority, status, submitted_s, started_s, ended_s, "
        "justification FROM goals WHERE mission_id = ? ORDER BY id");
    select.bind(1, mission_id);
    std::vector<GoalRecord> goals;
    while (select.executeStep()) {
      GoalRecord goal;
      goal.id = select.getColumn(0).getInt64();
      goal.mission_id = select.getColumn(1).getInt64();
      goal.goal = select.getColumn(2).getString();
      goal.priority = select.getColumn(3).getInt();
      goal.status = select.getColumn(4).getString();
      goal.submitted_s = select.getColumn(5).getDouble();
      goal.started_s = OptionalDouble(select.getColumn(6));
      goal.ended_s = OptionalDouble(select.getColumn(7));
      goal.justification = select.getColumn(8).getString();
      goals.push_back(std::move(goal));
    }
    return goals;
  });
}

Result<std::vector<NodeRecord>> SqliteExperienceStore::NodesOf(int64_t goal_id) {
  return impl_->Guard("read nodes", [&]() -> Result<std::vector<NodeRecord>> {
    SQLite::Statement& select = impl_->Statement(
        "SELECT id, goal_id, parent_id, ordinal, kind, signature, arguments, context, "
        "status, "
        "outcome, start_s, end_s, duration_s, justification FROM nodes WHERE goal_id = ? "
        "ORDER BY id");
    select.bind(1, goal_id);
    std::vector<NodeRecord> nodes;
    while (select.executeStep()) {
      NodeRecord node;
      node.id = select.getColumn(0).getInt64();
      node.goal_id = select.getColumn(1).getInt64();
      node.parent_id = OptionalInt64(select.getColumn(2));
      node.ordinal = select.getColumn(3).getInt();
      node.kind = select.getColumn(4).getString();
      node.signature = select.getColumn(5).getString();
      node.arguments = select.getColumn(6).getString();
      auto context =
          StoredContext(*impl_, "nodes", node.id, select.getColumn(7).getString());
      if (!context) return std::unexpected(context.error());
      node.context = std::move(*context);
      node.status = select.getColumn(8).getString();
      if (auto code = OptionalInt64(select.getColumn(9))) {
        node.outcome = internal::OutcomeFromCode(*code);
        if (!node.outcome) {
          return std::unexpected(impl_->DatabaseError(
              "read nodes",
              fmt::format("node {} has an unknown outcome code {}", node.id, *code)));
        }
      }
      node.start_s = OptionalDouble(select.getColumn(10));
      node.end_s = OptionalDouble(select.getColumn(11));
      node.duration_s = OptionalDouble(select.getColumn(12));
      node.justification = select.getColumn(13).getString();
      nodes.push_back(std::move(node));
    }
    return nodes;
  });
}

// --- Predictions -------------------------------------------------------------------

Result<std::vector<PredictionRecord>> SqliteExperienceStore::PredictionsOf(
    int64_t mission_id) {
  return impl_->Guard("read predictions", [&]() -> Result<std::vector<PredictionRecord>> {
    SQLite::Statement& select = impl_->Statement(
        "SELECT id, mission_id, goal_id, node_id, signature, context, clock_s, made_at, "
        "mean, "
        "sd, level, lower, upper, alpha, beta, source, n, model_state FROM predictions "
        "WHERE mission_id = ? ORDER BY id");
    select.bind(1, mission_id);
    std::vector<PredictionRecord> predictions;
    while (select.executeStep()) {
      PredictionRecord prediction;
      prediction.id = select.getColumn(0).getInt64();
      prediction.mission_id = OptionalInt64(select.getColumn(1));
      prediction.goal_id = OptionalInt64(select.getColumn(2));
      prediction.node_id = OptionalInt64(select.getColumn(3));
      prediction.signature = select.getColumn(4).getString();
      auto context = StoredContext(*impl_, "predictions", prediction.id,
                                   select.getColumn(5).getString());
      if (!context) return std::unexpected(context.error());
      prediction.context = std::move(*context);
      prediction.clock_s = select.getColumn(6).getDouble();
      prediction.made_at = select.getColumn(7).getString();
      prediction.mean = select.getColumn(8).getDouble();
      prediction.sd = select.getColumn(9).getDouble();
      prediction.level = select.getColumn(10).getDouble();
      prediction.lower = select.getColumn(11).getDouble();
      prediction.upper = select.getColumn(12).getDouble();
      prediction.alpha = select.getColumn(13).getDouble();
      prediction.beta = select.getColumn(14).getDouble();
      prediction.source = select.getColumn(15).getString();
      prediction.n = select.getColumn(16).getDouble();
      prediction.model_state = select.getColumn(17).getString();
      predictions.push_back(std::move(prediction));
    }
    return predictions;
  });
}

// --- Executions --------------------------------------------------------------------

Result<std::vector<ExecutionRecord>> SqliteExperienceStore::ExecutionsOf(
    int64_t mission_id) {
  return impl_->Guard("read executions", [&]() -> Result<std::vector<ExecutionRecord>> {
    SQLite::Statement& select = impl_->Statement(
        "SELECT id, signature_id, context_id, outcome, duration_s, mission_id, node_id, "
        "recorded_at FROM executions WHERE mission_id = ? ORDER BY id");
    select.bind(1, mission_id);
    struct Row {
      int64_t id, signature_id, context_id, outcome;
      std::optional<double> duration_s;
      std::optional<int64_t> mission_id, node_id;
      std::string recorded_at;
    };
    // Read the rows first: resolving an id runs another statement.
    std::vector<Row> rows;
    while (select.executeStep()) {
      rows.push_back(
          Row{select.getColumn(0).getInt64(), select.getColumn(1).getInt64(),
              select.getColumn(2).getInt64(), select.getColumn(3).getInt64(),
              OptionalDouble(select.getColumn(4)), OptionalInt64(select.getColumn(5)),
              OptionalInt64(select.getColumn(6)), select.getColumn(7).getString()});
    }
    std::vector<ExecutionRecord> executions;
    executions.reserve(rows.size());
    for (Row& row : rows) {
      auto signature = impl_->SignatureById(row.signature_id);
      if (!signature) return std::unexpected(signature.error());
      auto context = impl_->ContextById(row.context_id);
      if (!context) return std::unexpected(context.error());
      const std::optional<Outcome> outcome = internal::OutcomeFromCode(row.outcome);
      if (!outcome) {
        return std::unexpected(impl_->DatabaseError(
            "read executions", fmt::format("execution {} has an unknown outcome code {}",
                                           row.id, row.outcome)));
      }
      ExecutionRecord execution(
          Observation{**signature, **context, *outcome, row.duration_s});
      execution.id = row.id;
      execution.mission_id = row.mission_id;
      execution.node_id = row.node_id;
      execution.recorded_at = std::move(row.recorded_at);
      executions.push_back(std::move(execution));
    }
    return executions;
  });
}

// --- Model snapshots ---------------------------------------------------------------

Result<std::vector<ModelSnapshotRow>> SqliteExperienceStore::ModelSnapshot(
    int64_t mission_id, std::string_view phase) {
  return impl_->Guard(
      "read model snapshot", [&]() -> Result<std::vector<ModelSnapshotRow>> {
        SQLite::Statement& select = impl_->Statement(
            "SELECT mission_id, phase, signature, context, mean, sd, lower, upper, "
            "level, alpha, "
            "beta, n, source FROM model_snapshots WHERE mission_id = ? AND phase = ? "
            "ORDER BY signature, context");
        select.bind(1, mission_id);
        select.bind(2, std::string(phase));
        std::vector<ModelSnapshotRow> rows;
        while (select.executeStep()) {
          ModelSnapshotRow row;
          row.mission_id = select.getColumn(0).getInt64();
          row.phase = select.getColumn(1).getString();
          row.signature = select.getColumn(2).getString();
          auto context = StoredContext(*impl_, "model_snapshots", mission_id,
                                       select.getColumn(3).getString());
          if (!context) return std::unexpected(context.error());
          row.context = std::move(*context);
          row.mean = select.getColumn(4).getDouble();
          row.sd = select.getColumn(5).getDouble();
          row.lower = select.getColumn(6).getDouble();
          row.upper = select.getColumn(7).getDouble();
          row.level = select.getColumn(8).getDouble();
          row.alpha = select.getColumn(9).getDouble();
          row.beta = select.getColumn(10).getDouble();
          row.n = select.getColumn(11).getDouble();
          row.source = select.getColumn(12).getString();
          rows.push_back(std::move(row));
        }
        return rows;
      });
}

}  // namespace selfassess
