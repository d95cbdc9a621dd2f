// The subcommands of the `selfassess` program. Each takes its parsed flags and returns
// an error for the caller to print as one line (exit 2 for bad input, 1 otherwise).
#ifndef SELFASSESS_CLI_COMMANDS_H_
#define SELFASSESS_CLI_COMMANDS_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/error.h"

namespace selfassess::cli {

// Flags every command accepts.
struct GlobalFlags {
  std::string database;  // --db
  std::string library;   // --library
  std::vector<std::string> library_limits;  // --library-limit KEY=N (repeatable)
};

struct QueryFlags {
  std::string term;
  std::vector<std::string> context;
  double level = 0.9;
  std::optional<double> threshold;
  std::optional<double> within_s;  // also report P(done within this many seconds)
  // What-if hypotheses: states assumed (not(P) for false), steps assumed done, steps
  // left out.
  std::vector<std::string> assume;
  int completed = 0;
  std::vector<std::string> without;
  int64_t samples = 100000;  // Monte Carlo samples for plans (signed: -5 is reported as -5)
  uint64_t seed = 1;
  bool json = false;
};
[[nodiscard]] Result<void> RunQuery(const GlobalFlags& global, const QueryFlags& flags);

struct RecordFlags {
  std::string term;
  std::string outcome;
  std::optional<std::string> duration;  // parsed here, so "nan" or "1x" get a clear error
  std::vector<std::string> context;
};
[[nodiscard]] Result<void> RunRecord(const GlobalFlags& global, const RecordFlags& flags);

struct CompareFlags {
  std::string first;
  std::string second;
  std::string by = "success";  // success | duration | deadline=SECONDS
  std::vector<std::string> context;
  int64_t samples = 100000;
  uint64_t seed = 1;
  bool json = false;
};
[[nodiscard]] Result<void> RunCompare(const GlobalFlags& global, const CompareFlags& flags);

[[nodiscard]] Result<void> RunActions(const GlobalFlags& global);
[[nodiscard]] Result<void> RunDescribe(const GlobalFlags& global, const std::string& term);

struct ReportFlags {
  std::optional<int64_t> mission;  // default: the latest
  std::string format = "md";
  std::string out;  // a directory; empty: print to stdout
};
[[nodiscard]] Result<void> RunReport(const GlobalFlags& global, const ReportFlags& flags);

struct ChatFlags {
  std::string speaker = "Tyler";
  std::string script;               // empty: interactive, real time
  uint64_t seed = 1;
  std::vector<std::string> context;
  std::string report_dir;           // empty: <db dir>/reports
};
[[nodiscard]] Result<void> RunChat(const GlobalFlags& global, const ChatFlags& flags);

struct SimulateFlags {
  int missions = 10;
  uint64_t seed = 1;
  std::string goal = "dance";
  std::vector<std::string> context;  // fixed features
  std::vector<std::string> vary;     // features drawn anew each mission
};
[[nodiscard]] Result<void> RunSimulate(const GlobalFlags& global, const SimulateFlags& flags);

struct DemoFlags {
  std::string out = "selfassess-demo";  // the demo's database and report go here
  uint64_t seed = 1;
};
[[nodiscard]] Result<void> RunDemo(const GlobalFlags& global, const DemoFlags& flags);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_COMMANDS_H_
