// The posterior of a cell's log-normal duration parameters when some runs were
// right-censored (a time-out or a cancellation at log duration c: the run would have
// taken at least that long). No conjugate form exists; the MAP is found with Ceres and
// the posterior is then integrated on a deterministic grid around it.
#ifndef SELFASSESS_ESTIMATORS_CENSORED_DURATION_FIT_H_
#define SELFASSESS_ESTIMATORS_CENSORED_DURATION_FIT_H_

#include <random>
#include <span>
#include <string>
#include <vector>

#include "model/duration_model.h"
#include "model/error.h"
#include "model/performance_model.h"

namespace selfassess {

// The model. Parameters (mu, tau = log sigma); prior the Normal-Inverse-Gamma of
// model/duration_model.h (m, kappa, a, b) on (mu, sigma^2); data: uncensored log
// durations x_i (n of them, as sufficient statistics) and right-censored c_j. The log
// posterior density in (mu, tau), Jacobian of sigma^2 = exp(2 tau) included, is
//   L(mu, tau) = -(2a + 1 + n) tau
//                - [2b + kappa (mu - m)^2 + S + n (xbar - mu)^2] / (2 sigma^2)
//                + sum_j log Q((c_j - mu) / sigma)
// with S = sum (x_i - xbar)^2 and Q(z) = 1 - Phi(z) = erfc(z / sqrt 2) / 2 the normal
// survival function, taken in logs stably (an asymptotic series for z > 30). Its
// derivative uses the inverse Mills ratio lambda(z) = phi(z) / Q(z):
//   d/dmu log Q(z_j) = lambda(z_j) / sigma,   d/dtau log Q(z_j) = lambda(z_j) z_j.
// The posterior is proper for any data because the prior is.
//
// Fit: 1. the MAP (mu^, tau^) by Ceres' line-search L-BFGS on -L with the analytic
// gradient, started from the closed-form posterior with the censored runs taken as
// observed, then confirmed by Newton steps with the analytic Hessian (converged when
// the Newton decrement is below 1e-10 and the Hessian is negative definite). 2. A grid:
// rows in tau spanning every value whose Laplace-profile log density (and, upwards,
// that density times sigma^2, so E[sigma^2] converges) lies within
// `log_density_drop` of the mode; in each row, mu spans where L(., tau) is within
// `log_density_drop` of that row's mode (L is strictly concave in mu because log Q is
// concave), so the grid follows the posterior's shape - skewed by censoring, wider in
// mu at large sigma - instead of a Laplace ellipse. Cells carry weights L + log(row
// width), normalised in log space. Moments, draws and the predictive (a mixture of
// normals over the cells) come from the grid, which is accurate enough to pass
// simulation-based calibration (Talts et al. 2018; tests/statistical/duration_test.cc)
// where a Laplace approximation at small n is not.
struct CensoredFitOptions {
  // Default 200. Ceres iterations for the MAP; more never hurts, fewer can fail.
  int max_iterations = 200;
  // Default 48. Grid rows along tau = log sigma, at least; more (up to 4x) when the
  // range needs them to stay within half a Laplace sd of tau apart, as in heavy
  // sigma tails. Cost is linear in rows x columns x (1 + censored runs). Without
  // censoring, 48 x 40 reproduces the closed form to 1e-11 in log predictive quantiles,
  // E[sigma^2] and mean_s (n = 1 to 30; the library prior also at n = 0); the worst
  // case is the weak default with no data at all, whose sigma^2 tail decays like
  // s^-2.25: 2e-6 in quantiles, 1e-6 in E[sigma^2], 3e-6 in mean_s. With every run
  // censored (the weak default and one time-out at 10 s, a sigma^2 tail like s^-1.25)
  // the moments are within 1e-6 of an accurate integration and mean_s within 1e-5.
  int log_sigma_points = 48;
  // Default 40. Grid columns along mu within each row.
  int mu_points = 40;
  // Default 25 (a density ratio of e^-25 ≈ 1e-11). Where the grid ends, in both axes.
  double log_density_drop = 25.0;

  // Errors (kInvalidArgument) naming the field unless max_iterations >= 1, both point
  // counts in [8, 2000] and log_density_drop in [5, 200].
  [[nodiscard]] Result<void> Validate() const;
};

// What the fit did, for notes and debugging.
struct CensoredFitSummary {
  double map_mu = 0.0;
  double map_sigma = 1.0;
  int iterations = 0;
  std::string termination;       // Ceres' brief report of the MAP search
  int grid_cells = 0;            // cells kept (weight above 1e-16 of the largest)
  double log_sigma_lower = 0.0;  // grid range in tau = log sigma
  double log_sigma_upper = 0.0;
};

// The value of L (above) at (mu, log_sigma), up to its additive constant. Exposed for
// tests. `gradient`, when not nullptr, receives {dL/dmu, dL/dlog_sigma}; `hessian`
// receives {d2L/dmu2, d2L/dmu dlog_sigma, d2L/dlog_sigma2}. May be -inf for extreme
// arguments (sigma underflowing). REQUIRES: finite arguments and data.
double CensoredLogPosterior(const NormalInverseGamma& prior,
                            const LogDurationStats& uncensored,
                            std::span<const double> censored_log_durations, double mu,
                            double log_sigma, double* gradient,
                            double* hessian = nullptr);

// log Q(z) = log(1 - Phi(z)), finite for every finite z (the Monte Carlo engine's
// in-progress steps use it too).
double LogNormalSurvival(double z);

// The fitted posterior: an immutable value, thread-compatible.
class CensoredDurationPosterior {
 public:
  // Fits the posterior of the cell under `prior` (its current parameters: pass the
  // prior, not a model already updated with `uncensored`). An empty censored list is
  // allowed and reproduces the closed form up to grid error.
  // Errors: kInvalidArgument for invalid options or a non-finite censored value or
  // statistic; kInternal when the MAP search does not converge or the grid cannot be
  // normalised (the message says which and why). A returned posterior has converged:
  // it never yields NaN.
  [[nodiscard]] static Result<CensoredDurationPosterior> Fit(
      const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
      std::span<const double> censored_log_durations,
      const CensoredFitOptions& options = {});

  const CensoredFitSummary& summary() const { return summary_; }
  double map_mu() const { return summary_.map_mu; }
  double map_sigma() const { return summary_.map_sigma; }

  // Posterior moments of the parameters, integrated on the grid.
  double PosteriorMeanMu() const { return mean_mu_; }
  double PosteriorVarianceMu() const { return variance_mu_; }
  double PosteriorMeanSigmaSquared() const { return mean_sigma_squared_; }

  // The predictive of the next (uncensored) duration is the grid's mixture
  //   log d ~ sum_k w_k N(mu_k, sigma_k^2).
  // The q-quantile in seconds (the mixture CDF solved by safeguarded Newton).
  // REQUIRES: 0 < q < 1.
  double PredictiveQuantileS(double q) const;
  double PredictiveMedianS() const { return PredictiveQuantileS(0.5); }
  // P(next duration <= t_s): 0 for t_s <= 0, 1 for +inf. REQUIRES: t_s not NaN.
  double ProbabilityWithinS(double t_s) const;
  // Same definition as LogNormalDurationModel::MeanS:
  //   exp(E[mu] + (E[sigma^2] + Var[mu]) / 2), with the grid's moments.
  double MeanS() const;

  // One posterior draw: a grid cell by weight, then a uniform point inside the cell.
  LogDurationDraw Draw(std::mt19937_64& rng) const;

 private:
  struct Cell {
    double mu;         // cell centre
    double log_sigma;  // cell centre
    double sigma;
    double mu_width;  // the width of the cell in mu (its row's spacing)
  };
  CensoredDurationPosterior() = default;
  // The predictive CDF of log duration at x; the density at x into *density if given.
  double PredictiveCdf(double x, double* density) const;
  // Fit's last steps, on a posterior being built. KeepWeightiestCells appends to cells_
  // and weights_ the grid cells whose log weight lies within log(1e-16) of the largest
  // finite one, weighted relative to it, and returns the sum of those weights; error
  // (kInternal) when no weight is finite. IntegrateMoments sets the moments from every
  // grid cell with a finite weight (the pruned ones too: they carry the sigma^2 tail).
  // REQUIRES: KeepWeightiestCells succeeded. Normalise divides the weights by that sum
  // and sets cumulative_ and the brackets from them; error (kInternal) when a moment is
  // not finite.
  Result<double> KeepWeightiestCells(const std::vector<Cell>& cells,
                                     const std::vector<double>& log_weights);
  void IntegrateMoments(const std::vector<Cell>& cells,
                        const std::vector<double>& log_weights);
  Result<void> Normalise(double total);

  CensoredFitSummary summary_;
  std::vector<Cell> cells_;
  std::vector<double> weights_;     // normalised, same order as cells_
  std::vector<double> cumulative_;  // running sum of weights_, for Draw
  double log_sigma_width_ = 0.0;    // the rows' spacing in tau
  double min_mu_ = 0.0;             // a bracket of every cell's mu and sigma
  double max_mu_ = 0.0;
  double max_sigma_ = 1.0;
  double mean_mu_ = 0.0;
  double variance_mu_ = 0.0;
  double mean_sigma_squared_ = 1.0;
};

}  // namespace selfassess

#endif  // SELFASSESS_ESTIMATORS_CENSORED_DURATION_FIT_H_
