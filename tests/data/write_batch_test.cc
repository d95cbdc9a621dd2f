// Batches of writes (ExperienceStore::BeginBatch / CommitBatch): one transaction for
// many writes, each still atomic; nothing durable or visible before the commit; a
// failed write undone alone; a failure that ends the transaction loses the whole batch
// and says so; a batch left open by a dying process is rolled back, its mission
// interrupted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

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

class WriteBatch : public ::testing::Test {
 protected:
  std::string Path() const { return dir_.File("experience.db"); }
  // A trigger of the file that refuses executions of `duration_s` with `how`
  // (ABORT: the statement fails; ROLLBACK: SQLite ends the whole transaction, as it
  // may on a full disk).
  void Refuse(double duration_s, const std::string& how) {
    RawDb raw(Path());
    ASSERT_EQ(raw.Exec("CREATE TRIGGER refuse_" + how + " BEFORE INSERT ON executions WHEN "
                       "NEW.duration_s = " + std::to_string(duration_s) +
                       " BEGIN SELECT RAISE(" + how + ", 'refused'); END"),
              SQLITE_OK)
        << raw.last_error();
  }
  TempDir dir_;
};

ExecutionRecord Execution(const char* signature, double duration_s,
                          std::vector<std::string> context = {}) {
  return ExecutionRecord(Obs(signature, Outcome::kSuccess, duration_s, std::move(context)));
}

TEST_F(WriteBatch, WritesAreInvisibleToOtherConnectionsUntilTheCommit) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  ASSERT_OK(store->BeginBatch());
  EXPECT_TRUE(store->InBatch());
  ASSERT_OK(store->RecordExecution(Execution("raise(arms)", 1.0)));
  ASSERT_OK(store->RecordExecution(Execution("look(left)", 2.0, {"light=dim"})));
  // The store itself reads its own batch...
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 2u);
  // ...another connection sees the last commit.
  EXPECT_EQ(CountRows(Path(), "executions"), 0);

  ASSERT_OK(store->CommitBatch());
  EXPECT_FALSE(store->InBatch());
  EXPECT_EQ(CountRows(Path(), "executions"), 2);
  // After the commit, writes are lone transactions again: visible at once.
  ASSERT_OK(store->RecordExecution(Execution("raise(arms)", 3.0)));
  EXPECT_EQ(CountRows(Path(), "executions"), 3);
}

// A write refused inside the batch, after it had inserted a new signature and context,
// is undone alone (its SAVEPOINT), and the store forgets the ids it added: the same
// signature written next must be inserted again, not referred to by a rolled-back id.
TEST_F(WriteBatch, AFailedWriteIsUndoneAloneAndTheBatchGoesOn) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  Refuse(42.5, "ABORT");
  ASSERT_OK(store->BeginBatch());
  ASSERT_OK(store->RecordExecution(Execution("raise(arms)", 1.0)));
  const std::vector<ExecutionRecord> refused = {Execution("wave(hand)", 1.0, {"light=dim"}),
                                                Execution("wave(hand)", 42.5, {"light=dim"})};
  auto ids = store->RecordExecutions(refused);
  ASSERT_FALSE(ids.has_value());
  EXPECT_THAT(ids.error().message, HasSubstr("refused"));
  EXPECT_TRUE(store->InBatch());
  ASSERT_OK(store->RecordExecution(Execution("wave(hand)", 2.0, {"light=dim"})));
  ASSERT_OK(store->CommitBatch());

  EXPECT_EQ(CountRows(Path(), "executions"), 2);
  EXPECT_EQ(CountRows(Path(), "signatures"), 2);
  auto model = store->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 2u);
  auto reopened = OpenOrDie(Path());
  ASSERT_NE(reopened, nullptr);
  auto rebuilt = reopened->RebuildModel();
  ASSERT_OK(rebuilt);
  EXPECT_EQ(rebuilt->size(), 2u);
}

// SQLite may end the whole transaction on a failure (a full disk, RAISE(ROLLBACK)).
// Then every write of the batch is gone: the later ones fail at once with the cause,
// the commit says the batch was lost, and the store writes normally afterwards.
TEST_F(WriteBatch, AFailureThatEndsTheTransactionLosesTheBatchAndSaysSo) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  Refuse(42.5, "ROLLBACK");
  ASSERT_OK(store->BeginBatch());
  ASSERT_OK(store->RecordExecution(Execution("wave(hand)", 1.0, {"light=dim"})));
  auto refused = store->RecordExecution(Execution("raise(arms)", 42.5));
  ASSERT_FALSE(refused.has_value());
  auto later = store->RecordExecution(Execution("raise(arms)", 3.0));
  ASSERT_FALSE(later.has_value());
  EXPECT_EQ(later.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(later.error().message, HasSubstr("took the batch with it"));
  auto committed = store->CommitBatch();
  ASSERT_FALSE(committed.has_value());
  EXPECT_EQ(committed.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(committed.error().message, HasSubstr("the batch was lost, none of its 1 write"));
  EXPECT_FALSE(store->InBatch());
  EXPECT_EQ(CountRows(Path(), "executions"), 0);
  EXPECT_EQ(CountRows(Path(), "signatures"), 0);

  // The rolled-back signature and context are inserted again, with ids that exist.
  ASSERT_OK(store->RecordExecution(Execution("wave(hand)", 2.0, {"light=dim"})));
  EXPECT_EQ(CountRows(Path(), "executions"), 1);
  auto reopened = OpenOrDie(Path());
  ASSERT_NE(reopened, nullptr);
  auto model = reopened->RebuildModel();
  ASSERT_OK(model);
  EXPECT_EQ(model->size(), 1u);
}

TEST_F(WriteBatch, MisuseIsAnErrorThatChangesNothing) {
  auto store = OpenOrDie(Path());
  ASSERT_NE(store, nullptr);
  auto no_batch = store->CommitBatch();
  ASSERT_FALSE(no_batch.has_value());
  EXPECT_EQ(no_batch.error().code, ErrorCode::kFailedPrecondition);

  MissionRecord mission;
  mission.kind = "chat";
  auto mission_id = store->BeginMission(mission);
  ASSERT_OK(mission_id);
  ASSERT_OK(store->BeginBatch());
  auto twice = store->BeginBatch();
  ASSERT_FALSE(twice.has_value());
  EXPECT_EQ(twice.error().code, ErrorCode::kFailedPrecondition);
  auto begin = store->BeginMission(mission);
  ASSERT_FALSE(begin.has_value());
  EXPECT_EQ(begin.error().code, ErrorCode::kFailedPrecondition);
  EXPECT_THAT(begin.error().message, HasSubstr("inside a batch"));
  auto end = store->EndMission(*mission_id, MissionEnd::kCompleted);
  ASSERT_FALSE(end.has_value());
  EXPECT_EQ(end.error().code, ErrorCode::kFailedPrecondition);
  ASSERT_OK(store->CommitBatch());
  EXPECT_EQ(CountRows(Path(), "missions"), 1);
  ASSERT_OK(store->EndMission(*mission_id, MissionEnd::kCompleted));

  SqliteStoreOptions read_only;
  read_only.read_only = true;
  auto reader = OpenOrDie(Path(), read_only);
  ASSERT_NE(reader, nullptr);
  auto refused = reader->BeginBatch();
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(refused.error().code, ErrorCode::kDatabase);
}

// A process that dies with a batch open loses the batch (nothing of it was
// acknowledged as durable) and its mission is closed as interrupted by the next write.
TEST_F(WriteBatch, ABatchOfADeadProcessIsRolledBackAndItsMissionInterrupted) {
  const std::string path = Path();
  ASSERT_NE(OpenOrDie(path), nullptr);  // schema first, then no connection at fork
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    auto store = SqliteExperienceStore::Open(path);
    if (!store) ::_exit(3);
    MissionRecord mission;
    mission.kind = "chat";
    auto mission_id = (*store)->BeginMission(mission);
    if (!mission_id) ::_exit(4);
    if (!(*store)->BeginBatch()) ::_exit(5);
    ExecutionRecord execution = Execution("raise(arms)", 1.0);
    execution.mission_id = *mission_id;
    if (!(*store)->RecordExecution(execution)) ::_exit(6);
    [[maybe_unused]] SqliteExperienceStore* leaked = store->release();  // never closed
    ::_exit(0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  ASSERT_EQ(WEXITSTATUS(status), 0);

  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  EXPECT_EQ(CountRows(path, "executions"), 0);
  ASSERT_OK(store->RecordExecution(Execution("look(left)", 1.0)));  // the next write
  auto mission = store->LatestMission();
  ASSERT_OK(mission);
  EXPECT_EQ(mission->end, MissionEnd::kInterrupted);
}

}  // namespace
}  // namespace selfassess
