// ActionSelector: from a goal to the action script that achieves it: by name and
// arguments for an action goal (dance), by post-condition for a state goal
// (danced(self)), preferring the candidate with the highest assessed success.
#ifndef SELFASSESS_GOALMGR_ACTION_SELECTOR_H_
#define SELFASSESS_GOALMGR_ACTION_SELECTOR_H_

#include <functional>

#include "estimators/success_estimator.h"
#include "goalmgr/goal.h"
#include "model/action_library.h"
#include "model/context.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// The chosen script with its bindings and the ground action term that runs it.
struct Selection {
  Goal::Kind kind = Goal::Kind::kAction;
  ScriptMatch match;
  Term action;
};

// The success estimate of a ground action in a context (for a GoalManager: the plan
// assessment's, which composes control steps too).
using SuccessFunction =
    std::function<Result<SuccessEstimate>(const Term& action, const Context& context)>;

class ActionSelector {
 public:
  // `library` must outlive the selector.
  explicit ActionSelector(const ActionLibrary& library) : library_(library) {}

  // Selects the script for `target`: a script whose head unifies with it (an action
  // goal), else the scripts whose success post-conditions achieve it (a state goal),
  // ranked by the mean of `success` in `context` (library order on ties; a candidate
  // `success` cannot estimate ranks last).
  // Errors: kNotFound ("no action achieves fly") when nothing matches;
  // kInvalidArgument when the target is not a name or name(args), or the chosen
  // script's arguments stay unbound.
  [[nodiscard]] Result<Selection> Select(const Term& target, const SuccessFunction& success,
                                         const Context& context) const;

 private:
  const ActionLibrary& library_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_ACTION_SELECTOR_H_
