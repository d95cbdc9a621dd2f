// The seam through which the success estimator learns what a script's steps compose
// to. A script without an explicit prior takes the moment-matched Beta of its composed
// steps as its prior (DESIGN.md section 5); composing steps means building the
// script's plan (control steps included) and computing the exact moments of its
// success, which is plans/' work (plans/plan_composition.h implements this interface).
// The estimator asks through it and never builds a plan itself, so estimators/ does
// not depend on plans/.
#ifndef SELFASSESS_ESTIMATORS_COMPOSED_PRIOR_H_
#define SELFASSESS_ESTIMATORS_COMPOSED_PRIOR_H_

#include <optional>
#include <string>

#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// The exact first two moments of a script's composed success S over its steps (each
// step on its own model, where it has one, in the empty context, without beliefs).
struct ComposedMoments {
  double mean = 1.0;           // E[S]
  double second_moment = 1.0;  // E[S^2]
};

// A script's composition, or why it has none: an `if` that only beliefs can decide,
// or a plan whose success polynomial grew past the exact engine's limits.
struct Composition {
  std::optional<ComposedMoments> moments;
  std::string why_not;  // set when moments is unset
};

class ComposedPrior {
 public:
  virtual ~ComposedPrior() = default;

  // The composition of the ground script `script` (a head with its arguments bound)
  // over its steps. `depth` is how many scripts deep the script itself stands: a
  // step's own model may need that step's composition in turn, one script deeper, and
  // the implementation refuses to go deeper than its limit (kLimitExceeded). Other
  // errors: kNotFound for a step naming no action of the library. Thread-safe.
  [[nodiscard]] virtual Result<Composition> Compose(const Term& script,
                                                    int depth) const = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_COMPOSED_PRIOR_H_
