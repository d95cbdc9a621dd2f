#include "plans/root_conditions.h"

#include <algorithm>

namespace selfassess {
namespace {

bool Contains(const std::vector<Term>& terms, const Term& term) {
  return std::find(terms.begin(), terms.end(), term) != terms.end();
}

}  // namespace

Result<RootConditions> CheckRootConditions(const ActionLibrary& library,
                                           const BeliefStore* beliefs, const Term& action,
                                           const Hypotheses& hypotheses) {
  RootConditions result;
  auto match = library.Find(action);
  if (!match) return result;
  for (const std::vector<Term>* list : {&match->script->pre, &match->script->operating}) {
    for (const Term& condition : *list) {
      result.conditions.push_back(Substitute(condition, match->bindings));
    }
  }
  for (const Term& condition : result.conditions) {
    std::optional<bool> holds;
    if (Contains(hypotheses.assume_false, condition)) {
      holds = false;
    } else if (Contains(hypotheses.assume_true, condition)) {
      holds = true;
    } else if (beliefs != nullptr) {
      auto decided = HoldsUnder(*beliefs, hypotheses, {condition});
      if (!decided) return std::unexpected(decided.error());
      holds = *decided;
    }
    if (!holds) {
      result.undecided.push_back(condition);
    } else if (!*holds) {
      result.failed = condition;
      return result;
    }
  }
  return result;
}

}  // namespace selfassess
