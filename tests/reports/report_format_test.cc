// Tests of how the reports print numbers and Markdown cells
// (notebooks-free-reports/report_format.h).
#include "notebooks-free-reports/report_format.h"

#include <optional>

#include <gtest/gtest.h>

namespace selfassess {
namespace {

TEST(ReportFormat, ProbabilitiesHaveUpToFiveSignificantDigits) {
  EXPECT_EQ(internal::FormatProbability(0.9), "0.9");
  EXPECT_EQ(internal::FormatProbability(5.5 / 6.0), "0.91667");
  EXPECT_EQ(internal::FormatProbability(1.0), "1");
  EXPECT_EQ(internal::FormatProbability(0.0), "0");
  EXPECT_EQ(internal::FormatProbability(-0.0), "0");
  EXPECT_EQ(internal::FormatInterval(0.9, 0.63, 1.0), "90% interval [0.63, 1]");
  EXPECT_EQ(internal::FormatLevel(0.975), "97.5%");
}

TEST(ReportFormat, ChangesAreSigned) {
  EXPECT_EQ(internal::FormatChange(5.5 / 6.0 - 0.9), "+0.01667");
  EXPECT_EQ(internal::FormatChange(-0.1), "-0.1");
  EXPECT_EQ(internal::FormatChange(0.0), "0");
  EXPECT_EQ(internal::FormatChange(1.2e-6), "+1.2e-06");
}

TEST(ReportFormat, DurationsHaveThreeSignificantDigits) {
  EXPECT_EQ(internal::FormatDuration(1.234), "1.23 s");
  EXPECT_EQ(internal::FormatDuration(12.34), "12.3 s");
  EXPECT_EQ(internal::FormatDuration(0.0), "0 s");
  EXPECT_EQ(internal::FormatDuration(1234.4), "1234 s");
  EXPECT_EQ(internal::FormatDuration(std::nullopt), "—");
  EXPECT_EQ(internal::FormatClock(12.25), "t = 12.25 s");
  EXPECT_EQ(internal::FormatClock(3.0), "t = 3 s");
}

TEST(ReportFormat, MarkdownCellsEscapePipesAndLineBreaks) {
  EXPECT_EQ(internal::MarkdownCell("a | b\nc"), "a \\| b c");
  EXPECT_EQ(internal::MarkdownCell(""), "—");
}

}  // namespace
}  // namespace selfassess
