// Opening failures and lock contention: each is a clear Error with the right code,
// names the file, and changes nothing on disk.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::RawDb;
using testing_support::TempDir;

TEST(OpenErrors, MissingDirectoryIsAnIoError) {
  TempDir dir;
  const std::string missing = dir.File("no/such");
  const std::string path = missing + "/experience.db";
  auto store = SqliteExperienceStore::Open(path);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kIo);
  EXPECT_EQ(store.error().message, "cannot open database '" + path + "': directory '" +
                                       missing + "' does not exist");
  EXPECT_FALSE(fs::exists(dir.File("no")));  // parent directories are never created
}

// Runs `check` as the unprivileged user "nobody" (uid 65534) in a child process when
// the tests run as root (root ignores permission bits), else directly. Its result: 0
// for pass, else a code the caller explains; 20 when privileges could not be dropped.
int RunUnprivileged(const std::function<int()>& check) {
  if (::geteuid() != 0) return check();
  pid_t child = ::fork();
  if (child < 0) return 21;
  if (child == 0) {
    if (::setgid(65534) != 0 || ::setuid(65534) != 0) ::_exit(20);
    ::_exit(check());
  }
  int status = 0;
  if (::waitpid(child, &status, 0) != child || !WIFEXITED(status)) return 22;
  return WEXITSTATUS(status);
}

// A directory others may enter and read but not write, inside `dir`.
fs::path ReadOnlyDirectory(TempDir& dir) {
  const fs::path locked = dir.path() / "locked";
  fs::create_directory(locked);
  fs::permissions(dir.path(), fs::perms::all);  // nobody may enter the temp directory
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  return locked;
}

TEST(OpenErrors, UnwritableDirectoryIsAnIoError) {
  TempDir dir;
  const fs::path locked = ReadOnlyDirectory(dir);
  const std::string path = (locked / "experience.db").string();
  const int result = RunUnprivileged([&]() -> int {
    auto store = SqliteExperienceStore::Open(path);
    if (store.has_value()) return 10;
    if (store.error().code != ErrorCode::kIo) return 11;
    if (store.error().message.find(path) == std::string::npos) return 12;
    if (store.error().message.find("not writable") == std::string::npos) return 13;
    return 0;
  });
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(result, 0) << "10 opened, 11 wrong code, 12 path not named, 13 cause not named, "
                          "20 could not drop privileges";
  EXPECT_FALSE(fs::exists(path));
}

// A database the user may read but not write, in a directory it cannot write either
// (no shared-memory file can be made beside it): read-only it still reads, exactly,
// and leaves nothing behind.
TEST(OpenErrors, ReadOnlyOpenReadsADatabaseInAnUnwritableDirectory) {
  TempDir dir;
  const fs::path locked = dir.path() / "locked";
  fs::create_directory(locked);
  const std::string path = (locked / "experience.db").string();
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    ASSERT_TRUE(store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
    ASSERT_TRUE(store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kFailure))));
  }  // closed cleanly: the log is checkpointed into the file and removed
  ASSERT_FALSE(fs::exists(path + "-wal"));
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write |
                            fs::perms::others_read);
  ReadOnlyDirectory(dir);
  const int result = RunUnprivileged([&]() -> int {
    SqliteStoreOptions options;
    options.read_only = true;
    auto store = SqliteExperienceStore::Open(path, options);
    if (!store.has_value()) return 10;
    auto model = (*store)->RebuildModel();
    if (!model.has_value()) return 11;
    const CellStats* cell = nullptr;
    if (const auto* cells = model->Find(*Signature::Parse("raise(arms)"))) cell = &cells->total;
    if (cell == nullptr || cell->successes != 1.0 || cell->failures != 1.0) return 12;
    return 0;
  });
  fs::permissions(locked, fs::perms::owner_all);
  EXPECT_EQ(result, 0) << "10 not opened, 11 not read, 12 wrong counts, 20 could not drop "
                          "privileges";
  EXPECT_FALSE(fs::exists(path + "-shm"));
  EXPECT_FALSE(fs::exists(path + "-wal"));
}

TEST(OpenErrors, FileUsedAsDirectoryIsAnIoError) {
  // Fails for root too, unlike permission bits.
  TempDir dir;
  const std::string plain = dir.File("plain.txt");
  std::ofstream(plain) << "not a directory\n";
  std::vector<std::string> paths = {plain + "/experience.db"};
  if (fs::is_regular_file("/etc/hostname")) paths.push_back("/etc/hostname/x.db");
  for (const std::string& path : paths) {
    auto store = SqliteExperienceStore::Open(path);
    ASSERT_FALSE(store.has_value()) << path;
    EXPECT_EQ(store.error().code, ErrorCode::kIo) << path;
    EXPECT_THAT(store.error().message,
                AllOf(HasSubstr(path), HasSubstr("not a directory")));
  }
}

TEST(OpenErrors, ADirectoryIsNotADatabaseFile) {
  TempDir dir;
  auto store = SqliteExperienceStore::Open(dir.path().string());
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kIo);
  EXPECT_THAT(store.error().message, HasSubstr("is a directory"));
}

TEST(OpenErrors, TextFileIsNotADatabase) {
  TempDir dir;
  const std::string path = dir.File("notes.txt");
  std::string text;
  for (int i = 0; i < 50; ++i) text += "Human: please dance.\n";
  std::ofstream(path) << text;
  auto store = SqliteExperienceStore::Open(path);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kDatabase);
  EXPECT_EQ(store.error().message,
            "'" + path + "' is not a selfassess database: file is not a database");
  std::ifstream in(path);
  std::stringstream content;
  content << in.rdbuf();
  EXPECT_EQ(content.str(), text);  // untouched
  EXPECT_FALSE(fs::exists(path + "-wal"));
}

TEST(OpenErrors, InvalidOptionsAndPath) {
  SqliteStoreOptions options;
  options.busy_timeout_ms = -1;
  EXPECT_FALSE(options.Validate().has_value());
  auto store = SqliteExperienceStore::Open(":memory:", options);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kInvalidArgument);
  auto empty = SqliteExperienceStore::Open("");
  ASSERT_FALSE(empty.has_value());
  EXPECT_EQ(empty.error().code, ErrorCode::kInvalidArgument);
  EXPECT_TRUE(SqliteStoreOptions{}.Validate().has_value());
}

TEST(OpenErrors, InMemoryStoreWorks) {
  auto store = OpenOrDie(":memory:");
  ASSERT_NE(store, nullptr);
  ASSERT_OK(
      store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 1u);
}

// A file whose schema version says selfassess but whose tables were never made or
// were dropped is refused at open with what is missing (it used to crash on first use),
// read-write and read-only, and is left as it was.
TEST(OpenErrors, ASchemaVersionWithoutItsTablesIsRefusedNamingWhatIsMissing) {
  TempDir dir;
  const std::string bare = dir.File("bare.db");
  {
    RawDb raw(bare);
    ASSERT_EQ(raw.Exec("PRAGMA user_version = 1"), SQLITE_OK);
  }
  const std::string dropped = dir.File("dropped.db");
  ASSERT_NE(OpenOrDie(dropped), nullptr);
  {
    RawDb raw(dropped);
    ASSERT_EQ(raw.Exec("DROP TABLE executions"), SQLITE_OK) << raw.last_error();
  }
  const std::string no_column = dir.File("no_column.db");
  ASSERT_NE(OpenOrDie(no_column), nullptr);
  {
    RawDb raw(no_column);
    ASSERT_EQ(raw.Exec("ALTER TABLE executions DROP COLUMN duration_s"), SQLITE_OK)
        << raw.last_error();
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {bare, "table contexts is missing"},
      {dropped, "table executions is missing"},
      {no_column, "table executions has no column duration_s"}};
  for (const auto& [path, missing] : cases) {
    for (bool read_only : {false, true}) {
      SqliteStoreOptions options;
      options.read_only = read_only;
      auto store = SqliteExperienceStore::Open(path, options);
      ASSERT_FALSE(store.has_value()) << path;
      EXPECT_EQ(store.error().code, ErrorCode::kDatabase);
      EXPECT_EQ(store.error().message, "database '" + path + "': " + missing +
                                           "; not a selfassess database or damaged");
    }
  }
  RawDb raw(bare);
  EXPECT_EQ(raw.QueryInt("SELECT count(*) FROM sqlite_schema"), 0);
  EXPECT_EQ(raw.QueryInt("PRAGMA user_version"), 1);
}

// A table dropped behind an open store's back: its statement cannot be prepared. That
// is an error of the call, and the store keeps working (an empty cache slot used to be
// reset after the failure: a segfault).
TEST(OpenErrors, ATableDroppedWhileTheStoreIsOpenIsAnErrorNotACrash) {
  TempDir dir;
  const std::string path = dir.File("dropped_later.db");
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  {
    RawDb raw(path);
    ASSERT_EQ(raw.Exec("DROP TABLE executions"), SQLITE_OK) << raw.last_error();
  }
  for (int attempt = 0; attempt < 2; ++attempt) {
    auto written =
        store->RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess)));
    ASSERT_FALSE(written.has_value());
    EXPECT_EQ(written.error().code, ErrorCode::kDatabase);
    EXPECT_THAT(written.error().message, AllOf(HasSubstr(path), HasSubstr("executions")));
    auto rebuilt = store->RebuildModel();
    EXPECT_FALSE(rebuilt.has_value());
  }
  EXPECT_OK(store->Missions());  // the other tables still answer
}

// Another program holds the write lock: writes wait busy_timeout_ms, then fail
// with "locked" and change nothing; once the lock is gone they succeed.
TEST(OpenErrors, WriteWhileAnotherConnectionHoldsTheLock) {
  TempDir dir;
  const std::string path = dir.File("locked.db");
  ASSERT_NE(OpenOrDie(path), nullptr);  // creates the schema

  RawDb holder(path);
  ASSERT_EQ(holder.Exec("BEGIN EXCLUSIVE"), SQLITE_OK) << holder.last_error();
  ASSERT_EQ(holder.Exec("INSERT INTO contexts (key) VALUES ('holder=1')"), SQLITE_OK);

  SqliteStoreOptions options;
  options.busy_timeout_ms = 50;
  auto store = SqliteExperienceStore::Open(path, options);
  ASSERT_OK(store);  // WAL readers are not blocked by a writer
  auto written = (*store)->RecordExecution(
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 1.0)));
  ASSERT_FALSE(written.has_value());
  EXPECT_EQ(written.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(written.error().message,
              HasSubstr("database '" + path + "' is locked (busy for 50 ms)"));

  ASSERT_EQ(holder.Exec("ROLLBACK"), SQLITE_OK);
  ASSERT_OK((*store)->RecordExecution(
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 1.0))));
  EXPECT_EQ(testing_support::CountRows(path, "executions"), 1);
  EXPECT_EQ(testing_support::CountRows(path, "contexts"), 1);  // only the store's
}

// A connection in exclusive locking mode keeps even readers out: opening fails.
TEST(OpenErrors, OpenWhileAnotherConnectionHoldsAnExclusiveLock) {
  TempDir dir;
  const std::string path = dir.File("exclusive.db");
  RawDb holder(path);
  // A plain (rollback-journal) database: its exclusive lock blocks readers too.
  // Writing a table first makes the empty file a database, so the lock is a real one.
  ASSERT_EQ(holder.Exec("CREATE TABLE lock_probe (x); DROP TABLE lock_probe; "
                        "BEGIN EXCLUSIVE"),
            SQLITE_OK)
      << holder.last_error();

  SqliteStoreOptions options;
  options.busy_timeout_ms = 50;
  auto store = SqliteExperienceStore::Open(path, options);
  ASSERT_FALSE(store.has_value());
  EXPECT_EQ(store.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(store.error().message,
              HasSubstr("database '" + path + "' is locked (busy for 50 ms)"));
  ASSERT_EQ(holder.Exec("COMMIT"), SQLITE_OK);
  EXPECT_NE(OpenOrDie(path), nullptr);
}

}  // namespace
}  // namespace selfassess
