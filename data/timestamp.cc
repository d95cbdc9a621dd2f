#include "data/timestamp.h"

#include <fmt/format.h>

#include <ctime>

namespace selfassess {

std::string FormatUtcTimestamp(std::chrono::system_clock::time_point time) {
  using std::chrono::duration_cast;
  using std::chrono::floor;
  using std::chrono::milliseconds;
  using std::chrono::seconds;
  const auto whole_seconds = floor<seconds>(time);
  const auto millis = duration_cast<milliseconds>(time - whole_seconds).count();
  const std::time_t t = std::chrono::system_clock::to_time_t(whole_seconds);
  std::tm utc{};
  gmtime_r(&t, &utc);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:03}Z", utc.tm_year + 1900,
                     utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min, utc.tm_sec,
                     millis);
}

std::string NowUtcTimestamp() {
  return FormatUtcTimestamp(std::chrono::system_clock::now());
}

}  // namespace selfassess
