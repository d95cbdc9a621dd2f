// Fuzz harness: opening an experience store (SqliteExperienceStore::Open, data/) on a
// file holding arbitrary bytes, then reading it as the commands do: read-only (query,
// report), then read-write, which migrates (record, simulate). Each opening lists the
// missions, reads the goals, nodes, predictions and executions of the first few,
// scans every execution and rebuilds the model. An error (kDatabase, kIo, ...) at any
// step is a fine answer.
//
// The file lives in a directory of this process under the system's temporary
// directory, removed at exit; each input rewrites it and removes SQLite's journals.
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
  OpenAndRead(path, /*read_only=*/true);
  OpenAndRead(path, /*read_only=*/false);
  return 0;
}
