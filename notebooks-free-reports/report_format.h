// How the reports print numbers and table cells, in the number policy of
// model/number_format.h (written lines): probabilities with up to 5 significant
// digits, durations with 3, credible intervals with their level named, Markdown cells
// with '|' escaped. Internal to notebooks-free-reports/.
#ifndef SELFASSESS_NOTEBOOKS_FREE_REPORTS_REPORT_FORMAT_H_
#define SELFASSESS_NOTEBOOKS_FREE_REPORTS_REPORT_FORMAT_H_

#include <optional>
#include <string>
#include <string_view>

namespace selfassess::internal {

// Up to 5 significant digits, no trailing zeros: 0.9, 0.91667, 1, 0.13. Also used for
// effective sample sizes (1, 5.5). Non-finite values print as "nan" / "inf".
std::string FormatProbability(double p);

// A signed change of a probability: 5 decimals with trailing zeros trimmed
// ("+0.01667", "-0.1"), "0" for no change, and a change below 1e-4 in exponent form
// ("+1.2e-06") so that a real change never prints as zero.
std::string FormatChange(double delta);

// A duration in seconds with 3 significant digits: "1.23 s", "12.3 s", "0 s"; values
// of 1000 s or more print without decimals ("1234 s"). "—" when absent.
std::string FormatDuration(std::optional<double> duration_s);

// A time on the mission clock, to the millisecond with trailing zeros trimmed:
// "t = 12.5 s". "—" when absent.
std::string FormatClock(std::optional<double> clock_s);

// "90%" for 0.9, "97.5%" for 0.975.
std::string FormatLevel(double level);

// "90% interval [0.63, 1]".
std::string FormatInterval(double level, double lower, double upper);

// A Markdown table cell: '|' escaped as "\|", line breaks turned into spaces, and
// "—" for an empty text.
std::string MarkdownCell(std::string_view text);

// Text for a Markdown line outside tables: line breaks turned into spaces.
std::string MarkdownInline(std::string_view text);

}  // namespace selfassess::internal

#endif  // SELFASSESS_NOTEBOOKS_FREE_REPORTS_REPORT_FORMAT_H_
