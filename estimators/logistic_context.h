// The logistic context model of one signature: success in a context of several features
// at once, by Bayesian logistic regression, MAP-fitted (Ceres) with a Laplace posterior
// (Eigen). Callers report it as its own source, EstimateSource::kLogistic.
#ifndef SELFASSESS_ESTIMATORS_LOGISTIC_CONTEXT_H_
#define SELFASSESS_ESTIMATORS_LOGISTIC_CONTEXT_H_

#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "model/beta_bernoulli.h"
#include "model/context.h"
#include "model/error.h"

namespace selfassess {

// Grouped binomial data: the counts of one signature in one exact context. Counts may be
// fractional (weighted experience); several entries may share a context (they add up).
struct ContextCounts {
  Context context;
  double successes = 0.0;
  double failures = 0.0;
};

struct LogisticOptions {
  // Default 0 (p = 0.5). Prior mean of the intercept: the signature's base log-odds, e.g.
  // logit of its context-free posterior mean, so an unseen context starts from the
  // parent.
  double base_log_odds_mean = 0.0;
  // Default 1.5. Prior sd of the intercept. Wide enough for p in ~[0.05, 0.95] at 2 sd.
  double base_log_odds_sd = 1.5;
  // Default 1. Prior sd of every feature coefficient (one-hot and numeric, per unit of
  // the numeric feature). Smaller shrinks context effects harder toward the base rate.
  double coefficient_sd = 1.0;
  // Default 100. L-BFGS iterations before the fit gives up (converged() false).
  int max_iterations = 100;

  // Errors (kInvalidArgument) unless base_log_odds_mean is finite, both sds are finite
  // and > 0, and max_iterations >= 1.
  [[nodiscard]] Result<void> Validate() const;
};

// The model (a Bayesian logistic regression on grouped binomial counts):
//
//   features    x(c) = [1, one-hot(c), numeric(c) - centre]   (encoding below)
//   prior       θ_0 ~ N(base_log_odds_mean, base_log_odds_sd²),
//               θ_j ~ N(0, coefficient_sd²) for j > 0, independent
//   likelihood  s_i ~ Binomial(s_i + f_i, σ(x_iᵀθ)) per entry i, σ(η) = 1 / (1 + e^-η)
//   posterior   θ | data ≈ N(θ̂, Σ) (Laplace): θ̂ = argmax log p(θ | data) by Ceres
//               L-BFGS (analytic gradient), Σ = H⁻¹ with
//               H = Σ_i n_i σ_i (1 - σ_i) x_i x_iᵀ + diag(τ⁻²), τ the prior sds (Eigen
//               LDLT; positive definite because of the prior). The log posterior is
//               strictly concave, so the MAP is unique.
//   predictive  η = x(c)ᵀθ ~ N(m, v), m = x(c)ᵀθ̂, v = x(c)ᵀ Σ x(c) (+ the prior
//               variance of anything unseen); P(success) = E[σ(η)].
//   Reference: Bishop, Pattern Recognition and Machine Learning (2006), 4.4–4.5.
//
// Encoding (the columns of θ, in coefficients() order: the intercept, then by feature
// name):
// - "intercept".
// - categorical feature F: one indicator per value v seen in the data, named "F=v". There
//   is no reference level: the Gaussian prior makes θ identifiable and treats the levels
//   symmetrically. Only contrasts between levels (and intercept + level) are pinned down
//   by the data; a single level's coefficient alone is not (use Contrast()).
// - numeric feature F: one column named "F", the value centred at its data mean (weighted
//   by trials), so the intercept is the log-odds at the average value and the fit is well
//   conditioned. Predict centres the same way; coefficients() reports the slope per unit.
// - An entry without a (seen) feature is encoded as a query without it (below), so the
//   training data and the predictions use one encoding. Entries with zero trials are
//   ignored (they define no columns either).
// A feature name must be of one kind across the data (numeric or categorical).
//
// A query context c is encoded as follows:
// - a categorical value seen in the fit: its indicator is 1.
// - a categorical value (or a whole categorical feature) the fit never saw: contributes
//   0, the prior mean of its unknown coefficient, and adds its prior variance
//   coefficient_sd² to v; `extrapolated` is set. This is the exact posterior of the
//   model for a new level.
// - a categorical feature of the fit absent from c: each of its K indicators is 1/K, the
//   average of the linear predictor over its levels (uniform, not data-weighted). A
//   judgement call: the model always conditions on a value, so an unknown value is
//   averaged over. Unlike "contributes 0", this average is identified by the data.
// - a numeric feature of the fit: value - centre; absent from c (or not finite): 0, i.e.
//   its centre.
// - a numeric feature the fit never saw: contributes 0 and adds
//   value² · coefficient_sd² to v; `extrapolated` is set.
// - a feature whose kind differs from the fit's (battery=low for a numeric battery) is
//   treated as a new feature of that kind plus the fit's feature absent; `extrapolated`.
//
// Immutable after Fit; copies share the fitted state; thread-safe for concurrent reads.
class LogisticContextModel {
 public:
  // Fits the model to `data` (see above). Errors (kInvalidArgument): negative or
  // non-finite counts, a non-finite numeric feature, a feature that is numeric in one
  // entry and categorical in another, options that fail Validate(). A fit that does not
  // converge is NOT an error: converged() is false, message() says why, and the model
  // still answers (finite numbers from the last iterate) so the caller can decide to fall
  // back to the parent level. With no data the posterior is the prior.
  [[nodiscard]] static Result<LogisticContextModel> Fit(
      std::span<const ContextCounts> data, const LogisticOptions& options = {});

  struct Prediction {
    // E[σ(η)], η ~ N(m, v): Gauss–Hermite quadrature (32 nodes) for sqrt(v) <= 1.5 (error
    // below 2e-9), adaptive Gauss–Kronrod beyond, where Gauss–Hermite converges slowly
    // (σ(m + sqrt(v) t) nears a step; 32 nodes err by 1e-7 at sqrt(v) = 2, 1e-2 at 10).
    double mean = 0.5;
    // sqrt(E[σ(η)²] - mean²), by the same quadrature.
    double sd = 0.0;
    // [σ(m - z sqrt(v)), σ(m + z sqrt(v))], z = Φ⁻¹((1 + level) / 2): the exact
    // equal-tailed quantiles of σ(η), since σ is monotone. Within [0, 1].
    Interval interval;
    double linear_mean = 0.0;  // m
    double linear_sd = 0.0;    // sqrt(v)
    // The moment-matched Beta of (mean, sd²) (BetaBernoulli::MomentMatched, the mean
    // clamped to [1e-12, 1 - 1e-12]): what a caller puts into a SuccessEstimate (exact =
    // false).
    double alpha = 1.0;
    double beta = 1.0;
    // True when the context has a categorical value, a feature or a feature kind the fit
    // never saw (its effect is then the prior's).
    bool extrapolated = false;
  };
  // The posterior predictive success probability in `context`. Never NaN.
  // REQUIRES: 0 < level < 1.
  Prediction Predict(const Context& context, double level) const;

  // The posterior of the difference of linear predictors η(a) - η(b) (log-odds ratio),
  // e.g. Contrast({clutter=high}, {clutter=low}) = θ_high - θ_low, or, for a numeric
  // feature, Contrast({battery=1}, {battery=0}) = its slope. Unseen parts contribute
  // their prior variance as in Predict.
  struct LinearContrast {
    double mean = 0.0;
    double sd = 0.0;
  };
  LinearContrast Contrast(const Context& a, const Context& b) const;

  // True when the MAP was found: the Newton decrement at the returned point,
  // gᵀ H⁻¹ g / 2 (an estimate of how far the log posterior is below its maximum), is
  // below 1e-8 and every number is finite.
  bool converged() const;
  // Why: Ceres' brief report and the Newton decrement; for a failure, what went wrong.
  const std::string& message() const;
  // L-BFGS iterations used.
  int iterations() const;

  // The coefficients (intercept, then by feature name, see the encoding) with their
  // posterior means θ̂_j and sds sqrt(Σ_jj).
  struct Coefficient {
    std::string name;
    double mean = 0.0;
    double sd = 0.0;
  };
  std::vector<Coefficient> coefficients() const;
  // Σ, row-major, in coefficients() order (size coefficients().size()²).
  std::vector<double> covariance() const;
  // Total trials behind the fit: Σ (successes + failures).
  double observations() const;

 private:
  struct Impl;
  explicit LogisticContextModel(std::shared_ptr<const Impl> impl)
      : impl_(std::move(impl)) {}
  std::shared_ptr<const Impl> impl_;
};

// The highest-density (shortest) interval holding `level` of σ(η), η ~ N(m, s²): the
// shortest [σ(m + s z₁), σ(m + s z₂)] with Φ(z₂) − Φ(z₁) = level, since σ is monotone.
// Found on a grid of Φ(z₁) refined by golden-section search, so a U-shaped logit-normal
// (large s) gets its shortest interval, at one end, too. Within [0, 1].
// REQUIRES: 0 < level < 1, s >= 0.
Interval LogitNormalHighestDensity(double m, double s, double level);

namespace internal {

// The fit's objective, −log p(θ | data) up to a constant, at coefficients `theta` (in the
// coefficients() order of a fit on the same data), and its gradient when `gradient` is
// not null. For tests of the gradient and the MAP. Errors as Fit, and kInvalidArgument
// when theta has the wrong size.
[[nodiscard]] Result<double> LogisticNegativeLogPosterior(
    std::span<const ContextCounts> data, const LogisticOptions& options,
    std::span<const double> theta, std::vector<double>* gradient);

}  // namespace internal
}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_LOGISTIC_CONTEXT_H_
