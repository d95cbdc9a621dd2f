// SqliteExperienceStore: options, opening (path checks, pragmas, migrations) and the
// store's lifetime. Writes are in sqlite_store_writes.cc, reads in
// sqlite_store_reads.cc, the model rebuild in sqlite_store_rebuild.cc.
#include "data/sqlite_experience_store.h"

#include <unistd.h>

#include <filesystem>
#include <system_error>

#include "data/mission_owner_locks.h"
#include "data/schema.h"
#include "data/sqlite_store_impl.h"

namespace selfassess {
namespace {

namespace fs = std::filesystem;

std::unexpected<Error> IoError(std::string message) {
  return std::unexpected(Error{ErrorCode::kIo, std::move(message)});
}

// The checks SQLite would only report as "unable to open database file", made first
// so that the error names the cause. Creates nothing.
Result<void> CheckPath(const std::string& path, bool read_only) {
  const fs::path file(path);
  fs::path directory = file.parent_path();
  if (directory.empty()) directory = ".";
  std::error_code error;
  const fs::file_status directory_status = fs::status(directory, error);
  if (!fs::exists(directory_status)) {
    return IoError(fmt::format("cannot open database '{}': directory '{}' does not exist",
                               path, directory.string()));
  }
  if (!fs::is_directory(directory_status)) {
    return IoError(fmt::format("cannot open database '{}': '{}' is not a directory", path,
                               directory.string()));
  }
  const fs::file_status file_status = fs::status(file, error);
  const bool exists = fs::exists(file_status);
  if (exists && fs::is_directory(file_status)) {
    return IoError(fmt::format("cannot open database '{}': it is a directory", path));
  }
  if (read_only) {
    if (!exists) {
      return IoError(
          fmt::format("cannot open database '{}' read-only: the file does not "
                      "exist",
                      path));
    }
    if (::access(path.c_str(), R_OK) != 0) {
      return IoError(
          fmt::format("cannot open database '{}': the file is not readable", path));
    }
    return Ok();
  }
  // The journal (WAL) and shared-memory files are created beside the database.
  if (::access(directory.c_str(), W_OK | X_OK) != 0) {
    return IoError(
        fmt::format("cannot open database '{}': directory '{}' is not writable", path,
                    directory.string()));
  }
  if (exists && ::access(path.c_str(), R_OK | W_OK) != 0) {
    return IoError(
        fmt::format("cannot open database '{}': the file is not writable (open "
                    "it read-only to read it)",
                    path));
  }
  return Ok();
}

// How a read-only connection reaches a database in WAL mode. SQLite needs the
// shared-memory file beside it: it creates it when the directory is writable, uses it
// when it and the log exist, and otherwise can only read the file as immutable, which
// is exact when no log is pending (every write checkpointed into the file, as after a
// clean close) and would silently miss the log's transactions when one is.
enum class ReadOnlyAccess { kShared, kImmutable };

Result<ReadOnlyAccess> ReadOnlyAccessFor(const std::string& path) {
  fs::path directory = fs::path(path).parent_path();
  if (directory.empty()) directory = ".";
  if (::access(directory.c_str(), W_OK | X_OK) == 0) return ReadOnlyAccess::kShared;
  std::error_code error;
  const bool has_log = fs::exists(path + "-wal", error) && fs::file_size(path + "-wal", error) > 0;
  const bool has_shm = fs::exists(path + "-shm", error);
  if (has_log && has_shm) return ReadOnlyAccess::kShared;
  if (!has_log) return ReadOnlyAccess::kImmutable;
  return IoError(fmt::format("cannot read database '{}': its write-ahead log has "
                             "transactions not yet in the file (a writer has it open, or "
                             "did not close it), and directory '{}' is not writable, so "
                             "they cannot be read; retry when the writer has closed it",
                             path, directory.string()));
}

// A file: URI for SQLite naming `path` (%, ? and # escaped) with a query string.
std::string FileUri(const std::string& path, std::string_view query) {
  std::string uri = "file:";
  for (char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      uri += fmt::format("%{:02X}", static_cast<unsigned char>(c));
    } else {
      uri += c;
    }
  }
  return fmt::format("{}?{}", uri, query);
}

}  // namespace

// --- Options, opening --------------------------------------------------------------

Result<void> SqliteStoreOptions::Validate() const {
  if (busy_timeout_ms < 0) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("busy_timeout_ms must not be negative, got {}", busy_timeout_ms));
  }
  return Ok();
}

int SqliteExperienceStore::LatestSchemaVersion() { return internal::kSchemaVersion; }

SqliteExperienceStore::SqliteExperienceStore(std::unique_ptr<Impl> impl)
    : impl_(std::move(impl)) {}

SqliteExperienceStore::~SqliteExperienceStore() = default;

int SqliteExperienceStore::SchemaVersion() const { return impl_->schema_version; }

const std::string& SqliteExperienceStore::path() const { return impl_->path; }

Result<std::unique_ptr<SqliteExperienceStore>> SqliteExperienceStore::Open(
    const std::string& path, Options options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (path.empty())
    return MakeError(ErrorCode::kInvalidArgument, "the database path is empty");
  const bool in_memory = path == ":memory:";
  if (!in_memory) {
    if (auto ok = CheckPath(path, options.read_only); !ok)
      return std::unexpected(ok.error());
  }
  const internal::SqliteErrorContext where{path, options.busy_timeout_ms, "open"};
  try {
    // NOMUTEX: the store's own mutex serializes every use of the connection, so
    // SQLite's per-call connection mutex would only cost time on the scan.
    int flags = SQLite::OPEN_NOMUTEX |
                (options.read_only ? SQLite::OPEN_READONLY
                                   : (SQLite::OPEN_READWRITE | SQLite::OPEN_CREATE));
    std::string name = path;
    if (options.read_only && !in_memory) {
      auto access = ReadOnlyAccessFor(path);
      if (!access) return std::unexpected(access.error());
      if (*access == ReadOnlyAccess::kImmutable) {
        name = FileUri(path, "immutable=1");
        flags |= SQLite::OPEN_URI;
      }
    }
    SQLite::Database db(name, flags, options.busy_timeout_ms);
    // SQLite reads the file lazily: the first read (CheckSchema) is what reports a file
    // that is not a database, or one locked by another connection.
    // Refuse a newer or foreign database before changing anything in it.
    auto checked = internal::CheckSchema(db, path, internal::kSchemaVersion);
    if (!checked) return std::unexpected(checked.error());
    int version = *checked;
    // A file whose version says selfassess must hold the tables of that version: a
    // damaged one is refused here, with what is missing, rather than on first use.
    if (version > 0) {
      if (auto tables = internal::CheckTables(db, path, version); !tables)
        return std::unexpected(tables.error());
    }
    if (options.read_only && version != internal::kSchemaVersion) {
      return MakeError(ErrorCode::kDatabase,
                       fmt::format("database '{}': schema version {} is older than this "
                                   "selfassess ({}); open it read-write once to migrate it",
                                   path, version, internal::kSchemaVersion));
    }
    db.exec("PRAGMA foreign_keys = ON");
    // Memory-mapped reads spare a copy of every page: the rebuild scan runs ~20%
    // faster. Writes still go through the WAL.
    db.exec("PRAGMA mmap_size = 1073741824");
    if (!options.read_only) {
      const std::string mode = db.execAndGet("PRAGMA journal_mode = WAL").getString();
      if (mode != "wal" && !in_memory) {
        return MakeError(ErrorCode::kDatabase,
                         fmt::format("database '{}': cannot use the WAL journal (journal "
                                     "mode stays '{}')",
                                     path, mode));
      }
      db.exec("PRAGMA synchronous = FULL");
      auto migrated = internal::Migrate(db, path);
      if (!migrated) return std::unexpected(migrated.error());
      version = *migrated;
    }
    auto locks = std::make_unique<internal::MissionOwnerLocks>();
    if (!options.read_only && !in_memory) {
      auto opened = internal::MissionOwnerLocks::Open(path);
      if (!opened) return std::unexpected(opened.error());
      locks = std::move(*opened);
    }
    auto impl =
        std::make_unique<Impl>(path, options, std::move(db), version, std::move(locks));
    return std::unique_ptr<SqliteExperienceStore>(
        new SqliteExperienceStore(std::move(impl)));
  } catch (const SQLite::Exception& exception) {
    return std::unexpected(internal::SqliteError(exception, where));
  } catch (const std::exception& exception) {
    return MakeError(ErrorCode::kInternal, fmt::format("database '{}': open failed: {}",
                                                       path, exception.what()));
  }
}

}  // namespace selfassess
