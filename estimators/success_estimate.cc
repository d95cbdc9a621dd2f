#include "estimators/success_estimate.h"

#include <fmt/format.h>

namespace selfassess {

std::string_view ToString(EstimateSource source) {
  switch (source) {
    case EstimateSource::kContext: return "context";
    case EstimateSource::kSignature: return "signature";
    case EstimateSource::kAction: return "action";
    case EstimateSource::kLogistic: return "logistic";
    case EstimateSource::kComposed: return "composed";
    case EstimateSource::kPrior: return "prior";
    case EstimateSource::kDefault: return "default";
  }
  return "default";
}

Result<EstimateSource> ParseEstimateSource(std::string_view text) {
  for (EstimateSource source :
       {EstimateSource::kContext, EstimateSource::kSignature, EstimateSource::kAction,
        EstimateSource::kLogistic, EstimateSource::kComposed, EstimateSource::kPrior,
        EstimateSource::kDefault}) {
    if (ToString(source) == text) return source;
  }
  return MakeError(ErrorCode::kParse, fmt::format("unknown estimate source '{}'", text));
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
