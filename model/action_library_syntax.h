// Internal to the action library loader: what a name is in a library file, and how its
// error messages are spelled ("FILE:LINE:COLUMN: field: what", lists, signatures).
#ifndef SELFASSESS_MODEL_ACTION_LIBRARY_SYNTAX_H_
#define SELFASSESS_MODEL_ACTION_LIBRARY_SYNTAX_H_

#include <cstddef>
#include <expected>
#include <string>
#include <string_view>
#include <vector>

#include "model/action_script.h"
#include "model/error.h"

namespace selfassess::internal {

// A letter: how a name (and a variable name after '?') starts.
bool IsNameStart(char c);
// A letter, digit, '_' or '-': what may follow in a name.
bool IsNameChar(char c);
// True for a name: a letter, then letters, digits, '_' or '-'.
bool IsName(std::string_view text);

// `items` joined by `separator`; empty for no items.
std::string Join(const std::vector<std::string>& items, std::string_view separator);

// "name/arity", e.g. raise/1: how errors name an action.
std::string ActionSignature(std::string_view name, std::size_t arity);

// The loader's error: "FILE:LINE:COLUMN: path: what" ("FILE:LINE:COLUMN: what" when
// `path` is empty), with `code` (kParse for a malformed field, kInvalidArgument for
// fields inconsistent with each other).
std::unexpected<Error> FailAt(const SourceLocation& location, const std::string& path,
                              std::string what, ErrorCode code = ErrorCode::kParse);

}  // namespace selfassess::internal

#endif  // SELFASSESS_MODEL_ACTION_LIBRARY_SYNTAX_H_
