// One table of names for an enum with a fixed set of values, read by both its ToString
// and its Parse, so that the two never disagree and no switch is written twice. The
// names are given in one string, '|'-separated, in the order the enumerators are
// declared (an enum class whose values are 0, 1, ..., N - 1, as every enum here is):
//
//   enum class CompareBy { kSuccess, kDuration, kDeadline };
//   constexpr EnumNames<CompareBy, 3> kCompareByNames{"comparison",
//   "success|duration|deadline"}; std::string_view ToString(CompareBy by) { return
//   kCompareByNames.Name(by); }
//
// A table whose count of names differs from N does not compile.
#ifndef SELFASSESS_MODEL_ENUM_NAMES_H_
#define SELFASSESS_MODEL_ENUM_NAMES_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "model/error.h"

namespace selfassess {

template <typename Enum, std::size_t N>
class EnumNames {
 public:
  // `what` names a value in Parse's error ("action status"); `names` as above.
  consteval EnumNames(std::string_view what, std::string_view names) : what_(what) {
    std::size_t count = 0;
    while (true) {
      const std::size_t bar = names.find('|');
      if (count == N) throw "EnumNames: more names than enumerators";
      names_[count++] = names.substr(0, bar);
      if (bar == std::string_view::npos) break;
      names.remove_prefix(bar + 1);
    }
    if (count != N) throw "EnumNames: fewer names than enumerators";
  }

  // The name of `value`. REQUIRES: `value` is one of the N enumerators.
  constexpr std::string_view Name(Enum value) const {
    const auto index = static_cast<std::size_t>(value);
    SELFASSESS_CHECK(index < N);
    return names_[index];
  }

  // The value named exactly `text`, or nullopt.
  constexpr std::optional<Enum> Find(std::string_view text) const {
    for (std::size_t i = 0; i < N; ++i) {
      if (names_[i] == text) return static_cast<Enum>(i);
    }
    return std::nullopt;
  }

  // The value named exactly `text`. Errors: kParse "unknown WHAT 'TEXT'".
  [[nodiscard]] Result<Enum> Parse(std::string_view text) const {
    if (auto value = Find(text)) return *value;
    return MakeError(ErrorCode::kParse,
                     "unknown " + std::string(what_) + " '" + std::string(text) + "'");
  }

 private:
  std::string_view what_;
  std::array<std::string_view, N> names_{};
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_ENUM_NAMES_H_
