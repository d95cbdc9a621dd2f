// Goals (paper section 3.3): a desired state (danced(self)) or an action to perform
// (dance), in predicate form, with a priority and a GoalStatus.
#ifndef SELFASSESS_GOALMGR_GOAL_H_
#define SELFASSESS_GOALMGR_GOAL_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "model/error.h"
#include "model/term.h"

namespace selfassess {

enum class GoalStatus { kPending, kActive, kSuspended, kCanceled, kSatisfied, kFailed };
// "pending", "active", "suspended", "canceled", "satisfied", "failed".
std::string_view ToString(GoalStatus status);
[[nodiscard]] Result<GoalStatus> ParseGoalStatus(std::string_view text);
// True for canceled, satisfied and failed: the goal is in the past goal queue.
bool IsTerminal(GoalStatus status);

using GoalId = std::int64_t;

struct Goal {
  enum class Kind {
    kAction,  // perform this action: dance, raise(arms)
    kState,   // reach this state: danced(self)
  };

  GoalId id = 0;
  Kind kind = Kind::kAction;
  Term target;                 // what was asked for
  Term action;                 // the action chosen to achieve it (== target for kAction)
  int priority = 0;            // higher runs first
  std::optional<double> deadline_s;  // on the goal manager's clock, if any
  GoalStatus status = GoalStatus::kPending;
  std::string justification;   // why it ended as it did, or why it is suspended
  double submitted_s = 0.0;
  std::optional<double> started_s;
  std::optional<double> ended_s;
  bool suspended_by_request = false;  // suspended by Suspend() rather than preempted
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_GOAL_H_
