// The ranges in which selfassess's mathematics is sound, for every number a user
// supplies: library priors, duration priors, recorded durations. Inside them every
// summary (Beta quantiles and intervals through Boost.Math, log-normal moments, censored
// fits) is finite and accurate to the digits the CLI prints; outside them a value is
// rejected where it is read, with the range in the message. README.md lists the same
// ranges ("Ranges").
#ifndef SELFASSESS_MODEL_VALUE_RANGES_H_
#define SELFASSESS_MODEL_VALUE_RANGES_H_

#include <string>
#include <string_view>

#include "model/error.h"

namespace selfassess {

// A closed range [min, max] of finite numbers.
struct ValueRange {
  double min = 0.0;
  double max = 0.0;
  std::string_view unit;  // "" or " s", appended to the bounds when shown

  bool Contains(double value) const;  // false for NaN and infinities
  // "from 1e-06 to 0.999999", "from 1e-06 s to 10000000 s"
  std::string Describe() const;
};

// A prior mean of success (library `prior.mean`, an `if` step's `p:`): a probability
// further than a millionth from 0 and 1.
inline constexpr ValueRange kPriorMeanRange{1e-6, 1.0 - 1e-6, ""};
// A prior strength in pseudo-observations (library `prior.strength`). With the mean's
// range this keeps alpha and beta of every prior within [1e-9, 1e6]; Boost's incomplete
// beta inverse is accurate there, and stays so as experience adds counts (it is
// checked up to 1e10; BetaBernoulli falls back to the normal limit beyond that).
inline constexpr ValueRange kPriorStrengthRange{1e-3, 1e6, ""};
// A library duration prior's median (`duration_prior.median_s`): a millisecond to 11.6
// days.
inline constexpr ValueRange kDurationMedianRange{1e-3, 1e6, " s"};
// A duration prior's spread, the sd of log duration: exp(3) is a factor of 20 either
// way at one sd, and mean = median exp(spread^2 / 2) stays finite.
inline constexpr ValueRange kDurationSpreadRange{1e-2, 3.0, ""};
// A recorded duration (`record --duration`, stored executions): 0 (not moved: counts
// for success, not for duration), or a microsecond to 10^7 s (116 days), so that no
// single record can push a log-normal mean or a sum of durations to infinity, or drag
// a log-duration mean by hundreds of nats.
inline constexpr ValueRange kRecordedDurationRange{1e-6, 1e7, " s"};
bool IsRecordableDuration(double duration_s);  // 0, or within kRecordedDurationRange
// "a duration must be 0 or from 1e-06 s to 10000000 s"
std::string RecordableDurationRule();

// Ok when `range` contains `value`; else kInvalidArgument
// "<what>: outside the range from <min> to <max>" (`what` names the value as given:
// "--duration 1e308").
[[nodiscard]] Result<void> CheckInRange(double value, const ValueRange& range,
                                        std::string_view what);

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_VALUE_RANGES_H_
