// Tests of the mission report against a real SQLite experience store on a temporary
// file: a mission built by hand (goals, execution-tree nodes, predictions, executions,
// model snapshots), rendered as Markdown and JSON, and written to disk.
#include "notebooks-free-reports/mission_report.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "data/sqlite_experience_store.h"

namespace selfassess {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

// Fails the test with the error's message when `result` holds an error.
template <typename T>
T Unwrap(Result<T> result) {
  EXPECT_TRUE(result.has_value()) << result.error().message;
  if (!result) return T{};
  return std::move(*result);
}
void Unwrap(Result<void> result) {
  EXPECT_TRUE(result.has_value()) << result.error().message;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream content;
  content << in.rdbuf();
  return content.str();
}

Context MakeContext(const std::string& canonical) {
  auto context = Context::ParseCanonical(canonical);
  EXPECT_TRUE(context.has_value());
  return context.value_or(Context{});
}

class MissionReportTest : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() /
            UniqueName(std::string("selfassess-reports-") + info->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
    auto store = SqliteExperienceStore::Open((root_ / "experience.db").string());
    ASSERT_TRUE(store.has_value()) << store.error().message;
    store_ = std::move(*store);
  }

  void TearDown() override {
    store_.reset();
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  // A name no other test process uses at the same time.
  static std::string UniqueName(const std::string& prefix) {
    return prefix + "-" + std::to_string(::getpid());
  }

  int64_t Begin(const std::string& context, std::optional<uint64_t> seed) {
    MissionRecord mission;
    mission.kind = "demo";
    mission.robot = "nao (simulated)";
    mission.library_path = "nao/library/nao.yaml";
    mission.context = MakeContext(context);
    mission.seed = seed;
    return Unwrap(store_->BeginMission(mission));
  }

  int64_t Goal(int64_t mission, const std::string& text, const std::string& status,
               const std::string& justification) {
    GoalRecord goal;
    goal.mission_id = mission;
    goal.goal = text;
    goal.priority = 2;
    goal.status = status;
    goal.submitted_s = 0.0;
    goal.started_s = 0.5;
    goal.ended_s = 12.25;
    goal.justification = justification;
    return Unwrap(store_->InsertGoal(goal));
  }

  int64_t Node(int64_t goal, std::optional<int64_t> parent, int ordinal, const std::string& kind,
               const std::string& signature, const std::string& status,
               std::optional<Outcome> outcome, std::optional<double> duration_s,
               const std::string& justification) {
    NodeRecord node;
    node.goal_id = goal;
    node.parent_id = parent;
    node.ordinal = ordinal;
    node.kind = kind;
    node.signature = signature;
    node.status = status;
    node.outcome = outcome;
    if (duration_s) {
      node.start_s = 1.0;
      node.end_s = 1.0 + *duration_s;
    }
    node.duration_s = duration_s;
    node.justification = justification;
    return Unwrap(store_->InsertNode(node));
  }

  void Predict(int64_t mission, int64_t goal, int64_t node, const std::string& signature,
               double mean, double lower, double upper, double n) {
    PredictionRecord prediction;
    prediction.mission_id = mission;
    prediction.goal_id = goal;
    prediction.node_id = node;
    prediction.signature = signature;
    prediction.mean = mean;
    prediction.sd = 0.1;
    prediction.level = 0.9;
    prediction.lower = lower;
    prediction.upper = upper;
    prediction.alpha = 4.5;
    prediction.beta = 0.5;
    prediction.source = "prior";
    prediction.n = n;
    Unwrap(store_->RecordPrediction(prediction));
  }

  void Execute(int64_t mission, std::optional<int64_t> node, const std::string& signature,
               Outcome outcome, double duration_s) {
    auto parsed = Signature::Parse(signature);
    ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
    ExecutionRecord execution(Observation{*parsed, Context{}, outcome, duration_s});
    execution.mission_id = mission;
    execution.node_id = node;
    Unwrap(store_->RecordExecution(execution));
  }

  static ModelSnapshotRow Row(int64_t mission, const std::string& phase,
                              const std::string& signature, double mean, double lower,
                              double upper, double n) {
    ModelSnapshotRow row;
    row.mission_id = mission;
    row.phase = phase;
    row.signature = signature;
    row.mean = mean;
    row.sd = 0.1;
    row.lower = lower;
    row.upper = upper;
    row.level = 0.9;
    row.alpha = 1.0;
    row.beta = 1.0;
    row.n = n;
    row.source = "signature";
    return row;
  }

  // The demonstration-like mission: dance satisfied (two steps), fetch(cup) failed
  // (a grasp that fails under a control node), one execution outside any tree, and
  // model snapshots before and after.
  int64_t BuildDemoMission() {
    const int64_t mission = Begin("", 42);
    const int64_t dance = Goal(mission, "dance", "satisfied", "all steps succeeded");
    const int64_t dance_root = Node(dance, std::nullopt, 0, "action", "dance", "succeeded",
                                    Outcome::kSuccess, 11.75, "post-conditions hold");
    const int64_t raise = Node(dance, dance_root, 0, "action", "raise(arms)", "succeeded",
                               Outcome::kSuccess, 1.234, "");
    const int64_t lower = Node(dance, dance_root, 1, "action", "lower(arms)", "succeeded",
                               Outcome::kSuccess, 0.98, "");
    Predict(mission, dance, dance_root, "dance", 0.9, 0.63, 1.0, 0.0);
    Predict(mission, dance, raise, "raise(arms)", 0.5, 0.05, 0.95, 0.0);
    Predict(mission, dance, lower, "lower(arms)", 0.75, 0.4, 0.98, 2.0);
    Execute(mission, raise, "raise(arms)", Outcome::kSuccess, 1.234);
    Execute(mission, lower, "lower(arms)", Outcome::kSuccess, 0.98);
    Execute(mission, dance_root, "dance", Outcome::kSuccess, 11.75);

    const int64_t fetch = Goal(mission, "fetch(cup)", "failed", "step grasp(cup) failed");
    const int64_t fetch_root = Node(fetch, std::nullopt, 0, "action", "fetch(cup)", "failed",
                                    Outcome::kFailure, 3.5, "step grasp(cup) failed");
    const int64_t sequence =
        Node(fetch, fetch_root, 0, "control", "sequence", "failed", std::nullopt, 3.5, "");
    Node(fetch, sequence, 0, "condition", "reachable(cup)", "succeeded", std::nullopt, 0.0,
         "holds");
    const int64_t grasp = Node(fetch, sequence, 1, "action", "grasp(cup)", "failed",
                               Outcome::kFailure, 2.5,
                               "post-condition holding(cup) | gripper(closed) not observed");
    Node(fetch, sequence, 2, "action", "lift(cup)", "pending", std::nullopt, std::nullopt, "");
    Predict(mission, fetch, fetch_root, "fetch(cup)", 0.6, 0.3, 0.85, 1.0);
    Predict(mission, fetch, grasp, "grasp(cup)", 0.7, 0.4, 0.9, 3.0);
    Execute(mission, grasp, "grasp(cup)", Outcome::kFailure, 2.5);
    Execute(mission, fetch_root, "fetch(cup)", Outcome::kFailure, 3.5);
    Execute(mission, std::nullopt, "wave(hand)", Outcome::kSuccess, 2.0);

    const std::vector<ModelSnapshotRow> before = {
        Row(mission, "before", "dance", 0.9, 0.63, 1.0, 0.0),
        Row(mission, "before", "raise(arms)", 0.5, 0.05, 0.95, 0.0),
    };
    const std::vector<ModelSnapshotRow> after = {
        Row(mission, "after", "raise(arms)", 2.0 / 3.0, 0.2, 0.98, 1.0),
        Row(mission, "after", "dance", 5.5 / 6.0, 0.68, 1.0, 1.0),
        Row(mission, "after", "grasp(cup)", 1.0 / 3.0, 0.02, 0.8, 1.0),
    };
    Unwrap(store_->SaveModelSnapshot(before));
    Unwrap(store_->SaveModelSnapshot(after));
    Unwrap(store_->EndMission(mission, MissionEnd::kCompleted));
    return mission;
  }

  fs::path root_;
  std::unique_ptr<SqliteExperienceStore> store_;
};

TEST_F(MissionReportTest, MarkdownHasTitleSummaryAndFooter) {
  const int64_t mission = BuildDemoMission();
  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  const std::string md = RenderMarkdown(report);
  EXPECT_THAT(md, HasSubstr("# Mission " + std::to_string(mission) + ": demo\n"));
  EXPECT_THAT(md, HasSubstr("- Robot: nao (simulated)\n"));
  EXPECT_THAT(md, HasSubstr("- Library: nao/library/nao.yaml\n"));
  EXPECT_THAT(md, HasSubstr("- Context: none\n"));
  EXPECT_THAT(md, HasSubstr("- Seed: 42\n"));
  EXPECT_THAT(md, HasSubstr("- Started: " + report.mission.started_at));
  EXPECT_THAT(md, HasSubstr("- Ended: " + report.mission.ended_at));
  EXPECT_FALSE(report.mission.ended_at.empty());
  EXPECT_THAT(md, HasSubstr("- Goals: 1 satisfied, 1 failed, 0 canceled (2 in all)\n"));
  // raise, lower, grasp ran; the roots and the pending lift(cup) do not count.
  EXPECT_THAT(md, HasSubstr("- Steps run: 3\n"));
  EXPECT_THAT(md, HasSubstr("- Execution outcomes recorded: 6\n"));
  EXPECT_THAT(md, HasSubstr("## Goals\n"));
  EXPECT_THAT(md, HasSubstr("## What was learned\n"));
  EXPECT_THAT(md, HasSubstr("## Calibration of this mission's predictions\n"));
  EXPECT_THAT(md, HasSubstr("Every number above is traced in the experience store: tables "
                            "missions, goals, nodes, predictions, executions, "
                            "model_snapshots.\n"));
}

TEST_F(MissionReportTest, MarkdownShowsEachGoalWithItsPredictionAndTree) {
  const int64_t mission = BuildDemoMission();
  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  ASSERT_EQ(report.goals.size(), 2u);
  const std::string md = RenderMarkdown(report);
  const std::string dance_id = std::to_string(report.goals[0].goal.id);
  const std::string fetch_id = std::to_string(report.goals[1].goal.id);
  EXPECT_THAT(md, HasSubstr("### Goal " + dance_id + ": dance (satisfied)\n"));
  EXPECT_THAT(md, HasSubstr("### Goal " + fetch_id + ": fetch(cup) (failed)\n"));
  EXPECT_THAT(md, HasSubstr("- Priority: 2\n"));
  EXPECT_THAT(md, HasSubstr("submitted at t = 0 s, started at t = 0.5 s, ended at t = 12.25 s; "
                            "duration 11.8 s"));
  EXPECT_THAT(md, HasSubstr("- Justification: all steps succeeded\n"));
  EXPECT_THAT(md, HasSubstr("- Predicted before it started: P(success) 0.9, 90% interval "
                            "[0.63, 1], source prior, n = 0"));
  EXPECT_THAT(md, HasSubstr("| step | kind | status | outcome | duration | predicted "
                            "P(success) | justification |\n"));
  EXPECT_THAT(md, HasSubstr("| dance | action | succeeded | success | 11.8 s | 0.9 | "
                            "post-conditions hold |\n"));
  EXPECT_THAT(md, HasSubstr("| · raise(arms) | action | succeeded | success | 1.23 s | 0.5 | — |\n"));
  EXPECT_THAT(md, HasSubstr("| · lower(arms) | action | succeeded | success | 0.98 s | 0.75 | — |\n"));
  EXPECT_THAT(md, HasSubstr("| · sequence | control | failed | — | 3.5 s | — | — |\n"));
  EXPECT_THAT(md, HasSubstr("| · · reachable(cup) | condition | succeeded | — | 0 s | — | holds |\n"));
  // The failed step's justification, with its '|' escaped.
  EXPECT_THAT(md, HasSubstr("| · · grasp(cup) | action | failed | failure | 2.5 s | 0.7 | "
                            "post-condition holding(cup) \\| gripper(closed) not observed |\n"));
  EXPECT_THAT(md, Not(HasSubstr("holding(cup) | gripper")));
  EXPECT_THAT(md, HasSubstr("| · · lift(cup) | action | pending | — | — | — | — |\n"));
  // Tree order: the condition (ordinal 0) comes before the grasp (ordinal 1).
  EXPECT_LT(md.find("reachable(cup)"), md.find("· · grasp(cup)"));
  // The execution without a node is listed apart.
  EXPECT_THAT(md, HasSubstr("## Executions outside the goals' trees\n"));
  EXPECT_THAT(md, HasSubstr("| wave(hand) | none | success | 2 s |\n"));
}

TEST_F(MissionReportTest, MarkdownSaysWhatWasLearned) {
  const int64_t mission = BuildDemoMission();
  const std::string md = RenderMarkdown(Unwrap(BuildMissionReport(*store_, mission)));
  EXPECT_THAT(md, HasSubstr("| action | context | before | after | change in mean |\n"));
  EXPECT_THAT(md, HasSubstr("| dance | none | 0.9, 90% interval [0.63, 1], n = 0 | 0.91667, "
                            "90% interval [0.68, 1], n = 1 | +0.01667 |\n"));
  EXPECT_THAT(md, HasSubstr("| raise(arms) | none | 0.5, 90% interval [0.05, 0.95], n = 0 | "
                            "0.66667, 90% interval [0.2, 0.98], n = 1 | +0.16667 |\n"));
  EXPECT_THAT(md, HasSubstr("| grasp(cup) | none | — | 0.33333, 90% interval [0.02, 0.8], "
                            "n = 1 | — |\n"));
  // Sorted by signature: dance, grasp(cup), raise(arms).
  const size_t learned = md.find("## What was learned");
  EXPECT_LT(md.find("| dance | none | 0.9", learned), md.find("| grasp(cup) | none", learned));
  EXPECT_LT(md.find("| grasp(cup) | none", learned), md.find("| raise(arms) | none", learned));
}

TEST_F(MissionReportTest, CalibrationOfKnownPredictions) {
  // Predictions 0.9 (success) and 0.5 (failure): Brier ((0.1)^2 + (0.5)^2) / 2 = 0.13,
  // log loss -(ln 0.9 + ln 0.5) / 2.
  const int64_t mission = Begin("floor=carpet", std::nullopt);
  const int64_t goal = Goal(mission, "dance", "failed", "step look(left) failed");
  const int64_t root = Node(goal, std::nullopt, 0, "action", "dance", "failed",
                            Outcome::kFailure, 2.0, "step look(left) failed");
  const int64_t raise =
      Node(goal, root, 0, "action", "raise(arms)", "succeeded", Outcome::kSuccess, 1.0, "");
  const int64_t look =
      Node(goal, root, 1, "action", "look(left)", "failed", Outcome::kFailure, 1.0, "blocked");
  const int64_t canceled =
      Node(goal, root, 2, "action", "look(right)", "canceled", Outcome::kCanceled, 0.1, "");
  Predict(mission, goal, raise, "raise(arms)", 0.9, 0.6, 1.0, 4.0);
  Predict(mission, goal, look, "look(left)", 0.5, 0.1, 0.9, 0.0);
  Predict(mission, goal, canceled, "look(right)", 0.8, 0.5, 1.0, 0.0);  // no known outcome
  PredictionRecord unattached;
  unattached.mission_id = mission;
  unattached.signature = "dance";
  unattached.mean = 0.1;
  Unwrap(store_->RecordPrediction(unattached));  // no node: no outcome

  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  const MissionCalibration calibration = CalibrationOf(report);
  EXPECT_EQ(calibration.predictions, 4);
  EXPECT_EQ(calibration.count, 2);
  EXPECT_EQ(calibration.successes, 1);
  EXPECT_NEAR(calibration.mean_predicted, 0.7, 1e-12);
  EXPECT_NEAR(calibration.observed_rate, 0.5, 1e-12);
  EXPECT_NEAR(calibration.brier, 0.13, 1e-12);
  EXPECT_NEAR(calibration.log_loss, -(std::log(0.9) + std::log(0.5)) / 2.0, 1e-12);

  const std::string md = RenderMarkdown(report);
  EXPECT_THAT(md, HasSubstr("- Context: floor=carpet\n"));
  EXPECT_THAT(md, Not(HasSubstr("- Seed:")));
  EXPECT_THAT(md, HasSubstr("- Ended: not yet"));
  EXPECT_THAT(md, HasSubstr("- Predictions with a known outcome: 2 (of 4 recorded)\n"));
  EXPECT_THAT(md, HasSubstr("- Mean predicted P(success): 0.7\n"));
  EXPECT_THAT(md, HasSubstr("- Observed success rate: 0.5 (1 of 2)\n"));
  EXPECT_THAT(md, HasSubstr("- Brier score: 0.13 "));
  EXPECT_THAT(md, HasSubstr("- Log loss: 0.39925 "));
  EXPECT_THAT(md, HasSubstr("One mission is too few predictions for a calibration verdict"));
  EXPECT_THAT(md, HasSubstr("calibration report"));
  // No snapshot was saved.
  EXPECT_THAT(md, HasSubstr("No model snapshot was saved after this mission."));
}

TEST_F(MissionReportTest, CalibrationWithoutKnownOutcomesInventsNoNumbers) {
  const int64_t mission = Begin("", std::nullopt);
  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  const std::string md = RenderMarkdown(report);
  EXPECT_THAT(md, HasSubstr("No goals were submitted during this mission."));
  EXPECT_THAT(md, HasSubstr("None of the 0 predictions of this mission has a known outcome"));
  EXPECT_THAT(md, Not(HasSubstr("Brier score:")));
  const nlohmann::json json = nlohmann::json::parse(RenderJson(report));
  EXPECT_TRUE(json["calibration"]["brier"].is_null());
  EXPECT_EQ(json["calibration"]["count"], 0);
}

TEST_F(MissionReportTest, JsonHasTheExpectedFieldsAndValues) {
  const int64_t mission = BuildDemoMission();
  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  const std::string text = RenderJson(report);
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, false);
  ASSERT_FALSE(json.is_discarded()) << text;

  EXPECT_EQ(json["mission"]["id"], mission);
  EXPECT_EQ(json["mission"]["kind"], "demo");
  EXPECT_EQ(json["mission"]["robot"], "nao (simulated)");
  EXPECT_EQ(json["mission"]["context"], "");
  EXPECT_EQ(json["mission"]["seed"], 42);
  EXPECT_EQ(json["mission"]["ended_at"], report.mission.ended_at);
  EXPECT_EQ(json["mission"]["end_status"], "completed");
  EXPECT_EQ(json["summary"]["goals_satisfied"], 1);
  EXPECT_EQ(json["summary"]["goals_failed"], 1);
  EXPECT_EQ(json["summary"]["steps_run"], 3);
  EXPECT_EQ(json["summary"]["executions"], 6);

  ASSERT_EQ(json["goals"].size(), 2u);
  const nlohmann::json& dance = json["goals"][0];
  EXPECT_EQ(dance["goal"], "dance");
  EXPECT_EQ(dance["status"], "satisfied");
  EXPECT_DOUBLE_EQ(dance["duration_s"].get<double>(), 11.75);
  EXPECT_DOUBLE_EQ(dance["prediction"]["mean"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(dance["prediction"]["lower"].get<double>(), 0.63);
  EXPECT_EQ(dance["prediction"]["source"], "prior");
  ASSERT_EQ(dance["nodes"].size(), 3u);
  EXPECT_EQ(dance["nodes"][0]["signature"], "dance");
  EXPECT_TRUE(dance["nodes"][0]["parent_id"].is_null());
  EXPECT_EQ(dance["nodes"][1]["depth"], 1);
  EXPECT_EQ(dance["nodes"][1]["outcome"], "success");
  EXPECT_DOUBLE_EQ(dance["nodes"][1]["prediction"]["mean"].get<double>(), 0.5);
  EXPECT_TRUE(dance["nodes"][1]["arguments"].is_object());

  const nlohmann::json& fetch = json["goals"][1];
  ASSERT_EQ(fetch["nodes"].size(), 5u);
  EXPECT_EQ(fetch["nodes"][3]["signature"], "grasp(cup)");
  EXPECT_EQ(fetch["nodes"][3]["depth"], 2);
  EXPECT_EQ(fetch["nodes"][3]["justification"],
            "post-condition holding(cup) | gripper(closed) not observed");
  EXPECT_TRUE(fetch["nodes"][4]["prediction"].is_null());

  ASSERT_EQ(json["learned"].size(), 3u);
  EXPECT_EQ(json["learned"][0]["signature"], "dance");
  EXPECT_NEAR(json["learned"][0]["after"]["mean"].get<double>(), 0.91667, 1e-5);
  EXPECT_NEAR(json["learned"][0]["change_in_mean"].get<double>(), 0.0166667, 1e-6);
  EXPECT_EQ(json["learned"][1]["signature"], "grasp(cup)");
  EXPECT_TRUE(json["learned"][1]["before"].is_null());
  EXPECT_TRUE(json["learned"][1]["change_in_mean"].is_null());

  EXPECT_EQ(json["calibration"]["count"], 5);
  EXPECT_EQ(json["executions"].size(), 6u);

  // Keys in the order written.
  std::vector<std::string> keys;
  const nlohmann::ordered_json ordered = nlohmann::ordered_json::parse(text);
  for (const auto& [key, value] : ordered.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"mission", "summary", "goals", "learned",
                                            "calibration", "executions"}));
}

TEST_F(MissionReportTest, WriteCreatesNestedDirectoriesAndMatchesRender) {
  const int64_t mission = BuildDemoMission();
  const fs::path directory = root_ / "reports" / "nested" / "deeper";
  const std::string path = Unwrap(WriteMissionReport(*store_, mission, directory.string(), "md"));
  EXPECT_EQ(fs::path(path), directory / ("mission-" + std::to_string(mission) + ".md"));
  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  EXPECT_EQ(ReadFile(path), RenderMarkdown(report));

  const std::string json_path =
      Unwrap(WriteMissionReport(*store_, mission, directory.string(), "json"));
  EXPECT_EQ(fs::path(json_path), directory / ("mission-" + std::to_string(mission) + ".json"));
  EXPECT_EQ(ReadFile(json_path), RenderJson(report));

  // Rewriting replaces the file, and no temporary file is left behind.
  ASSERT_TRUE(WriteMissionReport(*store_, mission, directory.string(), "md").has_value());
  int files = 0;
  for (const auto& entry : fs::directory_iterator(directory)) {
    ++files;
    EXPECT_EQ(entry.path().filename().string().find(".mission"), std::string::npos);
  }
  EXPECT_EQ(files, 2);
}

// A mission whose program went away without ending it (here: its store closed) is
// closed as interrupted by the next write, and both reports say so.
TEST_F(MissionReportTest, ReportsSayAMissionWasInterrupted) {
  const int64_t mission = Begin("", 7);
  Execute(mission, std::nullopt, "wave(hand)", Outcome::kSuccess, 2.0);
  store_.reset();  // the program ends without EndMission
  auto reopened = SqliteExperienceStore::Open((root_ / "experience.db").string());
  ASSERT_TRUE(reopened.has_value()) << reopened.error().message;
  store_ = std::move(*reopened);
  const MissionReport open = Unwrap(BuildMissionReport(*store_, mission));
  EXPECT_THAT(RenderMarkdown(open), HasSubstr("- Ended: not yet (the mission is still open)"));
  Execute(mission, std::nullopt, "wave(hand)", Outcome::kFailure, 1.0);  // the next write

  const MissionReport report = Unwrap(BuildMissionReport(*store_, mission));
  EXPECT_EQ(report.mission.end, MissionEnd::kInterrupted);
  EXPECT_FALSE(report.mission.ended_at.empty());
  EXPECT_THAT(RenderMarkdown(report),
              HasSubstr("- Ended: interrupted, closed at " + report.mission.ended_at));
  const nlohmann::json json = nlohmann::json::parse(RenderJson(report));
  EXPECT_EQ(json["mission"]["end_status"], "interrupted");
  EXPECT_EQ(json["mission"]["ended_at"], report.mission.ended_at);
}

TEST_F(MissionReportTest, UnknownMissionIsNotFound) {
  auto report = BuildMissionReport(*store_, 77);
  ASSERT_FALSE(report.has_value());
  EXPECT_EQ(report.error().code, ErrorCode::kNotFound);
  EXPECT_EQ(report.error().message, "no mission 77 in the experience store");

  auto written = WriteMissionReport(*store_, 77, (root_ / "out").string(), "md");
  ASSERT_FALSE(written.has_value());
  EXPECT_EQ(written.error().code, ErrorCode::kNotFound);
}

TEST_F(MissionReportTest, BadFormatIsInvalidArgumentAndWritesNothing) {
  const int64_t mission = Begin("", std::nullopt);
  const fs::path directory = root_ / "html-out";
  auto written = WriteMissionReport(*store_, mission, directory.string(), "html");
  ASSERT_FALSE(written.has_value());
  EXPECT_EQ(written.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(written.error().message, HasSubstr("'html'"));
  EXPECT_FALSE(fs::exists(directory));
}

TEST_F(MissionReportTest, DirectoryThatIsARegularFileIsAnIoError) {
  const int64_t mission = Begin("", std::nullopt);
  const fs::path file = root_ / "not-a-directory";
  std::ofstream(file) << "x";
  for (const fs::path& directory : {file, file / "below"}) {
    auto written = WriteMissionReport(*store_, mission, directory.string(), "md");
    ASSERT_FALSE(written.has_value()) << directory;
    EXPECT_EQ(written.error().code, ErrorCode::kIo);
    EXPECT_THAT(written.error().message, HasSubstr(directory.string()));
  }
  EXPECT_EQ(ReadFile(file), "x");
}

}  // namespace
}  // namespace selfassess
