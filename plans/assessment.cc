#include "plans/assessment.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "model/enum_names.h"

namespace selfassess {
constexpr EnumNames<AssessmentMethod, 8> kMethodNames{
    "assessment method",
    "own model|default|exact composition|Monte Carlo|own model scaled by the plan|"
    "condition not met|in situ: own model spread over its steps|"
    "in situ: conditioned on the steps done"};

std::string_view ToString(AssessmentMethod method) { return kMethodNames.Name(method); }

Result<AssessmentMethod> ParseAssessmentMethod(std::string_view text) {
  return kMethodNames.Parse(text);
}

SuccessAnswer SuccessAnswer::Estimated(SuccessEstimate estimate) {
  SuccessAnswer answer;
  answer.estimated = std::move(estimate);
  return answer;
}

SuccessAnswer SuccessAnswer::OfMeanAndStrength(double mean, double strength) {
  SuccessAnswer answer;
  answer.beta =
      *BetaBernoulli::FromMeanStrength(std::clamp(mean, 1e-9, 1.0 - 1e-9), strength);
  answer.mean = mean;
  return answer;
}

SuccessAnswer SuccessAnswer::OfMoments(double mean, double variance) {
  SuccessAnswer answer;
  variance = std::max(variance, 0.0);
  answer.beta =
      BetaBernoulli::MomentMatched(std::clamp(mean, 1e-12, 1.0 - 1e-12), variance);
  answer.mean = mean;
  answer.sd = std::sqrt(variance);
  return answer;
}

SuccessEstimate ToEstimate(const SuccessAnswer& answer, const Term& action,
                           const Context& context, const EstimatorOptions& options) {
  if (answer.estimated) return *answer.estimated;
  SuccessEstimate estimate;
  estimate.action = action.ToString();
  estimate.context = context;
  if (answer.point_mass_at_zero) {
    estimate.level = options.level;
    estimate.threshold = options.threshold;
    estimate.alpha = 1e-9;
    estimate.beta = 1.0;
    estimate.mean = 0.0;
    estimate.sd = 0.0;
    estimate.interval = {0.0, 0.0};
    estimate.hdi = {0.0, 0.0};
    if (estimate.threshold) estimate.probability_above = 0.0;
  } else {
    Summarize(answer.beta, options.level, options.threshold, options.highest_density,
              estimate);
    estimate.mean = answer.mean;
    if (answer.sd) estimate.sd = *answer.sd;
  }
  estimate.exact = answer.exact;
  estimate.source = answer.source;
  estimate.n = answer.n;
  estimate.prior = answer.prior;
  estimate.note = answer.note;
  estimate.unmet_condition = answer.unmet_condition;
  return estimate;
}

}  // namespace selfassess
