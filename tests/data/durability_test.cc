// "A recorded outcome is durable once the call returns" and "bad input changes
// nothing": other connections and other processes see each write at once, rejected
// writes leave no row, a batch is all or nothing, and a process that dies without
// closing the store loses nothing it recorded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::HasSubstr;
using testing_support::CountRows;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::RawDb;
using testing_support::TempDir;

class DurabilityTest : public ::testing::Test {
 protected:
  std::string Path() const { return dir_.File("experience.db"); }
  TempDir dir_;
};

TEST_F(DurabilityTest, ASecondStoreSeesAnExecutionRightAfterTheCall) {
  auto writer = OpenOrDie(Path());
  auto reader = OpenOrDie(Path());  // opened before the write
  ASSERT_NE(writer, nullptr);
  ASSERT_NE(reader, nullptr);
  auto before = reader->RebuildModel();
  ASSERT_OK(before);
  EXPECT_EQ(before->size(), 0u);

  ASSERT_OK(writer->RecordExecution(
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 2.0))));
  auto after = reader->RebuildModel();
  ASSERT_OK(after);
  EXPECT_EQ(after->size(), 1u);
}

TEST_F(DurabilityTest, TheSqliteProgramSeesAnExecutionRightAfterTheCall) {
  // scripts/install-deps installs it (package sqlite3): its absence is a setup error.
  ASSERT_EQ(std::system("command -v sqlite3 > /dev/null 2>&1"), 0)
      << "the sqlite3 command-line program is not installed (run scripts/install-deps)";
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  ASSERT_OK(store->RecordExecution(
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 2.0))));

  const std::string output = dir_.File("count.txt");
  const std::string command =
      "sqlite3 '" + Path() + "' 'select count(*) from executions' > '" + output + "'";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in(output);
  std::string count;
  std::getline(in, count);
  EXPECT_EQ(count, "1");
}

TEST_F(DurabilityTest, BadObservationsAreRejectedAndNothingIsWritten) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  for (double duration_s :
       {std::nan(""), -1.0, std::numeric_limits<double>::infinity()}) {
    auto id = store->RecordExecution(
        ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, duration_s)));
    ASSERT_FALSE(id.has_value()) << duration_s;
    EXPECT_EQ(id.error().code, ErrorCode::kInvalidArgument);
    EXPECT_THAT(id.error().message, HasSubstr("raise(arms)"));
  }
  EXPECT_EQ(CountRows(Path(), "executions"), 0);
  EXPECT_EQ(CountRows(Path(), "signatures"), 0);
  EXPECT_EQ(CountRows(Path(), "contexts"), 0);
}

TEST_F(DurabilityTest, ABatchWithOneBadRecordWritesNothing) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  const std::vector<ExecutionRecord> batch = {
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 1.0)),
      ExecutionRecord(Obs("look(left)", Outcome::kFailure, 2.0, {"light=dim"})),
      ExecutionRecord(Obs("dance", Outcome::kSuccess, -3.0)),
      ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess, 1.0)),
  };
  auto ids = store->RecordExecutions(batch);
  ASSERT_FALSE(ids.has_value());
  EXPECT_EQ(ids.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(ids.error().message, HasSubstr("execution 3 of 4"));
  EXPECT_EQ(CountRows(Path(), "executions"), 0);
  EXPECT_EQ(CountRows(Path(), "signatures"), 0);

  auto good = store->RecordExecutions(std::span(batch).first(2));
  ASSERT_OK(good);
  ASSERT_EQ(good->size(), 2u);
  EXPECT_LT((*good)[0], (*good)[1]);
  EXPECT_EQ(CountRows(Path(), "executions"), 2);
}

// The batch fails inside the transaction, after rows and a new signature were
// inserted: everything rolls back, and the store's id caches forget the rolled-back
// ids (a later write of the same signature must insert it again).
TEST_F(DurabilityTest, ABatchFailingInsideTheTransactionWritesNothing) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  {
    RawDb raw(Path());
    ASSERT_EQ(
        raw.Exec("CREATE TRIGGER refuse_42 BEFORE INSERT ON executions "
                 "WHEN NEW.duration_s = 42.5 BEGIN SELECT RAISE(ABORT, 'refused'); END"),
        SQLITE_OK)
        << raw.last_error();
  }
  const std::vector<ExecutionRecord> batch = {
      ExecutionRecord(Obs("wave(hand)", Outcome::kSuccess, 1.0, {"light=dim"})),
      ExecutionRecord(Obs("wave(hand)", Outcome::kSuccess, 42.5, {"light=dim"})),
  };
  auto ids = store->RecordExecutions(batch);
  ASSERT_FALSE(ids.has_value());
  EXPECT_EQ(ids.error().code, ErrorCode::kInvalidArgument);  // a constraint of the file
  EXPECT_THAT(ids.error().message, HasSubstr("refused"));
  EXPECT_EQ(CountRows(Path(), "executions"), 0);
  EXPECT_EQ(CountRows(Path(), "signatures"), 0);
  EXPECT_EQ(CountRows(Path(), "contexts"), 0);

  ASSERT_OK(store->RecordExecution(
      ExecutionRecord(Obs("wave(hand)", Outcome::kFailure, 1.0, {"light=dim"}))));
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 1u);
  EXPECT_EQ(CountRows(Path(), "signatures"), 1);
}

enum class Death { kExit, kAbort };

// A child process records executions one by one, then dies without closing the
// store (no destructor, no checkpoint). The parent reopens and finds every row.
class CrashTest : public DurabilityTest, public ::testing::WithParamInterface<Death> {};

TEST_P(CrashTest, ProcessDeathAfterTheCallLosesNothing) {
  constexpr int kExecutions = 20;
  const std::string path = Path();
  ASSERT_NE(OpenOrDie(path), nullptr);  // schema first, then no connection at fork
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    const rlimit no_core{0, 0};
    ::setrlimit(RLIMIT_CORE, &no_core);
    auto store = SqliteExperienceStore::Open(path);
    if (!store) ::_exit(3);
    MissionRecord mission;
    mission.kind = "record";
    auto mission_id = (*store)->BeginMission(mission);
    if (!mission_id) ::_exit(4);
    for (int i = 0; i < kExecutions; ++i) {
      ExecutionRecord execution(Obs("raise(arms)",
                                    i % 3 ? Outcome::kSuccess : Outcome::kTimeout,
                                    0.5 + i, {"floor=carpet"}));
      execution.mission_id = *mission_id;
      if (!(*store)->RecordExecution(execution)) ::_exit(5);
    }
    [[maybe_unused]] SqliteExperienceStore* leaked = store->release();  // never closed
    if (GetParam() == Death::kAbort) std::abort();
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  if (GetParam() == Death::kAbort) {
    ASSERT_TRUE(WIFSIGNALED(status)) << status;
    EXPECT_EQ(WTERMSIG(status), SIGABRT);
  } else {
    ASSERT_TRUE(WIFEXITED(status)) << status;
    ASSERT_EQ(WEXITSTATUS(status), 0);
  }

  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  auto mission = store->LatestMission();
  ASSERT_OK(mission);
  auto executions = store->ExecutionsOf(mission->id);
  ASSERT_OK(executions);
  ASSERT_EQ(executions->size(), static_cast<std::size_t>(kExecutions));
  for (int i = 0; i < kExecutions; ++i) {
    EXPECT_EQ((*executions)[i].observation.duration_s, 0.5 + i);
  }
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), static_cast<std::size_t>(kExecutions));
}

INSTANTIATE_TEST_SUITE_P(ExitAndAbort, CrashTest,
                         ::testing::Values(Death::kExit, Death::kAbort),
                         [](const ::testing::TestParamInfo<Death>& info) {
                           return info.param == Death::kExit ? "Exit" : "Abort";
                         });

}  // namespace
}  // namespace selfassess
