// Internal to data/: turns SQLite failures (SQLiteCpp exceptions, raw result codes)
// into selfassess Errors that name the database and the operation. The SQLite types
// are only forward-declared, so this header pulls in no SQLite header.
#ifndef SELFASSESS_DATA_SQLITE_ERRORS_H_
#define SELFASSESS_DATA_SQLITE_ERRORS_H_

#include <string_view>

#include "model/error.h"

namespace SQLite {
class Exception;
}  // namespace SQLite

namespace selfassess::internal {

// Where a failure happened: the database file, its busy timeout (for "locked"
// messages) and the operation, e.g. "record execution".
struct SqliteErrorContext {
  std::string_view path;
  int busy_timeout_ms = 0;
  std::string_view operation;
};

// Maps a SQLite (extended) result code and message:
//   BUSY, LOCKED         -> kDatabase "database 'PATH' is locked (busy for N ms): OP"
//   NOTADB               -> kDatabase "'PATH' is not a selfassess database: file is not
//                           a database"
//   CORRUPT              -> kDatabase "database 'PATH' is corrupt: ..."
//   CONSTRAINT_FOREIGNKEY-> kNotFound (a referenced mission, goal or node is missing)
//   other CONSTRAINT     -> kInvalidArgument
//   FULL                 -> kIo "database 'PATH' is full (no space left on its disk,
//                           or its size limit reached): OP failed"
//   CANTOPEN, IOERR, READONLY, PERM -> kIo
//   anything else        -> kDatabase "database 'PATH': OP: MESSAGE"
Error SqliteError(int extended_code, std::string_view message,
                  const SqliteErrorContext& where);
Error SqliteError(const SQLite::Exception& exception, const SqliteErrorContext& where);

}  // namespace selfassess::internal

#endif  // SELFASSESS_DATA_SQLITE_ERRORS_H_
