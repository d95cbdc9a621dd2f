#include "model/number_format.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <string_view>
#include <system_error>

#include "model/error.h"

namespace selfassess {
namespace {

constexpr double kTiny = 1e-4;    // below: the tiny form of the style
constexpr int kMostDecimals = 9;  // the spoken form's finest decimal
constexpr double kHuge = 1e15;    // from here on, doubles are not all whole numbers
// 10^d for the significant digits d = 0 ... 17.
constexpr std::array<double, 18> kPowersOfTen = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,
                                                 1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17};

// Removes trailing zeros (and a trailing '.') of a fixed-point number.
std::string TrimZeros(std::string text) {
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  return text;
}

// The digits of `value` (not zero, finite) in `style`, without a '+'.
std::string Digits(double value, const NumberStyle& style) {
  const double magnitude = std::fabs(value);
  if (magnitude < kTiny && style.exponent_for_tiny) return fmt::format("{:.1e}", value);
  if (magnitude >= kHuge) {
    // 1.2346e+20: the significant digits and an exponent, the mantissa's zeros dropped.
    std::string text = fmt::format("{:.{}e}", value, style.significant_digits - 1);
    const std::size_t e = text.find('e');
    return TrimZeros(text.substr(0, e)) + text.substr(e);
  }
  if (!style.decimals && !style.keep_trailing_zeros && magnitude >= kTiny &&
      magnitude < kPowersOfTen[static_cast<std::size_t>(style.significant_digits)]) {
    // The common case in one call, allocating only the result: from 1e-4 up to
    // 10^digits, %g of this precision (std::to_chars, general) is exactly this policy
    // (fixed notation, trailing zeros dropped). A value that rounds up to 10^digits
    // comes back with an exponent and takes the general path below.
    char buffer[32];
    const auto written =
        std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general,
                      style.significant_digits);
    const std::string_view text(buffer, static_cast<std::size_t>(written.ptr - buffer));
    if (written.ec == std::errc() && text.find('e') == std::string_view::npos) {
      return std::string(text);
    }
  }
  int decimals = 0;
  if (style.decimals) {
    decimals = *style.decimals;
  } else {
    // As many decimals as the magnitude leaves for the significant digits.
    const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
    decimals = std::max(style.significant_digits - 1 - exponent, 0);
    if (magnitude < kTiny) decimals = std::min(decimals, kMostDecimals);
  }
  std::string text = fmt::format("{:.{}f}", value, decimals);
  if (!style.keep_trailing_zeros) text = TrimZeros(std::move(text));
  // A value that rounds to zero reads as zero, unsigned.
  if (text.find_first_not_of("-0.") == std::string::npos && text.front() == '-') {
    text.erase(0, 1);
  }
  return text;
}

}  // namespace

std::string FormatNumber(double value, NumberStyle style) {
  SELFASSESS_CHECK(style.significant_digits >= 1 && style.significant_digits <= 17);
  SELFASSESS_CHECK(!style.decimals || (*style.decimals >= 0 && *style.decimals <= 17));
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? (style.plus_sign ? "+inf" : "inf") : "-inf";
  if (value == 0.0) {
    return style.decimals && style.keep_trailing_zeros
               ? fmt::format("{:.{}f}", 0.0, *style.decimals)
               : std::string("0");
  }
  std::string digits = Digits(value, style);
  if (style.plus_sign && value > 0.0 &&
      digits.find_first_not_of("0.") != std::string::npos) {
    digits.insert(0, "+");
  }
  return digits;
}

}  // namespace selfassess
