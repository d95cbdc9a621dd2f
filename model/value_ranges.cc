#include "model/value_ranges.h"

#include <fmt/format.h>

#include <cmath>

namespace selfassess {

bool ValueRange::Contains(double value) const {
  return std::isfinite(value) && value >= min && value <= max;
}

std::string ValueRange::Describe() const {
  // Nine significant digits show 1 - 1e-6 as 0.999999, not 1.
  return fmt::format("from {:.9g}{} to {:.9g}{}", min, unit, max, unit);
}

bool IsRecordableDuration(double duration_s) {
  return duration_s == 0.0 || kRecordedDurationRange.Contains(duration_s);
}

std::string RecordableDurationRule() {
  return fmt::format("a duration must be 0 or {}", kRecordedDurationRange.Describe());
}

Result<void> CheckInRange(double value, const ValueRange& range, std::string_view what) {
  if (range.Contains(value)) return Ok();
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("{}: outside the range {}", what, range.Describe()));
}

}  // namespace selfassess
