#include "model/number_format.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "model/error.h"

namespace selfassess {
namespace {

constexpr double kTiny = 1e-4;     // below: the tiny form of the style
constexpr int kMostDecimals = 9;   // the spoken form's finest decimal
constexpr double kHuge = 1e15;     // from here on, doubles are not all whole numbers

// Removes trailing zeros (and a trailing '.') of a fixed-point number; "-0" is "0".
std::string TrimZeros(std::string text) {
  if (text.find('.') != std::string::npos) {
    while (text.back() == '0') text.pop_back();
    if (text.back() == '.') text.pop_back();
  }
  if (text == "-0") text = "0";
  return text;
}

}  // namespace

std::string FormatNumber(double value, NumberStyle style) {
  SELFASSESS_CHECK(style.significant_digits >= 1 && style.significant_digits <= 17);
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  if (value == 0.0) return "0";
  const double magnitude = std::fabs(value);
  if (magnitude < kTiny && style.exponent_for_tiny) return fmt::format("{:.1e}", value);
  if (magnitude >= kHuge) {
    // 1.2346e+20: the significant digits and an exponent, the mantissa's zeros dropped.
    std::string text = fmt::format("{:.{}e}", value, style.significant_digits - 1);
    const std::size_t e = text.find('e');
    return TrimZeros(text.substr(0, e)) + text.substr(e);
  }
  // As many decimals as the magnitude leaves for the significant digits.
  const int exponent = static_cast<int>(std::floor(std::log10(magnitude)));
  int decimals = std::max(style.significant_digits - 1 - exponent, 0);
  if (magnitude < kTiny) decimals = std::min(decimals, kMostDecimals);
  return TrimZeros(fmt::format("{:.{}f}", value, decimals));
}

}  // namespace selfassess
