#include "model/library_limits.h"

#include <fmt/format.h>

#include <charconv>
#include <cstdint>
#include <system_error>

#include "model/text.h"

namespace selfassess {

Result<void> LibraryLimits::Validate() const {
  if (max_file_bytes < 1 || max_steps < 1 || max_script_depth < 1 || max_name_bytes < 1 ||
      max_text_bytes < 1) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("library limits: file_bytes {}, steps {}, script_depth {}, "
                    "name_bytes {} and text_bytes {} must all be at least 1",
                    max_file_bytes, max_steps, max_script_depth, max_name_bytes,
                    max_text_bytes));
  }
  return Ok();
}

Result<void> LibraryLimits::Set(std::string_view assignment) {
  const std::size_t equals = assignment.find('=');
  const auto fail = [&](std::string_view what) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("--library-limit '{}': {}", Excerpt(assignment), what));
  };
  if (equals == std::string_view::npos) return fail("expected KEY=N");
  const std::string_view key = assignment.substr(0, equals);
  const std::string_view digits = assignment.substr(equals + 1);
  std::uint64_t value = 0;
  auto [end, error] =
      std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() ||
      value < 1) {
    return fail("N must be a whole decimal number of at least 1");
  }
  if (key == "file_bytes") {
    max_file_bytes = value;
  } else if (key == "steps") {
    max_steps = value;
  } else if (key == "name_bytes") {
    max_name_bytes = value;
  } else if (key == "text_bytes") {
    max_text_bytes = value;
  } else {
    return fail("KEY must be one of file_bytes, steps, name_bytes, text_bytes");
  }
  return Ok();
}

std::string LimitHint(std::string_view key, std::size_t value) {
  return fmt::format("(limit {} = {}; --library-limit {}=N)", key, value, key);
}

}  // namespace selfassess
