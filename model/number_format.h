// The one policy for numbers on user-facing lines — the command line's text, the notes
// of estimates, the justifications of the execution tree, the reports and the robot's
// speech: fixed notation, significant digits (or a fixed number of decimals where
// figures stand side by side), trailing zeros dropped, and tiny magnitudes in a
// readable form. (JSON output is not a line for people: it keeps every digit.)
#ifndef SELFASSESS_MODEL_NUMBER_FORMAT_H_
#define SELFASSESS_MODEL_NUMBER_FORMAT_H_

#include <optional>
#include <string>

namespace selfassess {

struct NumberStyle {
  // Default 5. At most this many significant digits (0.91667, 7.4153, 123457): the
  // integer part is never rounded away. Ignored when `decimals` is set.
  int significant_digits = 5;
  // Default unset. This many decimals instead, for figures compared side by side
  // ("0.80 vs 0.83", "+0.01667").
  std::optional<int> decimals = std::nullopt;
  // Default false: trailing zeros (and a trailing '.') are dropped. True keeps them:
  // "0.80", "2.0".
  bool keep_trailing_zeros = false;
  // How a magnitude below 1e-4 reads. Default false, as spoken: written out, to at
  // most 9 decimals, smaller magnitudes reading 0 ("0.000012346", "0.0000001", "0"),
  // never an exponent. True, for written lines where a tiny value must stay visible:
  // two significant digits and an exponent ("2.0e-11", "1.2e-06").
  bool exponent_for_tiny = false;
  // Default false. True: a positive value has a '+' ("+0.01667"), as a change does.
  bool plus_sign = false;
};

// The style of written lines: the command line, notes and reports.
inline constexpr NumberStyle kWrittenNumber{.exponent_for_tiny = true};

// `value` in `style`: "0.9", "0.91667", "1", "12.5", "123457", "-0.25"; magnitudes of
// 1e15 and more with an exponent ("1.2346e+20"); "0" for zero (never "-0"); "nan",
// "inf" and "-inf" for non-finite values.
// REQUIRES: 1 <= style.significant_digits <= 17; 0 <= *style.decimals <= 17.
std::string FormatNumber(double value, NumberStyle style = {});

// FormatNumber(value, kWrittenNumber): a number on a written line.
inline std::string WrittenNumber(double value) {
  return FormatNumber(value, kWrittenNumber);
}

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_NUMBER_FORMAT_H_
