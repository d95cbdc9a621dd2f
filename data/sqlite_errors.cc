#include "data/sqlite_errors.h"

#include <SQLiteCpp/Exception.h>
#include <fmt/format.h>
#include <sqlite3.h>

#include <string>

namespace selfassess::internal {

Error SqliteError(int extended_code, std::string_view message,
                  const SqliteErrorContext& where) {
  const int primary = extended_code & 0xff;
  switch (primary) {
    case SQLITE_BUSY:
    case SQLITE_LOCKED:
      return Error{ErrorCode::kDatabase,
                   fmt::format("database '{}' is locked (busy for {} ms): {} failed",
                               where.path, where.busy_timeout_ms, where.operation)};
    case SQLITE_NOTADB:
      return Error{
          ErrorCode::kDatabase,
          fmt::format("'{}' is not a selfassess database: file is not a database",
                      where.path)};
    case SQLITE_CORRUPT:
      return Error{ErrorCode::kDatabase,
                   fmt::format("database '{}' is corrupt: {} failed: {}", where.path,
                               where.operation, message)};
    case SQLITE_CONSTRAINT:
      if (extended_code == SQLITE_CONSTRAINT_FOREIGNKEY) {
        return Error{ErrorCode::kNotFound,
                     fmt::format("{}: it refers to a mission, goal or node that does not "
                                 "exist in '{}'",
                                 where.operation, where.path)};
      }
      return Error{ErrorCode::kInvalidArgument,
                   fmt::format("{}: the record breaks a rule of database '{}': {}",
                               where.operation, where.path, message)};
    case SQLITE_CANTOPEN:
      return Error{ErrorCode::kIo,
                   fmt::format("cannot open database '{}': {}", where.path, message)};
    case SQLITE_FULL:
      return Error{ErrorCode::kIo,
                   fmt::format("database '{}' is full (no space left on its disk, or its "
                               "size limit reached): {} failed",
                               where.path, where.operation)};
    case SQLITE_IOERR:
    case SQLITE_READONLY:
    case SQLITE_PERM:
      return Error{ErrorCode::kIo, fmt::format("database '{}': {} failed: {}", where.path,
                                               where.operation, message)};
    default:
      return Error{ErrorCode::kDatabase,
                   fmt::format("database '{}': {} failed: {}", where.path,
                               where.operation, message)};
  }
}

Error SqliteError(const SQLite::Exception& exception, const SqliteErrorContext& where) {
  int code = exception.getErrorCode();
  if (code < 0) code = SQLITE_ERROR;  // an error of SQLiteCpp itself, not of SQLite
  // The extended code comes from the connection; use it only when it agrees.
  const int extended = exception.getExtendedErrorCode();
  if (extended >= 0 && (extended & 0xff) == (code & 0xff)) code = extended;
  return SqliteError(code, exception.what(), where);
}

}  // namespace selfassess::internal
