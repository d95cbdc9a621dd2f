// The number policy of every user-facing line (model/number_format.h).
#include "model/number_format.h"

#include <gtest/gtest.h>

#include <limits>

namespace selfassess {
namespace {

TEST(NumberFormat, FiveSignificantDigitsInFixedNotation) {
  EXPECT_EQ(FormatNumber(0.9), "0.9");
  EXPECT_EQ(FormatNumber(5.5 / 6.0), "0.91667");
  EXPECT_EQ(FormatNumber(7.41528), "7.4153");
  EXPECT_EQ(FormatNumber(123456.7), "123457") << "the integer part is never rounded away";
  EXPECT_EQ(FormatNumber(-0.25), "-0.25");
  EXPECT_EQ(FormatNumber(-0.0), "0");
  EXPECT_EQ(FormatNumber(-1e-12), "0") << "spoken: rounds to zero, unsigned";
}

TEST(NumberFormat, TinyMagnitudesAreWrittenOutWhenSpokenAndInExponentFormWhenWritten) {
  // The interval [0.000000000020433, 0.18332].
  EXPECT_EQ(FormatNumber(2.0433e-11), "0");
  EXPECT_EQ(WrittenNumber(2.0433e-11), "2.0e-11");
  EXPECT_EQ(WrittenNumber(0.18332), "0.18332");
  EXPECT_EQ(FormatNumber(0.0000123456), "0.000012346");
  EXPECT_EQ(WrittenNumber(0.0000123456), "1.2e-05");
  EXPECT_EQ(WrittenNumber(0.00012346), "0.00012346") << "1e-4 and above: fixed";
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::denorm_min()), "0");
}

TEST(NumberFormat, HugeMagnitudesHaveAnExponent) {
  EXPECT_EQ(FormatNumber(1e308), "1e+308");
  EXPECT_EQ(WrittenNumber(1.23456789e20), "1.2346e+20");
  EXPECT_EQ(FormatNumber(999999999999999.0), "999999999999999");
}

TEST(NumberFormat, DecimalsForFiguresSideBySide) {
  const NumberStyle two{.decimals = 2, .keep_trailing_zeros = true};
  EXPECT_EQ(FormatNumber(0.8, two), "0.80");
  EXPECT_EQ(FormatNumber(0.0, two), "0.00");
  EXPECT_EQ(FormatNumber(0.125, {.decimals = 2}), "0.12")
      << "round half to even of 0.125";
  const NumberStyle change{.decimals = 5, .exponent_for_tiny = true, .plus_sign = true};
  EXPECT_EQ(FormatNumber(5.5 / 6.0 - 0.9, change), "+0.01667");
  EXPECT_EQ(FormatNumber(-0.1, change), "-0.1");
  EXPECT_EQ(FormatNumber(1.2e-6, change), "+1.2e-06");
}

TEST(NumberFormat, NonFiniteValuesAreNamed) {
  EXPECT_EQ(FormatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(WrittenNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(FormatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

}  // namespace
}  // namespace selfassess
