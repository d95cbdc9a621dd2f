// Internal to ActionLibrary: turns the YAML text of a library into validated
// ActionLibrary::Parts, or the first error at FILE:LINE:COLUMN. Keeps libyaml out of
// action_library.cc; no exception leaves it.
#ifndef SELFASSESS_MODEL_ACTION_LIBRARY_LOADER_H_
#define SELFASSESS_MODEL_ACTION_LIBRARY_LOADER_H_

#include <string_view>

#include "model/action_library.h"
#include "model/error.h"
#include "model/library_limits.h"

namespace selfassess::internal {

// Parses and validates a whole library; `source_name` stands for the file in error
// messages ("nao.yaml:14:13: actions[2].prior.mean: expected ...").
//
// Error codes: kParse when one field is malformed on its own (YAML syntax, a term that
// does not parse, a wrong kind of node, a number out of range, an unknown or missing
// key); kInvalidArgument when fields are well-formed but inconsistent with each other
// (a duplicate action, a step naming no action, an undeclared variable or type, a
// constant that is not a member of its argument's type, an action that calls itself);
// kInternal when libyaml or the allocator fails unexpectedly.
// `limits` bound the text's size, its steps (aliases counted each time), names, texts
// and script depth: kLimitExceeded. Text that is not UTF-8 or holds a NUL byte is
// kParse at its line and column.
[[nodiscard]] Result<ActionLibrary::Parts> LoadLibraryParts(std::string_view yaml,
                                                            std::string_view source_name,
                                                            const LibraryLimits& limits);

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_ACTION_LIBRARY_LOADER_H_
