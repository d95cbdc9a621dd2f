// What-if hypotheses over the robot's beliefs and plans: states assumed to hold or not,
// top-level steps assumed done, steps left out, and (in situ) the time the first
// remaining step has already run. An assessment under hypotheses executes nothing and
// changes no belief: the states are assumed on a copy.
#ifndef SELFASSESS_MODEL_HYPOTHESES_H_
#define SELFASSESS_MODEL_HYPOTHESES_H_

#include <vector>

#include "model/belief_store.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

struct Hypotheses {
  std::vector<Term> assume_true;   // states assumed to hold (decides ifs and conditions)
  std::vector<Term> assume_false;  // states assumed not to hold
  int completed = 0;               // the first N top-level steps are already done
  std::vector<Term> removed;       // steps left out wherever they occur
  // In situ: seconds the first remaining top-level step has been running.
  double current_elapsed_s = 0.0;

  bool empty() const {
    return assume_true.empty() && assume_false.empty() && completed == 0 &&
           removed.empty() && current_elapsed_s == 0.0;
  }
  // True when the only hypothesis is that the first `completed` (> 0) steps are done.
  bool only_completed() const {
    return completed > 0 && assume_true.empty() && assume_false.empty() &&
           removed.empty() && current_elapsed_s == 0.0;
  }
};

// Whether `conditions` all hold in `beliefs` once the hypotheses' states are assumed
// (asserted, then retracted); the beliefs are copied only when there is something to
// assume, and never changed. The belief store's errors.
[[nodiscard]] Result<bool> HoldsUnder(const BeliefStore& beliefs,
                                      const Hypotheses& hypotheses,
                                      const std::vector<Term>& conditions);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_HYPOTHESES_H_
