// The summary of a success distribution that every caller sees: mean, sd, credible
// intervals, the Beta behind them, how many observations and which level of the
// back-off chain answered. Never a bare number.
#ifndef SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATE_H_
#define SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATE_H_

#include <optional>
#include <string>
#include <string_view>

#include "model/beta_bernoulli.h"
#include "model/context.h"
#include "model/error.h"

namespace selfassess {

// Which level of the back-off chain (DESIGN.md section 5) produced an estimate.
enum class EstimateSource {
  kContext,    // 1: the signature's own cell in that context (its experience on its prior)
  kSignature,  // 2: the signature's own model without context (or for an empty context)
  kAction,     // 3: the action pooled over its arguments
  kLogistic,   // the logistic context model of a signature (several features at once)
  kComposed,   // 4: the composition of the script's steps
  kPrior,      // the library's explicit prior, no experience yet
  kDefault,    // 5: nothing known about a primitive: Beta(1, 1)
};
std::string_view ToString(EstimateSource source);
[[nodiscard]] Result<EstimateSource> ParseEstimateSource(std::string_view text);

struct SuccessEstimate {
  std::string action;         // the action or plan as asked: "dance", "raise(arms)"
  Context context;            // the context it was asked in
  double mean = 0.5;          // E[p]; also the predictive probability of the next attempt
  double sd = 0.0;
  double level = 0.9;         // the credible level of the intervals
  Interval interval;          // equal-tailed credible interval at `level`
  Interval hdi;               // highest-density interval at `level`
  double alpha = 1.0;         // the Beta: exact (conjugate) or moment-matched (composed)
  double beta = 1.0;
  bool exact = true;          // false when alpha/beta are moment-matched
  EstimateSource source = EstimateSource::kDefault;
  double n = 0.0;             // observations (trials) behind it
  std::string prior;          // where the prior came from: "library prior mean 0.9, strength 5"
  std::string note;           // anything the user should know (a fallback, an approximation)
  // Set when a pre- or operating condition of the action does not hold now (the
  // condition, "down(arms)"): the success is then certainly 0.
  std::optional<std::string> unmet_condition;
  std::optional<double> threshold;           // when asked: P(p > threshold)
  std::optional<double> probability_above;

  BetaBernoulli distribution() const;
};

// Fills mean, sd, intervals, alpha, beta (and P(p > threshold) when given) from a Beta;
// the highest-density interval only with `highest_density` (it costs a search), else
// hdi is the central interval. REQUIRES: 0 < level < 1; threshold, when given, in
// [0, 1].
void Summarize(const BetaBernoulli& beta, double level, std::optional<double> threshold,
               bool highest_density, SuccessEstimate& estimate);

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_SUCCESS_ESTIMATE_H_
