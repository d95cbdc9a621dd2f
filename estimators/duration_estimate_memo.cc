#include "estimators/duration_estimate_memo.h"

#include <algorithm>
#include <bit>
#include <utility>

namespace selfassess {
namespace {

// Bit patterns, so that the key compares (and hashes) the doubles exactly.
std::uint64_t Bits(double x) { return std::bit_cast<std::uint64_t>(x); }

void Mix(std::size_t& hash, std::uint64_t value) {
  hash ^= value + 0x9e3779b97f4a7c15ULL + (hash << 6) + (hash >> 2);
}

std::size_t HashOf(const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
                   std::span<const double> censored, int variant) {
  std::size_t hash = static_cast<std::size_t>(variant);
  const NormalInverseGamma& p = prior.parameters();
  for (double x : {p.mean, p.kappa, p.shape, p.scale, uncensored.count, uncensored.sum,
                   uncensored.sum_squares}) {
    Mix(hash, Bits(x));
  }
  Mix(hash, censored.size());
  for (double c : censored) Mix(hash, Bits(c));
  return hash;
}

bool SameBits(double a, double b) { return Bits(a) == Bits(b); }

}  // namespace

DurationEstimateMemo::DurationEstimateMemo(std::size_t capacity)
    : capacity_(std::max<std::size_t>(capacity, 1)) {}

bool DurationEstimateMemo::SameKey(const Key& key, const LogNormalDurationModel& prior,
                                   const LogDurationStats& uncensored,
                                   std::span<const double> censored, int variant,
                                   std::size_t hash) {
  const NormalInverseGamma& p = prior.parameters();
  return key.hash == hash && key.variant == variant &&
         SameBits(key.prior.mean, p.mean) && SameBits(key.prior.kappa, p.kappa) &&
         SameBits(key.prior.shape, p.shape) && SameBits(key.prior.scale, p.scale) &&
         SameBits(key.uncensored.count, uncensored.count) &&
         SameBits(key.uncensored.sum, uncensored.sum) &&
         SameBits(key.uncensored.sum_squares, uncensored.sum_squares) &&
         key.weak_default == prior.is_weak_default() &&
         key.censored.size() == censored.size() &&
         std::equal(key.censored.begin(), key.censored.end(), censored.begin(),
                    SameBits) &&
         key.description == prior.description();
}

Result<DurationEstimate> DurationEstimateMemo::GetOrCompute(
    const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
    std::span<const double> censored_log_durations, int variant,
    const std::function<Result<DurationEstimate>()>& compute) const {
  const std::size_t hash = HashOf(prior, uncensored, censored_log_durations, variant);
  {
    std::lock_guard lock(mutex_);
    for (const Entry& entry : entries_) {
      if (SameKey(entry.key, prior, uncensored, censored_log_durations, variant, hash)) {
        ++hits_;
        return entry.estimate;
      }
    }
  }
  // Computed outside the lock: a fit takes milliseconds, and two threads computing the
  // same answer at once both get it right.
  Result<DurationEstimate> estimate = compute();
  if (!estimate) return estimate;
  Entry entry{Key{prior.parameters(), prior.is_weak_default(), prior.description(),
                  uncensored,
                  std::vector<double>(censored_log_durations.begin(),
                                      censored_log_durations.end()),
                  variant, hash},
              *estimate};
  std::lock_guard lock(mutex_);
  ++misses_;
  if (entries_.size() < capacity_) {
    entries_.push_back(std::move(entry));
  } else {
    entries_[next_] = std::move(entry);
    next_ = (next_ + 1) % capacity_;
  }
  return estimate;
}

std::uint64_t DurationEstimateMemo::hits() const {
  std::lock_guard lock(mutex_);
  return hits_;
}

std::uint64_t DurationEstimateMemo::misses() const {
  std::lock_guard lock(mutex_);
  return misses_;
}

std::size_t DurationEstimateMemo::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

}  // namespace selfassess
