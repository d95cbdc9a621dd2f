#include "data/schema.h"

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fmt/format.h>

#include <array>
#include <map>
#include <set>
#include <string>

namespace selfassess::internal {
namespace {

constexpr std::string_view kVersion1 = R"sql(
CREATE TABLE missions (
  id            INTEGER PRIMARY KEY,
  kind          TEXT NOT NULL
                CHECK (kind IN ('demo', 'chat', 'simulate', 'record', 'import')),
  robot         TEXT NOT NULL,
  library_path  TEXT NOT NULL,
  context       TEXT NOT NULL,
  seed          INTEGER,
  started_at    TEXT NOT NULL,
  ended_at      TEXT
);

CREATE TABLE goals (
  id            INTEGER PRIMARY KEY,
  mission_id    INTEGER NOT NULL REFERENCES missions(id),
  goal          TEXT NOT NULL,
  priority      INTEGER NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('pending', 'active', 'suspended',
                                               'canceled', 'satisfied', 'failed')),
  submitted_s   REAL NOT NULL,
  started_s     REAL,
  ended_s       REAL,
  justification TEXT NOT NULL
);
CREATE INDEX goals_by_mission ON goals(mission_id);

CREATE TABLE nodes (
  id            INTEGER PRIMARY KEY,
  goal_id       INTEGER NOT NULL REFERENCES goals(id),
  parent_id     INTEGER REFERENCES nodes(id),
  ordinal       INTEGER NOT NULL,
  kind          TEXT NOT NULL CHECK (kind IN ('action', 'condition', 'control')),
  signature     TEXT NOT NULL,
  arguments     TEXT NOT NULL,
  context       TEXT NOT NULL,
  status        TEXT NOT NULL CHECK (status IN ('pending', 'checking-preconditions',
                                               'running', 'paused', 'succeeded',
                                               'failed', 'canceled')),
  outcome       INTEGER CHECK (outcome BETWEEN 0 AND 3),
  start_s       REAL,
  end_s         REAL,
  duration_s    REAL,
  justification TEXT NOT NULL
);
CREATE INDEX nodes_by_goal ON nodes(goal_id);

CREATE TABLE signatures (
  id            INTEGER PRIMARY KEY,
  key           TEXT NOT NULL UNIQUE,
  action        TEXT NOT NULL
);

CREATE TABLE contexts (
  id            INTEGER PRIMARY KEY,
  key           TEXT NOT NULL UNIQUE
);

CREATE TABLE executions (
  id            INTEGER PRIMARY KEY,
  signature_id  INTEGER NOT NULL REFERENCES signatures(id),
  context_id    INTEGER NOT NULL REFERENCES contexts(id),
  outcome       INTEGER NOT NULL CHECK (outcome BETWEEN 0 AND 3),
  duration_s    REAL CHECK (duration_s >= 0),
  mission_id    INTEGER REFERENCES missions(id),
  node_id       INTEGER REFERENCES nodes(id),
  recorded_at   TEXT NOT NULL
);
CREATE INDEX executions_by_mission ON executions(mission_id);

CREATE TABLE predictions (
  id            INTEGER PRIMARY KEY,
  mission_id    INTEGER REFERENCES missions(id),
  goal_id       INTEGER REFERENCES goals(id),
  node_id       INTEGER REFERENCES nodes(id),
  signature     TEXT NOT NULL,
  context       TEXT NOT NULL,
  clock_s       REAL NOT NULL,
  made_at       TEXT NOT NULL,
  mean          REAL NOT NULL,
  sd            REAL NOT NULL,
  level         REAL NOT NULL,
  lower         REAL NOT NULL,
  upper         REAL NOT NULL,
  alpha         REAL NOT NULL,
  beta          REAL NOT NULL,
  source        TEXT NOT NULL,
  n             REAL NOT NULL,
  model_state   TEXT NOT NULL
);
CREATE INDEX predictions_by_mission ON predictions(mission_id);

CREATE TABLE model_snapshots (
  mission_id    INTEGER NOT NULL REFERENCES missions(id),
  phase         TEXT NOT NULL CHECK (phase IN ('before', 'after')),
  signature     TEXT NOT NULL,
  context       TEXT NOT NULL,
  mean          REAL NOT NULL,
  sd            REAL NOT NULL,
  lower         REAL NOT NULL,
  upper         REAL NOT NULL,
  level         REAL NOT NULL,
  alpha         REAL NOT NULL,
  beta          REAL NOT NULL,
  n             REAL NOT NULL,
  source        TEXT NOT NULL,
  PRIMARY KEY (mission_id, phase, signature, context)
);
)sql";

// Version 2: how a mission ended, so that one whose program died can be closed as
// interrupted; the missions ended before it were closed by their programs. The partial
// index keeps the look-up of open missions, made on every write, independent of the
// number of missions.
constexpr std::string_view kVersion2 = R"sql(
ALTER TABLE missions ADD COLUMN end_status TEXT
  CHECK (end_status IN ('completed', 'interrupted'));
UPDATE missions SET end_status = 'completed' WHERE ended_at IS NOT NULL;
CREATE INDEX missions_open ON missions(id) WHERE ended_at IS NULL;
)sql";

constexpr std::array<Migration, 2> kMigrations = {{
    {1, "missions, goals, nodes, predictions, executions, model snapshots", kVersion1},
    {2, "how each mission ended: completed or interrupted", kVersion2},
}};

int CountUserTables(SQLite::Database& db) {
  return db
      .execAndGet("SELECT count(*) FROM sqlite_schema WHERE name NOT LIKE 'sqlite_%'")
      .getInt();
}

// The user tables of `db` by name, each with its column names.
std::map<std::string, std::set<std::string>> TablesAndColumns(SQLite::Database& db) {
  std::map<std::string, std::set<std::string>> tables;
  SQLite::Statement names(db,
                          "SELECT name FROM sqlite_schema WHERE type = 'table' AND name "
                          "NOT LIKE 'sqlite_%'");
  while (names.executeStep()) tables[names.getColumn(0).getString()];
  for (auto& [table, columns] : tables) {
    SQLite::Statement info(db, "SELECT name FROM pragma_table_info(?)");
    info.bind(1, table);
    while (info.executeStep()) columns.insert(info.getColumn(0).getString());
  }
  return tables;
}

}  // namespace

std::span<const Migration> Migrations() { return kMigrations; }

Result<void> CheckTables(SQLite::Database& db, std::string_view path, int version,
                         std::span<const Migration> migrations) {
  // The expected tables are those the migrations build, made in a private in-memory
  // database: one definition of the schema, no list to keep in step with it.
  std::size_t steps = 0;
  while (steps < migrations.size() && migrations[steps].version <= version) ++steps;
  SQLite::Database reference(":memory:", SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  auto built = Migrate(reference, ":memory:", migrations.first(steps));
  if (!built) return std::unexpected(built.error());
  const auto expected = TablesAndColumns(reference);
  const auto present = TablesAndColumns(db);
  for (const auto& [table, columns] : expected) {
    auto found = present.find(table);
    if (found == present.end()) {
      return MakeError(ErrorCode::kDatabase,
                       fmt::format("database '{}': table {} is missing; not a selfassess "
                                   "database or damaged",
                                   path, table));
    }
    for (const std::string& column : columns) {
      if (!found->second.contains(column)) {
        return MakeError(ErrorCode::kDatabase,
                         fmt::format("database '{}': table {} has no column {}; not a "
                                     "selfassess database or damaged",
                                     path, table, column));
      }
    }
  }
  return Ok();
}

int OutcomeCode(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return 0;
    case Outcome::kFailure:
      return 1;
    case Outcome::kTimeout:
      return 2;
    case Outcome::kCanceled:
      return 3;
  }
  return 1;
}

std::optional<Outcome> OutcomeFromCode(int64_t code) {
  switch (code) {
    case 0:
      return Outcome::kSuccess;
    case 1:
      return Outcome::kFailure;
    case 2:
      return Outcome::kTimeout;
    case 3:
      return Outcome::kCanceled;
    default:
      return std::nullopt;
  }
}

int ReadSchemaVersion(SQLite::Database& db) {
  return db.execAndGet("PRAGMA user_version").getInt();
}

Result<int> CheckSchema(SQLite::Database& db, std::string_view path, int latest_version) {
  const int version = ReadSchemaVersion(db);
  if (version > latest_version) {
    return MakeError(ErrorCode::kDatabase,
                     fmt::format("database '{}': schema version {} is newer than this "
                                 "selfassess ({}); upgrade selfassess to open it",
                                 path, version, latest_version));
  }
  if (version == 0 && CountUserTables(db) > 0) {
    return MakeError(ErrorCode::kDatabase,
                     fmt::format("'{}' is not a selfassess database: it holds tables but "
                                 "no selfassess schema version",
                                 path));
  }
  return version;
}

Result<int> Migrate(SQLite::Database& db, std::string_view path,
                    std::span<const Migration> migrations) {
  const int target = migrations.empty() ? 0 : migrations.back().version;
  auto version = CheckSchema(db, path, target);
  if (!version || *version == target) return version;

  SQLite::Transaction transaction(db, SQLite::TransactionBehavior::IMMEDIATE);
  // Another process may have migrated between the read above and the lock.
  version = CheckSchema(db, path, target);
  if (!version) return version;
  int current = *version;
  for (const Migration& migration : migrations) {
    if (migration.version <= current) continue;
    try {
      db.exec(std::string(migration.sql));
      db.exec(fmt::format("PRAGMA user_version = {}", migration.version));
    } catch (const SQLite::Exception& error) {
      // The transaction's destructor rolls back every step applied so far.
      return MakeError(
          ErrorCode::kDatabase,
          fmt::format("database '{}': migration to schema version {} ({}) "
                      "failed: {}",
                      path, migration.version, migration.description, error.what()));
    }
    current = migration.version;
  }
  transaction.commit();
  return current;
}

}  // namespace selfassess::internal
