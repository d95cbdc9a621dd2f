// The performance model's data: sufficient statistics of every recorded execution,
// keyed by signature x exact context, with running aggregates per signature, per
// signature x single feature value, and per action name (pooled over arguments).
// It holds counts, never priors: estimators/ combines these with the library's priors
// through the back-off chain of DESIGN.md section 5. The experience store is the truth;
// a PerformanceModel can always be rebuilt by replaying recorded executions.
#ifndef SELFASSESS_MODEL_PERFORMANCE_MODEL_H_
#define SELFASSESS_MODEL_PERFORMANCE_MODEL_H_

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "model/context.h"
#include "model/error.h"
#include "model/signature.h"

namespace selfassess {

// How an execution ended. For the success model, kFailure and kTimeout count as
// failures and kCanceled counts as neither (the action was stopped from outside). For
// the duration model, kTimeout and kCanceled are right-censored observations of the
// success duration: it would have taken at least that long.
enum class Outcome { kSuccess, kFailure, kTimeout, kCanceled };
std::string_view ToString(Outcome outcome);
// "success", "failure", "timeout", "canceled" (also "cancelled"). Errors name the text.
[[nodiscard]] Result<Outcome> ParseOutcome(std::string_view text);

// One execution of a signature in a context.
struct Observation {
  Signature signature;
  Context context;
  Outcome outcome = Outcome::kSuccess;
  std::optional<double> duration_s;  // absent when not measured

  // Errors (kInvalidArgument) for a negative, NaN or infinite duration, naming it.
  [[nodiscard]] Result<void> Validate() const;
};

// Sufficient statistics of uncensored log durations: count, sum, sum of squares.
struct LogDurationStats {
  double count = 0.0;
  double sum = 0.0;
  double sum_squares = 0.0;
  void Add(double log_duration);
  void Merge(const LogDurationStats& other);
  double Mean() const { return count > 0 ? sum / count : 0.0; }
};

// Sufficient statistics of one cell (any aggregation level).
struct CellStats {
  double successes = 0.0;
  double failures = 0.0;   // includes timeouts
  double timeouts = 0.0;
  double canceled = 0.0;
  LogDurationStats success_log_durations;
  LogDurationStats failure_log_durations;
  // log(duration) of timed-out and canceled runs: right-censored success durations.
  std::vector<double> censored_log_durations;

  void Add(const Observation& observation);
  void Merge(const CellStats& other);
  // Trials that inform the success model: successes + failures.
  double trials() const { return successes + failures; }
  // Every execution, canceled ones included.
  double executions() const { return successes + failures + canceled; }
};

// Every cell of one signature.
struct SignatureCells {
  CellStats total;
  std::map<Context, CellStats> by_context;   // exact full contexts as recorded
  std::map<Feature, CellStats> by_feature;   // each single feature value, marginal
};

class PerformanceModel {
 public:
  // Adds one execution. Errors (from Observation::Validate) change nothing.
  [[nodiscard]] Result<void> Record(const Observation& observation);
  // Adds `cell`, the statistics of executions of `signature` all in exactly `context`
  // (built with CellStats::Add), as if each execution had been passed to Record: sums
  // may differ in the last bits and censored durations come in another order. An
  // empty cell adds nothing. Lets the experience store replay executions aggregated
  // per cell (data/sqlite_store_rebuild.cc).
  void RecordCell(const Signature& signature, const Context& context,
                  const CellStats& cell);

  // The cells of a signature, or nullptr when it was never recorded.
  const SignatureCells* Find(const Signature& signature) const;
  // The cell of the signature in exactly this context, or nullptr.
  const CellStats* FindCell(const Signature& signature, const Context& context) const;
  // The marginal cell of one feature value, or nullptr.
  const CellStats* FindFeatureCell(const Signature& signature, const Feature& feature) const;
  // The action's pooled cell over all its signatures, or nullptr.
  const CellStats* FindAction(std::string_view action) const;
  // The recorded signatures of an action, sorted.
  std::vector<Signature> SignaturesOf(std::string_view action) const;
  // Every recorded signature, sorted.
  std::vector<Signature> Signatures() const;

  // Number of executions recorded.
  std::size_t size() const { return size_; }
  // Changes whenever the model changes (every Record and RecordCell), so that fits
  // derived from it can be cached and invalidated.
  std::uint64_t version() const { return version_; }

 private:
  std::unordered_map<Signature, SignatureCells, SignatureHash> signatures_;
  std::unordered_map<std::string, CellStats> actions_;
  std::size_t size_ = 0;
  std::uint64_t version_ = 0;
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_PERFORMANCE_MODEL_H_
