#include "notebooks-free-reports/report_format.h"

#include <fmt/format.h>

#include "model/number_format.h"

namespace selfassess::internal {

std::string FormatProbability(double p) { return WrittenNumber(p); }

std::string FormatChange(double delta) {
  // To the 5 decimals of the probabilities it compares; a change too small for them in
  // exponent form, so that a real change never prints as zero.
  return FormatNumber(delta, {.decimals = 5, .exponent_for_tiny = true, .plus_sign = true});
}

std::string FormatDuration(std::optional<double> duration_s) {
  if (!duration_s) return "—";
  return FormatNumber(*duration_s, {.significant_digits = 3, .exponent_for_tiny = true}) + " s";
}

std::string FormatClock(std::optional<double> clock_s) {
  if (!clock_s) return "—";
  return fmt::format("t = {} s", FormatNumber(*clock_s, {.decimals = 3}));
}

std::string FormatLevel(double level) {
  return FormatNumber(level * 100.0, {.significant_digits = 4}) + "%";
}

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
