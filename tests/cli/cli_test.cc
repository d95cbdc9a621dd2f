// End-to-end tests through the built `selfassess` program: the demonstration
// transcript, persistence across processes, and bad input of every kind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/demo_transcript.h"
#include "tests/support/run_command.h"

namespace selfassess {
namespace {

using testing::HasSubstr;
using testing::Not;
using testing_support::CommandResult;
using testing_support::ReadFile;
using testing_support::RunCommand;
using testing_support::ShellQuote;
using testing_support::TempDir;
using testing_support::WriteFile;

const std::string kBinary = SELFASSESS_CLI_BINARY;
const std::string kSource = SELFASSESS_SOURCE_DIR;

const std::vector<std::string>& kDemoTranscript = testing_support::DemoTranscript();

class CliTest : public testing::Test {
 protected:
  CommandResult Run(const std::string& arguments) {
    return RunCommand(ShellQuote(kBinary) + " --db " + ShellQuote(db_) + " " + arguments);
  }
  // One clear line on stderr.
  static void ExpectOneLineError(const CommandResult& result) {
    ASSERT_FALSE(result.err.empty());
    EXPECT_EQ(result.err.find('\n'), result.err.size() - 1) << result.err;
    EXPECT_THAT(result.err, testing::StartsWith("selfassess: "));
  }
  // Rows of a table; 0 when the database was never created (reading commands create
  // nothing).
  int CountRows(const std::string& table) {
    if (!std::filesystem::exists(db_)) return 0;
    CommandResult count =
        RunCommand("sqlite3 " + ShellQuote(db_) + " 'select count(*) from " + table + "'");
    EXPECT_EQ(count.exit_code, 0) << count.err;
    return std::atoi(count.out.c_str());
  }
  int MissionCount() { return CountRows("missions"); }
  int ExecutionCount() { return CountRows("executions"); }

  TempDir dir_;
  std::string db_ = dir_ / "experience.db";
};

TEST_F(CliTest, ChatScriptReproducesTheDemonstrationLineForLine) {
  CommandResult chat = Run("chat --script " + ShellQuote(kSource + "/nao/demo.script"));
  ASSERT_EQ(chat.exit_code, 0) << chat.err;
  EXPECT_EQ(chat.OutLines(), kDemoTranscript);
  EXPECT_EQ(chat.err, "");
}

TEST_F(CliTest, ASecondProcessSeesWhatTheFirstRecorded) {
  ASSERT_EQ(Run("chat --script " + ShellQuote(kSource + "/nao/demo.script")).exit_code, 0);
  CommandResult query = Run("query dance --json");
  ASSERT_EQ(query.exit_code, 0) << query.err;
  auto json = nlohmann::json::parse(query.out);
  EXPECT_NEAR(json["mean"].get<double>(), 0.916667, 1e-6);
  EXPECT_DOUBLE_EQ(json["alpha"].get<double>(), 5.5);
  EXPECT_DOUBLE_EQ(json["beta"].get<double>(), 0.5);
  EXPECT_EQ(json["source"], "signature");
  EXPECT_EQ(json["n"].get<double>(), 1.0);
  for (const char* field : {"action", "context", "mean", "sd", "level", "lower", "upper",
                            "alpha", "beta", "source", "n"}) {
    EXPECT_TRUE(json.contains(field)) << field;
  }
}

TEST_F(CliTest, DemoPrintsTheTranscriptAndTheReportPath) {
  std::string out = dir_ / "demo";
  CommandResult demo = RunCommand(ShellQuote(kBinary) + " demo --out " + ShellQuote(out));
  ASSERT_EQ(demo.exit_code, 0) << demo.err;
  std::vector<std::string> lines = demo.OutLines();
  ASSERT_EQ(lines.size(), kDemoTranscript.size() + 2);
  EXPECT_EQ(std::vector<std::string>(lines.begin(), lines.begin() + kDemoTranscript.size()),
            kDemoTranscript);
  std::string report = out + "/mission-1.md";
  EXPECT_EQ(lines.back(), "Mission report: " + report);
  std::string markdown = ReadFile(report);
  EXPECT_THAT(markdown, HasSubstr("# Mission 1: demo"));
  EXPECT_THAT(markdown, HasSubstr("0.91667"));
  // A second demo starts again from a fresh database: the same transcript.
  CommandResult again = RunCommand(ShellQuote(kBinary) + " demo --out " + ShellQuote(out));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.OutLines(), lines);
}

TEST_F(CliTest, DemoRefusesAnExistingDatabase) {
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);
  CommandResult demo = Run("demo --out " + ShellQuote(dir_ / "demo"));
  EXPECT_EQ(demo.exit_code, 2);
  ExpectOneLineError(demo);
  EXPECT_THAT(demo.err, HasSubstr("fresh database"));
}

// The demo's own database is DIR/demo.db: a user's experience.db in DIR is never
// touched, and a demo.db holding anything but demo missions is not replaced.
TEST_F(CliTest, DemoNeverReplacesAUsersDatabase) {
  std::string out = dir_ / "shared";
  std::filesystem::create_directories(out);
  std::string users = out + "/experience.db";
  CommandResult record = RunCommand(ShellQuote(kBinary) + " --db " + ShellQuote(users) +
                                    " record dance --outcome success");
  ASSERT_EQ(record.exit_code, 0) << record.err;
  ASSERT_EQ(RunCommand(ShellQuote(kBinary) + " demo --out " + ShellQuote(out)).exit_code, 0);
  CommandResult kept = RunCommand("sqlite3 " + ShellQuote(users) +
                                  " 'select count(*) from executions'");
  EXPECT_EQ(kept.out, "1\n") << "the user's database keeps its execution";
  // Rerunning replaces the demo's own database; one with a foreign execution is refused.
  ASSERT_EQ(RunCommand(ShellQuote(kBinary) + " demo --out " + ShellQuote(out)).exit_code, 0);
  ASSERT_EQ(RunCommand(ShellQuote(kBinary) + " --db " + ShellQuote(out + "/demo.db") +
                       " record dance --outcome failure")
                .exit_code,
            0);
  CommandResult refused = RunCommand(ShellQuote(kBinary) + " demo --out " + ShellQuote(out));
  EXPECT_EQ(refused.exit_code, 2);
  ExpectOneLineError(refused);
  EXPECT_THAT(refused.err, HasSubstr("recorded outside a demo"));
}

// Reading commands open the database read-only: a missing one is answered from the
// priors and not created.
TEST_F(CliTest, ReadingCommandsCreateNothing) {
  for (const char* arguments : {"query dance", "compare dance 'look(left)' --samples 2000"}) {
    CommandResult result = Run(arguments);
    EXPECT_EQ(result.exit_code, 0) << arguments << ": " << result.err;
  }
  EXPECT_THAT(Run("query dance").out, HasSubstr("mean 0.9,"));
  CommandResult report = Run("report");
  EXPECT_EQ(report.exit_code, 2);
  ExpectOneLineError(report);
  EXPECT_FALSE(std::filesystem::exists(db_)) << "nothing was created";
}

// A database whose version says selfassess but that lacks its tables (never made, or
// executions dropped) used to crash every command (exit 139, nothing printed): each
// command now fails with one line naming the database and the missing table, exit 1.
TEST_F(CliTest, ADamagedDatabaseIsOneClearErrorNotACrash) {
  ASSERT_EQ(RunCommand("sqlite3 " + ShellQuote(db_) + " 'PRAGMA user_version = 1'").exit_code,
            0);
  const std::string dropped = dir_ / "dropped.db";
  ASSERT_EQ(RunCommand(ShellQuote(kBinary) + " --db " + ShellQuote(dropped) +
                       " record dance --outcome success")
                .exit_code,
            0);
  ASSERT_EQ(RunCommand("sqlite3 " + ShellQuote(dropped) + " 'DROP TABLE executions'").exit_code,
            0);
  const std::vector<std::pair<std::string, std::string>> databases = {
      {db_, "table contexts is missing"}, {dropped, "table executions is missing"}};
  for (const auto& [database, missing] : databases) {
    for (const char* arguments :
         {"query dance", "compare dance 'look(left)'", "report", "record dance --outcome success",
          "simulate --missions 1", "chat --script /dev/null"}) {
      CommandResult result = RunCommand(ShellQuote(kBinary) + " --db " + ShellQuote(database) +
                                        " " + arguments);
      EXPECT_EQ(result.exit_code, 1) << arguments << ": " << result.err;
      ExpectOneLineError(result);
      EXPECT_THAT(result.err, HasSubstr("database '" + database + "': " + missing +
                                        "; not a selfassess database or damaged"))
          << arguments;
    }
  }
}

// A disk that fills during `simulate` (here: a file-size limit, which fails SQLite's
// writes as a full disk does) used to report only "end mission failed". The error now
// says which mission lost what and what became of it, and the next write closes the
// mission as interrupted.
TEST_F(CliTest, AFullDiskDuringSimulateSaysWhatWasNotRecorded) {
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);  // the schema, checkpointed
  // SIGXFSZ ignored, so that a write past the limit fails (EFBIG) instead of killing.
  CommandResult simulate = RunCommand("trap '' XFSZ; ulimit -f 160; exec " +
                                      ShellQuote(kBinary) + " --db " + ShellQuote(db_) +
                                      " simulate --missions 50 --seed 3");
  EXPECT_EQ(simulate.exit_code, 1) << simulate.out << simulate.err;
  ExpectOneLineError(simulate);
  EXPECT_THAT(simulate.err, testing::MatchesRegex(
                                "selfassess: mission [0-9]+: .*executions.* not recorded: "
                                "database '.*failed.*; (the mission is marked "
                                "interrupted|it could not be closed either, and the next "
                                "write to the database will mark it interrupted)\n"));
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);  // the next write
  CommandResult open = RunCommand(
      "sqlite3 " + ShellQuote(db_) + " " +
      ShellQuote("select count(*) from missions where ended_at is null; "
                 "select count(*) from missions where end_status = 'interrupted'"));
  EXPECT_EQ(open.out, "0\n1\n") << "no mission left open; the one that lost events "
                                   "is interrupted";
}

// A chat script commits its events in batches (one fsync for many events, issue 12's
// 1,000 "Please dance." lines): a batch that a full disk refuses is counted as lost
// in the error, with every event of it, and the mission is marked interrupted; what
// earlier batches committed stays.
TEST_F(CliTest, AFullDiskDuringAChatScriptSaysWhatWasNotRecorded) {
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);  // the schema, checkpointed
  std::string script = dir_ / "dances.script";
  std::string text;
  for (int i = 0; i < 1000; ++i) text += "Human: Please dance.\n";
  WriteFile(script, text);
  CommandResult chat = RunCommand("trap '' XFSZ; ulimit -f 160; exec " + ShellQuote(kBinary) +
                                  " --db " + ShellQuote(db_) + " chat --script " +
                                  ShellQuote(script));
  EXPECT_EQ(chat.exit_code, 1) << chat.err;
  ExpectOneLineError(chat);
  EXPECT_THAT(chat.err, testing::MatchesRegex(
                            "selfassess: mission [0-9]+: [0-9]+ events .* not recorded: "
                            "database '.*': commit a batch failed: .*; none of the "
                            "batch's [0-9]+ write\\(s\\) is kept; (the mission is "
                            "marked interrupted|it could not be closed either, and the "
                            "next write to the database will mark it interrupted)\n"));
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);  // the next write
  CommandResult counts = RunCommand(
      "sqlite3 " + ShellQuote(db_) + " " +
      ShellQuote("select count(*) < 1000 from goals; "
                 "select end_status from missions where kind = 'chat'"));
  // (How many goals the batches before the full disk kept depends on the speed of the
  // machine; that they are kept is WriteBatch's test.)
  EXPECT_EQ(counts.out, "1\ninterrupted\n");
}

// Bad input that used to leave traces: a goal with an unbound argument, a chat script
// that does not load. Nothing is recorded for them.
TEST_F(CliTest, RejectedMissionsLeaveNoMission) {
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);
  CommandResult simulate = Run("simulate --missions 2 --goal 'raise(?x)'");
  EXPECT_EQ(simulate.exit_code, 2);
  ExpectOneLineError(simulate);
  std::string script = dir_ / "bad.script";
  WriteFile(script, "Human: Please dance.\n@wait abc\n");
  CommandResult chat = Run("chat --script " + ShellQuote(script));
  EXPECT_EQ(chat.exit_code, 2);
  ExpectOneLineError(chat);
  EXPECT_EQ(MissionCount(), 0);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "experience-reports"));
}

// Issue 12: a chat script that could only fail, a script that is a directory and a
// report directory that cannot be made are refused before the mission is written (they
// used to leave a mission and 8 executions, an empty mission, or a mission without its
// report); @after with no goal running is bad input, exit 2 (it was 1).
TEST_F(CliTest, AChatThatCannotRunWritesNothing) {
  std::string fly = dir_ / "fly.script";
  WriteFile(fly, "Human: Please dance.\n@after fly(moon)\n");
  CommandResult unknown_step = Run("chat --script " + ShellQuote(fly));
  EXPECT_EQ(unknown_step.exit_code, 2);
  ExpectOneLineError(unknown_step);
  EXPECT_THAT(unknown_step.err,
              HasSubstr("fly.script:2: @after fly(moon): no action of the library is fly(moon)"));

  CommandResult directory = Run("chat --script " + ShellQuote(dir_.path().string()));
  EXPECT_EQ(directory.exit_code, 2);
  EXPECT_THAT(directory.err, HasSubstr("is a directory, not a chat script"));

  std::string one = dir_ / "one.script";
  WriteFile(one, "Human: Please dance.\n@wait done\n");
  std::string file = dir_ / "a-file";
  WriteFile(file, "not a directory");
  CommandResult report_dir = Run("chat --script " + ShellQuote(one) + " --report-dir " +
                                 ShellQuote(file + "/reports"));
  EXPECT_EQ(report_dir.exit_code, 1);
  ExpectOneLineError(report_dir);
  EXPECT_THAT(report_dir.err, HasSubstr("cannot create report directory"));
  EXPECT_EQ(MissionCount(), 0);
  EXPECT_EQ(ExecutionCount(), 0);

  std::string no_goal = dir_ / "no-goal.script";
  WriteFile(no_goal, "@after raise(arms)\n");
  CommandResult after = Run("chat --script " + ShellQuote(no_goal));
  EXPECT_EQ(after.exit_code, 2);
  EXPECT_THAT(after.err, HasSubstr("no goal is running"));
}

// Issue 12: CLI11 alone stored --seed -1 as 2^64 - 1 and '' as 0, ran --missions 0x10 as
// 16, ignored --threshold '' and read --level '' as 0. Only plain decimals pass now.
TEST_F(CliTest, NumbersOnTheCommandLineArePlainDecimals) {
  for (const char* arguments :
       {"simulate --missions 1 --seed -1", "simulate --missions 1 --seed 1e23",
        "simulate --missions 1 --seed ''", "simulate --missions 0x10",
        "simulate --missions ''", "query dance --threshold ''", "query dance --level ''",
        "query dance --level 0x1p-1", "query dance --within ''", "query dance --samples 1e3",
        "report --mission 0x1"}) {
    CommandResult result = Run(arguments);
    EXPECT_EQ(result.exit_code, 2) << arguments;
    ExpectOneLineError(result);
    EXPECT_THAT(result.err, HasSubstr("expected a")) << arguments;
  }
  EXPECT_EQ(MissionCount(), 0);
  CommandResult fine = Run("simulate --missions 1 --seed 18446744073709551615");
  EXPECT_EQ(fine.exit_code, 0) << fine.err;
}

// Issue 12: a recorded duration of 1e308 s was accepted and made every later median
// NaN.
TEST_F(CliTest, ARecordedDurationOutsideItsRangeIsRefused) {
  CommandResult huge = Run("record dance --outcome success --duration 1e308");
  EXPECT_EQ(huge.exit_code, 2);
  ExpectOneLineError(huge);
  EXPECT_THAT(huge.err, HasSubstr("--duration 1e308: outside the range from 1e-06 s to "
                                  "10000000 s"));
  EXPECT_EQ(ExecutionCount(), 0);
  ASSERT_EQ(Run("record dance --outcome success --duration 1e7").exit_code, 0);
  CommandResult query = Run("query dance --json");
  ASSERT_EQ(query.exit_code, 0) << query.err;
  EXPECT_THAT(query.out, Not(HasSubstr("null")));
  // A row written before the check (or by another program) counts its outcome but
  // not its duration, and stays in the store.
  ASSERT_EQ(RunCommand("sqlite3 " + ShellQuote(db_) +
                       " 'UPDATE executions SET duration_s = 1e308'")
                .exit_code,
            0);
  CommandResult poisoned = Run("query dance --json");
  ASSERT_EQ(poisoned.exit_code, 0) << poisoned.err;
  EXPECT_THAT(poisoned.out, Not(HasSubstr("null")));
  EXPECT_THAT(poisoned.out, HasSubstr("\"n\": 1.0"));
  EXPECT_EQ(ExecutionCount(), 1);
}

// Issue 12: a bad term echoed the whole 128 KB input twice in a 240 KB line, and cut a
// UTF-8 character in half.
TEST_F(CliTest, ABadTermIsEchoedShortAndWhole) {
  std::string long_term(100000, '(');
  CommandResult parens = Run("query " + ShellQuote(long_term));
  EXPECT_EQ(parens.exit_code, 2);
  ExpectOneLineError(parens);
  EXPECT_LT(parens.err.size(), 400u);
  EXPECT_THAT(parens.err, HasSubstr("... (100000 bytes)"));
  std::string accents;
  for (int i = 0; i < 300; ++i) accents += "\xc3\xa9";  // é
  CommandResult utf8 = Run("query " + ShellQuote(accents));
  EXPECT_EQ(utf8.exit_code, 2);
  EXPECT_THAT(utf8.err, HasSubstr("unexpected '\xc3\xa9'"));
}

// Issue 12: a chain of 20000 scripts took > 120 s and left a mission open; a YAML alias
// bomb of 10^9 steps ran 80 s to bad_alloc; a 50 MB robot name took 9 s. Each is now
// refused at load, naming its limit, in well under a second.
TEST_F(CliTest, AHostileLibraryIsRefusedQuicklyNamingItsLimit) {
  std::string chain = "robot: {name: R}\nactions:\n";
  for (int i = 0; i < 20000; ++i) {
    chain += "  - {name: a" + std::to_string(i) + ", steps: [a" + std::to_string(i + 1) +
             "]}\n";
  }
  chain += "  - {name: a20000, primitive: true}\n";
  std::string bomb = "robot: {name: R}\nactions:\n  - {name: p, primitive: true}\n"
                     "  - name: b0\n    steps: &a0 [p, p, p, p, p, p, p, p, p, p]\n";
  for (int i = 1; i < 9; ++i) {
    bomb += "  - name: b" + std::to_string(i) + "\n    steps: &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) {
      bomb += std::string(k ? ", " : "") + "{repeat: *a" + std::to_string(i - 1) + ", times: 1}";
    }
    bomb += "]\n";
  }
  struct Case {
    std::string name;
    std::string yaml;
    std::string expected;
  };
  for (const Case& c : std::vector<Case>{
           {"chain.yaml", chain,
            "'a0/0' runs scripts 20000 deep (a0/0 -> a1/0 -> a2/0 -> a3/0 -> a4/0 -> ... -> "
            "a20000/0), deeper than 32"},
           {"bomb.yaml", bomb,
            "the library has more than 100000 steps (limit steps = 100000; --library-limit "
            "steps=N)"},
           {"name.yaml",
            "robot: {name: " + std::string(300, 'x') + "}\nactions:\n  - {name: p, primitive: true}\n",
            "robot.name: a robot name of 300 bytes is longer than 256 bytes (limit "
            "name_bytes = 256; --library-limit name_bytes=N)"},
           {"big.yaml", "robot: {name: R}\n#" + std::string(17 << 20, 'x') + "\n",
            "the library has 17825811 bytes, more than 16777216 (limit file_bytes"}}) {
    std::string path = dir_ / c.name;
    WriteFile(path, c.yaml);
    for (const char* command : {"query a0", "simulate --missions 1 --goal a0"}) {
      CommandResult result = Run("--library " + ShellQuote(path) + " " + command);
      EXPECT_EQ(result.exit_code, 2) << c.name << ": " << command;
      ExpectOneLineError(result);
      EXPECT_THAT(result.err, HasSubstr(c.expected)) << c.name;
    }
  }
  EXPECT_EQ(MissionCount(), 0);
  // The limit is the user's to raise.
  std::string name_yaml = dir_ / "name.yaml";
  CommandResult raised =
      Run("--library " + ShellQuote(name_yaml) + " --library-limit name_bytes=300 query p");
  EXPECT_EQ(raised.exit_code, 0) << raised.err;
  CommandResult bad_limit = Run("--library-limit steps=0x10 query dance");
  EXPECT_EQ(bad_limit.exit_code, 2);
  EXPECT_THAT(bad_limit.err, HasSubstr("--library-limit 'steps=0x10'"));
}

TEST_F(CliTest, UsageMistakesAreNamed) {
  CommandResult bogus = Run("bogus");
  EXPECT_EQ(bogus.exit_code, 2);
  ExpectOneLineError(bogus);
  EXPECT_THAT(bogus.err, HasSubstr("unknown command 'bogus'"));
  CommandResult empty = RunCommand(ShellQuote(kBinary) + " --db '' query dance");
  EXPECT_EQ(empty.exit_code, 2);
  ExpectOneLineError(empty);
  CommandResult unbound = Run("describe raise");
  EXPECT_EQ(unbound.exit_code, 2);
  EXPECT_THAT(unbound.err, HasSubstr("raise(?part:bodypart) with bodypart one of arms"));
  CommandResult tie = Run("compare dance dance");
  ASSERT_EQ(tie.exit_code, 0) << tie.err;
  EXPECT_THAT(tie.out, HasSubstr("dance and dance are equal by success"));
}

// A chat's report goes beside its database, in a directory named after it.
TEST_F(CliTest, ChatReportsGoBesideTheirDatabase) {
  std::string script = dir_ / "hello.script";
  WriteFile(script, "Human: Hello Dempster.\n");
  CommandResult chat = Run("chat --script " + ShellQuote(script));
  ASSERT_EQ(chat.exit_code, 0) << chat.err;
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(dir_ / "experience-reports") / "mission-1.md"));
}

TEST_F(CliTest, RecordThenQueryUpdatesTheDistribution) {
  CommandResult record =
      Run("record 'raise(arms)' --outcome failure --duration 1.5 --context floor=carpet");
  ASSERT_EQ(record.exit_code, 0) << record.err;
  EXPECT_THAT(record.out, HasSubstr("raise(arms) failure"));
  CommandResult query = Run("query 'raise(arms)' --json --level 0.95 --threshold 0.2");
  ASSERT_EQ(query.exit_code, 0) << query.err;
  auto json = nlohmann::json::parse(query.out);
  EXPECT_DOUBLE_EQ(json["alpha"].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(json["beta"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(json["level"].get<double>(), 0.95);
  EXPECT_TRUE(json.contains("p_above"));
  CommandResult text = Run("query 'raise(arms)'");
  ASSERT_EQ(text.exit_code, 0);
  EXPECT_THAT(text.out, HasSubstr("mean 0.33333"));
}

TEST_F(CliTest, AMalformedLibraryIsRejectedWholeWithItsPlace) {
  std::string library = dir_ / "bad.yaml";
  WriteFile(library,
            "robot:\n  name: R\nactions:\n  - name: dance\n    steps: [look(left)]\n"
            "    prior: {mean: 1.5, strength: 5}\n  - name: look\n    args: [?dir]\n"
            "    primitive: true\n");
  CommandResult query = Run("--library " + ShellQuote(library) + " query dance");
  EXPECT_EQ(query.exit_code, 2);
  ExpectOneLineError(query);
  EXPECT_THAT(query.err, HasSubstr("bad.yaml:6:"));
  EXPECT_THAT(query.err, HasSubstr("actions[0].prior.mean"));
  EXPECT_FALSE(std::filesystem::exists(db_)) << "nothing was opened or written";
}

// Each malformed control step is rejected with file:line and the field, before any
// database is opened.
TEST_F(CliTest, AMalformedControlStepIsRejectedWithItsPlace) {
  struct Case {
    const char* step;
    const char* field;
  };
  const Case cases[] = {
      {"      - retry: [look(left)]\n        attempts: 0\n", "attempts"},
      {"      - repeat: [look(left)]\n        times: -1\n", "times"},
      {"      - if: [far(person)]\n        p: 1.5\n        then: [look(left)]\n", "p"},
      {"      - choose: []\n", "choose"},
  };
  for (const Case& c : cases) {
    std::string library = dir_ / "control.yaml";
    WriteFile(library, std::string("robot:\n  name: R\nactions:\n  - name: look\n"
                                   "    args: [?dir]\n    primitive: true\n"
                                   "  - name: plan\n    steps:\n") +
                           c.step);
    CommandResult query = Run("--library " + ShellQuote(library) + " query plan");
    EXPECT_EQ(query.exit_code, 2) << c.step;
    ExpectOneLineError(query);
    EXPECT_THAT(query.err, HasSubstr("control.yaml:")) << c.step;
    EXPECT_THAT(query.err, HasSubstr(c.field)) << c.step;
  }
  EXPECT_FALSE(std::filesystem::exists(db_)) << "nothing was opened or written";
}

// A script that includes itself is an error naming the cycle, not a stack overflow.
TEST_F(CliTest, AScriptThatIncludesItselfIsBadInput) {
  std::string library = dir_ / "cycle.yaml";
  WriteFile(library,
            "robot:\n  name: R\nactions:\n  - name: look\n    args: [?dir]\n"
            "    primitive: true\n  - name: loop\n    steps: [look(left), loop]\n");
  CommandResult query = Run("--library " + ShellQuote(library) + " query loop");
  EXPECT_EQ(query.exit_code, 2);
  ExpectOneLineError(query);
  EXPECT_THAT(query.err, HasSubstr("loop"));
}

// The example of the context-aware models: a record with two context features, then a
// query of one of them at another level.
TEST_F(CliTest, RecordAndQueryInAContext) {
  CommandResult record = Run("record 'grasp(cup)' --outcome success --duration 3.1 "
                             "--context clutter=high --context light=dim");
  ASSERT_EQ(record.exit_code, 0) << record.err;
  CommandResult query = Run("query 'grasp(cup)' --context clutter=high --level 0.95 --json");
  ASSERT_EQ(query.exit_code, 0) << query.err;
  auto json = nlohmann::json::parse(query.out);
  EXPECT_EQ(json["context"]["clutter"], "high");
  EXPECT_DOUBLE_EQ(json["level"].get<double>(), 0.95);
  EXPECT_DOUBLE_EQ(json["n"].get<double>(), 1.0);
  // Beta(1, 1) updated by one success: Beta(2, 1), mean 2/3, 95% equal-tailed interval
  // [sqrt(0.025), sqrt(0.975)] (the CDF is p^2).
  EXPECT_DOUBLE_EQ(json["alpha"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(json["beta"].get<double>(), 1.0);
  EXPECT_NEAR(json["lower"].get<double>(), std::sqrt(0.025), 1e-9);
  EXPECT_NEAR(json["upper"].get<double>(), std::sqrt(0.975), 1e-9);
  EXPECT_NEAR(json["hdi"]["lower"].get<double>(), std::sqrt(0.05), 1e-6);
  EXPECT_EQ(json["duration"]["quantiles"].size(), 3u);
  EXPECT_GT(json["duration"]["median_s"].get<double>(), 3.07)
      << "one 3.1 s run pulls the prior median of 3.07 s up";
  EXPECT_LT(json["duration"]["median_s"].get<double>(), 3.1);
}

TEST_F(CliTest, AnUnknownTermIsBadInput) {
  for (const char* term : {"fly", "'raise(tail)'", "'raise(arms'"}) {
    CommandResult query = Run(std::string("query ") + term);
    EXPECT_EQ(query.exit_code, 2) << term;
    ExpectOneLineError(query);
  }
  EXPECT_THAT(Run("query fly").err, HasSubstr("unknown action 'fly'"));
  EXPECT_THAT(Run("query 'raise(arms'").err, HasSubstr("column 11"));
}

TEST_F(CliTest, RecordRejectsBadDurationsAndOutcomesAndWritesNothing) {
  ASSERT_EQ(Run("record dance --outcome success --duration 3").exit_code, 0);
  for (const char* arguments :
       {"record dance --outcome success --duration -1",
        "record dance --outcome success --duration nan",
        "record dance --outcome success --duration inf",
        "record dance --outcome success --duration 3s",
        "record dance --outcome success --duration 0",
        "record dance --outcome maybe",
        "record dance --outcome success --context floor",
        "record dance --outcome success --context floor=carpet --context floor=tile",
        "record fly --outcome success"}) {
    CommandResult record = Run(arguments);
    EXPECT_EQ(record.exit_code, 2) << arguments;
    ExpectOneLineError(record);
  }
  EXPECT_THAT(Run("record dance --outcome success --duration -1").err, HasSubstr("-1"));
  EXPECT_THAT(Run("record dance --outcome maybe").err, HasSubstr("maybe"));
  EXPECT_EQ(ExecutionCount(), 1);
}

TEST_F(CliTest, BadLevelsAndThresholdsAreBadInput) {
  for (const char* arguments : {"query dance --level 1", "query dance --level 0",
                                "query dance --level x", "query dance --threshold 1.5",
                                "query dance --threshold 0", "query dance --threshold 1",
                                "query dance --samples -5", "compare dance dance --samples 0",
                                "query dance --context =x"}) {
    CommandResult query = Run(arguments);
    EXPECT_EQ(query.exit_code, 2) << arguments;
    ExpectOneLineError(query);
  }
}

// README.md: a database that does not exist yet answers from the priors. An empty
// 0-byte file and a path in a directory that does not exist are such databases for
// the reading commands, which leave them as they are (they used to fail).
TEST_F(CliTest, AnEmptyFileOrAMissingDirectoryAnswersFromThePriors) {
  WriteFile(db_, "");
  const std::string in_missing = dir_ / "no/such/dir/x.db";
  for (const std::string& database : {db_, in_missing}) {
    const std::string db = " --db " + ShellQuote(database) + " ";
    CommandResult query = RunCommand(ShellQuote(kBinary) + db + "query dance");
    EXPECT_EQ(query.exit_code, 0) << database << ": " << query.err;
    EXPECT_THAT(query.out, HasSubstr("mean 0.9,"));
    EXPECT_THAT(query.out, HasSubstr("prior"));
    CommandResult compare =
        RunCommand(ShellQuote(kBinary) + db + "compare dance 'look(left)' --samples 2000");
    EXPECT_EQ(compare.exit_code, 0) << database << ": " << compare.err;
    CommandResult report = RunCommand(ShellQuote(kBinary) + db + "report");
    EXPECT_EQ(report.exit_code, 2) << database;
    ExpectOneLineError(report);
    EXPECT_THAT(report.err, HasSubstr("no missions recorded"));
  }
  EXPECT_EQ(std::filesystem::file_size(db_), 0u) << "the empty file is left as it was";
  for (const char* suffix : {"-wal", "-shm", "-lock"}) {
    EXPECT_FALSE(std::filesystem::exists(db_ + suffix)) << suffix;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "no")) << "no directory is created";
  // A writing command makes the empty file a database.
  ASSERT_EQ(Run("record dance --outcome success").exit_code, 0);
  EXPECT_EQ(ExecutionCount(), 1);
}

// The default location's directory is made by the writing commands only.
TEST_F(CliTest, ReadingCommandsDoNotCreateTheDefaultDirectory) {
  const std::string env = "env -u SELFASSESS_DB -u XDG_DATA_HOME HOME=" +
                          ShellQuote(dir_ / "home") + " " + ShellQuote(kBinary) + " ";
  std::filesystem::create_directories(dir_ / "home");
  CommandResult query = RunCommand(env + "query dance");
  EXPECT_EQ(query.exit_code, 0) << query.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "home/.local")) << "query created a directory";
  ASSERT_EQ(RunCommand(env + "record dance --outcome success").exit_code, 0);
  EXPECT_TRUE(std::filesystem::exists(dir_ / "home/.local/share/selfassess/experience.db"));
}

TEST_F(CliTest, ADatabaseInAMissingOrUnwritableDirectoryFailsWithOneLine) {
  CommandResult missing = RunCommand(ShellQuote(kBinary) + " --db " +
                                     ShellQuote(dir_ / "no/such/dir/x.db") +
                                     " record dance --outcome success");
  EXPECT_EQ(missing.exit_code, 1);
  ExpectOneLineError(missing);
  EXPECT_THAT(missing.err, HasSubstr("does not exist"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "no")) << "an explicit --db's directory is "
                                                        "not created";
  // A regular file used as a directory cannot be written, even by root.
  std::string file = dir_ / "plain-file";
  WriteFile(file, "x");
  CommandResult unwritable = RunCommand(ShellQuote(kBinary) + " --db " +
                                        ShellQuote(file + "/x.db") + " query dance");
  EXPECT_EQ(unwritable.exit_code, 1);
  ExpectOneLineError(unwritable);
}

TEST_F(CliTest, ACorruptDatabaseIsReportedNotOverwritten) {
  WriteFile(db_, "this is not a database, it is a text file that happens to be here\n");
  CommandResult query = Run("query dance");
  EXPECT_EQ(query.exit_code, 1);
  ExpectOneLineError(query);
  EXPECT_THAT(ReadFile(db_), HasSubstr("not a database"));
}

TEST_F(CliTest, EveryCommandHasHelp) {
  for (const char* command : {"", "demo", "chat", "query", "record", "actions", "describe",
                              "report", "compare", "simulate"}) {
    CommandResult help = RunCommand(ShellQuote(kBinary) + " " + command + " --help");
    EXPECT_EQ(help.exit_code, 0) << command;
    EXPECT_THAT(help.out, HasSubstr("Usage")) << command;
  }
  CommandResult none = RunCommand(ShellQuote(kBinary));
  EXPECT_EQ(none.exit_code, 2);
  CommandResult unknown = RunCommand(ShellQuote(kBinary) + " frobnicate");
  EXPECT_EQ(unknown.exit_code, 2);
  ExpectOneLineError(unknown);
}

TEST_F(CliTest, ActionsAndDescribeShowTheLibrary) {
  CommandResult actions = Run("actions");
  ASSERT_EQ(actions.exit_code, 0) << actions.err;
  EXPECT_THAT(actions.out, HasSubstr("dance"));
  EXPECT_THAT(actions.out, HasSubstr("raise(?part:bodypart)"));
  CommandResult describe = Run("describe dance");
  ASSERT_EQ(describe.exit_code, 0) << describe.err;
  EXPECT_THAT(describe.out, HasSubstr("Beta(4.5, 0.5)"));
  EXPECT_THAT(describe.out, HasSubstr("To dance, I raise my arms"));
  EXPECT_EQ(Run("describe fly").exit_code, 2);
}

TEST_F(CliTest, ReportPrintsTheLatestMission) {
  ASSERT_EQ(Run("chat --script " + ShellQuote(kSource + "/nao/demo.script")).exit_code, 0);
  CommandResult report = Run("report");
  ASSERT_EQ(report.exit_code, 0) << report.err;
  EXPECT_THAT(report.out, HasSubstr("# Mission 1: chat"));
  CommandResult json = Run("report --format json");
  ASSERT_EQ(json.exit_code, 0) << json.err;
  EXPECT_TRUE(nlohmann::json::accept(json.out)) << json.out;
  EXPECT_EQ(Run("report --mission 99").exit_code, 2);
  EXPECT_EQ(Run("report --format pdf").exit_code, 2);
}

TEST_F(CliTest, AChatScriptWithABadDirectiveNamesItsLine) {
  std::string script = dir_ / "bad.script";
  WriteFile(script, "Human: Hello Dempster.\n@sleep 3\n");
  CommandResult chat = Run("chat --script " + ShellQuote(script));
  EXPECT_EQ(chat.exit_code, 2);
  ExpectOneLineError(chat);
  EXPECT_THAT(chat.err, HasSubstr("bad.script:2"));
}

TEST_F(CliTest, InteractiveChatReadsLinesUntilTheEnd) {
  std::string input = dir_ / "input.txt";
  WriteFile(input, "Hello Dempster.\nDo you know how to fly?\nWhat is the probability that you "
                   "can dance?\nquit\n");
  CommandResult chat = Run("chat --speaker Ravenna < " + ShellQuote(input));
  ASSERT_EQ(chat.exit_code, 0) << chat.err;
  std::vector<std::string> lines = chat.OutLines();
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[0], "Robot: Hello Ravenna.");
  EXPECT_EQ(lines[1], "Robot: No, I do not know how to fly.");
  EXPECT_EQ(lines[2], "Robot: The probability that I dance is 0.9.");
  EXPECT_THAT(lines[3], HasSubstr("Mission report:"));
}

TEST_F(CliTest, QueryAnswersPlansWithControlStepsAndWhatIfs) {
  CommandResult plan = Run("query kick_ball --json --within 30 --samples 20000");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  auto json = nlohmann::json::parse(plan.out);
  EXPECT_EQ(json["source"], "composed");
  EXPECT_EQ(json["method"], "exact composition");
  EXPECT_TRUE(json.contains("duration"));
  EXPECT_TRUE(json.contains("success_within_deadline"));
  EXPECT_EQ(json["monte_carlo"]["samples"], 20000);
  // Assuming the first three dance steps done raises the answer above the prior's 0.9.
  CommandResult done = Run("query dance --completed 3 --json --samples 5000");
  ASSERT_EQ(done.exit_code, 0) << done.err;
  EXPECT_GT(nlohmann::json::parse(done.out)["mean"].get<double>(), 0.9);
  CommandResult assumed = Run("query exercise --assume 'sitting(self)' --json --samples 5000");
  ASSERT_EQ(assumed.exit_code, 0) << assumed.err;
  CommandResult standing = Run("query exercise --assume 'not(sitting(self))' --json --samples 5000");
  ASSERT_EQ(standing.exit_code, 0) << standing.err;
  EXPECT_LT(nlohmann::json::parse(assumed.out)["mean"].get<double>(),
            nlohmann::json::parse(standing.out)["mean"].get<double>())
      << "sitting adds a stand step that can fail";
  for (const char* bad : {"query dance --completed 99", "query dance --completed -1",
                          "query exercise --without 'kick(ball)'", "query dance --assume 'x('",
                          "query dance --without fly"}) {
    CommandResult result = Run(bad);
    EXPECT_EQ(result.exit_code, 2) << bad;
    ExpectOneLineError(result);
  }
  EXPECT_EQ(ExecutionCount(), 0) << "a query, what-ifs included, records nothing";
}

TEST_F(CliTest, CompareNamesTheBetterOne) {
  CommandResult by_success = Run("compare dance 'look(left)' --samples 5000");
  ASSERT_EQ(by_success.exit_code, 0) << by_success.err;
  EXPECT_THAT(by_success.out, HasSubstr("dance is better by success"));
  CommandResult by_duration = Run("compare dance 'look(left)' --by duration --json --samples 5000");
  ASSERT_EQ(by_duration.exit_code, 0) << by_duration.err;
  auto json = nlohmann::json::parse(by_duration.out);
  EXPECT_EQ(json["better_action"], "look(left)");
  CommandResult by_deadline = Run("compare find_ball kick_ball --by deadline=10 --samples 5000");
  ASSERT_EQ(by_deadline.exit_code, 0) << by_deadline.err;
  EXPECT_THAT(by_deadline.out, HasSubstr("within 10 s"));
  for (const char* bad : {"compare dance fly", "compare dance dance --by speed",
                          "compare dance dance --by deadline=-3", "compare dance"}) {
    CommandResult result = Run(bad);
    EXPECT_EQ(result.exit_code, 2) << bad;
    ExpectOneLineError(result);
  }
}

TEST_F(CliTest, SimulateRecordsMissionsWithKnownTruth) {
  CommandResult simulate =
      Run("simulate --missions 5 --seed 3 --context floor=carpet --vary clutter");
  ASSERT_EQ(simulate.exit_code, 0) << simulate.err;
  EXPECT_THAT(simulate.out, HasSubstr("simulated 5 missions of dance (seeds 3..7)"));
  EXPECT_GE(ExecutionCount(), 5);
  CommandResult query = Run("query dance --json");
  ASSERT_EQ(query.exit_code, 0);
  EXPECT_GE(nlohmann::json::parse(query.out)["n"].get<double>(), 5.0);
  for (const char* bad : {"simulate --missions 0", "simulate --vary weather",
                          "simulate --context floor=lava", "simulate --goal fly",
                          "simulate --vary floor --context floor=tile"}) {
    CommandResult result = Run(bad);
    EXPECT_EQ(result.exit_code, 2) << bad;
    ExpectOneLineError(result);
  }
}

}  // namespace
}  // namespace selfassess
