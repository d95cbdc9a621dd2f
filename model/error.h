// The one error type of selfassess: a code and a message that names what and where.
// Recoverable failures return Result<T> (std::expected<T, Error>); no exception
// crosses a module's public API.
#ifndef SELFASSESS_MODEL_ERROR_H_
#define SELFASSESS_MODEL_ERROR_H_

#include <expected>
#include <string>
#include <string_view>
#include <utility>

namespace selfassess {

enum class ErrorCode {
  kInvalidArgument,     // a value out of range or malformed (bad usage or bad input)
  kParse,               // text that does not parse: a term, a YAML file, a context feature
  kNotFound,            // an unknown action, goal, step or record
  kUnsupported,         // a valid request this version cannot answer
  kFailedPrecondition,  // the state does not allow it (no goal running, ...)
  kLimitExceeded,       // a configured bound was hit (resolution depth, plan size)
  kIo,                  // a file or directory cannot be read or written
  kDatabase,            // the experience store failed (corrupt, locked, ...)
  kInternal,            // a bug or an unexpected failure of a dependency
};

// "invalid_argument", "parse", ...
std::string_view ToString(ErrorCode code);

// True for the codes that mean the caller's input was wrong (CLI exit status 2);
// false for failures of the environment or the program (exit status 1).
bool IsInputError(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;

  // Returns a copy whose message is "prefix: message" (adds where it happened).
  Error WithContext(std::string_view prefix) const;
};

template <typename T>
using Result = std::expected<T, Error>;

// Result<void> success value: `return Ok();`
inline Result<void> Ok() { return {}; }

inline std::unexpected<Error> MakeError(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

// Programmer errors (a violated REQUIRES: of a header) abort through this check.
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition);

}  // namespace selfassess

#define SELFASSESS_CHECK(condition)                                       \
  do {                                                                   \
    if (!(condition)) ::selfassess::CheckFailed(__FILE__, __LINE__, #condition); \
  } while (false)

#endif  // SELFASSESS_MODEL_ERROR_H_
