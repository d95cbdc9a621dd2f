// Internal to the action library loader: reads the steps: of one action (action terms
// and the control steps if / retry / choose / repeat, nested) into Step trees.
#ifndef SELFASSESS_MODEL_ACTION_STEP_READER_H_
#define SELFASSESS_MODEL_ACTION_STEP_READER_H_

#include <cstddef>
#include <vector>

#include "model/action_library_validation.h"
#include "model/action_script.h"
#include "model/error.h"
#include "model/yaml_field_reader.h"

namespace selfassess::internal {

// The most attempts of a `retry` and times of a `repeat` a library may ask for: every
// plan assessment simulates each attempt, so a count in the millions would make one
// answer take minutes (the Monte Carlo engine bounds the work per sample as well, see
// MonteCarloOptions::max_leaf_runs).
inline constexpr int kMaxRetryAttempts = 10000;
inline constexpr int kMaxRepeatTimes = 10000;

// The steps in `field` (a list; an empty node is no steps) of `script`, whose name and
// args are already read. Each action step must use only the script's variables; it is
// appended to `references` with `caller` (the script's index) so that the whole-library
// checks can resolve it later. Error: kParse for a malformed step, nesting deeper
// than 64, or attempts / times above kMaxRetryAttempts / kMaxRepeatTimes, kInvalidArgument for an undeclared variable. On error, `references` may hold
// some of the script's steps.
// kLimitExceeded once `budget` is used up (an alias bomb stops there, not after 10^9
// steps).
// REQUIRES: references != nullptr, budget != nullptr.
// The steps read so far in the whole library, each occurrence of a YAML alias counted
// again, and how many may be (LibraryLimits::max_steps).
struct StepBudget {
  std::size_t read = 0;
  std::size_t max = 0;
};

[[nodiscard]] Result<std::vector<Step>> ReadSteps(const FieldReader& reader,
                                                  const Field& field,
                                                  const ActionScript& script,
                                                  std::size_t caller,
                                                  std::vector<StepReference>* references,
                                                  StepBudget* budget);

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_ACTION_STEP_READER_H_
