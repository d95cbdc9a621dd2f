// Round trips of every record type through a real database file, the not-found and
// bad-record errors of each method, and calls from several threads.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "data/sqlite_experience_store.h"
#include "tests/data/store_test_support.h"

namespace selfassess {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing_support::Ctx;
using testing_support::Obs;
using testing_support::OpenOrDie;
using testing_support::TempDir;

const std::regex kTimestamp(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z)");

class ExperienceStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    store_ = OpenOrDie(dir_.File("experience.db"));
    ASSERT_NE(store_, nullptr);
  }

  int64_t NewMission() {
    MissionRecord mission;
    mission.kind = "demo";
    mission.robot = "nao (simulated)";
    auto id = store_->BeginMission(mission);
    EXPECT_TRUE(id.has_value());
    return id.value_or(0);
  }

  int64_t NewGoal(int64_t mission_id) {
    GoalRecord goal;
    goal.mission_id = mission_id;
    goal.goal = "dance";
    auto id = store_->InsertGoal(goal);
    EXPECT_TRUE(id.has_value());
    return id.value_or(0);
  }

  TempDir dir_;
  std::unique_ptr<SqliteExperienceStore> store_;
};

TEST_F(ExperienceStoreTest, MissionRoundTrip) {
  MissionRecord mission;
  mission.kind = "simulate";
  mission.robot = "nao (simulated)";
  mission.library_path = "nao/library.yaml";
  mission.context = Ctx({"floor=carpet", "battery=0.4"});
  mission.seed = (uint64_t{1} << 63) + 5;  // beyond int64: stored bit for bit
  mission.started_at = "ignored";
  auto id = store_->BeginMission(mission);
  ASSERT_OK(id);

  auto loaded = store_->LoadMission(*id);
  ASSERT_OK(loaded);
  EXPECT_EQ(loaded->id, *id);
  EXPECT_EQ(loaded->kind, "simulate");
  EXPECT_EQ(loaded->robot, "nao (simulated)");
  EXPECT_EQ(loaded->library_path, "nao/library.yaml");
  EXPECT_EQ(loaded->context, mission.context);
  EXPECT_EQ(loaded->seed, mission.seed);
  EXPECT_TRUE(std::regex_match(loaded->started_at, kTimestamp)) << loaded->started_at;
  EXPECT_EQ(loaded->ended_at, "");

  ASSERT_OK(store_->EndMission(*id, MissionEnd::kCompleted));
  loaded = store_->LoadMission(*id);
  ASSERT_OK(loaded);
  EXPECT_TRUE(std::regex_match(loaded->ended_at, kTimestamp)) << loaded->ended_at;
  EXPECT_GE(loaded->ended_at, loaded->started_at);
}

TEST_F(ExperienceStoreTest, MissionWithoutSeedHasNoSeed) {
  auto loaded = store_->LoadMission(NewMission());
  ASSERT_OK(loaded);
  EXPECT_FALSE(loaded->seed.has_value());
  EXPECT_TRUE(loaded->context.empty());
}

TEST_F(ExperienceStoreTest, LatestMissionAndMissionsInOrder) {
  auto none = store_->LatestMission();
  ASSERT_FALSE(none.has_value());
  EXPECT_EQ(none.error().code, ErrorCode::kNotFound);

  const int64_t first = NewMission();
  const int64_t second = NewMission();
  EXPECT_LT(first, second);
  auto latest = store_->LatestMission();
  ASSERT_OK(latest);
  EXPECT_EQ(latest->id, second);
  auto missions = store_->Missions();
  ASSERT_OK(missions);
  ASSERT_EQ(missions->size(), 2u);
  EXPECT_EQ((*missions)[0].id, first);
  EXPECT_EQ((*missions)[1].id, second);
}

TEST_F(ExperienceStoreTest, UnknownMissionIsNotFound) {
  auto loaded = store_->LoadMission(42);
  ASSERT_FALSE(loaded.has_value());
  EXPECT_EQ(loaded.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(loaded.error().message, HasSubstr("mission 42"));
  auto ended = store_->EndMission(42, MissionEnd::kCompleted);
  ASSERT_FALSE(ended.has_value());
  EXPECT_EQ(ended.error().code, ErrorCode::kNotFound);
}

TEST_F(ExperienceStoreTest, BadMissionKindIsRejectedAndNothingWritten) {
  MissionRecord mission;
  mission.kind = "party";
  auto id = store_->BeginMission(mission);
  ASSERT_FALSE(id.has_value());
  EXPECT_EQ(id.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(id.error().message, HasSubstr("party"));
  auto missions = store_->Missions();
  ASSERT_OK(missions);
  EXPECT_TRUE(missions->empty());
}

TEST_F(ExperienceStoreTest, GoalRoundTripAndUpdate) {
  const int64_t mission_id = NewMission();
  GoalRecord goal;
  goal.mission_id = mission_id;
  goal.goal = "danced(self)";
  goal.priority = 3;
  goal.status = "pending";
  goal.submitted_s = 1.5;
  auto id = store_->InsertGoal(goal);
  ASSERT_OK(id);

  goal.id = *id;
  goal.status = "satisfied";
  goal.started_s = 2.0;
  goal.ended_s = 9.25;
  goal.justification = "every step succeeded";
  goal.priority = 5;
  ASSERT_OK(store_->UpdateGoal(goal));

  auto goals = store_->GoalsOf(mission_id);
  ASSERT_OK(goals);
  ASSERT_EQ(goals->size(), 1u);
  const GoalRecord& loaded = goals->front();
  EXPECT_EQ(loaded.id, *id);
  EXPECT_EQ(loaded.mission_id, mission_id);
  EXPECT_EQ(loaded.goal, "danced(self)");
  EXPECT_EQ(loaded.priority, 5);
  EXPECT_EQ(loaded.status, "satisfied");
  EXPECT_EQ(loaded.submitted_s, 1.5);
  EXPECT_EQ(loaded.started_s, 2.0);
  EXPECT_EQ(loaded.ended_s, 9.25);
  EXPECT_EQ(loaded.justification, "every step succeeded");

  auto other = store_->GoalsOf(mission_id + 100);
  ASSERT_OK(other);
  EXPECT_TRUE(other->empty());
}

TEST_F(ExperienceStoreTest, GoalErrors) {
  GoalRecord goal;
  goal.mission_id = 77;
  goal.goal = "dance";
  auto orphan = store_->InsertGoal(goal);
  ASSERT_FALSE(orphan.has_value());
  EXPECT_EQ(orphan.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(orphan.error().message, HasSubstr("mission 77"));

  goal.mission_id = NewMission();
  goal.status = "sleeping";
  auto bad = store_->InsertGoal(goal);
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().code, ErrorCode::kInvalidArgument);

  goal.status = "active";
  goal.id = 999;
  auto missing = store_->UpdateGoal(goal);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);
  auto goals = store_->GoalsOf(goal.mission_id);
  ASSERT_OK(goals);
  EXPECT_TRUE(goals->empty());
}

TEST_F(ExperienceStoreTest, NodeRoundTripParentsBeforeChildren) {
  const int64_t goal_id = NewGoal(NewMission());
  NodeRecord root;
  root.goal_id = goal_id;
  root.kind = "control";
  root.signature = "dance";
  root.status = "running";
  auto root_id = store_->InsertNode(root);
  ASSERT_OK(root_id);

  NodeRecord step;
  step.goal_id = goal_id;
  step.parent_id = *root_id;
  step.ordinal = 1;
  step.kind = "action";
  step.signature = "raise(arms)";
  step.arguments = R"({"part":"arms"})";
  step.context = Ctx({"floor=carpet"});
  step.status = "running";
  step.start_s = 3.0;
  auto step_id = store_->InsertNode(step);
  ASSERT_OK(step_id);

  step.id = *step_id;
  step.status = "failed";
  step.outcome = Outcome::kTimeout;
  step.end_s = 8.5;
  step.duration_s = 5.5;
  step.justification = "operating condition standing(self) stopped holding";
  ASSERT_OK(store_->UpdateNode(step));

  auto nodes = store_->NodesOf(goal_id);
  ASSERT_OK(nodes);
  ASSERT_EQ(nodes->size(), 2u);
  const NodeRecord& first = (*nodes)[0];
  EXPECT_EQ(first.id, *root_id);
  EXPECT_FALSE(first.parent_id.has_value());
  EXPECT_EQ(first.kind, "control");
  EXPECT_EQ(first.arguments, "{}");  // "" is stored as the empty object
  EXPECT_FALSE(first.outcome.has_value());

  const NodeRecord& second = (*nodes)[1];
  EXPECT_EQ(second.id, *step_id);
  EXPECT_EQ(second.goal_id, goal_id);
  EXPECT_EQ(second.parent_id, *root_id);
  EXPECT_EQ(second.ordinal, 1);
  EXPECT_EQ(second.kind, "action");
  EXPECT_EQ(second.signature, "raise(arms)");
  EXPECT_EQ(second.arguments, R"({"part":"arms"})");
  EXPECT_EQ(second.context, Ctx({"floor=carpet"}));
  EXPECT_EQ(second.status, "failed");
  EXPECT_EQ(second.outcome, Outcome::kTimeout);
  EXPECT_EQ(second.start_s, 3.0);
  EXPECT_EQ(second.end_s, 8.5);
  EXPECT_EQ(second.duration_s, 5.5);
  EXPECT_EQ(second.justification, "operating condition standing(self) stopped holding");
}

TEST_F(ExperienceStoreTest, NodeErrors) {
  const int64_t mission_id = NewMission();
  const int64_t goal_a = NewGoal(mission_id);
  const int64_t goal_b = NewGoal(mission_id);
  NodeRecord node;
  node.goal_id = goal_a;
  node.kind = "action";
  node.signature = "look(left)";
  auto in_a = store_->InsertNode(node);
  ASSERT_OK(in_a);

  NodeRecord cross = node;
  cross.goal_id = goal_b;
  cross.parent_id = *in_a;
  auto crossed = store_->InsertNode(cross);
  ASSERT_FALSE(crossed.has_value());
  EXPECT_EQ(crossed.error().code, ErrorCode::kInvalidArgument);

  NodeRecord orphan = node;
  orphan.parent_id = 555;
  auto orphaned = store_->InsertNode(orphan);
  ASSERT_FALSE(orphaned.has_value());
  EXPECT_EQ(orphaned.error().code, ErrorCode::kNotFound);

  NodeRecord bad_arguments = node;
  bad_arguments.arguments = "[1, 2]";
  auto not_object = store_->InsertNode(bad_arguments);
  ASSERT_FALSE(not_object.has_value());
  EXPECT_EQ(not_object.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(not_object.error().message, HasSubstr("JSON object"));

  NodeRecord negative = node;
  negative.id = *in_a;
  negative.duration_s = -1.0;
  auto rejected = store_->UpdateNode(negative);
  ASSERT_FALSE(rejected.has_value());
  EXPECT_EQ(rejected.error().code, ErrorCode::kInvalidArgument);

  NodeRecord unknown = node;
  unknown.id = 4242;
  auto missing = store_->UpdateNode(unknown);
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().code, ErrorCode::kNotFound);

  auto nodes_a = store_->NodesOf(goal_a);
  auto nodes_b = store_->NodesOf(goal_b);
  ASSERT_OK(nodes_a);
  ASSERT_OK(nodes_b);
  EXPECT_EQ(nodes_a->size(), 1u);
  EXPECT_TRUE(nodes_b->empty());
  EXPECT_FALSE((*nodes_a)[0].duration_s.has_value());
}

TEST_F(ExperienceStoreTest, PredictionRoundTrip) {
  const int64_t mission_id = NewMission();
  const int64_t goal_id = NewGoal(mission_id);
  PredictionRecord prediction;
  prediction.mission_id = mission_id;
  prediction.goal_id = goal_id;
  prediction.signature = "dance";
  prediction.context = Ctx({"floor=carpet"});
  prediction.clock_s = 0.5;
  prediction.mean = 0.72;
  prediction.sd = 0.08;
  prediction.level = 0.9;
  prediction.lower = 0.58;
  prediction.upper = 0.84;
  prediction.alpha = 21.6;
  prediction.beta = 8.4;
  prediction.source = "signature x context";
  prediction.n = 28;
  prediction.model_state = R"({"prior":{"alpha":2,"beta":2},"successes":19.6})";
  auto id = store_->RecordPrediction(prediction);
  ASSERT_OK(id);

  auto predictions = store_->PredictionsOf(mission_id);
  ASSERT_OK(predictions);
  ASSERT_EQ(predictions->size(), 1u);
  const PredictionRecord& loaded = predictions->front();
  EXPECT_EQ(loaded.id, *id);
  EXPECT_EQ(loaded.mission_id, mission_id);
  EXPECT_EQ(loaded.goal_id, goal_id);
  EXPECT_FALSE(loaded.node_id.has_value());
  EXPECT_EQ(loaded.signature, "dance");
  EXPECT_EQ(loaded.context, prediction.context);
  EXPECT_EQ(loaded.clock_s, 0.5);
  EXPECT_TRUE(std::regex_match(loaded.made_at, kTimestamp)) << loaded.made_at;
  EXPECT_EQ(loaded.mean, 0.72);
  EXPECT_EQ(loaded.sd, 0.08);
  EXPECT_EQ(loaded.level, 0.9);
  EXPECT_EQ(loaded.lower, 0.58);
  EXPECT_EQ(loaded.upper, 0.84);
  EXPECT_EQ(loaded.alpha, 21.6);
  EXPECT_EQ(loaded.beta, 8.4);
  EXPECT_EQ(loaded.source, "signature x context");
  EXPECT_EQ(loaded.n, 28);
  EXPECT_EQ(loaded.model_state, prediction.model_state);
}

TEST_F(ExperienceStoreTest, BadPredictionIsRejected) {
  PredictionRecord prediction;
  prediction.signature = "dance";
  prediction.mean = 1.5;
  auto id = store_->RecordPrediction(prediction);
  ASSERT_FALSE(id.has_value());
  EXPECT_EQ(id.error().code, ErrorCode::kInvalidArgument);
  prediction.mean = 0.5;
  prediction.node_id = 31;
  id = store_->RecordPrediction(prediction);
  ASSERT_FALSE(id.has_value());
  EXPECT_EQ(id.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(testing_support::CountRows(store_->path(), "predictions"), 0);
}

TEST_F(ExperienceStoreTest, ExecutionRoundTrip) {
  const int64_t mission_id = NewMission();
  NodeRecord node;
  node.goal_id = NewGoal(mission_id);
  node.kind = "action";
  node.signature = "raise(arms)";
  auto node_id = store_->InsertNode(node);
  ASSERT_OK(node_id);

  ExecutionRecord execution(
      Obs("raise(arms)", Outcome::kSuccess, 2.25, {"floor=carpet"}));
  execution.mission_id = mission_id;
  execution.node_id = *node_id;
  auto id = store_->RecordExecution(execution);
  ASSERT_OK(id);
  ASSERT_OK(
      store_->RecordExecution(ExecutionRecord(Obs("look(left)", Outcome::kFailure))));

  auto executions = store_->ExecutionsOf(mission_id);
  ASSERT_OK(executions);
  ASSERT_EQ(executions->size(), 1u);  // the second was recorded outside the mission
  const ExecutionRecord& loaded = executions->front();
  EXPECT_EQ(loaded.id, *id);
  EXPECT_EQ(loaded.observation.signature.key(), "raise(arms)");
  EXPECT_EQ(loaded.observation.context, Ctx({"floor=carpet"}));
  EXPECT_EQ(loaded.observation.outcome, Outcome::kSuccess);
  EXPECT_EQ(loaded.observation.duration_s, 2.25);
  EXPECT_EQ(loaded.mission_id, mission_id);
  EXPECT_EQ(loaded.node_id, *node_id);
  EXPECT_TRUE(std::regex_match(loaded.recorded_at, kTimestamp)) << loaded.recorded_at;
}

TEST_F(ExperienceStoreTest, ExecutionOfUnknownMissionIsNotFound) {
  ExecutionRecord execution(Obs("raise(arms)", Outcome::kSuccess, 1.0));
  execution.mission_id = 9;
  auto id = store_->RecordExecution(execution);
  ASSERT_FALSE(id.has_value());
  EXPECT_EQ(id.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(testing_support::CountRows(store_->path(), "executions"), 0);
}

TEST_F(ExperienceStoreTest, ModelSnapshotRoundTripSortedAndReplaced) {
  const int64_t mission_id = NewMission();
  auto row = [&](std::string phase, std::string signature, double mean) {
    ModelSnapshotRow snapshot;
    snapshot.mission_id = mission_id;
    snapshot.phase = std::move(phase);
    snapshot.signature = std::move(signature);
    snapshot.context = Ctx({"floor=carpet"});
    snapshot.mean = mean;
    snapshot.sd = 0.1;
    snapshot.lower = 0.2;
    snapshot.upper = 0.9;
    snapshot.level = 0.95;
    snapshot.alpha = 3;
    snapshot.beta = 2;
    snapshot.n = 3;
    snapshot.source = "prior";
    return snapshot;
  };
  const std::vector<ModelSnapshotRow> rows = {row("before", "raise(arms)", 0.6),
                                              row("before", "look(left)", 0.8),
                                              row("after", "raise(arms)", 0.7)};
  ASSERT_OK(store_->SaveModelSnapshot(rows));

  auto before = store_->ModelSnapshot(mission_id, "before");
  ASSERT_OK(before);
  ASSERT_EQ(before->size(), 2u);
  EXPECT_EQ((*before)[0].signature, "look(left)");  // sorted by signature
  EXPECT_EQ((*before)[1].signature, "raise(arms)");
  EXPECT_EQ((*before)[1].mean, 0.6);
  EXPECT_EQ((*before)[1].context, Ctx({"floor=carpet"}));
  EXPECT_EQ((*before)[1].sd, 0.1);
  EXPECT_EQ((*before)[1].lower, 0.2);
  EXPECT_EQ((*before)[1].upper, 0.9);
  EXPECT_EQ((*before)[1].level, 0.95);
  EXPECT_EQ((*before)[1].alpha, 3);
  EXPECT_EQ((*before)[1].beta, 2);
  EXPECT_EQ((*before)[1].n, 3);
  EXPECT_EQ((*before)[1].source, "prior");
  EXPECT_EQ((*before)[1].phase, "before");

  const std::vector<ModelSnapshotRow> again = {row("after", "raise(arms)", 0.75)};
  ASSERT_OK(store_->SaveModelSnapshot(again));
  auto after = store_->ModelSnapshot(mission_id, "after");
  ASSERT_OK(after);
  ASSERT_EQ(after->size(), 1u);
  EXPECT_EQ((*after)[0].mean, 0.75);
}

TEST_F(ExperienceStoreTest, BadSnapshotRowWritesNoRow) {
  const int64_t mission_id = NewMission();
  ModelSnapshotRow good;
  good.mission_id = mission_id;
  good.phase = "before";
  good.signature = "raise(arms)";
  ModelSnapshotRow bad = good;
  bad.phase = "during";
  const std::vector<ModelSnapshotRow> rows = {good, bad};
  auto saved = store_->SaveModelSnapshot(rows);
  ASSERT_FALSE(saved.has_value());
  EXPECT_EQ(saved.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(saved.error().message, HasSubstr("row 2 of 2"));
  EXPECT_EQ(testing_support::CountRows(store_->path(), "model_snapshots"), 0);
}

TEST_F(ExperienceStoreTest, CallsFromSeveralThreads) {
  const int64_t mission_id = NewMission();
  constexpr int kThreads = 4;
  constexpr int kPerThread = 25;
  std::vector<std::thread> threads;
  std::vector<int> failures(kThreads, 0);
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kPerThread; ++i) {
        ExecutionRecord execution(Obs("raise(arms)",
                                      i % 2 ? Outcome::kSuccess : Outcome::kFailure,
                                      1.0 + t, {"thread=t" + std::to_string(t)}));
        execution.mission_id = mission_id;
        if (!store_->RecordExecution(execution)) ++failures[t];
        if (!store_->ExecutionsOf(mission_id)) ++failures[t];
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_THAT(failures, ElementsAre(0, 0, 0, 0));
  auto executions = store_->ExecutionsOf(mission_id);
  ASSERT_OK(executions);
  EXPECT_EQ(executions->size(), static_cast<std::size_t>(kThreads * kPerThread));
  EXPECT_EQ(testing_support::CountRows(store_->path(), "contexts"), kThreads);
}

}  // namespace
}  // namespace selfassess
