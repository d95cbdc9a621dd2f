#include "model/hypotheses.h"

namespace selfassess {

Result<bool> HoldsUnder(const BeliefStore& beliefs, const Hypotheses& hypotheses,
                        const std::vector<Term>& conditions) {
  if (hypotheses.assume_true.empty() && hypotheses.assume_false.empty()) {
    return beliefs.HoldsAll(conditions);
  }
  BeliefStore assumed = beliefs;
  for (const Term& fact : hypotheses.assume_true) (void)assumed.Assert(fact);
  for (const Term& fact : hypotheses.assume_false) assumed.Retract(fact);
  return assumed.HoldsAll(conditions);
}

}  // namespace selfassess
