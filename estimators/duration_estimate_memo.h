// A memo of EstimateDuration's answers for the long-lived duration estimators: a cell
// with censored runs costs a numerical fit of several milliseconds, and its answer
// changes only when the cell's runs or its prior do. Keyed by the inputs themselves
// (the prior's parameters and description, the uncensored statistics, every censored
// run), so an entry can never be stale: a new run changes the key, not the entry.
#ifndef SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_MEMO_H_
#define SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_MEMO_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "estimators/duration_estimate.h"
#include "model/duration_model.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

class DurationEstimateMemo {
 public:
  // Keeps at most `capacity` answers; the oldest is dropped first. REQUIRES:
  // capacity >= 1.
  explicit DurationEstimateMemo(std::size_t capacity = 256);

  // The answer remembered for exactly these inputs, else compute() (called without
  // the memo's lock held), remembered when it succeeds; errors are not remembered.
  // `variant` tells apart answers of the same inputs that differ in what was computed
  // (with or without the quantiles). compute() must be a pure function of the inputs
  // and the variant (EstimateDuration with fixed options is). Thread-safe.
  [[nodiscard]] Result<DurationEstimate> GetOrCompute(
      const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
      std::span<const double> censored_log_durations, int variant,
      const std::function<Result<DurationEstimate>()>& compute) const;

  // Answers served from the memo and answers computed, since construction (tests).
  std::uint64_t hits() const;
  std::uint64_t misses() const;
  std::size_t size() const;

 private:
  struct Key {
    NormalInverseGamma prior;
    bool weak_default = false;
    std::string description;
    LogDurationStats uncensored;
    std::vector<double> censored;
    int variant = 0;
    std::size_t hash = 0;
  };
  struct Entry {
    Key key;
    DurationEstimate estimate;
  };
  static bool SameKey(const Key& key, const LogNormalDurationModel& prior,
                      const LogDurationStats& uncensored,
                      std::span<const double> censored, int variant, std::size_t hash);

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  mutable std::vector<Entry> entries_;  // a ring of capacity_ once full
  mutable std::size_t next_ = 0;        // the slot the next answer replaces, once full
  mutable std::uint64_t hits_ = 0;
  mutable std::uint64_t misses_ = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_DURATION_ESTIMATE_MEMO_H_
