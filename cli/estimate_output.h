// How the command line prints estimates: one JSON object (query --json) or a few
// lines of text.
#ifndef SELFASSESS_CLI_ESTIMATE_OUTPUT_H_
#define SELFASSESS_CLI_ESTIMATE_OUTPUT_H_

#include <string>

#include "estimators/duration_estimate.h"
#include "plans/plan_assessor.h"
#include "estimators/success_estimate.h"

namespace selfassess::cli {

// {"action", "context": {feature: value}, "mean", "sd", "level", "lower", "upper",
//  "hdi": {"lower", "upper"}, "alpha", "beta", "exact", "source", "n", "prior",
//  "predictive", and when asked "threshold", "p_above"; "note" when there is one}.
// With a duration estimate, a "duration" object: {"mean_s", "median_s", "quantiles":
// {"0.1": s, ...}, "n", "censored", "source", "prior", and "within_s", "p_within" when
// asked}.
std::string EstimateJson(const SuccessEstimate& estimate,
                         const DurationEstimate* duration = nullptr);

// "dance: P(success) mean 0.91667 (sd 0.10758), 90% interval [0.7018, 1] ..." lines.
std::string EstimateText(const SuccessEstimate& estimate,
                         const DurationEstimate* duration = nullptr);

// A plan assessment: EstimateJson's fields and a "duration" object, plus "method",
// "monte_carlo" ({"samples", "success_se"} when sampled) and, with a deadline,
// "success_within_deadline".
std::string AssessmentJson(const PlanAssessment& assessment);
std::string AssessmentText(const PlanAssessment& assessment);

// {"by", "deadline_s", "better": 0|1 and its action, "reason", "first": {...},
//  "second": {...}} (each an AssessmentJson object).
std::string ComparisonJson(const Comparison& comparison);
std::string ComparisonText(const Comparison& comparison);

// A number on a written line (model/number_format.h, kWrittenNumber): up to 5 significant
// digits in fixed notation, 0.9, 0.91667; a tiny magnitude as 2.0e-11.
std::string Number(double value);

}  // namespace selfassess::cli

#endif  // SELFASSESS_CLI_ESTIMATE_OUTPUT_H_
