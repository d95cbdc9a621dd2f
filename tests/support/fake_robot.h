// A scriptable fake Robot for unit tests: every primitive succeeds after a fixed
// duration unless told otherwise; outcomes can be queued per signature; calls are
// counted; a hook can act at the end of each primitive. Takes its time on the given
// Clock, like a real body.
#ifndef SELFASSESS_TESTS_SUPPORT_FAKE_ROBOT_H_
#define SELFASSESS_TESTS_SUPPORT_FAKE_ROBOT_H_

#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "goalmgr/clock.h"
#include "goalmgr/robot.h"

namespace selfassess::testing_support {

class FakeRobot : public Robot {
 public:
  explicit FakeRobot(Clock& clock, double default_duration_s = 1.0)
      : clock_(clock), default_duration_s_(default_duration_s) {}

  // The next executions of `signature` (a key such as "look(left)") end like this.
  void QueueOutcome(const std::string& signature, Outcome outcome, double duration_s,
                    std::string justification = "") {
    std::lock_guard lock(mutex_);
    queued_[signature].push_back(PrimitiveResult{outcome, duration_s, std::move(justification)});
  }
  void SetDuration(const std::string& signature, double duration_s) {
    std::lock_guard lock(mutex_);
    durations_[signature] = duration_s;
  }
  // Primitives named here (action names) cannot be executed by this body.
  void Forbid(const std::string& action) {
    std::lock_guard lock(mutex_);
    forbidden_.insert(action);
  }
  void SetContext(Context context) {
    std::lock_guard lock(mutex_);
    context_ = std::move(context);
  }
  void SetObservation(const std::string& condition, std::optional<bool> value) {
    std::lock_guard lock(mutex_);
    observations_[condition] = value;
  }
  // Called in every Execute() once the primitive's time has passed and before its result
  // is decided, without the robot's lock: a test acts there "in the last moment" of a
  // primitive (a stop requested then does not cancel it). The goal manager's lock is
  // released while a primitive runs, so the hook may call the manager.
  void SetAfterSleep(std::function<void(const Signature&)> hook) {
    std::lock_guard lock(mutex_);
    after_sleep_ = std::move(hook);
  }

  bool CanExecute(const Signature& primitive) const override {
    std::lock_guard lock(mutex_);
    return forbidden_.count(primitive.action()) == 0;
  }

  PrimitiveResult Execute(const Signature& primitive, std::stop_token stop) override {
    PrimitiveResult result{Outcome::kSuccess, default_duration_s_, ""};
    {
      std::lock_guard lock(mutex_);
      calls_.push_back(primitive.key());
      if (auto it = durations_.find(primitive.key()); it != durations_.end()) {
        result.duration_s = it->second;
      }
      if (auto it = queued_.find(primitive.key()); it != queued_.end() && !it->second.empty()) {
        result = it->second.front();
        it->second.pop_front();
      }
    }
    double waited = clock_.SleepFor(result.duration_s, stop);
    std::function<void(const Signature&)> after_sleep;
    {
      std::lock_guard lock(mutex_);
      after_sleep = after_sleep_;
    }
    if (after_sleep) after_sleep(primitive);
    if (stop.stop_requested() && waited < result.duration_s) {
      return PrimitiveResult{Outcome::kCanceled, waited, "stopped"};
    }
    return result;
  }

  Context CurrentContext() const override {
    std::lock_guard lock(mutex_);
    return context_;
  }

  std::optional<bool> Observe(const Term& condition) override {
    std::lock_guard lock(mutex_);
    observed_.push_back(condition.ToString());
    auto it = observations_.find(condition.ToString());
    if (it == observations_.end()) return std::nullopt;
    return it->second;
  }

  std::vector<std::string> calls() const {
    std::lock_guard lock(mutex_);
    return calls_;
  }
  std::vector<std::string> observed() const {
    std::lock_guard lock(mutex_);
    return observed_;
  }
  int CallCount(const std::string& signature) const {
    std::lock_guard lock(mutex_);
    int count = 0;
    for (const std::string& call : calls_) count += call == signature ? 1 : 0;
    return count;
  }

 private:
  Clock& clock_;
  double default_duration_s_;
  mutable std::mutex mutex_;
  std::map<std::string, std::deque<PrimitiveResult>> queued_;
  std::map<std::string, double> durations_;
  std::map<std::string, std::optional<bool>> observations_;
  std::set<std::string> forbidden_;
  std::function<void(const Signature&)> after_sleep_;
  Context context_;
  std::vector<std::string> calls_;
  std::vector<std::string> observed_;
};

}  // namespace selfassess::testing_support

#endif  // SELFASSESS_TESTS_SUPPORT_FAKE_ROBOT_H_
