// Internal to data/: the state behind SqliteExperienceStore's pimpl — the connection,
// its lock, cached prepared statements and the id caches of the signatures and
// contexts lookup tables — and the guard that turns every SQLite exception into an
// Error. Shared by the store's write and read translation units.
#ifndef SELFASSESS_DATA_SQLITE_STORE_IMPL_H_
#define SELFASSESS_DATA_SQLITE_STORE_IMPL_H_

#include <SQLiteCpp/Database.h>
#include <SQLiteCpp/Exception.h>
#include <SQLiteCpp/Statement.h>
#include <SQLiteCpp/Transaction.h>
#include <fmt/format.h>
#include <sqlite3.h>

#include <cstddef>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "data/mission_owner_locks.h"
#include "data/records.h"
#include "data/sqlite_errors.h"
#include "data/sqlite_experience_store.h"
#include "data/timestamp.h"
#include "model/context.h"
#include "model/error.h"
#include "model/signature.h"

namespace selfassess {

struct SqliteExperienceStore::Impl {
  Impl(std::string path_in, Options options_in, SQLite::Database db_in, int version,
       std::unique_ptr<internal::MissionOwnerLocks> locks)
      : path(std::move(path_in)),
        options(options_in),
        schema_version(version),
        owner_locks(std::move(locks)),
        db(std::move(db_in)) {}

  const std::string path;
  const Options options;
  const int schema_version;
  // The locks of the missions this store runs (never null; without a side file for
  // read-only and in-memory stores). Declared before db: destroyed after it, so a
  // mission's lock outlives every write of the connection.
  const std::unique_ptr<internal::MissionOwnerLocks> owner_locks;

  std::mutex mutex;  // guards everything below
  SQLite::Database db;

  // Prepared statements, made on first use and kept for the life of the store.
  std::unordered_map<std::string, std::unique_ptr<SQLite::Statement>> statements;

  // The lookup tables' ids: key -> id, and id -> parsed value (filled on demand).
  std::unordered_map<std::string, int64_t> signature_ids;
  std::unordered_map<std::string, int64_t> context_ids;
  std::unordered_map<int64_t, Signature> signatures_by_id;
  std::unordered_map<int64_t, Context> contexts_by_id;
  // (key, id) inserted by the open transaction: forgotten if it rolls back. In a
  // batch, the entries from forget_from_* on are the current write's (its SAVEPOINT
  // may roll back alone); outside one, both marks are 0.
  std::vector<std::pair<std::string, int64_t>> new_signatures;
  std::vector<std::pair<std::string, int64_t>> new_contexts;
  std::size_t forget_from_signature = 0;
  std::size_t forget_from_context = 0;

  // The open batch (BeginBatch): its transaction is open on db while batch_open.
  bool batch_open = false;
  // How many writes of the open batch returned Ok, for messages.
  int64_t batch_writes = 0;
  // Set when SQLite rolled the open batch's transaction back (a full disk): the cause.
  std::optional<Error> batch_lost;

  // The cached statement for `sql`, reset and with its bindings cleared. Throws
  // SQLite::Exception when it cannot be prepared ("no such table"); then nothing is
  // cached, so no empty slot is left for ResetStatements() to reset.
  SQLite::Statement& Statement(const std::string& sql) {
    auto it = statements.find(sql);
    if (it == statements.end()) {
      auto prepared = std::make_unique<SQLite::Statement>(db, sql);  // may throw
      it = statements.emplace(sql, std::move(prepared)).first;
    }
    SQLite::Statement& statement = *it->second;
    statement.tryReset();  // a failed step leaves its error in reset(): ignore it
    statement.clearBindings();
    return statement;
  }

  // Insert-or-get the id of a signature / context. REQUIRES: inside a write
  // transaction. Throws SQLite::Exception.
  int64_t SignatureId(const Signature& signature);
  int64_t ContextId(const Context& context);
  // The signature / context of an id, loaded and parsed on first use. Errors
  // (kDatabase) for an unknown id or a stored key that does not parse.
  Result<const Signature*> SignatureById(int64_t id);
  Result<const Context*> ContextById(int64_t id);
  // Loads every row of both lookup tables into the id -> value caches.
  Result<void> LoadLookupTables();

  // kNotFound ("mission 7 does not exist in 'PATH'") unless row `id` exists in
  // `table`; an absent optional id passes.
  Result<void> CheckExists(std::string_view table, std::string_view what, int64_t id);
  Result<void> CheckExists(std::string_view table, std::string_view what,
                           const std::optional<int64_t>& id);
  // Inserts one row of `executions` with the statement `insert` (kInsertExecutionSql)
  // and returns its id. REQUIRES: inside a write transaction; the record is valid.
  int64_t InsertExecution(SQLite::Statement& insert, const ExecutionRecord& execution,
                          const std::string& recorded_at);

  // Ends the bookkeeping of the open transaction's new ids.
  void KeepNewIds() {
    new_signatures.clear();
    new_contexts.clear();
    forget_from_signature = forget_from_context = 0;
  }
  // Forgets the ids that the failed write (from the forget_from_* marks on) added.
  void ForgetNewIds() {
    for (std::size_t i = forget_from_signature; i < new_signatures.size(); ++i) {
      signature_ids.erase(new_signatures[i].first);
      signatures_by_id.erase(new_signatures[i].second);
    }
    for (std::size_t i = forget_from_context; i < new_contexts.size(); ++i) {
      context_ids.erase(new_contexts[i].first);
      contexts_by_id.erase(new_contexts[i].second);
    }
    new_signatures.resize(forget_from_signature);
    new_contexts.resize(forget_from_context);
  }
  // Forgets every id the open transaction added (it was rolled back as a whole).
  void ForgetAllNewIds() {
    forget_from_signature = forget_from_context = 0;
    ForgetNewIds();
  }

  internal::SqliteErrorContext Where(std::string_view operation) const {
    return {path, options.busy_timeout_ms, operation};
  }
  Error DatabaseError(std::string_view operation, std::string_view what) const {
    return Error{ErrorCode::kDatabase,
                 fmt::format("database '{}': {}: {}", path, operation, what)};
  }

  // Runs `body` (returning Result<T>) under the lock; SQLite exceptions become Errors.
  template <typename Body>
  auto Guard(std::string_view operation, Body&& body) -> decltype(body()) {
    std::lock_guard<std::mutex> lock(mutex);
    return Unlocked(operation, std::forward<Body>(body));
  }

  // Whether a write may join an open batch (BeginMission and EndMission may not:
  // their owner lock is taken or released around their commit).
  enum class Batching { kJoins, kRefused };

  // Runs `body` under the lock in one IMMEDIATE transaction: committed when it
  // returns a value, rolled back (with the id caches) on an error or exception. Each
  // transaction first closes, as interrupted, the open missions whose program has
  // died (CloseMissionsOfGoneOwners): "on the next write", whoever makes it. Inside a
  // batch, `body` runs in a SAVEPOINT of the batch's transaction instead.
  template <typename Body>
  auto Write(std::string_view operation, Body&& body, Batching batching = Batching::kJoins)
      -> decltype(body()) {
    std::lock_guard<std::mutex> lock(mutex);
    if (options.read_only) {
      return std::unexpected(Error{
          ErrorCode::kDatabase,
          fmt::format("database '{}' is open read-only: cannot {}", path, operation)});
    }
    if (batch_open) {
      if (batching == Batching::kRefused) {
        return std::unexpected(Error{
            ErrorCode::kFailedPrecondition,
            fmt::format("database '{}': cannot {} inside a batch: commit it first", path,
                        operation)});
      }
      return BatchedWrite(operation, std::forward<Body>(body));
    }
    return Unlocked(operation, [&]() -> decltype(body()) {
      SQLite::Transaction transaction(db, SQLite::TransactionBehavior::IMMEDIATE);
      CloseMissionsOfGoneOwners();
      auto result = body();
      if (!result) {
        ForgetNewIds();
        return result;  // the transaction's destructor rolls back
      }
      transaction.commit();
      KeepNewIds();
      return result;
    });
  }

  // Opens a batch: BEGIN IMMEDIATE, then the check for missions of dead programs that
  // each lone write makes. REQUIRES: the lock held, no batch open, writable.
  void OpenBatch() {
    db.exec("BEGIN IMMEDIATE");
    try {
      CloseMissionsOfGoneOwners();
    } catch (...) {
      db.tryExec("ROLLBACK");
      throw;
    }
    batch_open = true;
    batch_writes = 0;
    batch_lost.reset();
    KeepNewIds();
  }

  // Ends the open batch's bookkeeping; with `kept`, its new ids stay cached.
  void CloseBatch(bool kept) {
    if (kept) {
      KeepNewIds();
    } else {
      ForgetAllNewIds();
    }
    batch_open = false;
    batch_writes = 0;
    batch_lost.reset();
  }

  // Whether SQLite has ended the open transaction on its own (it rolls back the whole
  // transaction on a full disk, an I/O error or running out of memory).
  bool TransactionGone() const { return sqlite3_get_autocommit(db.getHandle()) != 0; }

 private:
  // One write of the open batch, in its own SAVEPOINT: released on success, rolled
  // back (with the ids it added) on an error, so that the batch's other writes stand.
  // When the failure took the whole transaction with it, the batch is marked lost.
  template <typename Body>
  auto BatchedWrite(std::string_view operation, Body&& body) -> decltype(body()) {
    if (batch_lost) {
      return std::unexpected(
          Error{ErrorCode::kDatabase,
                fmt::format("database '{}': cannot {}: an earlier write of this batch "
                            "failed and took the batch with it: {}",
                            path, operation, batch_lost->message)});
    }
    forget_from_signature = new_signatures.size();
    forget_from_context = new_contexts.size();
    auto result = Unlocked(operation, [&]() -> decltype(body()) {
      Statement("SAVEPOINT batched_write").exec();
      std::optional<decltype(body())> outcome;
      try {
        outcome.emplace(body());
      } catch (...) {
        UndoSavepoint();
        throw;
      }
      if (!*outcome) {
        UndoSavepoint();
        return std::move(*outcome);
      }
      Statement("RELEASE batched_write").exec();
      return std::move(*outcome);
    });
    if (result) {
      ++batch_writes;
    } else if (TransactionGone()) {
      batch_lost = result.error();
      ForgetAllNewIds();
    } else {
      ForgetNewIds();
    }
    forget_from_signature = new_signatures.size();
    forget_from_context = new_contexts.size();
    return result;
  }

  // Rolls the current write's SAVEPOINT back, unless SQLite has already rolled back
  // the whole transaction. Never throws: it runs while an error is on its way out.
  void UndoSavepoint() noexcept {
    if (TransactionGone()) return;
    db.tryExec("ROLLBACK TO batched_write");
    db.tryExec("RELEASE batched_write");
  }

  // Marks every open mission whose lock nobody holds (its program ended without
  // ending it) as ended now, interrupted. Under the write transaction, so no mission
  // can begin or end meanwhile; a mission's lock is taken before its BeginMission
  // commits, so a mission seen open here without a lock is really orphaned. One
  // look-up of the partial index missions_open per write, plus one fcntl per open
  // mission of another store. Throws SQLite::Exception.
  void CloseMissionsOfGoneOwners() {
    SQLite::Statement& open = Statement("SELECT id FROM missions WHERE ended_at IS NULL");
    std::vector<int64_t> gone;
    while (open.executeStep()) {
      const int64_t id = open.getColumn(0).getInt64();
      if (owner_locks->Probe(id) == internal::MissionOwnerLocks::Owner::kGone) {
        gone.push_back(id);
      }
    }
    open.tryReset();
    if (gone.empty()) return;
    SQLite::Statement& close = Statement(
        "UPDATE missions SET ended_at = ?, end_status = 'interrupted' WHERE id = ? AND "
        "ended_at IS NULL");
    const std::string now = NowUtcTimestamp();
    for (int64_t id : gone) {
      close.tryReset();
      close.clearBindings();
      close.bind(1, now);
      close.bind(2, id);
      close.exec();
    }
  }

  // Resets every cached statement, so that none keeps a read transaction (and an old
  // snapshot) open between calls.
  void ResetStatements() {
    for (auto& [sql, statement] : statements) {
      if (statement) statement->tryReset();
    }
  }

 public:
  // Runs `body`, turning SQLite's and other exceptions into Errors and resetting the
  // cached statements afterwards. REQUIRES: the lock held.
  template <typename Body>
  auto Unlocked(std::string_view operation, Body&& body) -> decltype(body()) {
    struct ResetOnExit {
      Impl& impl;
      ~ResetOnExit() { impl.ResetStatements(); }
    } reset_on_exit{*this};
    try {
      return body();
    } catch (const SQLite::Exception& exception) {
      ForgetNewIds();
      return std::unexpected(internal::SqliteError(exception, Where(operation)));
    } catch (const std::exception& exception) {
      ForgetNewIds();
      return std::unexpected(
          Error{ErrorCode::kInternal, fmt::format("database '{}': {} failed: {}", path,
                                                  operation, exception.what())});
    } catch (...) {
      ForgetNewIds();
      return std::unexpected(Error{
          ErrorCode::kInternal,
          fmt::format("database '{}': {} failed: unknown exception", path, operation)});
    }
  }
};

}  // namespace selfassess

#endif  // SELFASSESS_DATA_SQLITE_STORE_IMPL_H_
