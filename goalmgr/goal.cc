#include "goalmgr/goal.h"

#include <fmt/format.h>

namespace selfassess {

std::string_view ToString(GoalStatus status) {
  switch (status) {
    case GoalStatus::kPending: return "pending";
    case GoalStatus::kActive: return "active";
    case GoalStatus::kSuspended: return "suspended";
    case GoalStatus::kCanceled: return "canceled";
    case GoalStatus::kSatisfied: return "satisfied";
    case GoalStatus::kFailed: return "failed";
  }
  return "pending";
}

Result<GoalStatus> ParseGoalStatus(std::string_view text) {
  for (GoalStatus status : {GoalStatus::kPending, GoalStatus::kActive, GoalStatus::kSuspended,
                            GoalStatus::kCanceled, GoalStatus::kSatisfied, GoalStatus::kFailed}) {
    if (ToString(status) == text) return status;
  }
  return MakeError(ErrorCode::kParse, fmt::format("unknown goal status '{}'", text));
}

bool IsTerminal(GoalStatus status) {
  return status == GoalStatus::kCanceled || status == GoalStatus::kSatisfied ||
         status == GoalStatus::kFailed;
}

}  // namespace selfassess
