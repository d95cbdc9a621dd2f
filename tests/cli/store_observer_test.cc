// StoreObserver's group commit over a real SQLite store: events wait in a batch until
// the interval has passed (then the next event commits them first) or until Flush, and
// a second connection sees exactly what was committed.
#include "cli/store_observer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>

#include "data/sqlite_experience_store.h"
#include "goalmgr/goal.h"
#include "model/term.h"
#include "tests/data/store_test_support.h"

namespace selfassess::cli {
namespace {

using testing_support::CountRows;
using testing_support::TempDir;

class StoreObserverTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.File("experience.db");
    auto store = SqliteExperienceStore::Open(path_);
    ASSERT_TRUE(store.has_value()) << store.error().message;
    store_ = std::move(*store);
    MissionRecord mission;
    mission.kind = "chat";
    auto id = store_->BeginMission(mission);
    ASSERT_TRUE(id.has_value()) << id.error().message;
    mission_id_ = *id;
  }
  Goal MakeGoal(GoalId id) const {
    Goal goal;
    goal.id = id;
    goal.target = Term::Constant("dance");
    goal.action = goal.target;
    return goal;
  }

  TempDir dir_;  // declared first: removed after the store is closed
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
