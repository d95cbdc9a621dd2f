#include "notebooks-free-reports/report_format.h"

#include <cmath>

#include <fmt/format.h>

namespace selfassess::internal {
namespace {

// Removes trailing zeros (and a trailing '.') from a fixed-point number.
std::string TrimZeros(std::string text) {
  if (text.find('.') == std::string::npos) return text;
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

}  // namespace

std::string FormatProbability(double p) {
  if (p == 0.0) return "0";  // never "-0"
  return fmt::format("{:.5g}", p);
}

std::string FormatChange(double delta) {
  if (delta == 0.0) return "0";
  if (!std::isfinite(delta)) return fmt::format("{:+}", delta);
  if (std::fabs(delta) < 1e-5) return fmt::format("{:+.5g}", delta);
  return TrimZeros(fmt::format("{:+.5f}", delta));
}

std::string FormatDuration(std::optional<double> duration_s) {
  if (!duration_s) return "—";
  const double seconds = *duration_s;
  if (seconds == 0.0) return "0 s";
  if (std::isfinite(seconds) && std::fabs(seconds) >= 1000.0) {
    return fmt::format("{:.0f} s", seconds);
  }
  return fmt::format("{:.3g} s", seconds);
}

std::string FormatClock(std::optional<double> clock_s) {
  if (!clock_s) return "—";
  if (!std::isfinite(*clock_s)) return fmt::format("t = {} s", *clock_s);
  std::string text = TrimZeros(fmt::format("{:.3f}", *clock_s));
  if (text == "-0") text = "0";
  return fmt::format("t = {} s", text);
}

std::string FormatLevel(double level) { return fmt::format("{:.4g}%", level * 100.0); }

std::string FormatInterval(double level, double lower, double upper) {
  return fmt::format("{} interval [{}, {}]", FormatLevel(level), FormatProbability(lower),
                     FormatProbability(upper));
}

std::string MarkdownCell(std::string_view text) {
  if (text.empty()) return "—";
  std::string cell;
  cell.reserve(text.size());
  for (char c : text) {
    if (c == '|') {
      cell += "\\|";
    } else if (c == '\n' || c == '\r') {
      cell += ' ';
    } else {
      cell += c;
    }
  }
  return cell;
}

std::string MarkdownInline(std::string_view text) {
  std::string line(text);
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return line;
}

}  // namespace selfassess::internal
