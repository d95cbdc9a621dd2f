// How missions end: completed by their program, or closed as interrupted by the next
// write once their program has gone (a store closed without EndMission, a process
// killed with SIGKILL), while a mission whose program still runs is left open.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <string>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::HasSubstr;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::RawDb;
using testing_support::TempDir;

MissionRecord SimulateMission() {
  MissionRecord mission;
  mission.kind = "simulate";
  mission.robot = "nao (simulated)";
  return mission;
}

// One write that has nothing to do with missions.
void WriteSomething(SqliteExperienceStore& store) {
  ASSERT_OK(
      store.RecordExecution(ExecutionRecord(Obs("raise(arms)", Outcome::kSuccess))));
}

MissionRecord Load(SqliteExperienceStore& store, int64_t id) {
  auto mission = store.LoadMission(id);
  EXPECT_TRUE(mission.has_value()) << mission.error().message;
  return mission ? *mission : MissionRecord{};
}

TEST(MissionEnd, EndMissionRecordsHowTheMissionEnded) {
  TempDir dir;
  auto store = OpenOrDie(dir.File("ends.db"));
  ASSERT_NE(store, nullptr);
  auto completed = store->BeginMission(SimulateMission());
  auto interrupted = store->BeginMission(SimulateMission());
  ASSERT_OK(completed);
  ASSERT_OK(interrupted);
  EXPECT_FALSE(Load(*store, *completed).end.has_value());
  ASSERT_OK(store->EndMission(*completed, MissionEnd::kCompleted));
  ASSERT_OK(store->EndMission(*interrupted, MissionEnd::kInterrupted));
  EXPECT_EQ(Load(*store, *completed).end, MissionEnd::kCompleted);
  EXPECT_EQ(Load(*store, *interrupted).end, MissionEnd::kInterrupted);
  // An incomplete mission is never made complete afterwards.
  ASSERT_OK(store->EndMission(*interrupted, MissionEnd::kCompleted));
  EXPECT_EQ(Load(*store, *interrupted).end, MissionEnd::kInterrupted);
}

TEST(MissionEnd, AMissionWhoseStoreClosedIsInterruptedByTheNextWrite) {
  TempDir dir;
  const std::string path = dir.File("closed.db");
  int64_t id = 0;
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    auto begun = store->BeginMission(SimulateMission());
    ASSERT_OK(begun);
    id = *begun;
    WriteSomething(*store);  // its own writes leave it open
    EXPECT_TRUE(Load(*store, id).ended_at.empty());
  }  // closed without EndMission
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  EXPECT_TRUE(Load(*store, id).ended_at.empty()) << "opening writes nothing";
  WriteSomething(*store);
  const MissionRecord mission = Load(*store, id);
  EXPECT_EQ(mission.end, MissionEnd::kInterrupted);
  EXPECT_FALSE(mission.ended_at.empty());
}

TEST(MissionEnd, AMissionOfAnotherLiveStoreIsLeftOpen) {
  TempDir dir;
  const std::string path = dir.File("live.db");
  auto owner = OpenOrDie(path);
  auto other = OpenOrDie(path);  // same process, its own connection and lock file
  ASSERT_NE(owner, nullptr);
  ASSERT_NE(other, nullptr);
  auto id = owner->BeginMission(SimulateMission());
  ASSERT_OK(id);
  WriteSomething(*other);
  EXPECT_TRUE(Load(*other, *id).ended_at.empty()) << "its owner still runs";
  ASSERT_OK(owner->EndMission(*id, MissionEnd::kCompleted));
  EXPECT_EQ(Load(*other, *id).end, MissionEnd::kCompleted);
}

// The case of the issue: a program killed with SIGKILL in the middle of a mission.
TEST(MissionEnd, AMissionOfAKilledProcessIsInterruptedByTheNextWrite) {
  TempDir dir;
  const std::string path = dir.File("killed.db");
  ASSERT_NE(OpenOrDie(path), nullptr);  // the schema, made before the child starts
  int ready[2];
  ASSERT_EQ(::pipe(ready), 0);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::close(ready[0]);
    auto store = SqliteExperienceStore::Open(path);
    if (!store) ::_exit(10);
    auto id = (*store)->BeginMission(SimulateMission());
    if (!id) ::_exit(11);
    const int64_t mission = *id;
    if (::write(ready[1], &mission, sizeof mission) != sizeof mission) ::_exit(12);
    for (;;) ::pause();  // running until killed
  }
  ::close(ready[1]);
  int64_t id = 0;
  const ssize_t got = ::read(ready[0], &id, sizeof id);
  ::close(ready[0]);
  if (got != sizeof id) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
    FAIL() << "the child did not begin its mission";
  }

  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  WriteSomething(*store);
  EXPECT_TRUE(Load(*store, id).ended_at.empty()) << "the child still runs";

  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_TRUE(Load(*store, id).ended_at.empty()) << "only a write closes it";
  WriteSomething(*store);
  EXPECT_EQ(Load(*store, id).end, MissionEnd::kInterrupted);
  RawDb raw(path);
  EXPECT_EQ(raw.QueryInt("SELECT count(*) FROM missions WHERE end_status = 'interrupted' "
                         "AND ended_at IS NOT NULL"),
            1);
}

TEST(MissionEnd, ReadOnlyStoresCloseNothingAndMakeNoLockFile) {
  TempDir dir;
  const std::string path = dir.File("read_only.db");
  {
    auto store = OpenOrDie(path);
    ASSERT_NE(store, nullptr);
    ASSERT_OK(store->BeginMission(SimulateMission()));
  }
  std::filesystem::remove(path + "-lock");
  SqliteStoreOptions options;
  options.read_only = true;
  auto store = OpenOrDie(path, options);
  ASSERT_NE(store, nullptr);
  auto missions = store->Missions();
  ASSERT_OK(missions);
  ASSERT_EQ(missions->size(), 1u);
  EXPECT_FALSE((*missions)[0].end.has_value());
  EXPECT_FALSE(std::filesystem::exists(path + "-lock"));
}

TEST(MissionEnd, AnUnknownStoredEndIsADatabaseError) {
  TempDir dir;
  const std::string path = dir.File("bad_end.db");
  ASSERT_NE(OpenOrDie(path), nullptr);
  {
    RawDb raw(path);
    // Bypasses the CHECK constraint, as a damaged file could.
    ASSERT_EQ(
        raw.Exec("PRAGMA ignore_check_constraints = ON; INSERT INTO missions (kind, "
                 "robot, library_path, context, started_at, ended_at, end_status) "
                 "VALUES ('chat', 'r', '', '', 't', 't', 'exploded')"),
        SQLITE_OK)
        << raw.last_error();
  }
  auto store = OpenOrDie(path);
  ASSERT_NE(store, nullptr);
  auto mission = store->LoadMission(1);
  ASSERT_FALSE(mission.has_value());
  EXPECT_EQ(mission.error().code, ErrorCode::kDatabase);
  EXPECT_THAT(mission.error().message, HasSubstr("exploded"));
}

}  // namespace
}  // namespace selfassess
