// The SQL schema of the experience store and its migrations. Internal to data/: the
// SQLite types are only forward-declared here, so this header pulls in no SQLite
// header.
//
// The schema version is the database's `PRAGMA user_version`: 0 for a new (empty)
// file, kSchemaVersion once migrated. Migrations are applied in order, all in one
// transaction, when a store is opened read-write; a database of a newer version than
// this code is refused.
//
// Schema, version 2 (every table is a rowid table; `id INTEGER PRIMARY KEY` is the
// rowid; REAL times "_s" are seconds on the mission clock, TEXT times "_at" are
// ISO-8601 UTC wall times with milliseconds, "2026-12-12T10:07:55.123Z"):
//
//   missions         one run of the program that touched the store
//     id             INTEGER PRIMARY KEY
//     kind           TEXT NOT NULL     demo | chat | simulate | record | import
//     robot          TEXT NOT NULL     e.g. "nao (simulated)"
//     library_path   TEXT NOT NULL     the action library used, "" when none
//     context        TEXT NOT NULL     Context::ToString(), "floor=carpet,light=dim"
//     seed           INTEGER           the RNG seed (uint64 stored bit-for-bit as
//                                      int64), NULL when none
//     started_at     TEXT NOT NULL
//     ended_at       TEXT              NULL while the mission is open
//     end_status     TEXT              completed (closed by its program) |
//                                      interrupted (closed by a later write: its
//                                      program died, or events were lost); NULL
//                                      while open                 index missions_open
//                                      (partial: WHERE ended_at IS NULL)
//
//   goals            a goal submitted during a mission       index goals_by_mission
//     id             INTEGER PRIMARY KEY
//     mission_id     INTEGER NOT NULL REFERENCES missions(id)
//     goal           TEXT NOT NULL     term text, "dance"
//     priority       INTEGER NOT NULL
//     status         TEXT NOT NULL     pending | active | suspended | canceled |
//                                      satisfied | failed
//     submitted_s    REAL NOT NULL
//     started_s      REAL              NULL until started
//     ended_s        REAL              NULL until ended
//     justification  TEXT NOT NULL     why it ended as it did
//
//   nodes            one node of a goal's execution tree       index nodes_by_goal
//     id             INTEGER PRIMARY KEY
//     goal_id        INTEGER NOT NULL REFERENCES goals(id)
//     parent_id      INTEGER REFERENCES nodes(id)    NULL for a root
//     ordinal        INTEGER NOT NULL  position among its siblings
//     kind           TEXT NOT NULL     action | condition | control
//     signature      TEXT NOT NULL     "raise(arms)" or a condition's text
//     arguments      TEXT NOT NULL     JSON object of the bound arguments,
//                                      {"part":"arms"}
//     context        TEXT NOT NULL     Context::ToString()
//     status         TEXT NOT NULL     pending | checking-preconditions | running |
//                                      paused | succeeded | failed | canceled
//     outcome        INTEGER           outcome code (below), NULL until ended
//     start_s, end_s, duration_s  REAL NULL until known
//     justification  TEXT NOT NULL     which condition or step decided the status
//
//   signatures       lookup table of execution signatures
//     id             INTEGER PRIMARY KEY
//     key            TEXT NOT NULL UNIQUE   Signature::key(), "raise(arms)"
//     action         TEXT NOT NULL          Signature::action(), "raise"
//
//   contexts         lookup table of execution contexts
//     id             INTEGER PRIMARY KEY
//     key            TEXT NOT NULL UNIQUE   Context::ToString(); "" is the empty context
//
//   executions       one recorded execution outcome: what the model is rebuilt from.
//                    Kept narrow (integer keys into the lookup tables) so that a scan
//                    of millions of rows is fast.           index executions_by_mission
//     id             INTEGER PRIMARY KEY
//     signature_id   INTEGER NOT NULL REFERENCES signatures(id)
//     context_id     INTEGER NOT NULL REFERENCES contexts(id)
//     outcome        INTEGER NOT NULL  0 success, 1 failure, 2 timeout, 3 canceled
//     duration_s     REAL              >= 0, NULL when not measured
//     mission_id     INTEGER REFERENCES missions(id)  NULL outside a mission
//     node_id        INTEGER REFERENCES nodes(id)     NULL when not from a tree node
//     recorded_at    TEXT NOT NULL
//
//   predictions      a prediction made before a goal or step ran
//                                                           index predictions_by_mission
//     id             INTEGER PRIMARY KEY
//     mission_id     INTEGER REFERENCES missions(id)
//     goal_id        INTEGER REFERENCES goals(id)
//     node_id        INTEGER REFERENCES nodes(id)
//     signature      TEXT NOT NULL     the action or plan predicted
//     context        TEXT NOT NULL     Context::ToString()
//     clock_s        REAL NOT NULL     mission clock when made
//     made_at        TEXT NOT NULL
//     mean, sd, level, lower, upper, alpha, beta   REAL NOT NULL   the estimate
//     source         TEXT NOT NULL     level of the back-off chain that answered
//     n              REAL NOT NULL     effective number of observations
//     model_state    TEXT NOT NULL     JSON: prior, counts, back-off level; "" if none
//
//   model_snapshots  model cells before / after a mission
//     mission_id     INTEGER NOT NULL REFERENCES missions(id)
//     phase          TEXT NOT NULL     before | after
//     signature      TEXT NOT NULL
//     context        TEXT NOT NULL     Context::ToString()
//     mean, sd, lower, upper, level, alpha, beta, n   REAL NOT NULL
//     source         TEXT NOT NULL
//     PRIMARY KEY (mission_id, phase, signature, context)
//
// History: version 1 had no missions.end_status; migrating to 2 marks every ended
// mission completed.
//
// Beside the database, PATH-lock holds one advisory lock per mission that is running
// (data/mission_owner_locks.h): how a later write tells a dead mission from a live one.
#ifndef SELFASSESS_DATA_SCHEMA_H_
#define SELFASSESS_DATA_SCHEMA_H_

#include <optional>
#include <span>
#include <string_view>

#include "model/error.h"
#include "model/performance_model.h"

namespace SQLite {
class Database;
}  // namespace SQLite

namespace selfassess::internal {

// The schema version this code writes and reads.
inline constexpr int kSchemaVersion = 2;

// One step: the SQL that takes a database from version `version - 1` to `version`.
struct Migration {
  int version = 0;
  std::string_view description;
  std::string_view sql;
};

// The migrations of this code, versions 1..kSchemaVersion in order.
std::span<const Migration> Migrations();

// The stored code of an outcome (executions.outcome, nodes.outcome) and back.
int OutcomeCode(Outcome outcome);
std::optional<Outcome> OutcomeFromCode(int64_t code);

// Brings `db` to the last version of `migrations` (which must be in increasing
// version order, starting at 1), all steps in one IMMEDIATE transaction, and returns
// that version. `path` names the database in errors. Errors (kDatabase): the
// database's version is newer than the last migration; the file holds tables but no
// schema version (not a selfassess database). Any failing step rolls back every step.
// SQLite exceptions propagate (the caller maps them).
[[nodiscard]] Result<int> Migrate(SQLite::Database& db, std::string_view path,
                                  std::span<const Migration> migrations = Migrations());

// Reads the database's schema version and checks that code whose latest version is
// `latest_version` may open it. Errors (kDatabase): the version is newer; the file
// holds tables but no schema version (another application's database). Writes
// nothing. SQLite exceptions propagate.
[[nodiscard]] Result<int> CheckSchema(SQLite::Database& db, std::string_view path,
                                      int latest_version);

// Checks that the database holds every table, and every column of those tables, that
// the schema of `version` has (as `migrations` 1..version build it), so that a file
// whose version says selfassess but whose tables were dropped or never made is refused
// at open instead of failing on first use. Extra tables and columns are allowed.
// Errors (kDatabase), naming the database and the first thing missing:
//   "database 'PATH': table executions is missing; not a selfassess database or damaged"
//   "database 'PATH': table executions has no column outcome; not a selfassess ..."
// Writes nothing to `db`. SQLite exceptions propagate.
[[nodiscard]] Result<void> CheckTables(SQLite::Database& db, std::string_view path,
                                       int version,
                                       std::span<const Migration> migrations = Migrations());

// The database's PRAGMA user_version. Forces a read of the file header, so a file
// that is not a database fails here (as a SQLite exception).
int ReadSchemaVersion(SQLite::Database& db);

}  // namespace selfassess::internal

#endif  // SELFASSESS_DATA_SCHEMA_H_
