#include "goalmgr/action_selector.h"

#include <fmt/format.h>

namespace selfassess {

Result<Selection> ActionSelector::Select(const Term& target, const SuccessFunction& success,
                                         const Context& context) const {
  if (!target.is_atomic_or_compound() || target.name() == "not") {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("goal '{}' must be an action or a state, name or name(args)",
                                 target.ToString()));
  }
  if (auto match = library_.Find(target)) {
    Term action = Substitute(target, match->bindings);
    if (!action.IsGround()) {
      return MakeError(ErrorCode::kInvalidArgument,
                       fmt::format("goal '{}' leaves arguments unbound", target.ToString()));
    }
    return Selection{Goal::Kind::kAction, *match, action};
  }
  std::optional<Selection> best;
  double best_mean = -1.0;
  for (ScriptMatch& candidate : library_.FindByPostCondition(target)) {
    Term action = Substitute(candidate.script->Head(), candidate.bindings);
    if (!action.IsGround()) continue;  // the state does not determine every argument
    auto estimate = success(action, context);
    double mean = estimate ? estimate->mean : 0.0;
    if (mean > best_mean) {
      best_mean = mean;
      best = Selection{Goal::Kind::kState, std::move(candidate), action};
    }
  }
  if (best) return *best;
  return MakeError(ErrorCode::kNotFound,
                   fmt::format("no action of the library performs or achieves '{}'",
                               target.ToString()));
}

}  // namespace selfassess
