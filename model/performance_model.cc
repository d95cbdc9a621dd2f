#include "model/performance_model.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "model/enum_names.h"
#include "model/number_format.h"
#include "model/value_ranges.h"

namespace selfassess {

constexpr EnumNames<Outcome, 4> kOutcomeNames{"outcome", "success|failure|timeout|canceled"};

std::string_view ToString(Outcome outcome) { return kOutcomeNames.Name(outcome); }

Result<Outcome> ParseOutcome(std::string_view text) {
  std::string lowered(text);
  std::transform(lowered.begin(), lowered.end(), lowered.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (auto outcome = kOutcomeNames.Find(lowered)) return *outcome;
  if (lowered == "cancelled") return Outcome::kCanceled;
  return MakeError(ErrorCode::kInvalidArgument,
                   fmt::format("unknown outcome '{}': expected success, failure, timeout "
                               "or canceled",
                               text));
}

Result<void> Observation::Validate() const {
  if (duration_s && !IsRecordableDuration(*duration_s)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("duration {} s of {}: {}", WrittenNumber(*duration_s),
                                 signature.key(), RecordableDurationRule()));
  }
  return Ok();
}

void LogDurationStats::Add(double log_duration) {
  count += 1.0;
  sum += log_duration;
  sum_squares += log_duration * log_duration;
}

void LogDurationStats::Merge(const LogDurationStats& other) {
  count += other.count;
  sum += other.sum;
  sum_squares += other.sum_squares;
}

namespace {
// The log-duration of a measured duration; nullopt for an unmeasured one and for 0 s
// (a step rejected before it moved, a condition check): the log-normal has no mass
// there, and one log(0) clamped to a tiny value would drag its mean and inflate its
// spread by orders of magnitude. The outcome still counts.
std::optional<double> LogDuration(const std::optional<double>& duration_s) {
  if (!duration_s || !(*duration_s > 0.0)) return std::nullopt;
  return std::log(*duration_s);
}
}  // namespace

void CellStats::Add(const Observation& observation) {
  switch (observation.outcome) {
    case Outcome::kSuccess:
      successes += 1.0;
      if (auto log_s = LogDuration(observation.duration_s)) success_log_durations.Add(*log_s);
      break;
    case Outcome::kFailure:
      failures += 1.0;
      if (auto log_s = LogDuration(observation.duration_s)) failure_log_durations.Add(*log_s);
      break;
    case Outcome::kTimeout:
    case Outcome::kCanceled:
      if (observation.outcome == Outcome::kTimeout) {
        failures += 1.0;
        timeouts += 1.0;
      } else {
        canceled += 1.0;
      }
      // "It would have taken at least t": at t = 0 that says nothing.
      if (auto log_s = LogDuration(observation.duration_s)) censored_log_durations.push_back(*log_s);
      break;
  }
}

void CellStats::Merge(const CellStats& other) {
  successes += other.successes;
  failures += other.failures;
  timeouts += other.timeouts;
  canceled += other.canceled;
  success_log_durations.Merge(other.success_log_durations);
  failure_log_durations.Merge(other.failure_log_durations);
  censored_log_durations.insert(censored_log_durations.end(),
                                other.censored_log_durations.begin(),
                                other.censored_log_durations.end());
}

Result<void> PerformanceModel::Record(const Observation& observation) {
  if (auto valid = observation.Validate(); !valid) return valid;
  SignatureCells& cells = signatures_[observation.signature];
  cells.total.Add(observation);
  cells.by_context[observation.context].Add(observation);
  for (const Feature& feature : observation.context.features()) {
    cells.by_feature[feature].Add(observation);
  }
  actions_[observation.signature.action()].Add(observation);
  ++size_;
  ++version_;
  return Ok();
}

void PerformanceModel::RecordCell(const Signature& signature, const Context& context,
                                  const CellStats& cell) {
  if (cell.executions() <= 0.0) return;
  SignatureCells& cells = signatures_[signature];
  cells.total.Merge(cell);
  cells.by_context[context].Merge(cell);
  for (const Feature& feature : context.features()) cells.by_feature[feature].Merge(cell);
  actions_[signature.action()].Merge(cell);
  size_ += static_cast<std::size_t>(cell.executions());
  ++version_;
}

const SignatureCells* PerformanceModel::Find(const Signature& signature) const {
  auto it = signatures_.find(signature);
  return it == signatures_.end() ? nullptr : &it->second;
}

const CellStats* PerformanceModel::FindCell(const Signature& signature,
                                            const Context& context) const {
  const SignatureCells* cells = Find(signature);
  if (cells == nullptr) return nullptr;
  auto it = cells->by_context.find(context);
  return it == cells->by_context.end() ? nullptr : &it->second;
}

const CellStats* PerformanceModel::FindFeatureCell(const Signature& signature,
                                                   const Feature& feature) const {
  const SignatureCells* cells = Find(signature);
  if (cells == nullptr) return nullptr;
  auto it = cells->by_feature.find(feature);
  return it == cells->by_feature.end() ? nullptr : &it->second;
}

const CellStats* PerformanceModel::FindAction(std::string_view action) const {
  auto it = actions_.find(std::string(action));
  return it == actions_.end() ? nullptr : &it->second;
}

std::vector<Signature> PerformanceModel::SignaturesOf(std::string_view action) const {
  std::vector<Signature> result;
  for (const auto& [signature, cells] : signatures_) {
    if (signature.action() == action) result.push_back(signature);
  }
  std::sort(result.begin(), result.end());
  return result;
}

std::vector<Signature> PerformanceModel::Signatures() const {
  std::vector<Signature> result;
  result.reserve(signatures_.size());
  for (const auto& [signature, cells] : signatures_) result.push_back(signature);
  std::sort(result.begin(), result.end());
  return result;
}

}  // namespace selfassess
