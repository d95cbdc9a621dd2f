// Rebuilding the performance model from 1,000,000 recorded executions in the SQLite
// store (the budget: at least 3x faster than the sqlite3 command doing the
// equivalent GROUP BY on the same file; bench/compare_rebuild.sh runs both). The store
// is made once and kept: --rebuild_db=PATH (default /tmp/selfassess-bench/rebuild-1m.db)
// is reused when it holds exactly --rebuild_rows executions (default 1,000,000), else
// remade. Data are seeded: 50 signatures (10 actions x 5 arguments) x 20 contexts
// (floor x light), outcomes 80% success, 12% failure, 5% time-out, 3% canceled,
// log-normal durations, 2% of them not measured. Wall time (UseRealTime): the median of
// the repetitions is the figure. Nothing here asserts a timing.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "data/records.h"
#include "data/sqlite_experience_store.h"
#include "model/context.h"
#include "model/performance_model.h"
#include "model/signature.h"

namespace selfassess {
namespace {

std::string g_database_path = "/tmp/selfassess-bench/rebuild-1m.db";
int64_t g_rows = 1'000'000;

constexpr int kBatchSize = 10'000;
constexpr const char* kActions[] = {"raise", "lower", "look",  "walk",  "grasp",
                                    "place", "turn",  "point", "track", "wave"};
constexpr const char* kArguments[] = {"arms", "leftarm", "rightarm", "ball", "person"};
constexpr const char* kFloors[] = {"carpet", "tile", "wood", "concrete", "grass"};
constexpr const char* kLights[] = {"bright", "dim", "dark", "flicker"};

// The executions recorded in the store, or -1 when it cannot be opened or rebuilt.
int64_t RecordedRows(const std::string& path) {
  auto store = SqliteExperienceStore::Open(path);
  if (!store) return -1;
  auto model = (*store)->RebuildModel();
  if (!model) return -1;
  return static_cast<int64_t>(model->size());
}

void RemoveDatabase(const std::string& path) {
  std::error_code ignored;
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) {
    std::filesystem::remove(path + suffix, ignored);
  }
}

// Makes the store at `path` with `rows` seeded executions. False (with a message on
// stderr) on any error.
bool CreateDatabase(const std::string& path, int64_t rows) {
  RemoveDatabase(path);
  const std::filesystem::path directory = std::filesystem::path(path).parent_path();
  std::error_code error;
  if (!directory.empty()) std::filesystem::create_directories(directory, error);
  auto store = SqliteExperienceStore::Open(path);
  if (!store) {
    std::fprintf(stderr, "bench_rebuild: %s\n", store.error().message.c_str());
    return false;
  }
  std::vector<Signature> signatures;
  for (const char* action : kActions) {
    for (const char* argument : kArguments) {
      signatures.push_back(*Signature::Parse(std::string(action) + "(" + argument + ")"));
    }
  }
  std::vector<Context> contexts;
  for (const char* floor : kFloors) {
    for (const char* light : kLights) {
      contexts.push_back(*Context::Parse(
          {std::string("floor=") + floor, std::string("light=") + light}));
    }
  }
  std::mt19937_64 rng(1'000'000);
  std::uniform_int_distribution<std::size_t> pick_signature(0, signatures.size() - 1);
  std::uniform_int_distribution<std::size_t> pick_context(0, contexts.size() - 1);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> log_duration(std::log(1.3), 0.35);

  std::fprintf(stderr, "bench_rebuild: recording %lld executions in %s ...\n",
               static_cast<long long>(rows), path.c_str());
  std::vector<ExecutionRecord> batch;
  batch.reserve(kBatchSize);
  for (int64_t done = 0; done < rows;) {
    batch.clear();
    for (; done < rows && batch.size() < kBatchSize; ++done) {
      Observation observation{signatures[pick_signature(rng)],
                              contexts[pick_context(rng)], Outcome::kSuccess,
                              std::nullopt};
      const double draw = uniform(rng);
      observation.outcome = draw < 0.80   ? Outcome::kSuccess
                            : draw < 0.92 ? Outcome::kFailure
                            : draw < 0.97 ? Outcome::kTimeout
                                          : Outcome::kCanceled;
      if (uniform(rng) >= 0.02) {
        observation.duration_s =
            observation.outcome == Outcome::kTimeout ? 5.0 : std::exp(log_duration(rng));
      }
      batch.emplace_back(std::move(observation));
    }
    auto recorded = (*store)->RecordExecutions(batch);
    if (!recorded) {
      std::fprintf(stderr, "bench_rebuild: %s\n", recorded.error().message.c_str());
      return false;
    }
  }
  return true;
}

// Open + RebuildModel + close: what a session pays to get its model from the store.
void BM_OpenAndRebuild(benchmark::State& state) {
  std::size_t rows = 0;
  for (auto _ : state) {
    auto store = SqliteExperienceStore::Open(g_database_path);
    if (!store) {
      state.SkipWithError(store.error().message.c_str());
      return;
    }
    auto model = (*store)->RebuildModel();
    if (!model) {
      state.SkipWithError(model.error().message.c_str());
      return;
    }
    rows = model->size();
    benchmark::DoNotOptimize(rows);
  }
  state.counters["rows"] = static_cast<double>(rows);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) *
                          static_cast<int64_t>(rows));
}
BENCHMARK(BM_OpenAndRebuild)
    ->Iterations(1)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// RebuildModel alone on a store opened once (the scan and the aggregation).
void BM_RebuildOnly(benchmark::State& state) {
  auto store = SqliteExperienceStore::Open(g_database_path);
  if (!store) {
    state.SkipWithError(store.error().message.c_str());
    return;
  }
  for (auto _ : state) {
    auto model = (*store)->RebuildModel();
    if (!model) {
      state.SkipWithError(model.error().message.c_str());
      return;
    }
    benchmark::DoNotOptimize(model->size());
  }
}
BENCHMARK(BM_RebuildOnly)
    ->Iterations(1)
    ->Repetitions(9)
    ->ReportAggregatesOnly(true)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Takes --rebuild_db=PATH and --rebuild_rows=N out of argv; false on a bad value.
bool ParseOwnFlags(int& argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string_view argument = argv[i];
    if (argument.starts_with("--rebuild_db=")) {
      g_database_path = std::string(argument.substr(std::strlen("--rebuild_db=")));
    } else if (argument.starts_with("--rebuild_rows=")) {
      g_rows = std::atoll(argv[i] + std::strlen("--rebuild_rows="));
      if (g_rows <= 0) {
        std::fprintf(stderr, "bench_rebuild: --rebuild_rows must be positive\n");
        return false;
      }
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  return true;
}

}  // namespace
}  // namespace selfassess

int main(int argc, char** argv) {
  if (!selfassess::ParseOwnFlags(argc, argv)) return 2;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  // Reuse the file when it holds the right number of rows (this also warms the page
  // cache, so the first timed repetition is not the only one reading from disk).
  const std::string& path = selfassess::g_database_path;
  const int64_t found =
      std::filesystem::exists(path) ? selfassess::RecordedRows(path) : -1;
  if (found != selfassess::g_rows) {
    if (!selfassess::CreateDatabase(path, selfassess::g_rows)) return 1;
    const int64_t made = selfassess::RecordedRows(path);
    if (made != selfassess::g_rows) {
      std::fprintf(stderr, "bench_rebuild: %s holds %lld executions, expected %lld\n",
                   path.c_str(), static_cast<long long>(made),
                   static_cast<long long>(selfassess::g_rows));
      return 1;
    }
  }
  benchmark::AddCustomContext("rebuild_db", path);
  benchmark::AddCustomContext("rebuild_rows", std::to_string(selfassess::g_rows));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
