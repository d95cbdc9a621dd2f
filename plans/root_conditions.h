// The asked action's own pre- and operating conditions, decided now against the
// beliefs with what-if hypotheses applied: one that does not hold means the action
// cannot succeed now (the executor would not start it, or would stop it at once).
#ifndef SELFASSESS_PLANS_ROOT_CONDITIONS_H_
#define SELFASSESS_PLANS_ROOT_CONDITIONS_H_

#include <optional>
#include <vector>

#include "model/action_library.h"
#include "model/belief_store.h"
#include "model/error.h"
#include "model/hypotheses.h"
#include "model/term.h"

namespace selfassess {

struct RootConditions {
  std::vector<Term> conditions;  // pre then operating, bound
  std::optional<Term> failed;    // the first one that does not hold
  std::vector<Term> undecided;   // those no belief store or hypothesis decides
};

// The conditions of `action` (none for an action the library does not know: the
// estimators name it), each decided by the hypotheses (assume_false first, then
// assume_true), else by `beliefs` under the hypotheses, else undecided (no beliefs).
// Stops at the first that fails. Errors: the belief store's.
[[nodiscard]] Result<RootConditions> CheckRootConditions(const ActionLibrary& library,
                                                         const BeliefStore* beliefs,
                                                         const Term& action,
                                                         const Hypotheses& hypotheses);

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_ROOT_CONDITIONS_H_
