#include "model/error.h"

#include <cstdio>
#include <cstdlib>

namespace selfassess {

std::string_view ToString(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument: return "invalid_argument";
    case ErrorCode::kParse: return "parse";
    case ErrorCode::kNotFound: return "not_found";
    case ErrorCode::kUnsupported: return "unsupported";
    case ErrorCode::kFailedPrecondition: return "failed_precondition";
    case ErrorCode::kLimitExceeded: return "limit_exceeded";
    case ErrorCode::kIo: return "io";
    case ErrorCode::kDatabase: return "database";
    case ErrorCode::kInternal: return "internal";
  }
  return "internal";
}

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
