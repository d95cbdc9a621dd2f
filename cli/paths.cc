#include "cli/paths.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

namespace selfassess::cli {
namespace {

std::string Env(const char* name) {
  const char* value = std::getenv(name);
  return value == nullptr ? std::string() : std::string(value);
}

// The installed copy of a data file, PREFIX/share/selfassess/RELATIVE for the program
// installed as PREFIX/bin/selfassess (found through /proc/self/exe, which names the
// program itself even when it was started through a symbolic link), else the copy of
// this source tree: a program that runs from its build tree has no installed copy.
std::string DataFile(const std::filesystem::path& relative) {
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        program.parent_path().parent_path() / SELFASSESS_INSTALL_DATA_DIR / relative;
    if (std::filesystem::is_regular_file(installed, error)) return installed.string();
  }
  return (std::filesystem::path(SELFASSESS_SOURCE_DIR) / relative).string();
}

}  // namespace

Result<std::string> ResolveDatabasePath(const std::string& flag, DatabaseUse use) {
  if (!flag.empty()) return flag;
  if (std::string env = Env("SELFASSESS_DB"); !env.empty()) return env;
  std::filesystem::path base;
  if (std::string xdg = Env("XDG_DATA_HOME"); !xdg.empty()) {
    base = xdg;
  } else if (std::string home = Env("HOME"); !home.empty()) {
    base = std::filesystem::path(home) / ".local" / "share";
  } else {
    return MakeError(ErrorCode::kIo,
                     "no database location: pass --db PATH or set SELFASSESS_DB, "
                     "XDG_DATA_HOME or HOME");
  }
  std::filesystem::path directory = base / "selfassess";
  if (use == DatabaseUse::kRead) return (directory / "experience.db").string();
  std::error_code error;
  std::filesystem::create_directories(directory, error);
  if (error) {
    return MakeError(ErrorCode::kIo, fmt::format("cannot create the database directory '{}': {}",
                                                 directory.string(), error.message()));
  }
  return (directory / "experience.db").string();
}

std::string ResolveLibraryPath(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (std::string env = Env("SELFASSESS_LIBRARY"); !env.empty()) return env;
  return DataFile("nao/library/nao.yaml");
}

Result<LibraryLimits> ParseLibraryLimits(const std::vector<std::string>& assignments) {
  LibraryLimits limits;
  for (const std::string& assignment : assignments) {
    if (auto ok = limits.Set(assignment); !ok) return std::unexpected(ok.error());
  }
  return limits;
}

Result<ActionLibrary> LoadLibraryOf(const std::string& flag,
                                    const std::vector<std::string>& assignments) {
  auto limits = ParseLibraryLimits(assignments);
  if (!limits) return std::unexpected(limits.error());
  return ActionLibrary::LoadFile(ResolveLibraryPath(flag), *limits);
}

std::string DefaultDemoScriptPath() { return DataFile("nao/demo.script"); }

std::string ReportDirectoryFor(const std::string& database_path) {
  const std::filesystem::path database(database_path);
  // One directory per database: two databases side by side never overwrite each
  // other's mission-N reports.
  return (database.parent_path() / (database.stem().string() + "-reports")).string();
}

}  // namespace selfassess::cli
