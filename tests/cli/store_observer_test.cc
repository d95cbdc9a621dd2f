// StoreObserver's group commit over a real SQLite store: events wait in a batch until
// the interval has passed (then the next event commits them first) or until Flush, and
// a second connection sees exactly what was committed.
#include "cli/store_observer.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "data/sqlite_experience_store.h"
#include "goalmgr/goal.h"
#include "model/term.h"

namespace selfassess::cli {
namespace {

// Rows of `table`, counted through a connection of its own (another program's view).
std::optional<int64_t> CountRows(const std::string& path, const std::string& table) {
  sqlite3* db = nullptr;
  std::optional<int64_t> count;
  if (sqlite3_open(path.c_str(), &db) == SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    const std::string sql = "SELECT count(*) FROM " + table;
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      count = sqlite3_column_int64(statement, 0);
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return count;
}

class StoreObserverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "selfassess-observer-XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
    path_ = (dir_ / "experience.db").string();
    auto store = SqliteExperienceStore::Open(path_);
    ASSERT_TRUE(store.has_value()) << store.error().message;
    store_ = std::move(*store);
    MissionRecord mission;
    mission.kind = "chat";
    auto id = store_->BeginMission(mission);
    ASSERT_TRUE(id.has_value()) << id.error().message;
    mission_id_ = *id;
  }
  void TearDown() override {
    store_.reset();
    std::error_code error;
    std::filesystem::remove_all(dir_, error);
  }
  Goal MakeGoal(GoalId id) const {
    Goal goal;
    goal.id = id;
    goal.target = Term::Constant("dance");
    goal.action = goal.target;
    return goal;
  }

  std::filesystem::path dir_;
  std::string path_;
  std::unique_ptr<SqliteExperienceStore> store_;
  int64_t mission_id_ = 0;
};

TEST_F(StoreObserverTest, EventsWaitInTheBatchUntilFlush) {
  StoreObserver observer(*store_, mission_id_);
  observer.GroupCommits(std::chrono::hours(1));
  for (GoalId id = 1; id <= 3; ++id) observer.OnGoal(MakeGoal(id));
  observer.Checkpoint();  // not due
  EXPECT_EQ(CountRows(path_, "goals"), 0);
  EXPECT_TRUE(store_->InBatch());
  observer.Flush();
  EXPECT_FALSE(store_->InBatch());
  EXPECT_EQ(CountRows(path_, "goals"), 3);
  EXPECT_EQ(observer.LossSummary(), "");
}

// A batch past its interval is committed by the next event before that event is
// written: the write lock is never held for a whole long goal.
TEST_F(StoreObserverTest, TheNextEventAfterTheIntervalCommitsTheBatchFirst) {
  StoreObserver observer(*store_, mission_id_);
  observer.GroupCommits(std::chrono::milliseconds(0));
  observer.OnGoal(MakeGoal(1));
  EXPECT_EQ(CountRows(path_, "goals"), 0);
  observer.OnGoal(MakeGoal(2));
  EXPECT_EQ(CountRows(path_, "goals"), 1);
  observer.OnGoal(MakeGoal(3));
  EXPECT_EQ(CountRows(path_, "goals"), 2);
  observer.Flush();
  EXPECT_EQ(CountRows(path_, "goals"), 3);
}

// A caller that returns early (an error between two missions) must not leave the store
// inside a batch, where the next BeginMission would be refused.
TEST_F(StoreObserverTest, AnObserverGoneWithABatchOpenCommitsIt) {
  {
    StoreObserver observer(*store_, mission_id_);
    observer.GroupCommits(std::chrono::hours(1));
    observer.OnGoal(MakeGoal(1));
    EXPECT_TRUE(store_->InBatch());
  }
  EXPECT_FALSE(store_->InBatch());
  EXPECT_EQ(CountRows(path_, "goals"), 1);
  MissionRecord next;
  next.kind = "simulate";
  auto begun = store_->BeginMission(next);
  EXPECT_TRUE(begun.has_value()) << begun.error().message;
}

TEST_F(StoreObserverTest, WithoutGroupingEveryEventIsCommittedAtOnce) {
  StoreObserver observer(*store_, mission_id_);
  observer.OnGoal(MakeGoal(1));
  EXPECT_FALSE(store_->InBatch());
  EXPECT_EQ(CountRows(path_, "goals"), 1);
}

}  // namespace
}  // namespace selfassess::cli
