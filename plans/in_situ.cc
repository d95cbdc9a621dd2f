#include "plans/in_situ.h"

#include <algorithm>
#include <cmath>

namespace selfassess {

double RemainingComposedSuccess(double composed_all, double composed_done) {
  return composed_done > 0.0 ? std::min(composed_all / composed_done, 1.0) : 0.0;
}

double RemainingShare(int steps, int done) {
  if (steps <= 0) return 0.0;
  return static_cast<double>(std::max(steps - done, 0)) / steps;
}

double ScaleByPlan(double own_mean, double composed_rest, double composed_all,
                   double share_if_riskless) {
  if (composed_rest <= 0.0) return 0.0;
  double exponent = share_if_riskless;
  if (composed_all < 1.0 - 1e-12 && composed_all > 0.0) {
    exponent = std::log(composed_rest) / std::log(composed_all);
  }
  exponent = std::max(exponent, 0.0);
  return std::pow(std::clamp(own_mean, 0.0, 1.0), exponent);
}

double SuccessAfterSteps(std::optional<double> own_mean, double composed_all,
                         double composed_done, int steps, int done, double running_factor) {
  const double rest = std::clamp(
      RemainingComposedSuccess(composed_all, composed_done) * running_factor, 0.0, 1.0);
  if (!own_mean) return rest;
  return ScaleByPlan(*own_mean, rest, composed_all, RemainingShare(steps, done));
}

double InSituSuccess(const InSituBaseline& baseline, int done, double running_factor) {
  return SuccessAfterSteps(
      baseline.own_model ? std::optional<double>(baseline.a_priori_mean) : std::nullopt,
      baseline.prefix_success.back(), baseline.prefix_success[done], baseline.steps(), done,
      running_factor);
}

}  // namespace selfassess
