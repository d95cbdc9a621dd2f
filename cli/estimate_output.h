// How the command line prints estimates: one JSON object (query --json) or a few
// lines of text.
#ifndef SELFASSESS_CLI_ESTIMATE_OUTPUT_H_
#define SELFASSESS_CLI_ESTIMATE_OUTPUT_H_

#include <string>

#include "estimators/success_estimate.h"

namespace selfassess::cli {

// {"action", "context": {feature: value}, "mean", "sd", "level", "lower", "upper",
//  "hdi": {"lower", "upper"}, "alpha", "beta", "exact", "source", "n", "prior",
//  "predictive", and when asked "threshold", "p_above"; "note" when there is one}.
std::string EstimateJson(const SuccessEstimate& estimate);

// "dance: P(success) mean 0.91667 (sd 0.10758), 90% interval [0.7018, 1] ..." lines.
std::string EstimateText(const SuccessEstimate& estimate);

// Up to 5 significant digits, never in exponent form for values in [1e-5, 1e6).
std::string Number(double value);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_ESTIMATE_OUTPUT_H_
