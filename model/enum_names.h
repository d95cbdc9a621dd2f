// One table of names for an enum with a fixed set of values, read by both its ToString
// and its Parse, so that the two never disagree and no switch is written twice:
//
//   constexpr EnumNames<CompareBy, 3> kCompareByNames{
//       "comparison", {{{CompareBy::kSuccess, "success"}, {CompareBy::kDuration, "duration"},
//                       {CompareBy::kDeadline, "deadline"}}}};
//   std::string_view ToString(CompareBy by) { return kCompareByNames.Name(by); }
#ifndef SELFASSESS_MODEL_ENUM_NAMES_H_
#define SELFASSESS_MODEL_ENUM_NAMES_H_

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>

#include "model/error.h"

namespace selfassess {

template <typename Enum, std::size_t N>
struct EnumNames {
  // What a value is, for Parse's error: "action status".
  std::string_view what;
  std::array<std::pair<Enum, std::string_view>, N> entries;

  // The name of `value`. REQUIRES: `value` is in the table (it aborts otherwise).
  constexpr std::string_view Name(Enum value) const {
    for (const auto& [entry, name] : entries) {
      if (entry == value) return name;
    }
    SELFASSESS_CHECK(false && "a value missing from its EnumNames table");
    return {};
  }

  // The value named `text` (exactly). Errors: kParse "unknown WHAT 'TEXT'".
  [[nodiscard]] Result<Enum> Parse(std::string_view text) const {
    for (const auto& [entry, name] : entries) {
      if (name == text) return entry;
    }
    return MakeError(ErrorCode::kParse,
                     "unknown " + std::string(what) + " '" + std::string(text) + "'");
  }
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_ENUM_NAMES_H_
