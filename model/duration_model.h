// The duration model of one performance cell: durations are log-normal and the
// parameters of log duration carry a conjugate Normal-Inverse-Gamma prior, so the
// posterior after uncensored runs and the predictive of the next duration are closed
// form (a Student-t on log duration). Right-censored runs (time-outs, cancellations)
// need the numerical fit of estimators/censored_duration_fit.h on the same prior.
#ifndef SELFASSESS_MODEL_DURATION_MODEL_H_
#define SELFASSESS_MODEL_DURATION_MODEL_H_

#include <random>
#include <string>
#include <utility>

#include "model/action_script.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// The model, with x = log(duration / 1 s):
//   sigma^2      ~ InvGamma(shape a, scale b)         (density ∝ s^-(a+1) exp(-b / s))
//   mu | sigma^2 ~ Normal(mean m, sigma^2 / kappa)
//   x_i | mu, sigma^2 ~ Normal(mu, sigma^2), independent.
// kappa is the prior weight of m in pseudo-observations; InvGamma(a, b) weighs like
// 2a pseudo-observations with sample variance b / a. E[sigma^2] = b / (a - 1).
// Conjugate update by n observations with mean xbar and S = sum (x_i - xbar)^2
// (Murphy 2007, "Conjugate Bayesian analysis of the Gaussian distribution", sec. 3):
//   kappa_n = kappa + n,   m_n = (kappa m + n xbar) / kappa_n,   a_n = a + n / 2,
//   b_n = b + S / 2 + kappa n (xbar - m)^2 / (2 kappa_n).
struct NormalInverseGamma {
  double mean = 0.0;   // m: prior location of mu (log seconds)
  double kappa = 1.0;  // > 0
  double shape = 2.0;  // a > 1 (so that E[sigma^2], and mean_s, are finite)
  double scale = 1.0;  // b > 0

  // Errors (kInvalidArgument) unless every field is finite, kappa > 0, shape > 1 and
  // scale > 0; the message names the field and its value.
  [[nodiscard]] Result<void> Validate() const;
  // "NIG(m=0.2390, kappa=1, a=2, b=0.09)".
  std::string ToString() const;
};

// One draw of the log-duration parameters: log d ~ Normal(mu, sigma_squared).
struct LogDurationDraw {
  double mu = 0.0;
  double sigma_squared = 1.0;
};

// An immutable value; thread-compatible. Copy freely (a few doubles and a string).
class LogNormalDurationModel {
 public:
  // From a library duration_prior {median_s, spread} (DESIGN.md section 4):
  //   m = log(median_s), kappa = 1, a = 2, b = spread^2 (a - 1) = spread^2,
  // so E[sigma^2] = spread^2 and the predictive of the first run is a Student-t with
  // 4 degrees of freedom, location log(median_s) and scale exactly `spread`: the
  // predictive median is median_s. Weights: kappa = 1 makes the author's median worth
  // one run of the action, so a handful of runs dominate it; a = 2 is the smallest
  // integer shape with finite E[sigma^2] (needed by MeanS) and weighs the spread like
  // 2a = 4 runs, enough to keep a one-run posterior from collapsing to zero spread.
  // Errors (kInvalidArgument) for a non-positive or non-finite median_s or spread,
  // naming the value: "duration_prior median_s -1: must be positive and finite".
  [[nodiscard]] static Result<LogNormalDurationModel> FromPrior(
      const DurationPrior& prior);

  // The weak default for an action whose library entry gives no duration_prior:
  // median 1 s (m = 0), E[sigma^2] = 0.5 (spread about 0.71), location weight
  // kappa = 0.1 run, shape a = 1.25 and b = 0.5 (a - 1) = 0.125. The first-run
  // predictive is a t with 2.5 dof and scale sqrt(b (kappa + 1) / (a kappa)) = 1.05 in
  // log seconds (80% interval 0.16 s to 6.1 s, 98% 0.004 s to 270 s); mean_s
  // exp(E[sigma^2] (1 + 1/kappa) / 2) = 15.6 s. Why these weights: the sigma prior
  // counts like 2a = 2.5 runs with a pseudo sum of squares 2b = 0.25, small next to
  // real data, so it barely inflates the spread (E[sigma^2] = 1 with a = 2 inflated a
  // true sigma of 0.3 by about 28% at n = 50 and biased the censored-fit median up by
  // 2.7%; now 7% and 1%); a still smaller shape would give sigma^2 an even heavier
  // tail (Var[sigma^2] is already infinite for a <= 2). One caveat of the conjugate
  // form: a true median far from 1 s adds about kappa (xbar - m)^2 / 2 to b (0.26 for
  // a 10 s action, 0.84 for 1 min), inflating the spread at small n, so a library
  // duration_prior is better whenever the author knows the order of magnitude.
  static LogNormalDurationModel WeakDefault();

  // Any valid parameters (errors from NormalInverseGamma::Validate).
  [[nodiscard]] static Result<LogNormalDurationModel> FromParameters(
      const NormalInverseGamma& parameters);

  // The posterior after the uncensored log durations summarised by `stats` (counts
  // may be fractional). S is computed as max(0, sum_squares - sum^2 / n). An empty
  // `stats` returns a copy. The description and weak-default flag are kept: they say
  // where the prior came from. REQUIRES: stats.count >= 0, all fields finite.
  LogNormalDurationModel Updated(const LogDurationStats& stats) const;

  const NormalInverseGamma& parameters() const { return parameters_; }
  // Where the prior came from: "library duration_prior median 1.27 s, spread 0.3",
  // "weak default duration prior (median 1 s, spread 0.71, weight 0.1 run)", or the
  // parameters.
  const std::string& description() const { return description_; }
  // True for WeakDefault() and its updates.
  bool is_weak_default() const { return weak_default_; }

  // The posterior predictive of the next log duration:
  //   x_new ~ Student-t(nu = 2a, location m, scale s),
  //   s = sqrt(b (kappa + 1) / (a kappa)).
  double PredictiveDof() const;
  double PredictiveLocation() const { return parameters_.mean; }
  double PredictiveScale() const;
  // exp of the q-quantile of the predictive t (Boost.Math students_t), in seconds.
  // Never NaN; may be +inf for q extremely close to 1. REQUIRES: 0 < q < 1.
  double PredictiveQuantileS(double q) const;
  // exp(m): the t is symmetric, so this is the predictive median in seconds.
  double PredictiveMedianS() const;
  // P(next duration <= t_s) under the predictive: 0 for t_s <= 0, 1 for +inf.
  // REQUIRES: t_s is not NaN.
  double ProbabilityWithinS(double t_s) const;

  // Posterior moments of the parameters: E[mu] = m, Var[mu] = b / ((a - 1) kappa),
  // E[sigma^2] = b / (a - 1).
  double PosteriorMeanMu() const { return parameters_.mean; }
  double PosteriorVarianceMu() const;
  double PosteriorMeanSigmaSquared() const;

  // The reported "mean_s". The predictive of a duration (exp of a t) has no finite
  // mean, so mean_s is defined as the predictive mean with sigma^2 fixed at its
  // posterior mean sbar^2 = E[sigma^2]: d | sbar^2 ~ LogNormal(m, sbar^2 (1 + 1/kappa)),
  //   mean_s = exp(E[mu] + (E[sigma^2] + Var[mu]) / 2)
  //          = exp(m + sbar^2 (kappa + 1) / (2 kappa)).
  // Finite because a > 1. The censored fit reports the same formula with its moments.
  double MeanS() const;

  // One draw of (mu, sigma^2) from the posterior: sigma^2 = b / G with G ~ Gamma(a, 1),
  // then mu ~ Normal(m, sigma^2 / kappa). Deterministic for a given generator state.
  LogDurationDraw Draw(std::mt19937_64& rng) const;

 private:
  LogNormalDurationModel(NormalInverseGamma parameters, std::string description,
                         bool weak_default)
      : parameters_(parameters),
        description_(std::move(description)),
        weak_default_(weak_default) {}

  NormalInverseGamma parameters_;
  std::string description_;
  bool weak_default_ = false;
};

}  // namespace selfassess

#endif  // SELFASSESS_MODEL_DURATION_MODEL_H_
