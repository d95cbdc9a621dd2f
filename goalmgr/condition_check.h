// The kinds of condition check the executor makes, each a kCondition node of the
// execution tree whose label is the kind's name: a step's pre-conditions before it
// starts, its operating conditions while it runs, its post-conditions after, and the
// condition of an `if`.
#ifndef SELFASSESS_GOALMGR_CONDITION_CHECK_H_
#define SELFASSESS_GOALMGR_CONDITION_CHECK_H_

#include <string_view>

#include "goalmgr/execution_tree.h"
#include "model/error.h"

namespace selfassess {

enum class ConditionCheck { kPre, kOperating, kPost, kIf };
// "pre", "operating", "post", "if": the check node's label.
std::string_view ToString(ConditionCheck check);

// Why a node fails when a check of this kind finds a condition that does not hold:
// kPreconditionFailed, kOperatingConditionFailed, kPostconditionFailed, or (an `if`
// whose condition is false) kConditionFalse.
Justification::Reason FailureReason(ConditionCheck check);

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CONDITION_CHECK_H_
