// Partial pooling by empirical Bayes: the prior of a sparse context cell is centred on
// its parent level, with a concentration fitted to the sibling cells by maximizing the
// beta-binomial marginal likelihood (MAP-II, Ceres; kept out of this header).
#ifndef SELFASSESS_ESTIMATORS_EMPIRICAL_BAYES_H_
#define SELFASSESS_ESTIMATORS_EMPIRICAL_BAYES_H_

#include <cmath>
#include <optional>
#include <span>
#include <string>

#include "model/beta_bernoulli.h"
#include "model/error.h"

namespace selfassess {

// The model (Gelman et al., "Bayesian Data Analysis", 3rd ed., section 5.3, the rat
// tumour example; Kass & Steffey, JASA 1989, for parametric empirical Bayes), for the
// sibling cells c = 1..C of one parent:
//
//   prior       p_c | μ, κ  ~ Beta(μκ, (1-μ)κ)            (mean μ, strength κ)
//   likelihood  s_c | p_c   ~ Binomial(n_c, p_c),  n_c = s_c + f_c
//   marginal    s_c | μ, κ  ~ BetaBinomial(n_c, a = μκ, b = (1-μ)κ):
//     log P(s | n, a, b) = log C(n, s) + [lgamma(s+a) - lgamma(a)]
//                        + [lgamma(f+b) - lgamma(b)] - [lgamma(n+κ) - lgamma(κ)]
//   hyperprior  θ = log κ ~ Normal(m, σ)                   (EmpiricalBayesOptions)
//               μ ~ Beta(α0, β0) (FitMeanAndConcentration only; Beta(1, 1) when absent)
//
// A fit returns the mode of the posterior density of the unconstrained parameters
// (θ, and η = logit μ for the joint fit). With ψ the digamma function and
// Δψ(x, d) = ψ(x+d) - ψ(x), the gradient of ℓ = Σ_c log P(s_c | n_c, a, b) is
//   dℓ/dκ = Σ_c [μ Δψ(a, s_c) + (1-μ) Δψ(b, f_c) - Δψ(κ, n_c)]
//   dℓ/dμ = κ Σ_c [Δψ(a, s_c) - Δψ(b, f_c)]
// and the chain rule gives dℓ/dθ = κ dℓ/dκ, dℓ/dη = μ(1-μ) dℓ/dμ; the hyperpriors add
// -(θ - m)/σ² and α0 (1-μ) - β0 μ (the Beta density of μ times the Jacobian μ(1-μ) of
// the logit). Counts may be fractional (lgamma extends the binomial coefficient).
// Laplace sds: the inverse square root of the negative second derivative of the log
// posterior at the mode (the inverse negative Hessian for the joint fit), by central
// differences of the analytic gradient.
// The lgamma and digamma differences are evaluated without cancellation (Stirling series
// for large arguments), so counts of 0 and κ up to ~1e12 give finite, accurate values
// (relative error of ℓ ~1e-14 for counts up to 1e12).
// The cell posterior given the fit is the conjugate Beta(μκ + s_c, (1-μ)κ + f_c): a
// sparse cell borrows strength from its parent, a well-observed one follows its data.

// Successes and failures of one cell. Counts may be fractional; both must be >= 0.
struct BinomialCounts {
  double successes = 0.0;
  double failures = 0.0;
};

struct EmpiricalBayesOptions {
  // log κ ~ Normal(log_concentration_mean, log_concentration_sd). Default Normal(log 10,
  // 2): centred on a prior worth 10 pseudo-trials, with a 95% range of κ in about
  // [0.2, 500]. The hyperprior keeps κ finite when the siblings agree perfectly (the
  // marginal MLE then runs off to infinity) and positive when they disagree wildly (the
  // MLE then tends to 0). A smaller sd pulls κ harder towards the mean (more stable with
  // few cells, but it overrides the data); a larger sd approaches the marginal MLE.
  double log_concentration_mean = std::log(10.0);
  double log_concentration_sd = 2.0;
  // Clamp range of the fitted κ (default [0.05, 1e5]). An optimum outside it is clamped
  // and reported as converged = false. Must satisfy 0 < min < max, finite.
  double min_concentration = 0.05;
  double max_concentration = 1e5;
  // LBFGS iterations allowed to Ceres (default 200; a 1-D fit typically needs < 15).
  int max_iterations = 200;

  // kInvalidArgument naming the offending field unless: the mean is finite, the sd is
  // positive and finite, 0 < min_concentration < max_concentration < inf, and
  // max_iterations >= 1.
  [[nodiscard]] Result<void> Validate() const;
};

struct ConcentrationFit {
  double concentration = 0.0;  // κ: the prior of each cell is Beta(μκ, (1-μ)κ)
  double log_concentration_sd = 0.0;  // Laplace sd of log κ at the optimum (curvature)
  bool converged = false;
  int iterations = 0;
  int cells_used = 0;   // cells with at least one trial (n_c > 0)
  std::string message;  // why it did not converge, when it did not
};

// κ by MAP-II with the mean fixed at the parent's mean μ (0 < μ < 1): maximizes
//   Σ_c log BetaBinomial(s_c | n_c, μκ, (1-μ)κ) + log Normal(log κ | m, σ)
// over θ = log κ with Ceres (LBFGS, analytic gradient above), then Newton steps until
// |d/dθ| <= 1e-8 (converged = false, with a message, when they cannot get there). Cells
// with n_c = 0 carry no information and are skipped; identical cells are evaluated once.
// Never an error for data that cannot be fitted: with fewer than 2 cells with data it
// returns converged = false, κ = exp(m) clamped and the hyperprior's sd ("nothing to
// pool"); when Ceres fails or the optimum lies outside [min, max] the result is clamped,
// finite, converged = false, and `message` says why. Callers then fall back to the
// parent level. The result is never NaN.
// Errors (kInvalidArgument, naming the value): μ not in (0, 1), a count negative, not
// finite or above 1e12 (where n + κ no longer resolves κ in double precision), invalid
// options.
// Thread-safe (no shared state); cost O(C log C) to group the cells plus O(unique cells)
// per iteration, about 1 ms for 1,000 cells.
[[nodiscard]] Result<ConcentrationFit> FitConcentration(
    std::span<const BinomialCounts> cells, double mean,
    const EmpiricalBayesOptions& options = {});

struct BetaBinomialFit {
  double mean = 0.5;           // μ̂
  double concentration = 0.0;  // κ̂
  bool converged = false;
  int iterations = 0;
  int cells_used = 0;          // cells with at least one trial
  std::string message;         // why it did not converge, when it did not
  double logit_mean_sd = 0.0;  // Laplace sds (marginal, from the 2x2 curvature)
  double log_concentration_sd = 0.0;
};

// μ and κ jointly: the mode of the posterior density of (η = logit μ, θ = log κ) under
// the same likelihood, the Normal hyperprior on θ and a Beta(α0, β0) hyperprior on μ
// (`mean_prior`, e.g. the parent's prior; Beta(1, 1) when absent). The Jacobian of the
// logit adds one pseudo-success and one pseudo-failure to the hyperprior on μ, which
// keeps μ̂ inside (0, 1) even when every cell is all successes. For levels without an
// informative parent. Converged means the max norm of the gradient in (η, θ) is at most
// 1e-8 (Ceres, then Newton steps). Fewer than 2 cells with data: converged = false,
// μ = the mean of the hyperprior updated with the pooled counts, κ = exp(m) clamped.
// Failure handling, errors and thread-safety as FitConcentration.
[[nodiscard]] Result<BetaBinomialFit> FitMeanAndConcentration(
    std::span<const BinomialCounts> cells, std::optional<BetaBernoulli> mean_prior,
    const EmpiricalBayesOptions& options = {});

// log BetaBinomial(s | n = s + f, alpha, beta), with the binomial coefficient log C(n, s)
// when `include_binomial` (the pmf of the count) and without it otherwise (the
// probability of one particular sequence). Exposed for tests. REQUIRES: successes,
// failures >= 0 and alpha, beta > 0, all finite.
double BetaBinomialLogLikelihood(double successes, double failures, double alpha,
                                 double beta, bool include_binomial = true);

// The objectives the fits maximize (log posterior up to a constant: the binomial
// coefficients and the hyperpriors' normalizers are dropped), exposed for tests and
// diagnostics. `gradient`, when not null, receives d/d log κ (ConcentrationLogPosterior)
// or {d/d logit μ, d/d log κ} (MeanConcentrationLogPosterior). Cells are not validated.
// REQUIRES: counts >= 0 and finite, 0 < mean < 1, options valid.
double ConcentrationLogPosterior(std::span<const BinomialCounts> cells, double mean,
                                 double log_concentration,
                                 const EmpiricalBayesOptions& options,
                                 double* gradient = nullptr);
double MeanConcentrationLogPosterior(std::span<const BinomialCounts> cells,
                                     const BetaBernoulli& mean_prior, double logit_mean,
                                     double log_concentration,
                                     const EmpiricalBayesOptions& options,
                                     double* gradient = nullptr);

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_EMPIRICAL_BAYES_H_
