#include "estimators/censored_duration_fit.h"
#include "estimators/censored_log_posterior.h"
#include "estimators/gradient_solver.h"

#include <boost/math/distributions/normal.hpp>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace selfassess {
namespace {

using internal::Evaluate;
using internal::EvaluateValue;
using internal::Evaluation;
using internal::kLogSqrtTwoPi;
using internal::kSqrtHalf;
using internal::MakeData;
using internal::PosteriorData;

const boost::math::normal_distribution<double> kStandardNormal;
// The MAP is accepted when the Newton decrement g' P^-1 g falls below this.
constexpr double kNewtonDecrementTolerance = 1e-10;
constexpr int kNewtonPolishIterations = 20;
// Cells whose weight is below this fraction of the largest are dropped from the
// predictive mixture and the draws (log of 1e-16). The moments keep every cell: where
// the sigma^2 tail is heavy (the weak default, shape 1.25, with only censored runs),
// the cells beyond that ratio still carry ~1e-3 of E[sigma^2] and Var[mu].
constexpr double kPruneLogRatio = -36.84;
// The grid's tau range is searched in steps of half a Laplace sd, at most this many.
constexpr int kMaxRangeSteps = 400;

// -L for Ceres, over (mu, tau).
class NegativeLogPosterior final : public ceres::FirstOrderFunction {
 public:
  explicit NegativeLogPosterior(const PosteriorData& data) : data_(data) {}
  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const Evaluation e = internal::Evaluate(data_, parameters[0], parameters[1]);
    if (!std::isfinite(e.value) || !std::isfinite(e.d_mu) || !std::isfinite(e.d_tau)) {
      return false;
    }
    *cost = -e.value;
    if (gradient != nullptr) {
      gradient[0] = -e.d_mu;
      gradient[1] = -e.d_tau;
    }
    return true;
  }
  int NumParameters() const override { return 2; }

 private:
  PosteriorData data_;
};

// The mode of L(., tau) in mu (L is strictly concave in mu), by Newton with
// backtracking from `start`.
struct RowMode {
  double mu;
  double value;
  double curvature;  // -d2L/dmu2 > 0
};

RowMode FindRowMode(const PosteriorData& data, double tau, double start) {
  double mu = start;
  Evaluation e = Evaluate(data, mu, tau);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double curvature = -e.d_mu_mu;
    const double step = e.d_mu / curvature;
    double t = 1.0;
    Evaluation next = Evaluate(data, mu + step, tau);
    while (!(next.value >= e.value) && t > 1e-12) {
      t *= 0.5;
      next = Evaluate(data, mu + t * step, tau);
    }
    if (!(next.value >= e.value)) break;
    mu += t * step;
    e = next;
    if (std::abs(t * step) < 1e-10 / std::sqrt(curvature)) break;
  }
  return {mu, e.value, -e.d_mu_mu};
}

// The distance from a row's mode at which L falls `drop` below its mode value, in
// direction `sign` (L is concave along mu, so monotone on each side), found to within
// 1/1024 of itself and rounded outwards, so that the row keeps all it must: a bracket
// from the quadratic's crossing sqrt(2 drop / curvature), which the row's L (a
// quadratic plus the concave log Q terms) meets nearby, then false position with the
// Illinois modification. Some seven evaluations of L where doubling from one Laplace sd
// and ten bisections took some fifteen.
double RowHalfWidth(const PosteriorData& data, double tau, const RowMode& mode,
                    double drop, double sign) {
  const double target = mode.value - drop;
  auto excess = [&](double distance) {
    return EvaluateValue(data, mode.mu + sign * distance, tau) - target;
  };
  double inside = 0.0;  // excess >= 0 here
  double inside_excess = drop;
  double outside = std::sqrt(2.0 * drop / mode.curvature);  // excess < 0 here
  double outside_excess = excess(outside);
  for (int step = 0; step < 80 && outside_excess >= 0.0; ++step) {
    inside = outside;
    inside_excess = outside_excess;
    outside *= 2.0;
    outside_excess = excess(outside);
  }
  if (!(outside_excess < 0.0)) return outside;  // NaN or never below: the last tried
  int kept_side = 0;  // which end stayed put in the last step (Illinois)
  for (int iteration = 0; iteration < 60 && outside - inside > outside / 1024.0;
       ++iteration) {
    double next = inside + (outside - inside) * inside_excess / (inside_excess - outside_excess);
    if (!(next > inside && next < outside)) next = 0.5 * (inside + outside);
    const double value = excess(next);
    if (value >= 0.0) {
      inside = next;
      inside_excess = value;
      if (kept_side == 1) outside_excess *= 0.5;
      kept_side = 1;
    } else {
      outside = next;
      outside_excess = value;
      if (kept_side == -1) inside_excess *= 0.5;
      kept_side = -1;
    }
  }
  return outside;
}

double StandardNormalCdf(double z) { return 0.5 * std::erfc(-z * kSqrtHalf); }

// Errors (kInvalidArgument) unless the statistics are finite with a non-negative count
// and every censored log duration is finite.
Result<void> ValidateCellData(const LogDurationStats& uncensored,
                              std::span<const double> censored_log_durations) {
  if (!std::isfinite(uncensored.count) || uncensored.count < 0.0 ||
      !std::isfinite(uncensored.sum) || !std::isfinite(uncensored.sum_squares)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("censored fit: log-duration statistics (count {}, sum {}, sum "
                    "of squares {}) must be finite with a non-negative count",
                    uncensored.count, uncensored.sum, uncensored.sum_squares));
  }
  for (double c : censored_log_durations) {
    if (!std::isfinite(c)) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("censored fit: censored log duration {} must be finite", c));
    }
  }
  return Ok();
}

// Where the Newton polish of the MAP ended: (mu, tau) is in `theta`.
struct PolishedMode {
  bool converged = false;  // the decrement fell below kNewtonDecrementTolerance
  Evaluation at;           // L and its derivatives at theta
};

// Newton steps with the analytic Hessian and backtracking from `theta` (updated in
// place), which also confirm a line search that stopped on rounding.
PolishedMode PolishMode(const PosteriorData& data, double* theta) {
  PolishedMode polished;
  Evaluation& at = polished.at;
  at = Evaluate(data, theta[0], theta[1]);
  for (int iteration = 0; iteration < kNewtonPolishIterations && std::isfinite(at.value);
       ++iteration) {
    const double p_mm = -at.d_mu_mu, p_mt = -at.d_mu_tau, p_tt = -at.d_tau_tau;
    const double determinant = p_mm * p_tt - p_mt * p_mt;
    if (!(p_mm > 0.0 && determinant > 0.0)) break;
    const double step_mu = (p_tt * at.d_mu - p_mt * at.d_tau) / determinant;
    const double step_tau = (p_mm * at.d_tau - p_mt * at.d_mu) / determinant;
    const double decrement = at.d_mu * step_mu + at.d_tau * step_tau;
    if (decrement < kNewtonDecrementTolerance) {
      polished.converged = true;
      break;
    }
    double t = 1.0;
    Evaluation next = Evaluate(data, theta[0] + step_mu, theta[1] + step_tau);
    while (!(next.value >= at.value) && t > 1e-12) {
      t *= 0.5;
      next = Evaluate(data, theta[0] + t * step_mu, theta[1] + t * step_tau);
    }
    if (!(next.value >= at.value)) break;
    theta[0] += t * step_mu;
    theta[1] += t * step_tau;
    at = next;
  }
  return polished;
}

// The confirmed MAP in (mu, tau = log sigma), with L's derivatives there.
struct PosteriorMode {
  double mu;
  double tau;
  Evaluation at;
};

// Step 1 of the fit: the MAP by Ceres' L-BFGS from the closed form with every censored
// run taken as observed, then confirmed by PolishMode. Records the search in `summary`
// (iterations, termination, map_mu, map_sigma). Errors (kInternal) when Ceres does not
// converge or the polish confirms no mode.
Result<PosteriorMode> FindPosteriorMode(const LogNormalDurationModel& prior,
                                        const LogDurationStats& uncensored,
                                        std::span<const double> censored_log_durations,
                                        const PosteriorData& data, int max_iterations,
                                        CensoredFitSummary& summary) {
  LogDurationStats as_observed = uncensored;
  for (double c : censored_log_durations) as_observed.Add(c);
  const NormalInverseGamma start = prior.Updated(as_observed).parameters();
  double theta[2] = {start.mean, 0.5 * std::log(start.scale / start.shape)};

  const ceres::GradientProblemSolver::Options solver_options =
      internal::SilentGradientSolver(max_iterations, {.function = 1e-12,
                                                      .gradient = 1e-9,
                                                      .parameter = 1e-12});
  ceres::GradientProblem problem(new NegativeLogPosterior(data));
  ceres::GradientProblemSolver::Summary solver_summary;
  ceres::Solve(solver_options, problem, theta, &solver_summary);

  summary.iterations = static_cast<int>(solver_summary.iterations.size());
  summary.termination = solver_summary.BriefReport();
  if (solver_summary.termination_type == ceres::NO_CONVERGENCE) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("censored duration fit: the MAP search did not converge in {} "
                    "iterations ({})",
                    max_iterations, solver_summary.message));
  }
  const PolishedMode polished = PolishMode(data, theta);
  if (!polished.converged) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("censored duration fit: no confirmed posterior mode near mu {}, "
                    "log sigma {} ({})",
                    theta[0], theta[1], solver_summary.message));
  }
  summary.map_mu = theta[0];
  summary.map_sigma = std::exp(theta[1]);
  return PosteriorMode{theta[0], theta[1], polished.at};
}

// log of the integral of exp(L(., tau)) over mu by Laplace's method at a row's mode,
// up to a constant: L(row mode) - log(curvature) / 2.
double LaplaceProfile(const RowMode& mode) {
  return mode.value - 0.5 * std::log(mode.curvature);
}

// The grid's range in tau and the row through the MAP.
struct LogSigmaRange {
  RowMode centre;  // the row mode at the MAP's tau
  double lower;
  double upper;
};

// The tau range of the grid: from the MAP's tau in steps of half a Laplace sd
// (`sd_tau`), each way until the row's LaplaceProfile falls `drop` below the centre's
// (upwards until the sigma^2-weighted profile does too), at most kMaxRangeSteps.
LogSigmaRange FindLogSigmaRange(const PosteriorData& data, double map_mu, double map_tau,
                                double sd_tau, double drop) {
  const RowMode centre = FindRowMode(data, map_tau, map_mu);
  const double reference = LaplaceProfile(centre);
  // Upwards the range also covers the sigma^2-weighted profile (+ 2 tau), so that
  // E[sigma^2] and mean_s converge even when the posterior shape is small (the weak
  // default with only censored runs has a tail in sigma^2 like s^-2.25).
  double bounds[2] = {map_tau, map_tau};
  for (int side = 0; side < 2; ++side) {
    const double direction = side == 0 ? -1.0 : 1.0;
    double mu = centre.mu;
    for (int k = 1; k <= kMaxRangeSteps; ++k) {
      const double tau = map_tau + direction * k * 0.5 * sd_tau;
      const RowMode mode = FindRowMode(data, tau, mu);
      mu = mode.mu;
      bounds[side] = tau;
      const double log_density = LaplaceProfile(mode);
      const double weighted =
          side == 0 ? log_density : log_density + 2.0 * (tau - map_tau);
      if (!(std::max(log_density, weighted) >= reference - drop)) break;
    }
  }
  return {centre, bounds[0], bounds[1]};
}

}  // namespace

Result<void> CensoredFitOptions::Validate() const {
  if (max_iterations < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("censored fit max_iterations {}: must be at least 1",
                                 max_iterations));
  }
  for (auto [name, value] : {std::pair{"log_sigma_points", log_sigma_points},
                             std::pair{"mu_points", mu_points}}) {
    if (value < 8 || value > 2000) {
      return MakeError(
          ErrorCode::kInvalidArgument,
          fmt::format("censored fit {} {}: must lie in [8, 2000]", name, value));
    }
  }
  if (!(log_density_drop >= 5.0 && log_density_drop <= 200.0)) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("censored fit log_density_drop {}: must lie in [5, 200]",
                                 log_density_drop));
  }
  return Ok();
}

Result<CensoredDurationPosterior> CensoredDurationPosterior::Fit(
    const LogNormalDurationModel& prior, const LogDurationStats& uncensored,
    std::span<const double> censored_log_durations, const CensoredFitOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = ValidateCellData(uncensored, censored_log_durations); !valid) {
    return std::unexpected(valid.error());
  }
  const PosteriorData data =
      MakeData(prior.parameters(), uncensored, censored_log_durations);

  // 1. The MAP.
  CensoredDurationPosterior posterior;
  CensoredFitSummary& summary = posterior.summary_;
  const auto map = FindPosteriorMode(prior, uncensored, censored_log_durations, data,
                                     options.max_iterations, summary);
  if (!map) return std::unexpected(map.error());
  const double map_mu = map->mu;
  const double map_tau = map->tau;
  const Evaluation& at = map->at;

  // 2. The grid. The tau range: where the Laplace profile of each row,
  // log of the integral over mu ≈ L(row mode) - log(curvature) / 2, stays within `drop`.
  const double drop = options.log_density_drop;
  const double p_mm = -at.d_mu_mu, p_mt = -at.d_mu_tau, p_tt = -at.d_tau_tau;
  const double sd_tau = std::sqrt(p_mm / (p_mm * p_tt - p_mt * p_mt));
  const LogSigmaRange range = FindLogSigmaRange(data, map_mu, map_tau, sd_tau, drop);
  summary.log_sigma_lower = range.lower;
  summary.log_sigma_upper = range.upper;
  // At least log_sigma_points rows, more (up to 4x) when the range is so wide that
  // rows would lie more than half a Laplace sd of tau apart.
  const int rows = std::clamp(
      static_cast<int>(std::ceil((range.upper - range.lower) / (0.5 * sd_tau))),
      options.log_sigma_points, 4 * options.log_sigma_points);
  const int columns = options.mu_points;
  posterior.log_sigma_width_ = (range.upper - range.lower) / rows;

  std::vector<Cell> cells;
  std::vector<double> log_weights;
  cells.reserve(static_cast<std::size_t>(rows) * columns);
  log_weights.reserve(cells.capacity());
  double mu_start = range.centre.mu;
  bool mu_start_set = false;
  for (int row = 0; row < rows; ++row) {
    const double tau = range.lower + (row + 0.5) * posterior.log_sigma_width_;
    const RowMode mode = FindRowMode(
        data, tau, mu_start_set ? mu_start : map_mu + (p_mt / p_mm) * (map_tau - tau));
    mu_start = mode.mu;
    mu_start_set = true;
    const double lower = mode.mu - RowHalfWidth(data, tau, mode, drop, -1.0);
    const double upper = mode.mu + RowHalfWidth(data, tau, mode, drop, 1.0);
    const double width = (upper - lower) / columns;
    for (int column = 0; column < columns; ++column) {
      const double mu = lower + (column + 0.5) * width;
      cells.push_back({mu, tau, std::exp(tau), width});
      log_weights.push_back(EvaluateValue(data, mu, tau) + std::log(width));
    }
  }
  const auto total = posterior.KeepWeightiestCells(cells, log_weights);
  if (!total) return std::unexpected(total.error());
  summary.grid_cells = static_cast<int>(posterior.cells_.size());
  posterior.IntegrateMoments(cells, log_weights);
  if (auto normalised = posterior.Normalise(*total); !normalised) {
    return std::unexpected(normalised.error());
  }
  return posterior;
}

void CensoredDurationPosterior::IntegrateMoments(const std::vector<Cell>& cells,
                                                 const std::vector<double>& log_weights) {
  double max_log_weight = -std::numeric_limits<double>::infinity();
  for (double w : log_weights) {
    if (std::isfinite(w)) max_log_weight = std::max(max_log_weight, w);
  }
  // Sums of positive weights relative to the largest (exp underflows harmlessly to 0);
  // the variance from deviations about the mean, in a second pass.
  double total = 0.0, mean_mu = 0.0, mean_sigma_squared = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!std::isfinite(log_weights[k])) continue;
    const double weight = std::exp(log_weights[k] - max_log_weight);
    total += weight;
    mean_mu += weight * cells[k].mu;
    mean_sigma_squared += weight * cells[k].sigma * cells[k].sigma;
  }
  mean_mu /= total;
  double variance_mu = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (!std::isfinite(log_weights[k])) continue;
    const double deviation = cells[k].mu - mean_mu;
    variance_mu += std::exp(log_weights[k] - max_log_weight) * deviation * deviation;
  }
  mean_mu_ = mean_mu;
  variance_mu_ = variance_mu / total;
  mean_sigma_squared_ = mean_sigma_squared / total;
}

Result<double> CensoredDurationPosterior::KeepWeightiestCells(
    const std::vector<Cell>& cells, const std::vector<double>& log_weights) {
  double max_log_weight = -std::numeric_limits<double>::infinity();
  for (double w : log_weights) {
    if (std::isfinite(w)) max_log_weight = std::max(max_log_weight, w);
  }
  if (!std::isfinite(max_log_weight)) {
    return MakeError(ErrorCode::kInternal,
                     "censored duration fit: the posterior grid has no finite weight");
  }
  double total = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const double relative = log_weights[k] - max_log_weight;
    if (!(relative > kPruneLogRatio)) continue;  // also drops NaN and -inf
    cells_.push_back(cells[k]);
    weights_.push_back(std::exp(relative));
    total += weights_.back();
  }
  return total;
}

Result<void> CensoredDurationPosterior::Normalise(double total) {
  // Normalise; brackets for the predictive quantile search.
  double running = 0.0;
  min_mu_ = std::numeric_limits<double>::infinity();
  max_mu_ = -std::numeric_limits<double>::infinity();
  max_sigma_ = 0.0;
  cumulative_.reserve(cells_.size());
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const Cell& cell = cells_[k];
    double& weight = weights_[k];
    weight /= total;
    running += weight;
    cumulative_.push_back(running);
    min_mu_ = std::min(min_mu_, cell.mu);
    max_mu_ = std::max(max_mu_, cell.mu);
    max_sigma_ = std::max(max_sigma_, cell.sigma);
  }
  if (!std::isfinite(mean_mu_) || !std::isfinite(variance_mu_) ||
      !std::isfinite(mean_sigma_squared_) || !std::isfinite(max_sigma_)) {
    return MakeError(
        ErrorCode::kInternal,
        fmt::format("censored duration fit: non-finite posterior moments on the grid "
                    "(log sigma from {} to {})",
                    summary_.log_sigma_lower, summary_.log_sigma_upper));
  }
  return Ok();
}

double CensoredDurationPosterior::PredictiveCdf(double x, double* density) const {
  double cdf = 0.0, pdf = 0.0;
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const double z = (x - cells_[k].mu) / cells_[k].sigma;
    cdf += weights_[k] * StandardNormalCdf(z);
    if (density != nullptr) {
      pdf += weights_[k] * std::exp(-0.5 * z * z - kLogSqrtTwoPi) / cells_[k].sigma;
    }
  }
  if (density != nullptr) *density = pdf;
  return std::clamp(cdf, 0.0, 1.0);
}

double CensoredDurationPosterior::PredictiveQuantileS(double q) const {
  SELFASSESS_CHECK(q > 0.0 && q < 1.0);
  double lower = min_mu_ - 40.0 * max_sigma_;
  double upper = max_mu_ + 40.0 * max_sigma_;
  // Started at the quantile of the normal with the mixture's mean and variance, close
  // to the answer, so that Newton needs a few passes over the grid instead of some
  // eight from the mean (each pass is one normal CDF per cell).
  const double z = boost::math::quantile(kStandardNormal, q);
  double x = std::clamp(mean_mu_ + z * std::sqrt(variance_mu_ + mean_sigma_squared_),
                        lower, upper);
  for (int iteration = 0; iteration < 200; ++iteration) {
    double density = 0.0;
    const double error = PredictiveCdf(x, &density) - q;
    if (error < 0.0) {
      lower = x;
    } else {
      upper = x;
    }
    double next = density > 0.0 ? x - error / density : 0.5 * (lower + upper);
    if (!(next > lower && next < upper)) next = 0.5 * (lower + upper);
    const bool done = std::abs(next - x) <= 1e-12 * (1.0 + std::abs(x));
    x = next;
    if (done || upper - lower <= 1e-13 * (1.0 + std::abs(x))) break;
  }
  return std::exp(x);
}

double CensoredDurationPosterior::ProbabilityWithinS(double t_s) const {
  SELFASSESS_CHECK(!std::isnan(t_s));
  if (t_s <= 0.0) return 0.0;
  if (std::isinf(t_s)) return 1.0;
  return PredictiveCdf(std::log(t_s), nullptr);
}

double CensoredDurationPosterior::MeanS() const {
  return std::exp(mean_mu_ + 0.5 * (mean_sigma_squared_ + variance_mu_));
}

LogDurationDraw CensoredDurationPosterior::Draw(std::mt19937_64& rng) const {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const double r = uniform(rng) * cumulative_.back();
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), r);
  const std::size_t k =
      std::min<std::size_t>(it - cumulative_.begin(), cells_.size() - 1);
  const Cell& cell = cells_[k];
  const double tau = cell.log_sigma + (uniform(rng) - 0.5) * log_sigma_width_;
  LogDurationDraw draw;
  draw.mu = cell.mu + (uniform(rng) - 0.5) * cell.mu_width;
  draw.sigma_squared = std::exp(2.0 * tau);
  return draw;
}

}  // namespace selfassess
