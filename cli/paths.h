// Where the command line finds its files: the experience database (--db, else
// $SELFASSESS_DB, else $XDG_DATA_HOME/selfassess/experience.db, else
// ~/.local/share/selfassess/experience.db), the action library (--library, else
// $SELFASSESS_LIBRARY, else the Nao library) and the demonstration script.
#ifndef SELFASSESS_CLI_PATHS_H_
#define SELFASSESS_CLI_PATHS_H_

#include <string>
#include <vector>

#include "model/action_library.h"
#include "model/error.h"
#include "model/library_limits.h"

namespace selfassess::cli {

// What a command does with the database: a reading command creates nothing.
enum class DatabaseUse { kRead, kWrite };

// Resolves the database path. For the default locations (no flag, no $SELFASSESS_DB)
// the directory is created when `use` is kWrite; an explicit path is used as given, so
// a missing directory is reported by the store. Errors (kIo) when the default
// directory cannot be created or neither $XDG_DATA_HOME nor $HOME is set.
[[nodiscard]] Result<std::string> ResolveDatabasePath(const std::string& flag,
                                                      DatabaseUse use);

// Resolves the action library path (never fails; the loader reports a bad path): the
// flag, else $SELFASSESS_LIBRARY, else the Nao library installed with the program
// (PREFIX/share/selfassess/nao/library/nao.yaml for PREFIX/bin/selfassess) when it
// exists, else that of this source tree (nao/library/nao.yaml), which the program of
// a build tree reads.
std::string ResolveLibraryPath(const std::string& flag);

// The library limits with each "KEY=N" of `assignments` (--library-limit) applied.
// Errors (kInvalidArgument) name the assignment.
[[nodiscard]] Result<LibraryLimits> ParseLibraryLimits(
    const std::vector<std::string>& assignments);

// The library of --library `flag` (ResolveLibraryPath) loaded under the limits of
// --library-limit `assignments` (ParseLibraryLimits).
[[nodiscard]] Result<ActionLibrary> LoadLibraryOf(const std::string& flag,
                                                 const std::vector<std::string>& assignments);

// The demonstration chat script: the one installed with the program
// (PREFIX/share/selfassess/nao/demo.script) when it exists, else that of this source
// tree (nao/demo.script).
std::string DefaultDemoScriptPath();

// The directory mission reports go to for a database: "<db dir>/<db stem>-reports"
// (experience.db: experience-reports/).
std::string ReportDirectoryFor(const std::string& database_path);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_PATHS_H_
