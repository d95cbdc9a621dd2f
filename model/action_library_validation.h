// Internal to the action library loader: the checks that relate fields to each other
// (duplicate actions, steps naming unknown actions or non-members, undeclared variables,
// recursion). Plain data in; errors are kInvalidArgument at FILE:LINE:COLUMN.
#ifndef SELFASSESS_MODEL_ACTION_LIBRARY_VALIDATION_H_
#define SELFASSESS_MODEL_ACTION_LIBRARY_VALIDATION_H_

#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "model/action_script.h"
#include "model/error.h"
#include "model/script_index.h"
#include "model/term.h"

namespace selfassess::internal {

// A step that names an action, recorded while reading and checked once every action has
// been read.
struct StepReference {
  Term action;
  SourceLocation location;
  std::string path;        // e.g. actions[2].steps[0]
  std::size_t caller = 0;  // index of the script whose steps hold it
};

// Every variable in `used` must be an argument of `script` or ?actor. `what` names the
// user ("step 'raise(?part)'", "say '...'"); `location` and `path` are where it was
// written. Error: kInvalidArgument listing the script's variables.
[[nodiscard]] Result<void> CheckVariables(const SourceLocation& location,
                                          const std::string& path, std::string_view what,
                                          const std::vector<std::string>& used,
                                          const ActionScript& script);

// No two scripts share a name and arity. The error is at the later one (actions[i]).
[[nodiscard]] Result<void> CheckDuplicates(const std::vector<ActionScript>& scripts,
                                           const ScriptIndex& index);

// Every reference names an action of `scripts`, with ground arguments that are members of
// the target's argument types (`types`: the closed types and their members).
[[nodiscard]] Result<void> CheckReferences(
    const std::vector<ActionScript>& scripts, const ScriptIndex& index,
    const std::vector<StepReference>& references,
    const std::map<std::string, std::vector<Term>>& types);

// No action may run itself through its steps: a plan must expand to a finite tree. The
// error is at the step that closes the cycle and spells the chain (a/0 -> b/0 -> a/0).
// Nor may a chain of scripts run one another more than `max_depth` calls deep
// (kLimitExceeded at the first script that starts one). Linear in scripts and steps.
// REQUIRES: CheckReferences(scripts, index, references, ...) succeeded, and every
// reference's caller indexes `scripts`.
[[nodiscard]] Result<void> CheckRecursion(const std::vector<ActionScript>& scripts,
                                          const ScriptIndex& index,
                                          const std::vector<StepReference>& references,
                                          int max_depth);

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_ACTION_LIBRARY_VALIDATION_H_
