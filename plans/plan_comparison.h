// Which of two actions or plans is better — by success, by duration, or by P(success
// within a deadline): the paper's "80% vs 40%" and "two hours vs 30 minutes". Computed
// by PlanAssessor::Compare (plans/plan_assessor.h) from the assessment of each.
#ifndef SELFASSESS_PLANS_PLAN_COMPARISON_H_
#define SELFASSESS_PLANS_PLAN_COMPARISON_H_

#include <optional>
#include <string>
#include <string_view>

#include "model/error.h"
#include "plans/assessment.h"

namespace selfassess {

// What a comparison compares. ToString: "success", "duration", "deadline".
enum class CompareBy { kSuccess, kDuration, kDeadline };
std::string_view ToString(CompareBy by);
// The inverse of ToString. Errors (kParse) name the text.
[[nodiscard]] Result<CompareBy> ParseCompareBy(std::string_view text);

// The comparison of `first` and `second` by `by`:
//  - kSuccess: P(success), higher wins;
//  - kDuration: the median duration given success, lower wins (the typical time of a
//    run that does the job: a run that fails early is short and must not win; the
//    median since with an unknown log-duration variance the predictive time has no
//    finite mean); a plan that never succeeds in the simulation has none and loses;
//  - kDeadline: P(succeeded and done within deadline_s), higher wins.
// `first_value` and `second_value` are the compared figures, `better` names the winner
// (0 or 1; the first on a tie, which tie() tells), `reason` says it in words
// ("P(success) 0.9 vs 0.5", "median duration given success 7.3 s vs 12 s").
struct Comparison {
  CompareBy by = CompareBy::kSuccess;
  std::optional<double> deadline_s;
  PlanAssessment first;
  PlanAssessment second;
  int better = 0;
  double first_value = 0.0;
  double second_value = 0.0;
  std::string reason;

  // The same figure (an action compared with itself, say): `better` names no winner.
  bool tie() const { return first_value == second_value; }
};

}  // namespace selfassess

#endif  // SELFASSESS_PLANS_PLAN_COMPARISON_H_
