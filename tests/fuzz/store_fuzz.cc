// Fuzz harness: opening an experience store (SqliteExperienceStore::Open, data/) on a
// file holding arbitrary bytes, then reading it as the commands do: read-only (query,
// report), then read-write, which migrates (record, simulate). Each opening lists the
// missions, reads the goals, nodes, predictions and executions of the first few,
// scans every execution and rebuilds the model. An error (kDatabase, kIo, ...) at any
// step is a fine answer.
//
// The file lives in a directory of this process under the system's temporary
// directory, removed at exit; each input rewrites it and removes SQLite's journals.
//
// In the fuzzing build only (SELFASSESS_FUZZ), SQLite files whose schema is not the
// store's own (sqlite_master unreadable, or different from a fresh store's with
// user_version >= 1) are skipped: any of them crashes on the known statement-cache bug
// (tests/fuzz/known/README.md), which would otherwise be all the fuzzer finds. Remove the
// filter with that fix; the replay build (make test) never filters.
#include <sqlite3.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "data/experience_store.h"
#include "data/records.h"
#include "data/sqlite_experience_store.h"
#include "model/error.h"
#include "tests/fuzz/fuzz_target.h"

namespace {

// Bounds the reads per input so that a large but valid store stays cheap to fuzz.
constexpr std::size_t kMissionsRead = 4;
constexpr std::size_t kGoalsRead = 4;

// The scratch directory, removed when the process exits normally.
class ScratchDirectory {
 public:
  ScratchDirectory()
      : path_(std::filesystem::temp_directory_path() /
              ("selfassess-fuzz-store-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

const ScratchDirectory& Scratch() {
  static const ScratchDirectory directory;
  return directory;
}

// Writes `size` bytes to DIRECTORY/experience.db, with no journal or WAL beside it.
std::string WriteDatabase(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path path = Scratch().path() / "experience.db";
  for (const char* suffix : {"-journal", "-wal", "-shm"}) {
    std::error_code ignored;
    std::filesystem::remove(path.string() + suffix, ignored);
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  file.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  file.close();
  FUZZ_EXPECT(file.good());
  return path.string();
}

#if defined(SELFASSESS_FUZZ)
// The schema of the file at `path` as one text (every row of sqlite_master) and its
// user_version; nullopt when SQLite cannot read them.
struct SchemaText {
  std::string rows;
  int user_version = 0;
};
std::optional<SchemaText> ReadSchema(const std::string& path) {
  sqlite3* db = nullptr;
  std::optional<SchemaText> schema;
  if (sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    SchemaText text;
    bool ok = true;
    for (const char* sql :
         {"SELECT type, name, tbl_name, sql FROM sqlite_master ORDER BY name",
          "PRAGMA user_version"}) {
      sqlite3_stmt* statement = nullptr;
      if (sqlite3_prepare_v2(db, sql, -1, &statement, nullptr) != SQLITE_OK) ok = false;
      int step = SQLITE_DONE;
      while (ok && (step = sqlite3_step(statement)) == SQLITE_ROW) {
        if (sqlite3_column_count(statement) == 1) {
          text.user_version = sqlite3_column_int(statement, 0);
          continue;
        }
        for (int column = 0; column < 4; ++column) {
          const unsigned char* value = sqlite3_column_text(statement, column);
          text.rows += value == nullptr ? "NULL" : reinterpret_cast<const char*>(value);
          text.rows += '\x1f';
        }
        text.rows += '\n';
      }
      if (step != SQLITE_DONE) ok = false;
      sqlite3_finalize(statement);
    }
    if (ok) schema = std::move(text);
  }
  sqlite3_close(db);
  return schema;
}

// True when the input at `path` would only hit the known statement-cache crash: a
// SQLite file whose schema SQLite cannot read (a statement of the store fails to
// build), or a store's version but not a store's schema.
bool HasForeignSchema(const std::string& path, std::string_view bytes) {
  static const std::string expected = [] {
    const std::string reference = (Scratch().path() / "reference.db").string();
    FUZZ_EXPECT(selfassess::SqliteExperienceStore::Open(reference).has_value());
    std::optional<SchemaText> schema = ReadSchema(reference);
    FUZZ_EXPECT(schema.has_value());
    return schema->rows;
  }();
  constexpr std::string_view kMagic("SQLite format 3\0", 16);
  std::optional<SchemaText> schema = ReadSchema(path);
  if (!schema) return bytes.starts_with(kMagic);
  return schema->user_version >= 1 && schema->rows != expected;
}
#endif  // SELFASSESS_FUZZ

// The reads of the commands; every error is a fine answer.
void ReadEverything(selfassess::ExperienceStore& store) {
  auto missions = store.Missions();
  if (missions) {
    for (std::size_t m = 0; m < missions->size() && m < kMissionsRead; ++m) {
      const int64_t mission_id = (*missions)[m].id;
      (void)store.LoadMission(mission_id);
      (void)store.PredictionsOf(mission_id);
      (void)store.ExecutionsOf(mission_id);
      (void)store.ModelSnapshot(mission_id, "before");
      auto goals = store.GoalsOf(mission_id);
      if (!goals) continue;
      for (std::size_t g = 0; g < goals->size() && g < kGoalsRead; ++g) {
        (void)store.NodesOf((*goals)[g].id);
      }
    }
  }
  (void)store.LatestMission();
  std::size_t executions = 0;
  (void)store.ForEachExecution(
      [&executions](const selfassess::Observation&) { ++executions; });
  (void)store.RebuildModel();
}

void OpenAndRead(const std::string& path, bool read_only) {
  selfassess::SqliteStoreOptions options;
  options.busy_timeout_ms = 0;
  options.read_only = read_only;
  auto store = selfassess::SqliteExperienceStore::Open(path, options);
  if (!store) return;
  ReadEverything(**store);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = WriteDatabase(data, size);
#if defined(SELFASSESS_FUZZ)
  // -1: libFuzzer keeps the input out of the corpus.
  if (HasForeignSchema(path, selfassess::fuzz::AsText(data, size))) return -1;
#endif
  OpenAndRead(path, /*read_only=*/true);
  OpenAndRead(path, /*read_only=*/false);
  return 0;
}
