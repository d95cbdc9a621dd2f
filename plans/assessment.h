// What the plan assessor answers (plans/plan_assessor.h): the success and duration of
// an action or plan, and how they were computed. Each answer mode computes a
// SuccessAnswer — one distribution type — and ToEstimate turns every one of them into
// the SuccessEstimate callers see, in one way.
#ifndef SELFASSESS_PLANS_ASSESSMENT_H_
#define SELFASSESS_PLANS_ASSESSMENT_H_

#include <optional>
#include <string>
#include <string_view>

#include "estimators/duration_estimate.h"
#include "estimators/success_estimate.h"
#include "estimators/success_estimator.h"
#include "model/beta_bernoulli.h"
#include "model/context.h"
#include "model/error.h"
#include "model/term.h"
#include "plans/plan_monte_carlo.h"

namespace selfassess {

// How an assessment's success was computed (its answer mode). ToString gives the text
// that `query` prints and `query --json` writes as "method".
enum class AssessmentMethod {
  kOwnModel,              // "own model": the back-off chain's model of the action itself
  kDefault,               // "default": a primitive with nothing known, Beta(1, 1)
  kExactComposition,      // "exact composition": the plan's success polynomial, exactly
  kMonteCarlo,            // "Monte Carlo": the plan's success sampled (no exact answer)
  kOwnModelScaledByPlan,  // "own model scaled by the plan": a what-if on an own model
  kConditionNotMet,       // "condition not met": a pre- or operating condition fails now
  kInSituOwnModel,        // "in situ: own model spread over its steps"
  kInSituConditioned,     // "in situ: conditioned on the steps done"
};
std::string_view ToString(AssessmentMethod method);
// The inverse of ToString. Errors (kParse) name the text.
[[nodiscard]] Result<AssessmentMethod> ParseAssessmentMethod(std::string_view text);

// The answer to "how likely, how sure, how long" for one action or plan.
//  - success: always set; its `source` says which level answered, its `note` any
//    approximation; a condition that does not hold now sets unmet_condition and makes
//    it a point mass at 0 (alpha 1e-9, beta 1 stand for it).
//  - duration: for a plan, the time of the runs that succeed (as an action's own model
//    counts its successful runs), probability_within P(done within T | success); the
//    figures over all runs are in `simulation` and named in duration.note. Empty (no
//    quantiles) when there is no duration: a condition not met, every step done, or
//    success asked alone.
//  - success_within_deadline: P(succeeded and done within T), when a deadline was set.
//  - simulation: the Monte Carlo run behind any sampled figure, when there was one.
struct PlanAssessment {
  SuccessEstimate success;
  DurationEstimate duration;
  std::optional<MonteCarloFigure> success_within_deadline;
  AssessmentMethod method = AssessmentMethod::kOwnModel;
  std::optional<MonteCarloResult> simulation;

  // Some figure came from sampling.
  bool monte_carlo() const { return simulation.has_value(); }
};

// One answer mode's success distribution, before it is summarized. Either the
// estimator's own summary, passed through as it is (`estimated`: an own model, whose
// logistic level has an interval of its own, or the default), or a Beta with the
// figures it stands for:
//  - beta: the distribution the intervals and P(p > t) are read from (exact, or
//    moment-matched to a composition, or of a given mean and strength);
//  - mean: the reported mean (the Beta's but for the clamp that keeps it proper);
//  - sd: the reported sd when it is known exactly and the Beta only matches it;
//  - point_mass_at_zero: a success that is certainly 0 (a condition not met): mean,
//    sd and intervals 0, alpha 1e-9 and beta 1 standing for it.
struct SuccessAnswer {
  std::optional<SuccessEstimate> estimated;
  BetaBernoulli beta;
  double mean = 0.5;
  std::optional<double> sd;
  bool point_mass_at_zero = false;
  bool exact = false;  // alpha and beta exact rather than matched
  EstimateSource source = EstimateSource::kComposed;
  double n = 0.0;
  std::string prior;
  std::string note;
  std::optional<std::string> unmet_condition;

  // The estimator's summary, unchanged.
  static SuccessAnswer Estimated(SuccessEstimate estimate);
  // The Beta of mean `mean` (kept within [1e-9, 1 - 1e-9]) and strength `strength`,
  // reporting `mean` itself: how a rescaled answer keeps the spread it had.
  static SuccessAnswer OfMeanAndStrength(double mean, double strength);
  // The moment-matched Beta of an exact (or sampled) mean and variance, reporting both.
  static SuccessAnswer OfMoments(double mean, double variance);
};

// The estimate callers see of `answer` for `action` in `context`: the estimated summary
// as it is, or the Beta summarized at options.level (with P(p > threshold) when asked,
// the highest-density interval when options.highest_density) and the answer's figures
// and provenance.
SuccessEstimate ToEstimate(const SuccessAnswer& answer, const Term& action,
                           const Context& context, const EstimatorOptions& options);

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_ASSESSMENT_H_
