// How the robot would do an action, in words (paper section 3.4.1, DESIGN.md section 6):
// "To dance, I raise my arms, I lower my arms, ..., and I lower my arms." Each step is a
// clause built from its script's say template; control steps are put in words.
#ifndef SELFASSESS_DIALOGUE_DESCRIPTION_H_
#define SELFASSESS_DIALOGUE_DESCRIPTION_H_

#include <string>
#include <vector>

#include "model/action_library.h"
#include "model/action_script.h"
#include "model/error.h"
#include "model/term.h"

namespace selfassess {

// One step as a clause, its variables bound by the enclosing script's `bindings`:
//   action  "I look left" (the step's say template filled in)
//   if      "if blocked(door), I push door, otherwise I open door" (no "otherwise"
//           part without else steps; "I do nothing" for an empty branch)
//   retry   "I grasp cup (trying up to 3 times)"
//   repeat  "I step forward 4 times" ("once" for 1)
//   choose  "either I open door and I walk through or I break door and I walk through"
std::string DescribeStep(const ActionLibrary& library, const Step& step,
                         const Bindings& bindings);
// A list of steps as one clause: the DescribeStep clauses joined by JoinClauses.
std::string DescribeSteps(const ActionLibrary& library, const std::vector<Step>& steps,
                          const Bindings& bindings);

// The whole answer to "Describe how to X." for an action the library knows:
//   a script     "To dance, I raise my arms, ..., and I lower my arms."
//   a primitive  "To raise my arms, I just raise my arms: it is one of my basic actions."
//   no steps     "To wait, I do nothing: it has no steps."
// Errors: kNotFound when ActionLibrary::Find has no script for `action`.
[[nodiscard]] Result<std::string> DescribeHow(const ActionLibrary& library, const Term& action);

}  // namespace selfassess

#endif  // SELFASSESS_DIALOGUE_DESCRIPTION_H_
