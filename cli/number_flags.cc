#include "cli/number_flags.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <system_error>

#include "model/text.h"

namespace selfassess::cli {
namespace {

bool AllDigits(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) {
    return std::isdigit(c) != 0;
  });
}

std::string Got(const std::string& text) {
  return fmt::format("got '{}'", Excerpt(text));
}

}  // namespace

CLI::Validator WholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        if (AllDigits(text)) return {};
        return fmt::format("expected a whole decimal number of 0 or more, {}", Got(text));
      },
      "N");
}

CLI::Validator SignedWholeNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::string_view digits = text;
        if (!digits.empty() && digits.front() == '-') digits.remove_prefix(1);
        if (AllDigits(digits)) return {};
        return fmt::format("expected a whole decimal number, {}", Got(text));
      },
      "N");
}

CLI::Validator DecimalNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double value = 0.0;
        const bool hex = text.find_first_of("xX") != std::string::npos;
        auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value,
                                            std::chars_format::general);
        if (!text.empty() && !hex && error == std::errc() &&
            end == text.data() + text.size() && std::isfinite(value)) {
          return {};
        }
        return fmt::format("expected a finite decimal number, {}", Got(text));
      },
      "X");
}

}  // namespace selfassess::cli
