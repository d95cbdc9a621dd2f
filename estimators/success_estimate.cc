#include "estimators/success_estimate.h"

#include <fmt/format.h>

#include "model/enum_names.h"

namespace selfassess {

constexpr EnumNames<EstimateSource, 7> kNames{
    "estimate source", "context|signature|action|logistic|composed|prior|default"};

std::string_view ToString(EstimateSource source) { return kNames.Name(source); }

Result<EstimateSource> ParseEstimateSource(std::string_view text) {
  return kNames.Parse(text);
}

BetaBernoulli SuccessEstimate::distribution() const {
  auto beta_distribution = BetaBernoulli::FromAlphaBeta(alpha, beta);
  SELFASSESS_CHECK(beta_distribution.has_value());
  return *beta_distribution;
}

void Summarize(const BetaBernoulli& beta, double level, std::optional<double> threshold,
               bool highest_density, SuccessEstimate& estimate) {
  estimate.mean = beta.Mean();
  estimate.sd = beta.Sd();
  estimate.level = level;
  estimate.interval = beta.CredibleInterval(level);
  estimate.hdi = highest_density ? beta.HighestDensityInterval(level) : estimate.interval;
  estimate.alpha = beta.alpha();
  estimate.beta = beta.beta();
  estimate.threshold = threshold;
  estimate.probability_above.reset();
  if (threshold) estimate.probability_above = beta.ProbabilityAbove(*threshold);
}

}  // namespace selfassess
