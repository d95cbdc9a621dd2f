#include "model/action_library_syntax.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace selfassess::internal {

bool IsNameStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }

bool IsNameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}

bool IsName(std::string_view text) {
  if (text.empty() || !IsNameStart(text.front())) return false;
  return std::all_of(text.begin(), text.end(), IsNameChar);
}

std::string Join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::string ActionSignature(std::string_view name, std::size_t arity) {
  return fmt::format("{}/{}", name, arity);
}

std::unexpected<Error> FailAt(const SourceLocation& location, const std::string& path,
                              std::string what, ErrorCode code) {
  std::string where = location.ToString();
  if (path.empty()) return MakeError(code, fmt::format("{}: {}", where, what));
  return MakeError(code, fmt::format("{}: {}: {}", where, path, what));
}

}  // namespace selfassess::internal
