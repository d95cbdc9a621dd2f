#include "goalmgr/goal.h"

#include <fmt/format.h>

#include "model/enum_names.h"

namespace selfassess {

constexpr EnumNames<GoalStatus, 6> kNames{
    "goal status", "pending|active|suspended|canceled|satisfied|failed"};

std::string_view ToString(GoalStatus status) { return kNames.Name(status); }

Result<GoalStatus> ParseGoalStatus(std::string_view text) { return kNames.Parse(text); }

bool IsTerminal(GoalStatus status) {
  return status == GoalStatus::kCanceled || status == GoalStatus::kSatisfied ||
         status == GoalStatus::kFailed;
}

}  // namespace selfassess
