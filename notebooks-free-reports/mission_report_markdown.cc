// RenderMarkdown: the mission report for people — what was predicted, what happened,
// what was learned, and how the predictions compare with the outcomes.
#include <cstdint>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "notebooks-free-reports/mission_report.h"
#include "notebooks-free-reports/report_format.h"

namespace selfassess {
namespace {

using internal::FormatChange;
using internal::FormatClock;
using internal::FormatDuration;
using internal::FormatInterval;
using internal::FormatProbability;
using internal::MarkdownCell;
using internal::MarkdownInline;

std::string ContextText(const Context& context) {
  return context.empty() ? "none" : context.ToString();
}

// "0.9, 90% interval [0.63, 1], n = 0".
std::string EstimateText(double mean, double level, double lower, double upper, double n) {
  return fmt::format("{}, {}, n = {}", FormatProbability(mean),
                     FormatInterval(level, lower, upper), FormatProbability(n));
}

void AppendSummary(const MissionReport& report, std::string& out) {
  const MissionRecord& mission = report.mission;
  const MissionCounts counts = CountsOf(report);
  auto it = std::back_inserter(out);
  fmt::format_to(it, "# Mission {}: {}\n\n", mission.id, MarkdownInline(mission.kind));
  fmt::format_to(it, "- Robot: {}\n", MarkdownInline(mission.robot));
  fmt::format_to(it, "- Library: {}\n",
                 mission.library_path.empty() ? "none" : MarkdownInline(mission.library_path));
  fmt::format_to(it, "- Context: {}\n", ContextText(mission.context));
  if (mission.seed) fmt::format_to(it, "- Seed: {}\n", *mission.seed);
  fmt::format_to(it, "- Started: {}\n", mission.started_at);
  if (mission.ended_at.empty()) {
    fmt::format_to(it, "- Ended: not yet (the mission is still open)\n");
  } else if (mission.end == MissionEnd::kInterrupted) {
    fmt::format_to(it,
                   "- Ended: interrupted, closed at {} (its program ended before closing "
                   "it, or could not record all of it: what follows may be incomplete)\n",
                   mission.ended_at);
  } else {
    fmt::format_to(it, "- Ended: {}\n", mission.ended_at);
  }
  fmt::format_to(it, "- Goals: {} satisfied, {} failed, {} canceled", counts.goals_satisfied,
                 counts.goals_failed, counts.goals_canceled);
  if (counts.goals_open > 0) fmt::format_to(it, ", {} still open", counts.goals_open);
  fmt::format_to(it, " ({} in all)\n", report.goals.size());
  fmt::format_to(it, "- Steps run: {}\n", counts.steps_run);
  fmt::format_to(it, "- Execution outcomes recorded: {}\n\n", counts.executions);
}

void AppendGoal(const MissionReport& report, const GoalReport& goal_report, std::string& out) {
  const GoalRecord& goal = goal_report.goal;
  auto it = std::back_inserter(out);
  fmt::format_to(it, "### Goal {}: {} ({})\n\n", goal.id, MarkdownInline(goal.goal),
                 goal.status);
  fmt::format_to(it, "- Priority: {}\n", goal.priority);
  std::optional<double> duration_s;
  if (goal.started_s && goal.ended_s) duration_s = *goal.ended_s - *goal.started_s;
  fmt::format_to(it,
                 "- Mission clock: submitted at {}, started at {}, ended at {}; duration {}\n",
                 FormatClock(goal.submitted_s), FormatClock(goal.started_s),
                 FormatClock(goal.ended_s), FormatDuration(duration_s));
  fmt::format_to(it, "- Justification: {}\n",
                 goal.justification.empty() ? "none recorded" : MarkdownInline(goal.justification));
  if (const PredictionRecord* prediction = PredictionForGoal(report, goal_report)) {
    fmt::format_to(it,
                   "- Predicted before it started: P(success) {}, {}, source {}, n = {} "
                   "(prediction {} for {}, context {})\n",
                   FormatProbability(prediction->mean),
                   FormatInterval(prediction->level, prediction->lower, prediction->upper),
                   prediction->source.empty() ? "unknown" : MarkdownInline(prediction->source),
                   FormatProbability(prediction->n), prediction->id,
                   MarkdownInline(prediction->signature), ContextText(prediction->context));
  } else {
    fmt::format_to(it, "- Predicted before it started: no prediction was recorded\n");
  }
  out += '\n';
  if (goal_report.nodes.empty()) {
    out += "No execution-tree nodes were recorded for this goal.\n\n";
    return;
  }
  out += "| step | kind | status | outcome | duration | predicted P(success) | justification |\n";
  out += "|---|---|---|---|---|---|---|\n";
  for (const TreeRow& row : TreeOrder(goal_report)) {
    const NodeRecord& node = *row.node;
    std::string step;
    for (int level = 0; level < row.depth; ++level) step += "· ";
    step += MarkdownCell(node.signature);
    const PredictionRecord* prediction = PredictionForNode(report, node.id);
    fmt::format_to(it, "| {} | {} | {} | {} | {} | {} | {} |\n", step, MarkdownCell(node.kind),
                   MarkdownCell(node.status),
                   node.outcome ? std::string(ToString(*node.outcome)) : "—",
                   FormatDuration(node.duration_s),
                   prediction ? FormatProbability(prediction->mean) : "—",
                   MarkdownCell(node.justification));
  }
  out += '\n';
}

void AppendGoals(const MissionReport& report, std::string& out) {
  out += "## Goals\n\n";
  if (report.goals.empty()) {
    out += "No goals were submitted during this mission.\n\n";
    return;
  }
  for (const GoalReport& goal : report.goals) AppendGoal(report, goal, out);
}

// Executions that belong to no node of the mission's goals (e.g. a `record` mission):
// without this table they would appear nowhere.
void AppendLooseExecutions(const MissionReport& report, std::string& out) {
  std::set<int64_t> node_ids;
  for (const GoalReport& goal : report.goals) {
    for (const NodeRecord& node : goal.nodes) node_ids.insert(node.id);
  }
  std::vector<const ExecutionRecord*> loose;
  for (const ExecutionRecord& execution : report.executions) {
    if (!execution.node_id || !node_ids.contains(*execution.node_id)) {
      loose.push_back(&execution);
    }
  }
  if (loose.empty()) return;
  auto it = std::back_inserter(out);
  out += "## Executions outside the goals' trees\n\n";
  out += "| execution | action | context | outcome | duration |\n|---|---|---|---|---|\n";
  for (const ExecutionRecord* execution : loose) {
    const Observation& observation = execution->observation;
    fmt::format_to(it, "| {} | {} | {} | {} | {} |\n", execution->id,
                   MarkdownCell(observation.signature.key()),
                   MarkdownCell(ContextText(observation.context)), ToString(observation.outcome),
                   FormatDuration(observation.duration_s));
  }
  out += '\n';
}

void AppendLearned(const MissionReport& report, std::string& out) {
  out += "## What was learned\n\n";
  const std::vector<LearnedRow> rows = LearnedRows(report);
  if (rows.empty()) {
    out += "No model snapshot was saved after this mission.\n\n";
    return;
  }
  auto it = std::back_inserter(out);
  out += "| action | context | before | after | change in mean |\n|---|---|---|---|---|\n";
  for (const LearnedRow& row : rows) {
    const ModelSnapshotRow& after = row.after;
    const std::string before =
        row.before ? EstimateText(row.before->mean, row.before->level, row.before->lower,
                                  row.before->upper, row.before->n)
                   : "—";
    fmt::format_to(it, "| {} | {} | {} | {} | {} |\n", MarkdownCell(row.signature),
                   MarkdownCell(ContextText(row.context)), before,
                   EstimateText(after.mean, after.level, after.lower, after.upper, after.n),
                   row.change_in_mean ? FormatChange(*row.change_in_mean) : "—");
  }
  out += '\n';
}

void AppendCalibration(const MissionReport& report, std::string& out) {
  out += "## Calibration of this mission's predictions\n\n";
  const MissionCalibration calibration = CalibrationOf(report);
  auto it = std::back_inserter(out);
  if (calibration.count == 0) {
    fmt::format_to(it,
                   "None of the {} predictions of this mission has a known outcome (a "
                   "finished step with outcome success, failure or timeout).\n\n",
                   calibration.predictions);
  } else {
    fmt::format_to(it, "- Predictions with a known outcome: {} (of {} recorded)\n",
                   calibration.count, calibration.predictions);
    fmt::format_to(it, "- Mean predicted P(success): {}\n",
                   FormatProbability(calibration.mean_predicted));
    fmt::format_to(it, "- Observed success rate: {} ({} of {})\n",
                   FormatProbability(calibration.observed_rate), calibration.successes,
                   calibration.count);
    fmt::format_to(it, "- Brier score: {} (mean of (p - y)^2; 0 is perfect)\n",
                   FormatProbability(calibration.brier));
    fmt::format_to(it, "- Log loss: {} (mean of -ln P(observed outcome), in nats)\n\n",
                   FormatProbability(calibration.log_loss));
  }
  out +=
      "One mission is too few predictions for a calibration verdict: these numbers "
      "describe this mission only. Whether the predictions are calibrated is for the "
      "calibration report across missions (a later feature).\n\n";
}

}  // namespace

std::string RenderMarkdown(const MissionReport& report) {
  std::string out;
  AppendSummary(report, out);
  AppendGoals(report, out);
  AppendLooseExecutions(report, out);
  AppendLearned(report, out);
  AppendCalibration(report, out);
  out +=
      "---\n\nEvery number above is traced in the experience store: tables missions, "
      "goals, nodes, predictions, executions, model_snapshots.\n";
  return out;
}

}  // namespace selfassess
