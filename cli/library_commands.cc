// query, record, actions, describe and report: the commands that read the library and
// the experience store without running the robot.
#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/estimate_output.h"
#include "cli/paths.h"
#include "data/sqlite_experience_store.h"
#include "dialogue/description.h"
#include "estimators/duration_estimator.h"
#include "plans/plan_assessor.h"
#include "estimators/success_estimator.h"
#include "model/action_library.h"
#include "model/text.h"
#include "model/value_ranges.h"
#include "notebooks-free-reports/mission_report.h"

namespace selfassess::cli {
namespace {

Result<ActionLibrary> LoadLibrary(const GlobalFlags& global) {
  return LoadLibraryOf(global.library, global.library_limits);
}

// The store `record` writes to, created when missing.
Result<std::unique_ptr<SqliteExperienceStore>> OpenStoreForWriting(const GlobalFlags& global) {
  auto path = ResolveDatabasePath(global.database, DatabaseUse::kWrite);
  if (!path) return std::unexpected(path.error());
  return SqliteExperienceStore::Open(*path);
}

// Whether nothing has been recorded at `path` yet: there is no file (in an existing
// directory or not: a writing command would make it), or an empty one, 0 bytes with no
// write-ahead log beside it. SQLite reads a 0-byte file as an empty database, and a
// writer's first open leaves one for an instant; read-only, it cannot be migrated, and
// it holds nothing to read. A path through a regular file ("file.txt/x.db") is not
// "nothing yet": the store names that error.
bool NothingRecordedYet(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) {
    // Not found is also what a path through a regular file gives (ENOTDIR): only a
    // path whose nearest existing ancestor is a directory is "nothing yet".
    fs::path ancestor = fs::path(path).parent_path();
    while (!ancestor.empty() && !fs::exists(ancestor, error)) ancestor = ancestor.parent_path();
    return ancestor.empty() || fs::is_directory(ancestor, error);
  }
  if (error || !fs::is_regular_file(status)) return false;
  const bool empty = fs::file_size(path, error) == 0 && !error;
  const std::string log = path + "-wal";
  const bool has_log = fs::exists(log, error) && fs::file_size(log, error) > 0;
  return empty && !has_log;
}

// The store of a command that only reads (query, compare, report), opened read-only:
// a database the user may only read can be queried, and nothing is ever written or
// created. nullptr when nothing has been recorded at the path yet (NothingRecordedYet):
// then the priors answer, and no file or directory is made.
Result<std::unique_ptr<SqliteExperienceStore>> OpenStoreForReading(const GlobalFlags& global) {
  auto path = ResolveDatabasePath(global.database, DatabaseUse::kRead);
  if (!path) return std::unexpected(path.error());
  if (NothingRecordedYet(*path)) return std::unique_ptr<SqliteExperienceStore>();
  SqliteExperienceStore::Options options;
  options.read_only = true;
  return SqliteExperienceStore::Open(*path, options);
}

// A script's head with its argument types: raise(?part:bodypart).
std::string ArgsText(const ActionScript& script) {
  std::vector<std::string> args;
  for (const ArgumentSpec& arg : script.args) {
    args.push_back(arg.type.empty() ? "?" + arg.variable : "?" + arg.variable + ":" + arg.type);
  }
  if (args.empty()) return script.name;
  return fmt::format("{}({})", script.name, fmt::join(args, ", "));
}

// The heads of the library's scripts called `name`, with their argument types and
// members: "raise(?part:bodypart) with bodypart one of arms, leftarm, rightarm".
std::string HeadsNamed(const ActionLibrary& library, const std::string& name) {
  std::vector<std::string> heads;
  for (const ActionScript& script : library.scripts()) {
    if (script.name != name) continue;
    std::vector<std::string> members;
    for (const ArgumentSpec& arg : script.args) {
      auto type = library.types().find(arg.type);
      if (type == library.types().end()) continue;
      std::vector<std::string> values;
      for (const Term& member : type->second) values.push_back(member.ToString());
      members.push_back(fmt::format("{} one of {}", arg.type, fmt::join(values, ", ")));
    }
    std::string head = ArgsText(script);
    if (!members.empty()) head += fmt::format(" with {}", fmt::join(members, "; "));
    heads.push_back(std::move(head));
  }
  return fmt::format("{}", fmt::join(heads, ", or "));
}

// The Monte Carlo samples (--samples, at least 1) and seed (--seed) into `options`.
Result<void> SetSampling(int64_t samples, uint64_t seed, AssessorOptions& options) {
  if (samples < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--samples {}: must be at least 1", samples));
  }
  options.monte_carlo.samples = static_cast<std::size_t>(samples);
  options.monte_carlo.seed = seed;
  return Ok();
}

// A term the library knows: a parse error or an unknown action is bad input.
Result<Term> ParseKnownAction(const ActionLibrary& library, const std::string& text) {
  auto term = Term::Parse(text);
  if (!term) return std::unexpected(term.error().WithContext(fmt::format("term '{}'", Excerpt(text))));
  if (!library.Find(*term)) {
    return MakeError(ErrorCode::kNotFound,
                     library.HasActionNamed(term->name())
                         ? fmt::format("unknown action '{}': no script of the library takes "
                                       "these arguments; {} is {}",
                                       text, term->name(), HeadsNamed(library, term->name()))
                         : fmt::format("unknown action '{}': the library has no action '{}' "
                                       "(see selfassess actions)",
                                       text, term->name()));
  }
  return term;
}

// Seconds given to `flag` ("--duration", or "--by deadline=" whose value follows the
// '=' directly): finite and not negative, and above zero when `positive`.
Result<double> ParseSeconds(const std::string& text, std::string_view flag, bool positive) {
  const std::string shown = flag.ends_with('=') ? fmt::format("{}{}", flag, text)
                                                : fmt::format("{} {}", flag, text);
  double value = 0.0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size()) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: '{}' is not a number of seconds", shown, text));
  }
  if (!std::isfinite(value) || value < 0.0 || (positive && value == 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("{}: a duration must be finite and {}", shown,
                                 positive ? "above 0 s" : "not negative"));
  }
  return value;
}

// What an assessment needs: the library's initial beliefs and the model rebuilt from
// the store.
struct AssessmentInputs {
  BeliefStore beliefs;
  PerformanceModel model;
};

Result<AssessmentInputs> LoadAssessmentInputs(const GlobalFlags& global,
                                              const ActionLibrary& library) {
  auto beliefs = library.MakeInitialBeliefs();
  if (!beliefs) return std::unexpected(beliefs.error());
  auto store = OpenStoreForReading(global);
  if (!store) return std::unexpected(store.error());
  if (!*store) return AssessmentInputs{std::move(*beliefs), PerformanceModel()};
  auto model = (*store)->RebuildModel();
  if (!model) return std::unexpected(model.error());
  return AssessmentInputs{std::move(*beliefs), std::move(*model)};
}

}  // namespace

Result<void> RunQuery(const GlobalFlags& global, const QueryFlags& flags) {
  if (auto valid = ValidateLevel(flags.level, fmt::format("--level {}", flags.level)); !valid) {
    return valid;
  }
  if (flags.within_s && (!std::isfinite(*flags.within_s) || *flags.within_s < 0.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--within {}: seconds must be finite and not negative",
                                 *flags.within_s));
  }
  if (flags.threshold && !(*flags.threshold > 0.0 && *flags.threshold < 1.0)) {
    // P(p > 0) = 1 and P(p > 1) = 0 whatever was learned: a threshold says something
    // only strictly inside (0, 1).
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--threshold {}: expected a probability strictly between 0 "
                                 "and 1",
                                 *flags.threshold));
  }
  if (flags.completed < 0) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--completed {}: must not be negative", flags.completed));
  }
  auto context = Context::Parse(flags.context);
  if (!context) return std::unexpected(context.error().WithContext("--context"));
  Hypotheses hypotheses;
  hypotheses.completed = flags.completed;
  for (const std::string& text : flags.assume) {
    auto state = Term::Parse(text);
    if (!state) return std::unexpected(state.error().WithContext(fmt::format("--assume '{}'", text)));
    if (state->name() == "not" && state->arity() == 1) {
      hypotheses.assume_false.push_back(state->args()[0]);
    } else {
      hypotheses.assume_true.push_back(*state);
    }
  }
  auto library = LoadLibrary(global);
  if (!library) return std::unexpected(library.error());
  for (const std::string& text : flags.without) {
    auto step = ParseKnownAction(*library, text);
    if (!step) return std::unexpected(step.error().WithContext("--without"));
    hypotheses.removed.push_back(*step);
  }
  auto term = ParseKnownAction(*library, flags.term);
  if (!term) return std::unexpected(term.error());
  auto inputs = LoadAssessmentInputs(global, *library);
  if (!inputs) return std::unexpected(inputs.error());
  AssessorOptions options;
  options.success.level = flags.level;
  options.success.threshold = flags.threshold;
  options.duration.within_s = flags.within_s;
  options.monte_carlo.deadline_s = flags.within_s;
  if (auto sampling = SetSampling(flags.samples, flags.seed, options); !sampling) {
    return sampling;
  }
  PlanAssessor assessor(*library, inputs->model, &inputs->beliefs, options);
  auto assessment = assessor.Assess(*term, *context, hypotheses);
  if (!assessment) return std::unexpected(assessment.error());
  fmt::print("{}", flags.json ? AssessmentJson(*assessment) + "\n" : AssessmentText(*assessment));
  return Ok();
}

Result<void> RunCompare(const GlobalFlags& global, const CompareFlags& flags) {
  CompareBy by = CompareBy::kSuccess;
  std::optional<double> deadline_s;
  if (flags.by == "success") {
    by = CompareBy::kSuccess;
  } else if (flags.by == "duration") {
    by = CompareBy::kDuration;
  } else if (flags.by.rfind("deadline=", 0) == 0) {
    by = CompareBy::kDeadline;
    auto seconds = ParseSeconds(flags.by.substr(9), "--by deadline=", /*positive=*/false);
    if (!seconds) return std::unexpected(seconds.error());
    deadline_s = *seconds;
  } else {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--by '{}': expected success, duration or deadline=SECONDS",
                                 flags.by));
  }
  auto context = Context::Parse(flags.context);
  if (!context) return std::unexpected(context.error().WithContext("--context"));
  auto library = LoadLibrary(global);
  if (!library) return std::unexpected(library.error());
  auto first = ParseKnownAction(*library, flags.first);
  if (!first) return std::unexpected(first.error());
  auto second = ParseKnownAction(*library, flags.second);
  if (!second) return std::unexpected(second.error());
  auto inputs = LoadAssessmentInputs(global, *library);
  if (!inputs) return std::unexpected(inputs.error());
  AssessorOptions options;
  if (auto sampling = SetSampling(flags.samples, flags.seed, options); !sampling) {
    return sampling;
  }
  PlanAssessor assessor(*library, inputs->model, &inputs->beliefs, options);
  auto comparison = assessor.Compare(*first, *second, by, deadline_s, *context);
  if (!comparison) return std::unexpected(comparison.error());
  fmt::print("{}", flags.json ? ComparisonJson(*comparison) + "\n" : ComparisonText(*comparison));
  return Ok();
}

Result<void> RunRecord(const GlobalFlags& global, const RecordFlags& flags) {
  auto outcome = ParseOutcome(flags.outcome);
  if (!outcome) return std::unexpected(outcome.error().WithContext("--outcome"));
  std::optional<double> duration_s;
  if (flags.duration) {
    auto parsed = ParseSeconds(*flags.duration, "--duration", /*positive=*/true);
    if (!parsed) return std::unexpected(parsed.error());
    if (auto ok = CheckInRange(*parsed, kRecordedDurationRange,
                               fmt::format("--duration {}", *flags.duration));
        !ok) {
      return std::unexpected(ok.error());
    }
    duration_s = *parsed;
  }
  auto context = Context::Parse(flags.context);
  if (!context) return std::unexpected(context.error().WithContext("--context"));
  auto library = LoadLibrary(global);
  if (!library) return std::unexpected(library.error());
  auto term = ParseKnownAction(*library, flags.term);
  if (!term) return std::unexpected(term.error());
  auto signature = Signature::FromTerm(*term);
  if (!signature) return std::unexpected(signature.error());
  auto store = OpenStoreForWriting(global);
  if (!store) return std::unexpected(store.error());
  ExecutionRecord record(Observation{*signature, *context, *outcome, duration_s});
  auto id = (*store)->RecordExecution(record);
  if (!id) return std::unexpected(id.error());
  fmt::print("recorded execution {}: {} {}{}{}\n", *id, signature->key(), ToString(*outcome),
             duration_s ? fmt::format(" in {} s", Number(*duration_s)) : "",
             context->empty() ? "" : fmt::format(" ({})", context->ToString()));
  return Ok();
}

Result<void> RunActions(const GlobalFlags& global) {
  auto library = LoadLibrary(global);
  if (!library) return std::unexpected(library.error());
  fmt::print("Actions of {} ({}):\n", library->robot_name(), ResolveLibraryPath(global.library));
  for (const ActionScript& script : library->scripts()) {
    std::string kind = script.primitive
                           ? "primitive"
                           : fmt::format("{} step{}", script.steps.size(),
                                         script.steps.size() == 1 ? "" : "s");
    std::string prior =
        script.prior ? fmt::format(", prior mean {} strength {}", Number(script.prior->mean),
                                   Number(script.prior->strength))
                     : "";
    fmt::print("  {:<28} \"{}\" ({}{})\n", ArgsText(script), script.say, kind, prior);
  }
  return Ok();
}

Result<void> RunDescribe(const GlobalFlags& global, const std::string& text) {
  auto library = LoadLibrary(global);
  if (!library) return std::unexpected(library.error());
  auto term = ParseKnownAction(*library, text);
  if (!term) return std::unexpected(term.error());
  auto match = library->Find(*term);
  const ActionScript& script = *match->script;
  fmt::print("{}  ({})\n", ArgsText(script), script.location.ToString());
  fmt::print("  say        {}\n", script.say);
  if (!script.pre.empty()) fmt::print("  pre        {}\n", JoinTerms(script.pre));
  if (!script.operating.empty()) fmt::print("  operating  {}\n", JoinTerms(script.operating));
  if (script.primitive) {
    fmt::print("  primitive  runs on the robot's body\n");
  } else {
    fmt::print("  steps\n");
    for (std::size_t i = 0; i < script.steps.size(); ++i) {
      fmt::print("    {}. {}\n", i + 1, script.steps[i].ToString());
    }
  }
  if (!script.post.empty()) fmt::print("  post       {}\n", JoinTerms(script.post));
  if (!script.fail_post.empty()) fmt::print("  fail_post  {}\n", JoinTerms(script.fail_post));
  if (script.prior) {
    auto beta = BetaBernoulli::FromMeanStrength(script.prior->mean, script.prior->strength);
    fmt::print("  prior      mean {}, strength {} = {}\n", Number(script.prior->mean),
               Number(script.prior->strength), beta ? beta->ToString() : "invalid");
  }
  if (script.duration_prior) {
    fmt::print("  duration   log-normal, median {} s, sd of log {}\n",
               Number(script.duration_prior->median_s), Number(script.duration_prior->spread));
  }
  auto words = DescribeHow(*library, *term);
  if (words) fmt::print("  in words   {}\n", *words);
  return Ok();
}

Result<void> RunReport(const GlobalFlags& global, const ReportFlags& flags) {
  if (flags.format != "md" && flags.format != "json") {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--format '{}': expected md or json", flags.format));
  }
  auto store = OpenStoreForReading(global);
  if (!store) return std::unexpected(store.error());
  if (!*store) {
    return MakeError(ErrorCode::kNotFound,
                     fmt::format("no missions recorded: nothing has been recorded in "
                                 "'{}' yet",
                                 *ResolveDatabasePath(global.database, DatabaseUse::kRead)));
  }
  int64_t mission_id = 0;
  if (flags.mission) {
    mission_id = *flags.mission;
  } else {
    auto latest = (*store)->LatestMission();
    if (!latest) return std::unexpected(latest.error());
    mission_id = latest->id;
  }
  if (!flags.out.empty()) {
    auto path = WriteMissionReport(**store, mission_id, flags.out, flags.format);
    if (!path) return std::unexpected(path.error());
    fmt::print("{}\n", *path);
    return Ok();
  }
  auto report = BuildMissionReport(**store, mission_id);
  if (!report) return std::unexpected(report.error());
  fmt::print("{}", flags.format == "md" ? RenderMarkdown(*report) : RenderJson(*report) + "\n");
  return Ok();
}

}  // namespace selfassess::cli
