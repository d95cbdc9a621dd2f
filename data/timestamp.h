// Wall-clock timestamps as the experience store writes them: ISO-8601 UTC with
// milliseconds, "2026-12-12T10:07:55.123Z" (sortable as text).
#ifndef SELFASSESS_DATA_TIMESTAMP_H_
#define SELFASSESS_DATA_TIMESTAMP_H_

#include <chrono>
#include <string>

namespace selfassess {

// "2026-12-12T10:07:55.123Z" for `time` (truncated to the millisecond).
std::string FormatUtcTimestamp(std::chrono::system_clock::time_point time);

// FormatUtcTimestamp(now).
std::string NowUtcTimestamp();

}  // namespace selfassess

#endif  // SELFASSESS_DATA_TIMESTAMP_H_
