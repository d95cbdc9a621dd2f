// chat and demo: the commands that run the simulated Nao through the goal manager and
// talk about it.
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/paths.h"
#include "cli/session.h"
#include "data/sqlite_experience_store.h"
#include "dialogue/chat_script.h"
#include "dialogue/conversation.h"
#include "model/text.h"

namespace selfassess::cli {
namespace {

// Plays a loaded script in `session` and prints the transcript. The mission is finished
// (and its report written) whether or not the script plays to the end: what ran is
// recorded. (A script that does not load never gets a session: callers load it first.)
Result<std::string> PlayScript(Session& session, const ChatScript& script,
                               const std::string& speaker, const std::string& report_dir) {
  Conversation conversation(session.manager(), session.assessment(), speaker);
  ScriptPlayer player(conversation, session.manager(), session.virtual_clock(),
                      [&session] { session.Checkpoint(); });
  auto transcript = player.Play(script);
  session.CommitEvents();  // what the transcript shows is on disk first
  if (transcript) {
    for (const std::string& line : *transcript) fmt::print("{}\n", line);
    std::fflush(stdout);
  }
  auto report = session.Finish(report_dir);
  if (!transcript) return std::unexpected(transcript.error());
  return report;
}

// Whether the database at `path` may be replaced by a fresh demo: it must be a
// selfassess database whose missions are all demos. Errors say why not (exit 2).
Result<void> CheckOnlyDemoMissions(const std::string& path) {
  SqliteExperienceStore::Options options;
  options.read_only = true;
  auto store = SqliteExperienceStore::Open(path, options);
  if (!store) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("the demo would replace '{}', which is not a demo database "
                                 "({}): give another --out",
                                 path, store.error().message));
  }
  auto missions = (*store)->Missions();
  if (!missions) return std::unexpected(missions.error());
  std::size_t in_missions = 0;
  for (const MissionRecord& mission : *missions) {
    if (mission.kind != "demo") {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("the demo would replace '{}', which holds a {} mission "
                                   "(mission {}): give another --out",
                                   path, mission.kind, mission.id));
    }
    auto executions = (*store)->ExecutionsOf(mission.id);
    if (!executions) return std::unexpected(executions.error());
    in_missions += executions->size();
  }
  std::size_t all = 0;
  auto counted = (*store)->ForEachExecution([&](const Observation&) { ++all; });
  if (!counted) return std::unexpected(counted.error());
  if (all != in_missions) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("the demo would replace '{}', which holds {} execution(s) "
                                 "recorded outside a demo: give another --out",
                                 path, all - in_missions));
  }
  return Ok();
}

Result<void> Interactive(Session& session, const std::string& speaker,
                         const std::string& report_dir) {
  Conversation conversation(session.manager(), session.assessment(), speaker);
  const bool prompt = isatty(fileno(stdin)) != 0;
  if (prompt) {
    fmt::print("Talking to {} (simulated Nao, real time). Type 'quit' to end.\n",
               session.library().robot_name());
  }
  std::string line;
  while (true) {
    if (prompt) {
      fmt::print("Human: ");
      std::fflush(stdout);
    }
    if (!std::getline(std::cin, line)) break;
    std::string_view text = Trim(line);
    if (text.starts_with("Human:")) text = Trim(text.substr(6));
    if (text.empty() || text.front() == '#') continue;
    if (text == "quit" || text == "exit" || text == "bye") break;
    fmt::print("Robot: {}\n", conversation.Respond(text));
    std::fflush(stdout);
  }
  auto report = session.Finish(report_dir);
  if (!report) return std::unexpected(report.error());
  fmt::print("Mission report: {}\n", *report);
  return Ok();
}

}  // namespace

Result<void> RunChat(const GlobalFlags& global, const ChatFlags& flags) {
  auto context = Context::Parse(flags.context);
  if (!context) return std::unexpected(context.error().WithContext("--context"));
  auto database = ResolveDatabasePath(global.database, DatabaseUse::kWrite);
  if (!database) return std::unexpected(database.error());
  // A script that does not load is bad input: no mission is started for it.
  std::optional<ChatScript> script;
  if (!flags.script.empty()) {
    auto loaded = LoadChatScript(flags.script);
    if (!loaded) return std::unexpected(loaded.error());
    script = std::move(*loaded);
  }
  SessionOptions options;
  options.database_path = *database;
  options.library_path = ResolveLibraryPath(global.library);
  auto limits = ParseLibraryLimits(global.library_limits);
  if (!limits) return std::unexpected(limits.error());
  options.library_limits = *limits;
  options.mission_kind = "chat";
  options.real_time = flags.script.empty();
  options.seed = flags.seed;
  options.context = *context;
  std::string report_dir =
      flags.report_dir.empty() ? ReportDirectoryFor(*database) : flags.report_dir;
  options.report_dir = report_dir;
  if (script) options.script = &*script;
  auto session = Session::Open(options);
  if (!session) return std::unexpected(session.error());
  if (!script) return Interactive(**session, flags.speaker, report_dir);
  auto report = PlayScript(**session, *script, flags.speaker, report_dir);
  if (!report) return std::unexpected(report.error());
  return Ok();
}

Result<void> RunDemo(const GlobalFlags& global, const DemoFlags& flags) {
  namespace fs = std::filesystem;
  std::error_code error;
  fs::create_directories(flags.out, error);
  if (error) {
    return MakeError(ErrorCode::kIo, fmt::format("cannot create the demo directory '{}': {}",
                                                 flags.out, error.message()));
  }
  auto script = LoadChatScript(DefaultDemoScriptPath());
  if (!script) return std::unexpected(script.error());
  std::string database = global.database;
  if (database.empty()) {
    // The demo's own database in its own directory, replaced by a fresh one every run:
    // named demo.db so that it is never a user's experience.db, and removed only when
    // it holds nothing but demo missions.
    database = (fs::path(flags.out) / "demo.db").string();
    if (fs::exists(database)) {
      if (auto replaceable = CheckOnlyDemoMissions(database); !replaceable) {
        return std::unexpected(replaceable.error());
      }
    }
    for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(database + suffix, error);
  } else if (fs::exists(database)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("the demo runs on a fresh database, and '{}' already exists: "
                                 "remove it or give another --db",
                                 database));
  }
  SessionOptions options;
  options.database_path = database;
  options.library_path = ResolveLibraryPath(global.library);
  auto limits = ParseLibraryLimits(global.library_limits);
  if (!limits) return std::unexpected(limits.error());
  options.library_limits = *limits;
  options.mission_kind = "demo";
  options.seed = flags.seed;
  auto session = Session::Open(options);
  if (!session) return std::unexpected(session.error());
  auto report = PlayScript(**session, *script, "Tyler", flags.out);
  if (!report) return std::unexpected(report.error());
  fmt::print("\nMission report: {}\n", *report);
  return Ok();
}

}  // namespace selfassess::cli
