// SqliteExperienceStore: the hot path. ForEachExecution and RebuildModel scan the
// executions table once with one raw prepared statement that reads four numeric
// columns; each distinct (signature_id, context_id) is resolved to a Signature and a
// Context once, through a dense id table.
#include <sqlite3.h>

#include <cmath>
#include <memory>
#include <unordered_map>
#include <vector>

#include "data/schema.h"
#include "data/sqlite_experience_store.h"
#include "data/sqlite_store_impl.h"
#include "model/value_ranges.h"

namespace selfassess {
namespace {

struct FinalizeStatement {
  void operator()(sqlite3_stmt* statement) const { sqlite3_finalize(statement); }
};

// Maps (signature_id, context_id) to a cell index: a dense table when the id ranges
// are small (the usual case: thousands of signatures and contexts at most), a hash map
// otherwise.
class CellIndex {
 public:
  static constexpr int32_t kNone = -1;

  // Ids may be anything a file holds, up to INT64_MAX: the dense table is sized only
  // when both ranges are below kMaxDenseCells, where neither +1 nor the product can
  // overflow.
  CellIndex(int64_t max_signature_id, int64_t max_context_id) {
    if (max_signature_id < 0 || max_signature_id >= kMaxDenseCells ||
        max_context_id < 0 || max_context_id >= kMaxDenseCells) {
      return;
    }
    signatures_ = max_signature_id + 1;
    contexts_ = max_context_id + 1;
    if (signatures_ * contexts_ <= kMaxDenseCells) {
      dense_.assign(static_cast<std::size_t>(signatures_ * contexts_), kNone);
    }
  }

  // The cell of the pair; kNone when it has none yet (assign to the reference).
  int32_t& Slot(int64_t signature_id, int64_t context_id) {
    if (!dense_.empty() && signature_id >= 0 && signature_id < signatures_ &&
        context_id >= 0 && context_id < contexts_) {
      return dense_[static_cast<std::size_t>(signature_id * contexts_ + context_id)];
    }
    const auto key = std::pair<int64_t, int64_t>(signature_id, context_id);
    return sparse_.try_emplace(key, kNone).first->second;
  }

 private:
  static constexpr int64_t kMaxDenseCells = int64_t{1} << 22;  // 16 MiB of int32
  struct PairHash {
    std::size_t operator()(const std::pair<int64_t, int64_t>& pair) const {
      // Unsigned: the ids of a file may be any int64, whose signed product overflows.
      return std::hash<uint64_t>()(static_cast<uint64_t>(pair.first) * 1000003u ^
                                   static_cast<uint64_t>(pair.second));
    }
  };
  int64_t signatures_ = 0;
  int64_t contexts_ = 0;
  std::vector<int32_t> dense_;
  std::unordered_map<std::pair<int64_t, int64_t>, int32_t, PairHash> sparse_;
};

int64_t MaxId(SQLite::Database& db, const char* table) {
  return db.execAndGet(fmt::format("SELECT coalesce(max(id), 0) FROM {}", table))
      .getInt64();
}

// The executions of one (signature, context) pair met during a scan.
struct ScanCell {
  Observation observation;  // reused for every row: only outcome and duration change
  CellStats stats;          // filled by RebuildModel only
};

// Calls visit(ScanCell&) for every execution row in id order, after setting the
// cell's observation to the row's outcome and duration. Throws SQLite::Exception (the
// caller's Guard maps it).
template <typename Visit>
Result<void> ScanExecutions(SqliteExperienceStore::Impl& impl,
                            std::vector<ScanCell>& cells, Visit&& visit) {
  if (auto loaded = impl.LoadLookupTables(); !loaded) return loaded;
  CellIndex index(MaxId(impl.db, "signatures"), MaxId(impl.db, "contexts"));

  sqlite3* handle = impl.db.getHandle();
  sqlite3_stmt* raw = nullptr;
  int code = sqlite3_prepare_v2(
      handle,
      "SELECT signature_id, context_id, outcome, duration_s FROM executions ORDER BY id",
      -1, &raw, nullptr);
  std::unique_ptr<sqlite3_stmt, FinalizeStatement> statement(raw);
  if (code != SQLITE_OK) throw SQLite::Exception(handle, code);

  while ((code = sqlite3_step(raw)) == SQLITE_ROW) {
    const int64_t signature_id = sqlite3_column_int64(raw, 0);
    const int64_t context_id = sqlite3_column_int64(raw, 1);
    int32_t& slot = index.Slot(signature_id, context_id);
    if (slot == CellIndex::kNone) {
      auto signature = impl.SignatureById(signature_id);
      if (!signature) return std::unexpected(signature.error());
      auto context = impl.ContextById(context_id);
      if (!context) return std::unexpected(context.error());
      slot = static_cast<int32_t>(cells.size());
      cells.push_back(ScanCell{
          Observation{**signature, **context, Outcome::kSuccess, std::nullopt}, {}});
    }
    ScanCell& cell = cells[static_cast<std::size_t>(slot)];
    const int64_t outcome_code = sqlite3_column_int64(raw, 2);
    const std::optional<Outcome> outcome = internal::OutcomeFromCode(outcome_code);
    if (!outcome) {
      return std::unexpected(impl.DatabaseError(
          "read executions",
          fmt::format("an execution has an unknown outcome code {}", outcome_code)));
    }
    cell.observation.outcome = *outcome;
    if (sqlite3_column_type(raw, 3) == SQLITE_NULL) {
      cell.observation.duration_s.reset();
    } else {
      const double duration_s = sqlite3_column_double(raw, 3);
      if (!std::isfinite(duration_s) || duration_s < 0.0) {
        return std::unexpected(impl.DatabaseError(
            "read executions",
            fmt::format("an execution of {} has an invalid duration {} s",
                        cell.observation.signature.key(), duration_s)));
      }
      // A duration outside the recordable range (written before it was checked, or
      // by another program: 1e308 s made every later median NaN) counts its outcome,
      // not its duration; the row itself is kept as it is.
      if (IsRecordableDuration(duration_s)) {
        cell.observation.duration_s = duration_s;
      } else {
        cell.observation.duration_s.reset();
      }
    }
    visit(cell);
  }
  if (code != SQLITE_DONE) throw SQLite::Exception(handle, code);
  return Ok();
}

}  // namespace

Result<void> SqliteExperienceStore::ForEachExecution(
    const std::function<void(const Observation&)>& visit) {
  return impl_->Guard("read executions", [&]() -> Result<void> {
    std::vector<ScanCell> cells;
    return ScanExecutions(*impl_, cells, [&](ScanCell& cell) {
      visit(static_cast<const Observation&>(cell.observation));
    });
  });
}

// Aggregates per (signature, context) cell during the scan (one CellStats::Add per
// row), then adds each cell to the model once: the model's maps are touched a few
// hundred times instead of once per row and feature.
Result<PerformanceModel> SqliteExperienceStore::RebuildModel() {
  return impl_->Guard("rebuild model", [&]() -> Result<PerformanceModel> {
    std::vector<ScanCell> cells;
    auto scanned = ScanExecutions(
        *impl_, cells, [](ScanCell& cell) { cell.stats.Add(cell.observation); });
    if (!scanned) return std::unexpected(scanned.error());
    PerformanceModel model;
    for (const ScanCell& cell : cells) {
      model.RecordCell(cell.observation.signature, cell.observation.context, cell.stats);
    }
    return model;
  });
}

}  // namespace selfassess
