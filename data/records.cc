#include "data/records.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

namespace selfassess {
namespace {

constexpr std::array<std::string_view, 5> kMissionKinds = {"demo", "chat", "simulate",
                                                           "record", "import"};
constexpr std::array<std::string_view, 6> kGoalStatuses = {
    "pending", "active", "suspended", "canceled", "satisfied", "failed"};
constexpr std::array<std::string_view, 3> kNodeKinds = {"action", "condition", "control"};
constexpr std::array<std::string_view, 7> kNodeStatuses = {
    "pending", "checking-preconditions", "running", "paused", "succeeded", "failed",
    "canceled"};
constexpr std::array<std::string_view, 2> kPhases = {"before", "after"};
constexpr std::array<std::string_view, 2> kMissionEnds = {"completed", "interrupted"};

template <std::size_t N>
bool Contains(const std::array<std::string_view, N>& values, std::string_view value) {
  return std::find(values.begin(), values.end(), value) != values.end();
}

template <std::size_t N>
std::string Join(const std::array<std::string_view, N>& values) {
  return fmt::format("{}", fmt::join(values, ", "));
}

Result<void> Invalid(std::string message) {
  return MakeError(ErrorCode::kInvalidArgument, std::move(message));
}

Result<void> CheckFinite(std::string_view what, std::string_view field,
                         std::optional<double> value) {
  if (value && !std::isfinite(*value)) {
    return Invalid(fmt::format("{}: {} must be finite, got {}", what, field, *value));
  }
  return Ok();
}

// The numbers of an estimate (prediction or snapshot cell).
Result<void> CheckEstimate(std::string_view what, double mean, double sd, double level,
                           double lower, double upper, double alpha, double beta,
                           double n) {
  const std::array<std::pair<std::string_view, double>, 8> fields = {{{"mean", mean},
                                                                      {"sd", sd},
                                                                      {"level", level},
                                                                      {"lower", lower},
                                                                      {"upper", upper},
                                                                      {"alpha", alpha},
                                                                      {"beta", beta},
                                                                      {"n", n}}};
  for (const auto& [field, value] : fields) {
    if (auto ok = CheckFinite(what, field, value); !ok) return ok;
  }
  for (const auto& [field, value] : {std::pair<std::string_view, double>{"mean", mean},
                                     {"lower", lower},
                                     {"upper", upper}}) {
    if (value < 0.0 || value > 1.0) {
      return Invalid(
          fmt::format("{}: {} {} is not a probability in [0, 1]", what, field, value));
    }
  }
  if (!(level > 0.0 && level < 1.0)) {
    return Invalid(
        fmt::format("{}: level {} must lie strictly between 0 and 1", what, level));
  }
  for (const auto& [field, value] : {std::pair<std::string_view, double>{"sd", sd},
                                     {"alpha", alpha},
                                     {"beta", beta},
                                     {"n", n}}) {
    if (value < 0.0) {
      return Invalid(
          fmt::format("{}: {} must not be negative, got {}", what, field, value));
    }
  }
  return Ok();
}

}  // namespace

bool IsMissionKind(std::string_view kind) { return Contains(kMissionKinds, kind); }
bool IsGoalStatus(std::string_view status) { return Contains(kGoalStatuses, status); }
bool IsNodeKind(std::string_view kind) { return Contains(kNodeKinds, kind); }
bool IsNodeStatus(std::string_view status) { return Contains(kNodeStatuses, status); }
bool IsSnapshotPhase(std::string_view phase) { return Contains(kPhases, phase); }

Result<void> MissionRecord::Validate() const {
  if (!IsMissionKind(kind)) {
    return Invalid(
        fmt::format("mission kind '{}' is not one of {}", kind, Join(kMissionKinds)));
  }
  return Ok();
}

Result<void> GoalRecord::Validate() const {
  const std::string what = fmt::format("goal '{}'", goal);
  if (goal.empty()) return Invalid("goal record: the goal text is empty");
  if (!IsGoalStatus(status)) {
    return Invalid(fmt::format("{}: status '{}' is not one of {}", what, status,
                               Join(kGoalStatuses)));
  }
  if (auto ok = CheckFinite(what, "submitted_s", submitted_s); !ok) return ok;
  if (auto ok = CheckFinite(what, "started_s", started_s); !ok) return ok;
  return CheckFinite(what, "ended_s", ended_s);
}

Result<void> NodeRecord::Validate() const {
  const std::string what = fmt::format("node '{}'", signature);
  if (signature.empty()) return Invalid("node record: the signature is empty");
  if (!IsNodeKind(kind)) {
    return Invalid(
        fmt::format("{}: kind '{}' is not one of {}", what, kind, Join(kNodeKinds)));
  }
  if (!IsNodeStatus(status)) {
    return Invalid(fmt::format("{}: status '{}' is not one of {}", what, status,
                               Join(kNodeStatuses)));
  }
  if (!arguments.empty()) {
    const nlohmann::json parsed = nlohmann::json::parse(arguments, nullptr, false);
    if (parsed.is_discarded() || !parsed.is_object()) {
      return Invalid(
          fmt::format("{}: arguments '{}' are not a JSON object", what, arguments));
    }
  }
  if (auto ok = CheckFinite(what, "start_s", start_s); !ok) return ok;
  if (auto ok = CheckFinite(what, "end_s", end_s); !ok) return ok;
  if (auto ok = CheckFinite(what, "duration_s", duration_s); !ok) return ok;
  if (duration_s && *duration_s < 0.0) {
    return Invalid(
        fmt::format("{}: duration_s must not be negative, got {}", what, *duration_s));
  }
  return Ok();
}

Result<void> PredictionRecord::Validate() const {
  if (signature.empty()) return Invalid("prediction record: the signature is empty");
  const std::string what = fmt::format("prediction for '{}'", signature);
  if (auto ok = CheckFinite(what, "clock_s", clock_s); !ok) return ok;
  if (auto ok = CheckEstimate(what, mean, sd, level, lower, upper, alpha, beta, n); !ok) {
    return ok;
  }
  if (!model_state.empty() && !nlohmann::json::accept(model_state)) {
    return Invalid(fmt::format("{}: model_state is not JSON: '{}'", what, model_state));
  }
  return Ok();
}

Result<void> ModelSnapshotRow::Validate() const {
  if (signature.empty()) return Invalid("model snapshot row: the signature is empty");
  const std::string what = fmt::format("model snapshot of '{}'", signature);
  if (!IsSnapshotPhase(phase)) {
    return Invalid(
        fmt::format("{}: phase '{}' is not one of {}", what, phase, Join(kPhases)));
  }
  return CheckEstimate(what, mean, sd, level, lower, upper, alpha, beta, n);
}

std::string_view ToString(MissionEnd end) {
  return kMissionEnds[static_cast<std::size_t>(end)];
}

Result<MissionEnd> ParseMissionEnd(std::string_view text) {
  for (std::size_t i = 0; i < kMissionEnds.size(); ++i) {
    if (kMissionEnds[i] == text) return static_cast<MissionEnd>(i);
  }
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("unknown mission end '{}': expected one of {}", text,
                               Join(kMissionEnds)));
}

}  // namespace selfassess
