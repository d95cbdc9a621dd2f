// The clock the executor and the robot share: virtual in tests and scripted chats
// (time moves only when something waits), real time in interactive use.
#ifndef SELFASSESS_GOALMGR_CLOCK_H_
#define SELFASSESS_GOALMGR_CLOCK_H_

#include <atomic>
#include <chrono>
#include <stop_token>

namespace selfassess {

class Clock {
 public:
  virtual ~Clock() = default;
  // Seconds since the clock's epoch (its construction). Thread-safe.
  virtual double NowS() const = 0;
  // Waits `duration_s` seconds, or less when `stop` is requested first. Returns the
  // seconds actually waited. A virtual clock advances at once and never blocks.
  // REQUIRES: duration_s >= 0.
  virtual double SleepFor(double duration_s, std::stop_token stop = {}) = 0;
};

// Time moves only through SleepFor() and Advance(). Thread-safe.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(double start_s = 0.0) : now_s_(start_s) {}
  double NowS() const override { return now_s_.load(); }
  double SleepFor(double duration_s, std::stop_token stop = {}) override;
  // REQUIRES: duration_s >= 0.
  void Advance(double duration_s);

 private:
  std::atomic<double> now_s_;
};

// std::chrono::steady_clock; SleepFor() sleeps in short slices so a stop request is
// honoured within about 10 ms. Thread-safe.
class RealClock final : public Clock {
 public:
  RealClock() : epoch_(std::chrono::steady_clock::now()) {}
  double NowS() const override;
  double SleepFor(double duration_s, std::stop_token stop = {}) override;

 private:
  std::chrono::steady_clock::time_point epoch_;
};

}  // namespace selfassess

#endif  // SELFASSESS_GOALMGR_CLOCK_H_
