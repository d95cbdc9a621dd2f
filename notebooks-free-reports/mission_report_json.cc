// RenderJson: the mission report for programs, one JSON object with exact numbers.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "notebooks-free-reports/mission_report.h"

namespace selfassess {
namespace {

using Json = nlohmann::ordered_json;

template <typename T>
Json Nullable(const std::optional<T>& value) {
  return value ? Json(*value) : Json(nullptr);
}

// The stored arguments text as a JSON object; {} for "", the raw text if it does not
// parse (the store validates it, so that should not happen).
Json ArgumentsJson(const std::string& arguments) {
  if (arguments.empty()) return Json::object();
  Json parsed = Json::parse(arguments, nullptr, /*allow_exceptions=*/false);
  return parsed.is_discarded() ? Json(arguments) : parsed;
}

// The success distribution a prediction or a model snapshot records: mean, sd, the
// interval at its level, the Beta.
template <typename Record>
void AddDistribution(const Record& record, Json& json) {
  json["mean"] = record.mean;
  json["sd"] = record.sd;
  json["level"] = record.level;
  json["lower"] = record.lower;
  json["upper"] = record.upper;
  json["alpha"] = record.alpha;
  json["beta"] = record.beta;
}

Json PredictionJson(const PredictionRecord* prediction) {
  if (prediction == nullptr) return nullptr;
  Json json;
  json["id"] = prediction->id;
  json["signature"] = prediction->signature;
  json["context"] = prediction->context.ToString();
  json["clock_s"] = prediction->clock_s;
  json["made_at"] = prediction->made_at;
  AddDistribution(*prediction, json);
  json["source"] = prediction->source;
  json["n"] = prediction->n;
  return json;
}

Json SnapshotJson(const ModelSnapshotRow& row) {
  Json json;
  AddDistribution(row, json);
  json["n"] = row.n;
  json["source"] = row.source;
  return json;
}

Json MissionJson(const MissionRecord& mission) {
  Json json;
  json["id"] = mission.id;
  json["kind"] = mission.kind;
  json["robot"] = mission.robot;
  json["library_path"] = mission.library_path;
  json["context"] = mission.context.ToString();
  json["seed"] = Nullable(mission.seed);
  json["started_at"] = mission.started_at;
  json["ended_at"] = mission.ended_at.empty() ? Json(nullptr) : Json(mission.ended_at);
  // "completed", "interrupted", or null while the mission is open.
  json["end_status"] = mission.end ? Json(std::string(ToString(*mission.end))) : Json(nullptr);
  return json;
}

Json SummaryJson(const MissionReport& report) {
  const MissionCounts counts = CountsOf(report);
  Json json;
  json["goals"] = report.goals.size();
  json["goals_satisfied"] = counts.goals_satisfied;
  json["goals_failed"] = counts.goals_failed;
  json["goals_canceled"] = counts.goals_canceled;
  json["goals_open"] = counts.goals_open;
  json["steps_run"] = counts.steps_run;
  json["executions"] = counts.executions;
  return json;
}

Json NodeJson(const MissionReport& report, const TreeRow& row) {
  const NodeRecord& node = *row.node;
  Json json;
  json["id"] = node.id;
  json["parent_id"] = Nullable(node.parent_id);
  json["depth"] = row.depth;
  json["ordinal"] = node.ordinal;
  json["kind"] = node.kind;
  json["signature"] = node.signature;
  json["arguments"] = ArgumentsJson(node.arguments);
  json["context"] = node.context.ToString();
  json["status"] = node.status;
  json["outcome"] = node.outcome ? Json(std::string(ToString(*node.outcome))) : Json(nullptr);
  json["start_s"] = Nullable(node.start_s);
  json["end_s"] = Nullable(node.end_s);
  json["duration_s"] = Nullable(node.duration_s);
  json["justification"] = node.justification;
  json["prediction"] = PredictionJson(PredictionForNode(report, node.id));
  return json;
}

Json GoalJson(const MissionReport& report, const GoalReport& goal_report) {
  const GoalRecord& goal = goal_report.goal;
  Json json;
  json["id"] = goal.id;
  json["goal"] = goal.goal;
  json["priority"] = goal.priority;
  json["status"] = goal.status;
  json["submitted_s"] = goal.submitted_s;
  json["started_s"] = Nullable(goal.started_s);
  json["ended_s"] = Nullable(goal.ended_s);
  json["duration_s"] = goal.started_s && goal.ended_s ? Json(*goal.ended_s - *goal.started_s)
                                                      : Json(nullptr);
  json["justification"] = goal.justification;
  json["prediction"] = PredictionJson(PredictionForGoal(report, goal_report));
  Json nodes = Json::array();
  for (const TreeRow& row : TreeOrder(goal_report)) nodes.push_back(NodeJson(report, row));
  json["nodes"] = std::move(nodes);
  return json;
}

Json LearnedJson(const MissionReport& report) {
  Json learned = Json::array();
  for (const LearnedRow& row : LearnedRows(report)) {
    Json json;
    json["signature"] = row.signature;
    json["context"] = row.context.ToString();
    json["before"] = row.before ? SnapshotJson(*row.before) : Json(nullptr);
    json["after"] = SnapshotJson(row.after);
    json["change_in_mean"] = Nullable(row.change_in_mean);
    learned.push_back(std::move(json));
  }
  return learned;
}

Json CalibrationJson(const MissionReport& report) {
  const MissionCalibration calibration = CalibrationOf(report);
  const bool known = calibration.count > 0;
  Json json;
  json["predictions"] = calibration.predictions;
  json["count"] = calibration.count;
  json["successes"] = calibration.successes;
  json["mean_predicted"] = known ? Json(calibration.mean_predicted) : Json(nullptr);
  json["observed_rate"] = known ? Json(calibration.observed_rate) : Json(nullptr);
  json["brier"] = known ? Json(calibration.brier) : Json(nullptr);
  json["log_loss"] = known ? Json(calibration.log_loss) : Json(nullptr);
  json["note"] =
      "one mission is too few predictions for a calibration verdict; see the calibration "
      "report across missions";
  return json;
}

Json ExecutionsJson(const MissionReport& report) {
  Json executions = Json::array();
  for (const ExecutionRecord& execution : report.executions) {
    const Observation& observation = execution.observation;
    Json json;
    json["id"] = execution.id;
    json["node_id"] = Nullable(execution.node_id);
    json["signature"] = observation.signature.key();
    json["context"] = observation.context.ToString();
    json["outcome"] = std::string(ToString(observation.outcome));
    json["duration_s"] = Nullable(observation.duration_s);
    json["recorded_at"] = execution.recorded_at;
    executions.push_back(std::move(json));
  }
  return executions;
}

}  // namespace

std::string RenderJson(const MissionReport& report) {
  Json json;
  json["mission"] = MissionJson(report.mission);
  json["summary"] = SummaryJson(report);
  Json goals = Json::array();
  for (const GoalReport& goal : report.goals) goals.push_back(GoalJson(report, goal));
  json["goals"] = std::move(goals);
  json["learned"] = LearnedJson(report);
  json["calibration"] = CalibrationJson(report);
  json["executions"] = ExecutionsJson(report);
  // Non-finite numbers cannot appear (the store validates them); invalid UTF-8 in a
  // stored string is replaced rather than thrown.
  return json.dump(2, ' ', /*ensure_ascii=*/false, Json::error_handler_t::replace) + "\n";
}

}  // namespace selfassess
