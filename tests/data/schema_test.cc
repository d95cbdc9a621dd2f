// The versioned schema: migrating a new (empty) file, idempotent re-opening, refusing
// a newer version or another application's database, the migration machinery (steps
// in order, skipped when applied, all rolled back when one fails) and read-only opens.
#include "data/schema.h"

#include <SQLiteCpp/Database.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsSupersetOf;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::RawDb;
using testing_support::TempDir;

const std::vector<std::string> kTables = {"contexts",    "executions",      "goals",
                                          "missions",    "model_snapshots", "nodes",
                                          "predictions", "signatures"};

std::vector<std::string> Tables(const std::string& path) {
  RawDb raw(path);
  return raw.QueryStrings(
      "SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name");
}

TEST(Schema, MigratesAnEmptyFile) {
  TempDir dir;
  const std::string path = dir.File("empty.db");
  std::ofstream(path).close();  // a 0-byte file is an empty SQLite database
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->SchemaVersion(), SqliteExperienceStore::LatestSchemaVersion());
  EXPECT_EQ(store->SchemaVersion(), internal::kSchemaVersion);
  store.reset();
  EXPECT_EQ(Tables(path), kTables);
  RawDb raw(path);
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), internal::kSchemaVersion);
  EXPECT_EQ(raw.QueryStrings("PRAGMA journal_mode"), std::vector<std::string>{"wal"});
}

TEST(Schema, ExecutionsTableHasTheDocumentedColumns) {
  TempDir dir;
  const std::string path = dir.File("columns.db");
  ASSERT_NE(OpenOrDie(path), nullptr);
  RawDb raw(path);
  EXPECT_THAT(raw.QueryStrings("SELECT name FROM pragma_table_info('executions')"),
              ElementsAre("id", "signature_id", "context_id", "outcome", "duration_s",
                          "mission_id", "node_id", "recorded_at"));
  EXPECT_THAT(
      raw.QueryStrings("SELECT name FROM sqlite_schema WHERE type = 'index'"),
      IsSupersetOf({"executions_by_mission", "goals_by_mission", "nodes_by_goal"}));
}

TEST(Schema, ReopeningIsIdempotentAndKeepsData) {
  TempDir dir;
  const std::string path = dir.File("reopen.db");
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    ASSERT_OK(
        store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  }
  for (int i = 0; i < 2; ++i) {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    EXPECT_EQ(store->SchemaVersion(), internal::kSchemaVersion);
    auto model = store->RebuildModel();
    ASSERT_OK(model);
    EXPECT_EQ(model->size(), 1u);
  }
  EXPECT_EQ(Tables(path), kTables);
}

TEST(Schema, RefusesANewerSchemaVersion) {
  TempDir dir;
  const std::string path = dir.File("newer.db");
  ASSERT_NE(OpenOrDie(path), nullptr);
  {
    RawDb raw(path);
    ASSERT_EQ(raw.Exec("PRAGMA user_version = 7"), SQLITE_OK);
  }
  for (bool read_only : {false, true}) {
    SqliteStoreOptions options;
    options.read_only = read_only;
    auto store = SqliteExperienceStore::Open(path, options);
    ASSERT_FALSE(store.has_value());
    EXPECT_EQ(store.error().code, ErrorCode::kDatabase);
    EXPECT_THAT(
        store.error().message,
        HasSubstr(fmt::format("schema version 7 is newer than this selfassess ({})",
                              internal::kSchemaVersion)));
    EXPECT_THAT(store.error().message, HasSubstr(path));
  }
  RawDb raw(path);
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), 7);  // left as it was
}

TEST(Schema, RefusesAnotherApplicationsDatabase) {
  TempDir dir;
  const std::string path = dir.File("other.db");
  {
    RawDb raw(path);
    ASSERT_EQ(raw.Exec("CREATE TABLE recipes (name TEXT)"), SQLITE_OK);
  }
  auto store = SqliteExperienceStore::Open(path);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(store.error().message, HasSubstr("is not a selfassess database"));
  EXPECT_EQ(Tables(path), std::vector<std::string>{"recipes"});
  RawDb raw(path);
  EXPECT_EQ(raw.QueryStrings("PRAGMA journal_mode"), std::vector<std::string>{"delete"});
}

TEST(Schema, MigrationStepsRunInOrderAndOnlyOnce) {
  TempDir dir;
  const std::string path = dir.File("steps.db");
  SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  // Step 2 fails if step 1 has not run; re-running step 1 would fail too.
  const std::vector<internal::Migration> two = {
      {1, "a", "CREATE TABLE a (x INTEGER)"},
      {2, "b", "CREATE TABLE b (x INTEGER); INSERT INTO a VALUES (2)"},
  };
  auto version = internal::Migrate(db, path, two);
  ASSERT_OK(version);
  EXPECT_EQ(*version, 2);

  std::vector<internal::Migration> three = two;
  three.push_back({3, "c", "INSERT INTO a VALUES (3)"});
  version = internal::Migrate(db, path, three);
  ASSERT_OK(version);
  EXPECT_EQ(*version, 3);
  EXPECT_EQ(internal::ReadSchemaVersion(db), 3);
  EXPECT_EQ(db.execAndGet("SELECT group_concat(x) FROM a").getString(), "2,3");

  version = internal::Migrate(db, path, two);  // code older than the file
  ASSERT_FALSE(version.has_value());
  EXPECT_THAT(version.error().message, HasSubstr("schema version 3 is newer"));
}

TEST(Schema, AFailingMigrationRollsBackEveryStep) {
  TempDir dir;
  const std::string path = dir.File("failing.db");
  SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
  const std::vector<internal::Migration> steps = {
      {1, "a", "CREATE TABLE a (x INTEGER)"},
      {2, "broken", "CREATE TABLE a (y INTEGER)"},  // a exists: fails
  };
  auto version = internal::Migrate(db, path, steps);
  ASSERT_FALSE(version.has_value());
  EXPECT_EQ(version.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(version.error().message,
              HasSubstr("migration to schema version 2 (broken)"));
  EXPECT_EQ(internal::ReadSchemaVersion(db), 0);
  EXPECT_FALSE(db.tableExists("a"));
}

TEST(Schema, ReadOnlyOpenReadsButDoesNotWrite) {
  TempDir dir;
  const std::string path = dir.File("read_only.db");
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    ASSERT_OK(
        store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  }
  SqliteStoreOptions options;
  options.read_only = true;
  auto store = OpenOrDie(path, options);
  ASSERT_NE(store, nullptr);
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 1u);
  auto written =
      store->RecordExecution(ExecutionRecord(Obs("look(left)", Outcome::kSuccess)));
  ASSERT_FALSE(written.has_value());
  EXPECT_EQ(written.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(written.error().message, HasSubstr("read-only"));
  EXPECT_EQ(testing_support::CountRows(path, "executions"), 1);
}

TEST(Schema, ReadOnlyOpenCreatesNothing) {
  TempDir dir;
  const std::string path = dir.File("absent.db");
  SqliteStoreOptions options;
  options.read_only = true;
  auto store = SqliteExperienceStore::Open(path, options);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kIo);
  EXPECT_FALSE(std::filesystem::exists(path));
}

// A database of version 1 (before missions.end_status): migrated on the first
// read-write open, its ended missions become completed, its open ones stay open until
// a write finds their program gone. Read-only, it is refused until then.
TEST(Schema, MigratesVersion1MissionsToVersion2) {
  TempDir dir;
  const std::string path = dir.File("version1.db");
  {
    SQLite::Database db(path, SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE);
    ASSERT_OK(internal::Migrate(db, path, internal::Migrations().first(1)));
    db.exec(
        "INSERT INTO missions (kind, robot, library_path, context, started_at, ended_at) "
        "VALUES ('demo', 'nao', '', '', '2026-01-01T00:00:00.000Z', "
        "'2026-01-01T00:01:00.000Z'), ('simulate', 'nao', '', '', "
        "'2026-01-02T00:00:00.000Z', NULL)");
  }
  {
    RawDb raw(path);
    EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), 1);
  }
  SqliteStoreOptions read_only;
  read_only.read_only = true;
  auto refused = SqliteExperienceStore::Open(path, read_only);
  ASSERT_FALSE(refused.has_value());
  EXPECT_THAT(refused.error().message, HasSubstr("schema version 1 is older"));

  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(store->SchemaVersion(), 2);
  auto ended = store->LoadMission(1);
  ASSERT_OK(ended);
  EXPECT_EQ(ended->end, MissionEnd::kCompleted);
  EXPECT_EQ(ended->ended_at, "2026-01-01T00:01:00.000Z");
  auto open = store->LoadMission(2);
  ASSERT_OK(open);
  EXPECT_FALSE(open->end.has_value());
  EXPECT_TRUE(open->ended_at.empty());
  ASSERT_OK(
      store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  open = store->LoadMission(2);
  ASSERT_OK(open);
  EXPECT_EQ(open->end, MissionEnd::kInterrupted);
  RawDb raw(path);
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), 2);
  EXPECT_THAT(raw.QueryStrings("SELECT name FROM sqlite_schema WHERE type = 'index'"),
              IsSupersetOf({"missions_open"}));
}

TEST(Schema, OutcomeCodesAreStable) {
  // These numbers are on disk: changing them would misread every old database.
  EXPECT_EQ(internal::OutcomeCode(Outcome::kSuccess), 0);
  EXPECT_EQ(internal::OutcomeCode(Outcome::kFailure), 1);
  EXPECT_EQ(internal::OutcomeCode(Outcome::kTimeout), 2);
  EXPECT_EQ(internal::OutcomeCode(Outcome::kCanceled), 3);
  for (Outcome outcome :
       {Outcome::kSuccess, Outcome::kFailure, Outcome::kTimeout, Outcome::kCanceled}) {
    EXPECT_EQ(internal::OutcomeFromCode(internal::OutcomeCode(outcome)), outcome);
  }
  EXPECT_FALSE(internal::OutcomeFromCode(4).has_value());
}

}  // namespace
}  // namespace selfassess
