#include "goalmgr/clock.h"

#include <algorithm>
#include <thread>

#include "model/error.h"

namespace selfassess {

double VirtualClock::SleepFor(double duration_s, std::stop_token stop) {
  SELFASSESS_CHECK(duration_s >= 0.0);
  if (stop.stop_requested()) return 0.0;
  Advance(duration_s);
  return duration_s;
}

void VirtualClock::Advance(double duration_s) {
  SELFASSESS_CHECK(duration_s >= 0.0);
  double current = now_s_.load();
  while (!now_s_.compare_exchange_weak(current, current + duration_s)) {
  }
}

double RealClock::NowS() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - epoch_).count();
}

double RealClock::SleepFor(double duration_s, std::stop_token stop) {
  SELFASSESS_CHECK(duration_s >= 0.0);
  const double start = NowS();
  const double end = start + duration_s;
  while (!stop.stop_requested()) {
    double remaining = end - NowS();
    if (remaining <= 0.0) break;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(remaining, 0.01)));
  }
  return std::min(NowS() - start, duration_s);
}

}  // namespace selfassess
