// PlanAssessor::Compare (declared in plans/plan_assessor.h, its result in
// plans/plan_comparison.h).
#include "plans/plan_comparison.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include "model/enum_names.h"
#include "model/number_format.h"
#include "plans/plan_assessor.h"

namespace selfassess {
namespace {

constexpr EnumNames<CompareBy, 3> kCompareByNames{"comparison",
                                                  "success|duration|deadline"};

// The compared figure of one assessment.
double FigureOf(const PlanAssessment& assessment, CompareBy by) {
  switch (by) {
    case CompareBy::kSuccess:
      return assessment.success.mean;
    case CompareBy::kDuration:
      // The median given success; a plan that cannot succeed has none and loses.
      return assessment.duration.quantiles.empty() && assessment.duration.median_s <= 0.0
                 ? std::numeric_limits<double>::infinity()
                 : assessment.duration.median_s;
    case CompareBy::kDeadline:
      return assessment.success_within_deadline
                 ? assessment.success_within_deadline->value
                 : 0.0;
  }
  return 0.0;
}

std::string ReasonOf(const Comparison& comparison) {
  const std::string first = WrittenNumber(comparison.first_value);
  const std::string second = WrittenNumber(comparison.second_value);
  switch (comparison.by) {
    case CompareBy::kSuccess:
      return fmt::format("P(success) {} vs {}", first, second);
    case CompareBy::kDuration:
      return fmt::format("median duration given success {} s vs {} s", first, second);
    case CompareBy::kDeadline:
      return fmt::format("P(success within {} s) {} vs {}",
                         WrittenNumber(*comparison.deadline_s), first, second);
  }
  return "";
}

}  // namespace

std::string_view ToString(CompareBy by) { return kCompareByNames.Name(by); }

Result<CompareBy> ParseCompareBy(std::string_view text) {
  return kCompareByNames.Parse(text);
}

Result<Comparison> PlanAssessor::Compare(const Term& first, const Term& second,
                                         CompareBy by, std::optional<double> deadline_s,
                                         const Context& context) const {
  if (by == CompareBy::kDeadline &&
      (!deadline_s || !std::isfinite(*deadline_s) || *deadline_s < 0)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        "a comparison by deadline needs a finite, non-negative deadline in seconds");
  }
  // By deadline, both are simulated with it (an assessor of its own unless this one
  // already has that deadline).
  std::unique_ptr<PlanAssessor> with_deadline;
  const PlanAssessor* assessor = this;
  if (by == CompareBy::kDeadline && options_.monte_carlo.deadline_s != deadline_s) {
    AssessorOptions options = options_;
    options.monte_carlo.deadline_s = deadline_s;
    with_deadline = std::make_unique<PlanAssessor>(library_, model_, beliefs_, options);
    assessor = with_deadline.get();
  }
  Comparison comparison;
  comparison.by = by;
  comparison.deadline_s = deadline_s;
  auto a = assessor->Assess(first, context);
  if (!a) return std::unexpected(a.error());
  auto b = assessor->Assess(second, context);
  if (!b) return std::unexpected(b.error());
  comparison.first = std::move(*a);
  comparison.second = std::move(*b);
  comparison.first_value = FigureOf(comparison.first, by);
  comparison.second_value = FigureOf(comparison.second, by);
  const bool lower_is_better = by == CompareBy::kDuration;
  comparison.better = (lower_is_better ? comparison.second_value < comparison.first_value
                                       : comparison.second_value > comparison.first_value)
                          ? 1
                          : 0;
  comparison.reason = ReasonOf(comparison);
  return comparison;
}

}  // namespace selfassess
