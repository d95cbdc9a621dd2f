// chat and demo: the commands that run the simulated Nao through the goal manager and
// talk about it.
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <system_error>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/paths.h"
#include "cli/session.h"
#include "dialogue/chat_script.h"
#include "dialogue/responder.h"

namespace selfassess::cli {
namespace {

std::string_view Trim(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) {
    text.remove_prefix(1);
  }
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) {
    text.remove_suffix(1);
  }
  return text;
}

// Plays `script_path` in `session` and prints the transcript. The mission is finished
// (and its report written) whether or not the script plays to the end.
Result<std::string> PlayScript(Session& session, const std::string& script_path,
                               const std::string& speaker, const std::string& report_dir) {
  auto script = LoadChatScript(script_path);
  if (!script) {
    (void)session.Finish(report_dir);
    return std::unexpected(script.error());
  }
  Conversation conversation(session.manager(), speaker);
  ScriptPlayer player(conversation, session.manager(), session.virtual_clock());
  auto transcript = player.Play(*script);
  if (transcript) {
    for (const std::string& line : *transcript) fmt::print("{}\n", line);
    std::fflush(stdout);
  }
  auto report = session.Finish(report_dir);
  if (!transcript) return std::unexpected(transcript.error());
  return report;
}

Result<void> Interactive(Session& session, const std::string& speaker,
                         const std::string& report_dir) {
  Conversation conversation(session.manager(), speaker);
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
  auto database = ResolveDatabasePath(global.database);
  if (!database) return std::unexpected(database.error());
  SessionOptions options;
  options.database_path = *database;
  options.library_path = ResolveLibraryPath(global.library);
  options.mission_kind = "chat";
  options.real_time = flags.script.empty();
  options.seed = flags.seed;
  options.context = *context;
  auto session = Session::Open(options);
  if (!session) return std::unexpected(session.error());
  std::string report_dir =
      flags.report_dir.empty() ? ReportDirectoryFor(*database) : flags.report_dir;
  if (flags.script.empty()) return Interactive(**session, flags.speaker, report_dir);
  auto report = PlayScript(**session, flags.script, flags.speaker, report_dir);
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
  std::string database = global.database;
  if (database.empty()) {
    // The demo's own database in its own directory: replaced by a fresh one every run.
    database = (fs::path(flags.out) / "experience.db").string();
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
  options.mission_kind = "demo";
  options.seed = flags.seed;
  auto session = Session::Open(options);
  if (!session) return std::unexpected(session.error());
  auto report = PlayScript(**session, DefaultDemoScriptPath(), "Tyler", flags.out);
  if (!report) return std::unexpected(report.error());
  fmt::print("\nMission report: {}\n", *report);
  return Ok();
}

}  // namespace selfassess::cli
