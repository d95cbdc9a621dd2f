#include "cli/estimate_output.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "model/number_format.h"

namespace selfassess::cli {
namespace {

nlohmann::ordered_json ContextJson(const Context& context) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  for (const Feature& feature : context.features()) {
    if (feature.value.is_numeric()) {
      json[feature.name] = feature.value.number();
    } else {
      json[feature.name] = feature.value.category();
    }
  }
  return json;
}

nlohmann::ordered_json EstimateObject(const SuccessEstimate& estimate,
                                      const DurationEstimate* duration) {
  nlohmann::ordered_json json;
  json["action"] = estimate.action;
  json["context"] = ContextJson(estimate.context);
  json["mean"] = estimate.mean;
  json["sd"] = estimate.sd;
  json["level"] = estimate.level;
  json["lower"] = estimate.interval.lower;
  json["upper"] = estimate.interval.upper;
  json["hdi"] = {{"lower", estimate.hdi.lower}, {"upper", estimate.hdi.upper}};
  json["alpha"] = estimate.alpha;
  json["beta"] = estimate.beta;
  json["exact"] = estimate.exact;
  json["source"] = std::string(ToString(estimate.source));
  json["n"] = estimate.n;
  json["prior"] = estimate.prior;
  json["predictive"] = estimate.mean;
  if (estimate.threshold) {
    json["threshold"] = *estimate.threshold;
    json["p_above"] = estimate.probability_above.value_or(0.0);
  }
  if (!estimate.note.empty()) json["note"] = estimate.note;
  if (estimate.unmet_condition) json["unmet_condition"] = *estimate.unmet_condition;
  if (duration != nullptr) {
    nlohmann::ordered_json time;
    time["mean_s"] = duration->mean_s;
    time["median_s"] = duration->median_s;
    nlohmann::ordered_json quantiles = nlohmann::ordered_json::object();
    for (const auto& [q, seconds] : duration->quantiles) quantiles[fmt::format("{}", q)] = seconds;
    time["quantiles"] = quantiles;
    time["n"] = duration->n;
    time["censored"] = duration->censored;
    time["source"] = std::string(ToString(duration->source));
    time["prior"] = duration->prior;
    if (duration->within_s) {
      time["within_s"] = *duration->within_s;
      time["p_within"] = duration->probability_within.value_or(0.0);
    }
    if (!duration->note.empty()) time["note"] = duration->note;
    json["duration"] = time;
  }
  return json;
}

nlohmann::ordered_json AssessmentObject(const PlanAssessment& assessment) {
  const bool has_duration = !assessment.duration.quantiles.empty();
  nlohmann::ordered_json json =
      EstimateObject(assessment.success, has_duration ? &assessment.duration : nullptr);
  json["method"] = std::string(ToString(assessment.method));
  if (assessment.simulation) {
    // plan_success is the sampled success of the plan from its steps alone: the answer
    // itself when method is "Monte Carlo", else a cross-check of the exact composition
    // or the figure an action's own model was scaled by.
    json["monte_carlo"] = {{"samples", assessment.simulation->samples},
                           {"plan_success", assessment.simulation->success.value},
                           {"plan_success_se", assessment.simulation->success.standard_error},
                           {"duration_mean_se_s",
                            assessment.simulation->duration_mean_s.standard_error}};
    // The time of every sampled run, a failure ending the plan early (the `duration`
    // object above is the time given success).
    nlohmann::ordered_json all_runs;
    all_runs["mean_s"] = assessment.simulation->duration_mean_s.value;
    nlohmann::ordered_json quantiles;
    for (const auto& [q, figure] : assessment.simulation->duration_quantiles_s) {
      quantiles[Number(q)] = figure.value;
    }
    all_runs["quantiles"] = quantiles;
    if (assessment.simulation->within_deadline) {
      all_runs["p_within"] = assessment.simulation->within_deadline->value;
    }
    json["monte_carlo"]["all_runs"] = all_runs;
  }
  if (assessment.success_within_deadline) {
    json["success_within_deadline"] = assessment.success_within_deadline->value;
    json["success_within_deadline_se"] = assessment.success_within_deadline->standard_error;
  }
  return json;
}

}  // namespace

std::string Number(double value) { return FormatNumber(value, kWrittenNumber); }

std::string EstimateJson(const SuccessEstimate& estimate, const DurationEstimate* duration) {
  return EstimateObject(estimate, duration).dump(2);
}

std::string AssessmentJson(const PlanAssessment& assessment) {
  return AssessmentObject(assessment).dump(2);
}

std::string AssessmentText(const PlanAssessment& assessment) {
  const bool has_duration = !assessment.duration.quantiles.empty();
  std::string text =
      EstimateText(assessment.success, has_duration ? &assessment.duration : nullptr);
  text += fmt::format("  method       {}\n", ToString(assessment.method));
  if (assessment.simulation) {
    const bool is_answer = assessment.method == AssessmentMethod::kMonteCarlo;
    text += fmt::format("  monte carlo  {} samples; {} {} ± {} (standard error)\n",
                        assessment.simulation->samples,
                        is_answer ? "P(success)" : "P(its steps succeed)",
                        Number(assessment.simulation->success.value),
                        Number(assessment.simulation->success.standard_error));
  }
  if (assessment.success_within_deadline) {
    text += fmt::format("  P(success and done within {} s) {}\n",
                        Number(assessment.duration.within_s.value_or(0.0)),
                        Number(assessment.success_within_deadline->value));
  }
  return text;
}

std::string ComparisonJson(const Comparison& comparison) {
  nlohmann::ordered_json json;
  json["by"] = std::string(ToString(comparison.by));
  if (comparison.deadline_s) json["deadline_s"] = *comparison.deadline_s;
  const bool tie = comparison.tie();
  json["tie"] = tie;
  json["better"] = tie ? nlohmann::ordered_json() : nlohmann::ordered_json(comparison.better);
  json["better_action"] = tie ? nlohmann::ordered_json()
                        : nlohmann::ordered_json(comparison.better == 0
                                                     ? comparison.first.success.action
                                                     : comparison.second.success.action);
  json["first_value"] = comparison.first_value;
  json["second_value"] = comparison.second_value;
  json["reason"] = comparison.reason;
  json["first"] = AssessmentObject(comparison.first);
  json["second"] = AssessmentObject(comparison.second);
  return json.dump(2);
}

std::string ComparisonText(const Comparison& comparison) {
  if (comparison.tie()) {
    return fmt::format("{} and {} are equal by {}: {}\n", comparison.first.success.action,
                       comparison.second.success.action, ToString(comparison.by),
                       comparison.reason);
  }
  const std::string& better = comparison.better == 0 ? comparison.first.success.action
                                                     : comparison.second.success.action;
  return fmt::format("{} is better by {}: {}\n", better, ToString(comparison.by),
                     comparison.reason);
}

std::string EstimateText(const SuccessEstimate& estimate, const DurationEstimate* duration) {
  std::string context = estimate.context.empty() ? "any context" : estimate.context.ToString();
  std::string text = fmt::format("{} ({})\n", estimate.action, context);
  text += fmt::format("  P(success)   mean {}, sd {}\n", Number(estimate.mean), Number(estimate.sd));
  text += fmt::format("  {}% interval [{}, {}] equal-tailed; [{}, {}] highest density\n",
                      Number(estimate.level * 100.0), Number(estimate.interval.lower),
                      Number(estimate.interval.upper), Number(estimate.hdi.lower),
                      Number(estimate.hdi.upper));
  if (estimate.threshold) {
    text += fmt::format("  P(p > {})    {}\n", Number(*estimate.threshold),
                        Number(estimate.probability_above.value_or(0.0)));
  }
  text += fmt::format("  distribution Beta({}, {}){}\n", Number(estimate.alpha),
                      Number(estimate.beta), estimate.exact ? "" : " (moment-matched)");
  text += fmt::format("  source       {} (n = {})\n", ToString(estimate.source),
                      Number(estimate.n));
  if (!estimate.prior.empty()) text += fmt::format("  prior        {}\n", estimate.prior);
  if (!estimate.note.empty()) text += fmt::format("  note         {}\n", estimate.note);
  if (duration != nullptr) {
    std::string quantiles;
    for (const auto& [q, seconds] : duration->quantiles) {
      quantiles += fmt::format("{}{}: {} s", quantiles.empty() ? "" : ", ", Number(q),
                               Number(seconds));
    }
    text += fmt::format("  duration     median {} s, mean {} s; quantiles {}\n",
                        Number(duration->median_s), Number(duration->mean_s), quantiles);
    if (duration->within_s) {
      text += fmt::format("  P(done within {} s) {}\n", Number(*duration->within_s),
                          Number(duration->probability_within.value_or(0.0)));
    }
    text += fmt::format("  duration     source {} (n = {}{})\n", ToString(duration->source),
                        Number(duration->n),
                        duration->censored > 0
                            ? fmt::format(", {} censored", Number(duration->censored))
                            : "");
    if (!duration->note.empty()) text += fmt::format("  note         {}\n", duration->note);
  }
  return text;
}

}  // namespace selfassess::cli
