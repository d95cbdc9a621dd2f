#include "model/error.h"

#include <cstdio>
#include <cstdlib>

#include "model/enum_names.h"

namespace selfassess {

constexpr EnumNames<ErrorCode, 9> kErrorCodeNames{
    "error code",
    "invalid_argument|parse|not_found|unsupported|failed_precondition|limit_exceeded|io|"
    "database|internal"};

std::string_view ToString(ErrorCode code) { return kErrorCodeNames.Name(code); }

bool IsInputError(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
    case ErrorCode::kParse:
    case ErrorCode::kNotFound:
    case ErrorCode::kUnsupported:
    case ErrorCode::kLimitExceeded:
      return true;
    case ErrorCode::kFailedPrecondition:
    case ErrorCode::kIo:
    case ErrorCode::kDatabase:
    case ErrorCode::kInternal:
      return false;
  }
  return false;
}

Error Error::WithContext(std::string_view prefix) const {
  Error copy = *this;
  copy.message = std::string(prefix) + ": " + message;
  return copy;
}

void CheckFailed(const char* file, int line, const char* condition) {
  std::fprintf(stderr, "selfassess: check failed at %s:%d: %s\n", file, line, condition);
  std::abort();
}

}  // namespace selfassess
