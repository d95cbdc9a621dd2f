// Gathering a mission report from the store, the helpers both renderers use, and
// writing the rendered report to a file atomically.
#include "notebooks-free-reports/mission_report.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>
#include <tuple>
#include <utility>

#include <fmt/format.h>

namespace selfassess {
namespace {

bool IsOpenGoalStatus(std::string_view status) {
  return status == "pending" || status == "active" || status == "suspended";
}

// y for a node outcome: 1 success, 0 failure or timeout, none for canceled.
std::optional<int> SuccessIndicator(const std::optional<Outcome>& outcome) {
  if (!outcome) return std::nullopt;
  switch (*outcome) {
    case Outcome::kSuccess: return 1;
    case Outcome::kFailure:
    case Outcome::kTimeout: return 0;
    case Outcome::kCanceled: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

Result<MissionReport> BuildMissionReport(ExperienceStore& store, int64_t mission_id) {
  const auto with_context = [mission_id](const Error& error) {
    return std::unexpected(error.WithContext(fmt::format("mission report {}", mission_id)));
  };
  MissionReport report;
  auto mission = store.LoadMission(mission_id);
  if (!mission) {
    if (mission.error().code == ErrorCode::kNotFound) {
      return MakeError(ErrorCode::kNotFound,
                       fmt::format("no mission {} in the experience store", mission_id));
    }
    return with_context(mission.error());
  }
  report.mission = std::move(*mission);

  auto goals = store.GoalsOf(mission_id);
  if (!goals) return with_context(goals.error());
  for (GoalRecord& goal : *goals) {
    auto nodes = store.NodesOf(goal.id);
    if (!nodes) return with_context(nodes.error());
    report.goals.push_back(GoalReport{std::move(goal), std::move(*nodes)});
  }
  auto predictions = store.PredictionsOf(mission_id);
  if (!predictions) return with_context(predictions.error());
  report.predictions = std::move(*predictions);
  auto executions = store.ExecutionsOf(mission_id);
  if (!executions) return with_context(executions.error());
  report.executions = std::move(*executions);
  auto before = store.ModelSnapshot(mission_id, "before");
  if (!before) return with_context(before.error());
  report.before = std::move(*before);
  auto after = store.ModelSnapshot(mission_id, "after");
  if (!after) return with_context(after.error());
  report.after = std::move(*after);
  return report;
}

std::vector<TreeRow> TreeOrder(const GoalReport& goal) {
  std::set<int64_t> ids;
  for (const NodeRecord& node : goal.nodes) ids.insert(node.id);
  // Children of each parent id; roots (and orphans) under key nullopt.
  std::map<std::optional<int64_t>, std::vector<const NodeRecord*>> children;
  for (const NodeRecord& node : goal.nodes) {
    std::optional<int64_t> parent = node.parent_id;
    if (parent && (!ids.contains(*parent) || *parent == node.id)) parent.reset();
    children[parent].push_back(&node);
  }
  // Among siblings, the checks made before a step starts come first and the check of
  // its post-conditions last, whatever order the executor created them in.
  const auto phase = [](const NodeRecord* node) {
    if (node->kind != "condition") return 2;
    if (node->signature.starts_with("pre:")) return 0;
    if (node->signature.starts_with("operating:")) return 1;
    if (node->signature.starts_with("post:")) return 3;
    return 2;
  };
  for (auto& [parent, list] : children) {
    std::ranges::stable_sort(list, [&](const NodeRecord* a, const NodeRecord* b) {
      return std::make_tuple(phase(a), a->ordinal, a->id) <
             std::make_tuple(phase(b), b->ordinal, b->id);
    });
  }
  std::vector<TreeRow> rows;
  rows.reserve(goal.nodes.size());
  std::set<int64_t> visited;
  // Iterative depth-first walk; `visited` guards against a cycle in stored parent ids.
  std::vector<TreeRow> stack;
  const auto push_children = [&](std::optional<int64_t> parent, int depth) {
    auto found = children.find(parent);
    if (found == children.end()) return;
    for (auto it = found->second.rbegin(); it != found->second.rend(); ++it) {
      stack.push_back(TreeRow{*it, depth});
    }
  };
  push_children(std::nullopt, 0);
  while (!stack.empty()) {
    TreeRow row = stack.back();
    stack.pop_back();
    if (!visited.insert(row.node->id).second) continue;
    rows.push_back(row);
    push_children(row.node->id, row.depth + 1);
  }
  // Nodes only reachable through a cycle: shown as roots, in stored order.
  for (const NodeRecord& node : goal.nodes) {
    if (visited.insert(node.id).second) rows.push_back(TreeRow{&node, 0});
  }
  return rows;
}

const NodeRecord* RootOf(const GoalReport& goal) {
  for (const NodeRecord& node : goal.nodes) {
    if (!node.parent_id) return &node;
  }
  return nullptr;
}

const PredictionRecord* PredictionForNode(const MissionReport& report, int64_t node_id) {
  for (const PredictionRecord& prediction : report.predictions) {
    if (prediction.node_id == node_id) return &prediction;
  }
  return nullptr;
}

const PredictionRecord* PredictionForGoal(const MissionReport& report, const GoalReport& goal) {
  if (const NodeRecord* root = RootOf(goal)) {
    if (const PredictionRecord* prediction = PredictionForNode(report, root->id)) {
      return prediction;
    }
  }
  for (const PredictionRecord& prediction : report.predictions) {
    if (prediction.goal_id == goal.goal.id && !prediction.node_id) return &prediction;
  }
  return nullptr;
}

std::vector<LearnedRow> LearnedRows(const MissionReport& report) {
  std::map<std::pair<std::string, Context>, const ModelSnapshotRow*> before;
  for (const ModelSnapshotRow& row : report.before) {
    before.emplace(std::pair(row.signature, row.context), &row);
  }
  std::vector<LearnedRow> rows;
  rows.reserve(report.after.size());
  for (const ModelSnapshotRow& after : report.after) {
    LearnedRow row{after.signature, after.context, std::nullopt, after, std::nullopt};
    auto found = before.find(std::pair(after.signature, after.context));
    if (found != before.end()) {
      row.before = *found->second;
      row.change_in_mean = after.mean - found->second->mean;
    }
    rows.push_back(std::move(row));
  }
  std::ranges::stable_sort(rows, [](const LearnedRow& a, const LearnedRow& b) {
    return std::tie(a.signature, a.context) < std::tie(b.signature, b.context);
  });
  return rows;
}

MissionCounts CountsOf(const MissionReport& report) {
  MissionCounts counts;
  for (const GoalReport& goal : report.goals) {
    const std::string& status = goal.goal.status;
    if (status == "satisfied") ++counts.goals_satisfied;
    if (status == "failed") ++counts.goals_failed;
    if (status == "canceled") ++counts.goals_canceled;
    if (IsOpenGoalStatus(status)) ++counts.goals_open;
    const NodeRecord* root = RootOf(goal);
    for (const NodeRecord& node : goal.nodes) {
      if (&node == root || node.kind != "action" || node.status == "pending") continue;
      ++counts.steps_run;
    }
  }
  counts.executions = static_cast<int>(report.executions.size());
  return counts;
}

MissionCalibration CalibrationOf(const MissionReport& report) {
  std::map<int64_t, const NodeRecord*> nodes;
  for (const GoalReport& goal : report.goals) {
    for (const NodeRecord& node : goal.nodes) nodes.emplace(node.id, &node);
  }
  MissionCalibration calibration;
  calibration.predictions = static_cast<int>(report.predictions.size());
  double sum_p = 0.0;
  double sum_squares = 0.0;
  double sum_log = 0.0;
  for (const PredictionRecord& prediction : report.predictions) {
    if (!prediction.node_id) continue;
    auto found = nodes.find(*prediction.node_id);
    if (found == nodes.end()) continue;
    const std::optional<int> y = SuccessIndicator(found->second->outcome);
    if (!y) continue;
    const double p = prediction.mean;
    const double clipped = std::clamp(p, 1e-15, 1.0 - 1e-15);
    ++calibration.count;
    calibration.successes += *y;
    sum_p += p;
    sum_squares += (p - *y) * (p - *y);
    sum_log += *y == 1 ? std::log(clipped) : std::log1p(-clipped);
  }
  if (calibration.count > 0) {
    const double count = calibration.count;
    calibration.mean_predicted = sum_p / count;
    calibration.observed_rate = calibration.successes / count;
    calibration.brier = sum_squares / count;
    calibration.log_loss = -sum_log / count;
  }
  return calibration;
}

namespace {

Error IoError(const std::string& what, const std::filesystem::path& path, int error_number) {
  return Error{ErrorCode::kIo, fmt::format("{} '{}': {}", what, path.string(),
                                           std::strerror(error_number))};
}

// Writes all of `content` to `fd`, retrying partial writes and interruptions.
// Returns 0 or the errno of the failure.
int WriteAll(int fd, std::string_view content) {
  while (!content.empty()) {
    const ssize_t written = ::write(fd, content.data(), content.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    content.remove_prefix(static_cast<size_t>(written));
  }
  return 0;
}

// Writes `content` to `target` through a temporary file in the same directory, synced
// before it is renamed over `target`.
Result<void> WriteFileAtomically(const std::filesystem::path& target, std::string_view content) {
  namespace fs = std::filesystem;
  const fs::path directory = target.parent_path();
  fs::path temporary;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    temporary = directory / fmt::format(".{}.tmp-{}-{}", target.filename().string(),
                                        static_cast<long>(::getpid()), attempt);
    fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd < 0 && errno != EEXIST) {
      return std::unexpected(IoError("cannot create temporary report file", temporary, errno));
    }
  }
  if (fd < 0) {
    return std::unexpected(IoError("cannot create temporary report file", temporary, EEXIST));
  }
  int failure = WriteAll(fd, content);
  if (failure == 0 && ::fsync(fd) != 0) failure = errno;
  if (::close(fd) != 0 && failure == 0) failure = errno;
  if (failure != 0) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return std::unexpected(IoError("cannot write report file", temporary, failure));
  }
  std::error_code renamed;
  fs::rename(temporary, target, renamed);
  if (renamed) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    return std::unexpected(IoError("cannot write report file", target, renamed.value()));
  }
  // Make the rename itself durable; a failure here loses nothing already visible.
  const int directory_fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (directory_fd >= 0) {
    static_cast<void>(::fsync(directory_fd));
    ::close(directory_fd);
  }
  return Ok();
}

}  // namespace

Result<void> CreateReportDirectory(const std::string& directory) {
  namespace fs = std::filesystem;
  if (directory.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "report directory: the path is empty");
  }
  const fs::path directory_path(directory);
  std::error_code error;
  fs::create_directories(directory_path, error);
  if (!error && !fs::is_directory(directory_path, error) && !error) {
    error = std::make_error_code(std::errc::not_a_directory);
  }
  if (error) {
    return MakeError(ErrorCode::kIo, fmt::format("cannot create report directory '{}': {}",
                                                 directory, error.message()));
  }
  return Ok();
}

Result<std::string> WriteMissionReport(ExperienceStore& store, int64_t mission_id,
                                       const std::string& directory, std::string_view format) {
  namespace fs = std::filesystem;
  if (format != "md" && format != "json") {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("unknown report format '{}': expected md or json", format));
  }
  if (directory.empty()) {
    return MakeError(ErrorCode::kInvalidArgument, "report directory: the path is empty");
  }
  auto report = BuildMissionReport(store, mission_id);
  if (!report) return std::unexpected(report.error());
  const std::string content = format == "md" ? RenderMarkdown(*report) : RenderJson(*report);

  if (auto made = CreateReportDirectory(directory); !made) return std::unexpected(made.error());
  const fs::path directory_path(directory);
  const fs::path target = directory_path / fmt::format("mission-{}.{}", mission_id, format);
  if (auto written = WriteFileAtomically(target, content); !written) {
    return std::unexpected(written.error());
  }
  return target.string();
}

}  // namespace selfassess
