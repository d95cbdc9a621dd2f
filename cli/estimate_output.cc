#include "cli/estimate_output.h"

#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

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

}  // namespace

std::string Number(double value) {
  if (value == 0.0) return "0";
  double magnitude = std::fabs(value);
  if (magnitude >= 1e-5 && magnitude < 1e6) {
    int digits_before = static_cast<int>(std::floor(std::log10(magnitude))) + 1;
    int decimals = std::max(0, 5 - digits_before);
    std::string text = fmt::format("{:.{}f}", value, decimals);
    if (text.find('.') != std::string::npos) {
      while (text.back() == '0') text.pop_back();
      if (text.back() == '.') text.pop_back();
    }
    return text;
  }
  return fmt::format("{:.5g}", value);
}

std::string EstimateJson(const SuccessEstimate& estimate) {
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
  return json.dump(2);
}

std::string EstimateText(const SuccessEstimate& estimate) {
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
  return text;
}

}  // namespace selfassess::cli
