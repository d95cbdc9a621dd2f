// The bounds an action library must keep, so that any file, however hostile, is
// rejected quickly and in bounded memory (a YAML alias bomb of 10^9 steps, a 50 MB
// name, a chain of 20000 scripts). The defaults are far above any real library (the
// Nao's has 30 actions, 8 KB, nesting 3); each can be raised. An error names the limit
// it hit and how to change it: "... (limit steps = 100000; --library-limit
// steps=N)".
#ifndef SELFASSESS_MODEL_LIBRARY_LIMITS_H_
#define SELFASSESS_MODEL_LIBRARY_LIMITS_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "model/error.h"

namespace selfassess {

// How deep scripts may run one another: the plan builder's, the estimators' and the
// library's bound.
inline constexpr int kMaxScriptDepth = 32;

struct LibraryLimits {
  // Default 16 MiB. The size of the file (checked before it is read).
  std::size_t max_file_bytes = std::size_t{16} << 20;
  // Default 100,000. Steps read in the whole library, each occurrence of a YAML alias
  // counted again (an alias bomb expands to billions); reading that many takes about
  // half a second.
  std::size_t max_steps = 100000;
  // Default 32 (kMaxScriptDepth). The longest chain of scripts whose steps run one
  // another (a0 runs a1 runs a2 ...), counted in calls. Not settable with Set(): the
  // plan builder, the estimators and the executor expand to kMaxScriptDepth, and a
  // library they could not expand is rejected here, when it is loaded.
  int max_script_depth = kMaxScriptDepth;
  // Default 256 bytes. A name: the robot's, an action's, a type's, an argument's.
  std::size_t max_name_bytes = 256;
  // Default 4096 bytes. Any other text: a term, a condition, a say: text.
  std::size_t max_text_bytes = 4096;

  // Errors (kInvalidArgument) unless every limit is at least 1.
  [[nodiscard]] Result<void> Validate() const;
  // Sets the limit named `key` (file_bytes, steps, name_bytes, text_bytes) from
  // "KEY=N", N a whole decimal number >= 1.
  [[nodiscard]] Result<void> Set(std::string_view assignment);
};

// "(limit steps = 100000; --library-limit steps=N)": what a limit error appends.
std::string LimitHint(std::string_view key, std::size_t value);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_LIBRARY_LIMITS_H_
