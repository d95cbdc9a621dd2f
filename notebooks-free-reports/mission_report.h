// The mission report: what the robot predicted before each goal and step, what
// happened, and what it learned, gathered from the experience store and rendered as
// Markdown (for people) or JSON (for programs).
#ifndef SELFASSESS_NOTEBOOKS_FREE_REPORTS_MISSION_REPORT_H_
#define SELFASSESS_NOTEBOOKS_FREE_REPORTS_MISSION_REPORT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "data/experience_store.h"
#include "data/records.h"
#include "model/error.h"

namespace selfassess {

// One goal of the mission with its execution-tree nodes.
struct GoalReport {
  GoalRecord goal;
  std::vector<NodeRecord> nodes;  // as stored: by increasing id, parents first
};

// Everything a mission report shows, as read from the store; no number is computed
// at gathering time (the helpers below and the renderers derive the rest).
struct MissionReport {
  MissionRecord mission;
  std::vector<GoalReport> goals;                // by increasing goal id
  std::vector<PredictionRecord> predictions;    // by increasing id
  std::vector<ExecutionRecord> executions;      // by increasing id
  std::vector<ModelSnapshotRow> before;         // ModelSnapshot(mission, "before")
  std::vector<ModelSnapshotRow> after;          // ModelSnapshot(mission, "after")
};

// Reads mission `mission_id` and everything recorded about it: LoadMission, GoalsOf,
// NodesOf for every goal, PredictionsOf, ExecutionsOf and the "before" and "after"
// model snapshots. Errors: kNotFound "no mission N in the experience store"; any other
// store error is returned with "mission report N: " in front. Thread-safety: as the
// store (the reads are not one transaction: a mission still being written may be seen
// part-way).
[[nodiscard]] Result<MissionReport> BuildMissionReport(ExperienceStore& store,
                                                       int64_t mission_id);

// One node of a goal's tree in display order (depth first, siblings by ordinal then
// id), with its depth below the root (0 for the root).
struct TreeRow {
  const NodeRecord* node = nullptr;  // points into the GoalReport it came from
  int depth = 0;
};
// The nodes of `goal` in display order. Every node appears once; a node whose parent
// is not among the goal's nodes is shown as a root. The pointers stay valid while
// `goal` is alive and unchanged.
std::vector<TreeRow> TreeOrder(const GoalReport& goal);

// The root of a goal's tree: its first node without a parent, or nullptr.
const NodeRecord* RootOf(const GoalReport& goal);

// The prediction made before node `node_id` ran: the first (lowest id) prediction
// recorded for it, or nullptr. The pointer points into `report`.
const PredictionRecord* PredictionForNode(const MissionReport& report, int64_t node_id);

// The prediction made before `goal` started: the one for its root node, else the
// first prediction of the goal that names no node, else nullptr.
const PredictionRecord* PredictionForGoal(const MissionReport& report, const GoalReport& goal);

// The snapshot rows of both phases of one cell (signature x context).
struct LearnedRow {
  std::string signature;
  Context context;
  std::optional<ModelSnapshotRow> before;  // absent when the cell had no "before" row
  ModelSnapshotRow after;
  // after.mean - before->mean; absent without a before row.
  std::optional<double> change_in_mean;
};
// One row per "after" snapshot row, sorted by signature then context.
std::vector<LearnedRow> LearnedRows(const MissionReport& report);

// Counts for the summary. Steps run: action nodes other than a goal's root that left
// "pending" (they were started).
struct MissionCounts {
  int goals_satisfied = 0;
  int goals_failed = 0;
  int goals_canceled = 0;
  int goals_open = 0;  // pending, active or suspended
  int steps_run = 0;
  int executions = 0;  // execution outcomes recorded during the mission
};
MissionCounts CountsOf(const MissionReport& report);

// How this mission's predictions compare with what happened. A prediction counts when
// its node_id names a node of the mission whose outcome is success (y = 1), failure or
// timeout (y = 0); canceled runs inform neither (as in the success model).
//   Brier score = (1/count) sum (p - y)^2
//   log loss    = -(1/count) sum [y ln p + (1 - y) ln(1 - p)]   (nats; p clipped to
//                 [1e-15, 1 - 1e-15] so that a certain wrong prediction stays finite)
// One mission is far too few predictions for a calibration verdict: this is a
// description of the mission, not a test.
struct MissionCalibration {
  int predictions = 0;  // predictions recorded in the mission
  int count = 0;        // of them, with a known outcome
  int successes = 0;    // of those, outcome success
  // The fields below are meaningful only when count > 0 (0 otherwise).
  double mean_predicted = 0.0;
  double observed_rate = 0.0;  // successes / count
  double brier = 0.0;
  double log_loss = 0.0;
};
MissionCalibration CalibrationOf(const MissionReport& report);

// The report as Markdown: title and summary, goals with their predictions and
// execution-tree tables, what was learned, the calibration of the mission's
// predictions, and a footer naming the store's tables. Probabilities print with up to
// 5 significant digits, durations with 3.
std::string RenderMarkdown(const MissionReport& report);

// The report as one pretty-printed JSON object (keys in the order written:
// mission, summary, goals, learned, calibration, executions). Numbers are exact
// (full double precision), absent values are null.
std::string RenderJson(const MissionReport& report);

// Creates `directory` with its parents when missing. Errors: kInvalidArgument for an
// empty path, kIo when it cannot be made or is not a directory ("cannot create report
// directory 'x': Not a directory").
[[nodiscard]] Result<void> CreateReportDirectory(const std::string& directory);

// Builds the report of mission `mission_id` and writes it as `mission-N.md`
// (format "md") or `mission-N.json` (format "json") in `directory`, creating the
// directory and its parents when missing. The file is written atomically: to a
// temporary file in the same directory, flushed to disk, then renamed over the
// target, so a reader sees the old file or the new one, never a part. Returns the
// path written. Errors: kInvalidArgument for another format (nothing is read or
// written); kNotFound for an unknown mission; kIo naming the path when the directory
// cannot be created (e.g. it is a regular file) or the file cannot be written.
[[nodiscard]] Result<std::string> WriteMissionReport(ExperienceStore& store,
                                                     int64_t mission_id,
                                                     const std::string& directory,
                                                     std::string_view format);

}  // namespace selfassess

#endif  // SELFASSESS_NOTEBOOKS_FREE_REPORTS_MISSION_REPORT_H_
