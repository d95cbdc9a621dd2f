// selfassess: the command-line program. Thin: parses flags with CLI11 and hands them
// to the commands in cli/commands.h. Exit status 0 on success, 2 on bad usage or bad
// input, 1 on other failures; every error is one line on stderr.
#include <cstdio>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/number_flags.h"

namespace {

// The first argument that is neither a global option nor its value: what the user
// meant as the command.
std::optional<std::string> FirstCommandWord(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string_view argument = argv[i];
    if (argument == "--db" || argument == "--library" || argument == "--library-limit") {
      ++i;  // its value
      continue;
    }
    if (argument.starts_with("-")) continue;
    return std::string(argument);
  }
  return std::nullopt;
}

int Fail(const selfassess::Error& error) {
  std::string message = error.message;
  for (char& c : message) {
    if (c == '\n') c = ' ';
  }
  fmt::print(stderr, "selfassess: {}\n", message);
  return selfassess::IsInputError(error.code) ? 2 : 1;
}

using selfassess::Result;
using namespace selfassess::cli;

// One subcommand: its CLI11 app and what runs it (its flags live in the closure).
struct Command {
  CLI::App* app = nullptr;
  std::function<Result<void>()> run;
};

Command AddDemo(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<DemoFlags>();
  CLI::App* demo = app.add_subcommand(
      "demo", "The paper's demonstration on a fresh database, then the mission report");
  demo->add_option("--out", flags->out, "Directory for the demo's fresh database and its report")
      ->capture_default_str();
  demo->add_option("--seed", flags->seed, "Seed of the simulated Nao")->capture_default_str()
      ->check(WholeNumber());
  return {demo, [flags, &global] { return RunDemo(global, *flags); }};
}

Command AddChat(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<ChatFlags>();
  CLI::App* chat = app.add_subcommand(
      "chat", "Talk to the simulated Nao: interactively (real time), or play a script");
  chat->add_option("--speaker", flags->speaker, "Your name")->capture_default_str();
  chat->add_option("--script", flags->script,
                   "A chat script (Human: lines, @after STEP, @wait SECONDS|done): plays it on "
                   "a virtual clock and prints the transcript");
  chat->add_option("--seed", flags->seed, "Seed of the simulated Nao")->capture_default_str()
      ->check(WholeNumber());
  chat->add_option("--context", flags->context,
                   "The situation, e.g. --context floor=carpet --context battery=0.4");
  chat->add_option("--report-dir", flags->report_dir,
                   "Where the mission report goes (default: NAME-reports/ next to the database NAME.db)");
  return {chat, [flags, &global] { return RunChat(global, *flags); }};
}

Command AddSimulate(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* simulate = app.add_subcommand(
      "simulate", "Run simulated missions of the Nao and record everything (known truth)");
  simulate->add_option("--missions", flags->missions, "How many missions")
      ->capture_default_str()
      ->check(SignedWholeNumber());
  simulate->add_option("--seed", flags->seed, "Seed of the first mission (then +1 each)")
      ->capture_default_str()
      ->check(WholeNumber());
  simulate->add_option("--goal", flags->goal, "The goal of every mission")
      ->capture_default_str();
  simulate->add_option("--context", flags->context,
                       "A fixed context feature k=v (repeatable): floor, clutter, light, battery");
  simulate->add_option("--vary", flags->vary,
                       "A feature drawn anew for each mission (floor, clutter, light, battery)");
  return {simulate, [flags, &global] { return RunSimulate(global, *flags); }};
}

Command AddQuery(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<QueryFlags>();
  CLI::App* query =
      app.add_subcommand("query", "Success and duration distributions of an action");
  query->add_option("TERM", flags->term, "The action, e.g. dance or 'raise(arms)'")->required();
  query->add_option("--context", flags->context, "A context feature k=v (repeatable)");
  query->add_option("--level", flags->level, "Credible level of the intervals")
      ->capture_default_str()
      ->check(DecimalNumber());
  query->add_option("--threshold", flags->threshold, "Also report P(p > threshold)")
      ->check(DecimalNumber());
  query->add_option("--within", flags->within_s, "Also report P(done within this many seconds)")
      ->check(DecimalNumber());
  query->add_option("--assume", flags->assume,
                    "What-if: a state assumed to hold, or not(STATE) assumed not to (repeatable)");
  query->add_option("--completed", flags->completed,
                    "What-if: the first N top-level steps are already done")
      ->check(SignedWholeNumber());
  query->add_option("--without", flags->without,
                    "What-if: leave this step out wherever it occurs (repeatable)");
  query->add_option("--samples", flags->samples, "Monte Carlo samples for plans")
      ->capture_default_str()
      ->check(SignedWholeNumber());
  query->add_option("--seed", flags->seed, "Monte Carlo seed")->capture_default_str()
      ->check(WholeNumber());
  query->add_flag("--json", flags->json, "Print one JSON object");
  return {query, [flags, &global] { return RunQuery(global, *flags); }};
}

Command AddCompare(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<CompareFlags>();
  CLI::App* compare = app.add_subcommand(
      "compare", "Which of two actions or plans is better: by success, duration or deadline");
  compare->add_option("FIRST", flags->first, "An action or plan")->required();
  compare->add_option("SECOND", flags->second, "Another action or plan")->required();
  compare->add_option("--by", flags->by,
                      "success (P(success)), duration (median seconds) or deadline=SECONDS "
                      "(P(success within it))")
      ->capture_default_str();
  compare->add_option("--context", flags->context, "A context feature k=v (repeatable)");
  compare->add_option("--samples", flags->samples, "Monte Carlo samples for plans")
      ->capture_default_str()
      ->check(SignedWholeNumber());
  compare->add_option("--seed", flags->seed, "Monte Carlo seed")->capture_default_str()
      ->check(WholeNumber());
  compare->add_flag("--json", flags->json, "Print one JSON object");
  return {compare, [flags, &global] { return RunCompare(global, *flags); }};
}

Command AddRecord(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<RecordFlags>();
  CLI::App* record = app.add_subcommand(
      "record", "Record one execution outcome (for robots outside this program)");
  record->add_option("TERM", flags->term, "The action that ran, e.g. 'grasp(cup)'")->required();
  record->add_option("--outcome", flags->outcome, "success|failure|timeout|canceled")
      ->required();
  record->add_option("--duration", flags->duration, "How long it took, in seconds");
  record->add_option("--context", flags->context, "A context feature k=v (repeatable)");
  return {record, [flags, &global] { return RunRecord(global, *flags); }};
}

Command AddActions(CLI::App& app, const GlobalFlags& global) {
  return {app.add_subcommand("actions", "List the actions of the library"),
          [&global] { return RunActions(global); }};
}

Command AddDescribe(CLI::App& app, const GlobalFlags& global) {
  auto term = std::make_shared<std::string>();
  CLI::App* describe = app.add_subcommand("describe", "Show one action script in full");
  describe->add_option("TERM", *term, "The action, e.g. dance")->required();
  return {describe, [term, &global] { return RunDescribe(global, *term); }};
}

Command AddReport(CLI::App& app, const GlobalFlags& global) {
  auto flags = std::make_shared<ReportFlags>();
  CLI::App* report = app.add_subcommand("report", "A mission report from the experience store");
  report->add_option("--mission", flags->mission, "Mission id (default: the latest)")
      ->check(SignedWholeNumber());
  report->add_option("--format", flags->format, "md or json")->capture_default_str();
  report->add_option("--out", flags->out,
                     "Write mission-N.<format> into this directory instead of printing it");
  return {report, [flags, &global] { return RunReport(global, *flags); }};
}

// Parses the command line; on a parse error prints it (naming a misspelt command)
// and returns the exit status; nullopt when the command should run.
std::optional<int> Parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);  // --help
    std::string message = error.what();
    if (app.get_subcommands().empty()) {
      // CLI11 says "A subcommand is required" for a misspelt one: name it instead.
      if (auto word = FirstCommandWord(argc, argv)) {
        std::vector<std::string> names;
        for (const CLI::App* command : app.get_subcommands({})) names.push_back(command->get_name());
        message = fmt::format("unknown command '{}': expected one of {}", *word,
                              fmt::join(names, ", "));
      }
    }
    fmt::print(stderr, "selfassess: {} (see selfassess --help)\n", message);
    return 2;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "selfassess: a robot's self-assessment before, during and after a mission.\n"
      "Bayesian success distributions per action and context, from the experience\n"
      "store (SQLite), with the simulated Nao of the paper's demonstration."};
  app.require_subcommand(1);
  app.fallthrough();
  GlobalFlags global;
  app.add_option("--db", global.database,
                 "Experience database (default: $SELFASSESS_DB, else "
                 "$XDG_DATA_HOME/selfassess/experience.db)");
  app.add_option("--library", global.library,
                 "Action library YAML (default: $SELFASSESS_LIBRARY, else the installed "
                 "PREFIX/share/selfassess/nao/library/nao.yaml, else nao/library/nao.yaml "
                 "of the source tree)");
  app.add_option("--library-limit", global.library_limits,
                 "Raise or lower a bound of the library loader, KEY=N (repeatable): "
                 "file_bytes (16777216), steps (100000), name_bytes (256), "
                 "text_bytes (4096)");
  // In the order --help lists them.
  const std::vector<Command> commands = {
      AddDemo(app, global),   AddChat(app, global),    AddSimulate(app, global),
      AddQuery(app, global),  AddCompare(app, global), AddRecord(app, global),
      AddActions(app, global), AddDescribe(app, global), AddReport(app, global)};

  if (auto status = Parse(app, argc, argv)) return *status;
  for (const char* flag : {"--db", "--library"}) {
    if (app.get_option(flag)->count() > 0 &&
        (std::string(flag) == "--db" ? global.database : global.library).empty()) {
      fmt::print(stderr, "selfassess: {} '': the path is empty\n", flag);
      return 2;
    }
  }
  for (const Command& command : commands) {
    if (!*command.app) continue;
    if (auto result = command.run(); !result) return Fail(result.error());
    return 0;
  }
  return 0;
}
