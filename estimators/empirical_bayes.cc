#include "estimators/empirical_bayes.h"

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "model/number_format.h"
#include "estimators/beta_binomial_objective.h"
#include "estimators/gamma_differences.h"
#include "estimators/gradient_solver.h"

namespace selfassess {
namespace {

using internal::CellTable;
using internal::ConcentrationObjective;
using internal::GroupedCell;
using internal::JointObjective;
using internal::LogGamma;
using internal::LogGammaRatio;
using internal::MakeCellTable;
using internal::Softplus;
using internal::Trigamma;
using internal::ValidateCells;
using internal::ValidCount;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Ceres minimizes: cost = -log posterior. An evaluation that is not finite is reported
// as failed, which makes the line search step back.
class ConcentrationCost final : public ceres::FirstOrderFunction {
 public:
  ConcentrationCost(const CellTable* table, double mean,
                    const EmpiricalBayesOptions* options)
      : table_(table), mean_(mean), options_(options) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    double d_theta = 0.0;
    const double value =
        ConcentrationObjective(table_->groups, mean_, parameters[0], *options_,
                               gradient != nullptr ? &d_theta : nullptr);
    if (!std::isfinite(value) || !std::isfinite(d_theta)) return false;
    *cost = -value;
    if (gradient != nullptr) gradient[0] = -d_theta;
    return true;
  }
  int NumParameters() const override { return 1; }

 private:
  const CellTable* table_;
  double mean_;
  const EmpiricalBayesOptions* options_;
};

class JointCost final : public ceres::FirstOrderFunction {
 public:
  JointCost(const CellTable* table, double prior_alpha, double prior_beta,
            const EmpiricalBayesOptions* options)
      : table_(table),
        prior_alpha_(prior_alpha),
        prior_beta_(prior_beta),
        options_(options) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    double d[2] = {0.0, 0.0};
    const double value =
        JointObjective(table_->groups, prior_alpha_, prior_beta_, parameters[0],
                       parameters[1], *options_, gradient != nullptr ? d : nullptr);
    if (!std::isfinite(value) || !std::isfinite(d[0]) || !std::isfinite(d[1]))
      return false;
    *cost = -value;
    if (gradient != nullptr) {
      gradient[0] = -d[0];
      gradient[1] = -d[1];
    }
    return true;
  }
  int NumParameters() const override { return 2; }

 private:
  const CellTable* table_;
  double prior_alpha_;
  double prior_beta_;
  const EmpiricalBayesOptions* options_;
};

struct MinimizerRun {
  bool converged = false;
  int iterations = 0;
  std::string message;  // empty when converged
};

// Convergence is declared on the gradient: |d cost / d x| <= kGradientTolerance (max
// norm) puts x within 1e-8 * Var(x) of the mode (the cost is at least 1/σ²-convex near
// it), far inside the Laplace sd. Ceres' line search alone may stop short of it, on
// its function tolerance (a relative change of the cost below 1e-15 is a gradient of
// ~1e-7 on a cost of ~1e3 nats) or its parameter tolerance; PolishConcentration and
// PolishJoint then finish with Newton steps.
constexpr double kGradientTolerance = 1e-8;
// Newton steps allowed after Ceres; from a point that close two or three suffice.
constexpr int kNewtonPolishIterations = 20;

// LBFGS from `x` (updated in place). Takes ownership of `function`.
MinimizerRun Minimize(ceres::FirstOrderFunction* function, double* x,
                      int max_iterations) {
  ceres::GradientProblem problem(function);
  // The function and parameter tolerances are set below the rounding floor so that
  // they stop the search as late as they can; the Newton polish does the rest.
  const ceres::GradientProblemSolver::Options options = internal::SilentGradientSolver(
      max_iterations,
      {.function = 1e-15, .gradient = kGradientTolerance, .parameter = 1e-14});
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, x, &summary);
  MinimizerRun run;
  run.iterations = std::max(0, static_cast<int>(summary.iterations.size()) - 1);
  if (!summary.IsSolutionUsable()) {
    run.message = "Ceres failed: " + summary.message;
  } else if (summary.termination_type != ceres::CONVERGENCE) {
    run.message = fmt::format("no convergence after {} iterations: {}", run.iterations,
                              summary.message);
  } else {
    run.converged = true;
  }
  return run;
}

// Central difference of the analytic gradient: h = 1e-4 gives a truncation error of
// ~h² |f''''| / 6 and a rounding error of ~1e-12 / h, both far below the curvature.
constexpr double kCurvatureStep = 1e-4;

void AppendMessage(std::string& message, const std::string& more) {
  message += message.empty() ? more : "; " + more;
}

// FitMeanAndConcentration with fewer than two cells with data: μ and its logit sd from
// the hyperprior updated with the pooled counts (pooled_alpha, pooled_beta), κ at the
// hyperprior's median clamped (theta_start) with its sd; not converged.
BetaBinomialFit NothingToPoolFit(int cells_used, double pooled_alpha, double pooled_beta,
                                 double theta_start,
                                 const EmpiricalBayesOptions& options) {
  BetaBinomialFit fit;
  fit.cells_used = cells_used;
  fit.mean = pooled_alpha / (pooled_alpha + pooled_beta);
  fit.concentration = std::exp(theta_start);
  fit.logit_mean_sd = std::sqrt(Trigamma(pooled_alpha) + Trigamma(pooled_beta));
  fit.log_concentration_sd = options.log_concentration_sd;
  fit.message = fmt::format(
      "nothing to pool: {} cell(s) with data, at least 2 needed; mean from the pooled "
      "counts",
      cells_used);
  return fit;
}

// Makes the joint optimum x = (η, θ) usable: a non-finite one is replaced by `start`,
// and θ is clamped into [log_min, log_max]; each time converged = false and the
// message says why.
void ClampJointOptimum(const double* start, double log_min, double log_max,
                       const EmpiricalBayesOptions& options, double* x,
                       BetaBinomialFit& fit) {
  if (!std::isfinite(x[0]) || !std::isfinite(x[1])) {
    x[0] = start[0];
    x[1] = start[1];
    fit.converged = false;
    AppendMessage(fit.message,
                  "non-finite optimum; reporting the pooled mean and the "
                  "hyperprior median");
  }
  if (x[1] < log_min || x[1] > log_max) {
    const bool below = x[1] < log_min;
    AppendMessage(fit.message,
                  fmt::format("optimum κ = {} outside [{}, {}]: clamped to {}",
                              WrittenNumber(std::exp(x[1])), options.min_concentration,
                              options.max_concentration,
                              below ? "min_concentration" : "max_concentration"));
    x[1] = below ? log_min : log_max;
    fit.converged = false;
  }
}

// The negative Hessian of JointObjective at x = (η, θ): column j by central
// differences of the analytic gradient along coordinate j (not symmetrized).
std::array<std::array<double, 2>, 2> JointNegativeHessian(
    const std::vector<GroupedCell>& groups, double prior_alpha, double prior_beta,
    const double* x, const EmpiricalBayesOptions& options) {
  std::array<std::array<double, 2>, 2> hessian;
  for (int j = 0; j < 2; ++j) {
    double up[2] = {x[0], x[1]};
    double down[2] = {x[0], x[1]};
    up[j] += kCurvatureStep;
    down[j] -= kCurvatureStep;
    double gradient_up[2] = {kNaN, kNaN};
    double gradient_down[2] = {kNaN, kNaN};
    JointObjective(groups, prior_alpha, prior_beta, up[0], up[1], options, gradient_up);
    JointObjective(groups, prior_alpha, prior_beta, down[0], down[1], options,
                   gradient_down);
    for (int i = 0; i < 2; ++i) {
      hessian[i][j] = -(gradient_up[i] - gradient_down[i]) / (2.0 * kCurvatureStep);
    }
  }
  return hessian;
}

// The second derivative of ConcentrationObjective in θ, by central differences of
// the analytic gradient (NaN when an evaluation is not finite).
double ConcentrationSecondDerivative(const std::vector<GroupedCell>& groups, double mean,
                                     double theta, const EmpiricalBayesOptions& options) {
  double gradient_up = kNaN;
  double gradient_down = kNaN;
  ConcentrationObjective(groups, mean, theta + kCurvatureStep, options, &gradient_up);
  ConcentrationObjective(groups, mean, theta - kCurvatureStep, options, &gradient_down);
  return (gradient_up - gradient_down) / (2.0 * kCurvatureStep);
}

// Newton steps on θ from Ceres' optimum (updated in place) until |dℓ/dθ| <=
// kGradientTolerance. A step is taken only where the objective is concave and is
// halved until the gradient shrinks; θ stays where it was when no step helps. Returns
// the final |dℓ/dθ| (NaN when the objective is not finite at θ).
double PolishConcentration(const std::vector<GroupedCell>& groups, double mean,
                           const EmpiricalBayesOptions& options, double& theta) {
  double gradient = kNaN;
  ConcentrationObjective(groups, mean, theta, options, &gradient);
  for (int iteration = 0;
       iteration < kNewtonPolishIterations && std::abs(gradient) > kGradientTolerance;
       ++iteration) {
    const double second = ConcentrationSecondDerivative(groups, mean, theta, options);
    if (!(second < 0.0)) break;
    const double step = -gradient / second;
    bool improved = false;
    for (double t = 1.0; t > 1e-6 && !improved; t *= 0.5) {
      double next_gradient = kNaN;
      const double value =
          ConcentrationObjective(groups, mean, theta + t * step, options, &next_gradient);
      if (std::isfinite(value) && std::abs(next_gradient) < std::abs(gradient)) {
        theta += t * step;
        gradient = next_gradient;
        improved = true;
      }
    }
    if (!improved) break;
  }
  return std::abs(gradient);
}

// As PolishConcentration for the joint fit over x = (η, θ), with the Hessian of
// JointNegativeHessian (symmetrized) and the max norm of the gradient.
double PolishJoint(const std::vector<GroupedCell>& groups, double prior_alpha,
                   double prior_beta, const EmpiricalBayesOptions& options, double* x) {
  double gradient[2] = {kNaN, kNaN};
  JointObjective(groups, prior_alpha, prior_beta, x[0], x[1], options, gradient);
  auto norm = [](const double* g) { return std::max(std::abs(g[0]), std::abs(g[1])); };
  for (int iteration = 0;
       iteration < kNewtonPolishIterations && norm(gradient) > kGradientTolerance;
       ++iteration) {
    const std::array<std::array<double, 2>, 2> h =
        JointNegativeHessian(groups, prior_alpha, prior_beta, x, options);
    const double off_diagonal = 0.5 * (h[0][1] + h[1][0]);
    const double determinant = h[0][0] * h[1][1] - off_diagonal * off_diagonal;
    if (!(h[0][0] > 0.0 && determinant > 0.0)) break;
    const double step[2] = {
        (h[1][1] * gradient[0] - off_diagonal * gradient[1]) / determinant,
        (h[0][0] * gradient[1] - off_diagonal * gradient[0]) / determinant};
    bool improved = false;
    for (double t = 1.0; t > 1e-6 && !improved; t *= 0.5) {
      double next_gradient[2] = {kNaN, kNaN};
      const double value =
          JointObjective(groups, prior_alpha, prior_beta, x[0] + t * step[0],
                         x[1] + t * step[1], options, next_gradient);
      if (std::isfinite(value) && norm(next_gradient) < norm(gradient)) {
        x[0] += t * step[0];
        x[1] += t * step[1];
        gradient[0] = next_gradient[0];
        gradient[1] = next_gradient[1];
        improved = true;
      }
    }
    if (!improved) break;
  }
  return norm(gradient);
}

}  // namespace

Result<void> EmpiricalBayesOptions::Validate() const {
  if (!std::isfinite(log_concentration_mean)) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("EmpiricalBayesOptions.log_concentration_mean {} must be finite",
                    log_concentration_mean));
  }
  if (!std::isfinite(log_concentration_sd) || log_concentration_sd <= 0.0) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format(
            "EmpiricalBayesOptions.log_concentration_sd {} must be positive and finite",
            log_concentration_sd));
  }
  if (!std::isfinite(min_concentration) || min_concentration <= 0.0) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format(
            "EmpiricalBayesOptions.min_concentration {} must be positive and finite",
            min_concentration));
  }
  if (!std::isfinite(max_concentration) || max_concentration <= min_concentration) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("EmpiricalBayesOptions.max_concentration {} must be finite and "
                    "above min_concentration {}",
                    max_concentration, min_concentration));
  }
  if (max_iterations < 1) {
    return MakeError(ErrorCode::kInvalidArgument,
                     fmt::format("EmpiricalBayesOptions.max_iterations {} must be >= 1",
                                 max_iterations));
  }
  return Ok();
}

double BetaBinomialLogLikelihood(double successes, double failures, double alpha,
                                 double beta, bool include_binomial) {
  SELFASSESS_CHECK(ValidCount(successes) && ValidCount(failures));
  SELFASSESS_CHECK(std::isfinite(alpha) && alpha > 0.0 && std::isfinite(beta) &&
                   beta > 0.0);
  const double trials = successes + failures;
  double value = LogGammaRatio(alpha, successes) + LogGammaRatio(beta, failures) -
                 LogGammaRatio(alpha + beta, trials);
  if (include_binomial) {
    // log C(n, s) = lgamma(n+1) - lgamma(s+1) - lgamma(f+1), grouped as a ratio.
    value += LogGammaRatio(successes + 1.0, failures) - LogGamma(failures + 1.0);
  }
  return value;
}

double ConcentrationLogPosterior(std::span<const BinomialCounts> cells, double mean,
                                 double log_concentration,
                                 const EmpiricalBayesOptions& options, double* gradient) {
  const CellTable table = MakeCellTable(cells);
  return ConcentrationObjective(table.groups, mean, log_concentration, options, gradient);
}

double MeanConcentrationLogPosterior(std::span<const BinomialCounts> cells,
                                     const BetaBernoulli& mean_prior, double logit_mean,
                                     double log_concentration,
                                     const EmpiricalBayesOptions& options,
                                     double* gradient) {
  const CellTable table = MakeCellTable(cells);
  return JointObjective(table.groups, mean_prior.alpha(), mean_prior.beta(), logit_mean,
                        log_concentration, options, gradient);
}

Result<ConcentrationFit> FitConcentration(std::span<const BinomialCounts> cells,
                                          double mean,
                                          const EmpiricalBayesOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (!std::isfinite(mean) || mean <= 0.0 || mean >= 1.0) {
    return MakeError(
        ErrorCode::kInvalidArgument,
        fmt::format("empirical Bayes: mean {} must lie strictly between 0 and 1", mean));
  }
  if (auto valid = ValidateCells(cells); !valid) return std::unexpected(valid.error());
  const CellTable table = MakeCellTable(cells);

  const double log_min = std::log(options.min_concentration);
  const double log_max = std::log(options.max_concentration);
  const double start = std::clamp(options.log_concentration_mean, log_min, log_max);
  ConcentrationFit fit;
  fit.cells_used = table.cells_used;
  if (table.cells_used < 2) {
    // The posterior is (almost) the hyperprior: report its median and sd.
    fit.concentration = std::exp(start);
    fit.log_concentration_sd = options.log_concentration_sd;
    fit.message = fmt::format(
        "nothing to pool: {} cell(s) with data, at least 2 needed; fall back to the "
        "parent",
        table.cells_used);
    return fit;
  }

  double theta = start;
  const MinimizerRun run = Minimize(new ConcentrationCost(&table, mean, &options), &theta,
                                    options.max_iterations);
  fit.converged = run.converged;
  fit.iterations = run.iterations;
  fit.message = run.message;
  if (run.converged && std::isfinite(theta) &&
      !(PolishConcentration(table.groups, mean, options, theta) <= kGradientTolerance)) {
    fit.converged = false;
    fit.message =
        fmt::format("the gradient stays above {} at the optimum", kGradientTolerance);
  }
  if (!std::isfinite(theta)) {
    theta = start;
    fit.converged = false;
    AppendMessage(fit.message, "non-finite optimum; reporting the hyperprior median");
  }
  if (theta < log_min || theta > log_max) {
    const bool below = theta < log_min;
    AppendMessage(
        fit.message,
        fmt::format("optimum κ = {} outside [{}, {}]: clamped to {}; fall back "
                    "to the parent",
                    WrittenNumber(std::exp(theta)), options.min_concentration, options.max_concentration,
                    below ? "min_concentration" : "max_concentration"));
    theta = below ? log_min : log_max;
    fit.converged = false;
  }
  fit.concentration = std::exp(theta);

  // Laplace: sd of θ = 1 / sqrt(-d²/dθ² log posterior).
  double gradient_up = 0.0;
  double gradient_down = 0.0;
  ConcentrationObjective(table.groups, mean, theta + kCurvatureStep, options,
                         &gradient_up);
  ConcentrationObjective(table.groups, mean, theta - kCurvatureStep, options,
                         &gradient_down);
  const double curvature = -(gradient_up - gradient_down) / (2.0 * kCurvatureStep);
  if (std::isfinite(curvature) && curvature > 0.0) {
    fit.log_concentration_sd = 1.0 / std::sqrt(curvature);
  } else {
    fit.log_concentration_sd = options.log_concentration_sd;
    fit.converged = false;
    AppendMessage(fit.message,
                  "log posterior not concave at the optimum; reporting the "
                  "hyperprior sd");
  }
  return fit;
}

Result<BetaBinomialFit> FitMeanAndConcentration(std::span<const BinomialCounts> cells,
                                                std::optional<BetaBernoulli> mean_prior,
                                                const EmpiricalBayesOptions& options) {
  if (auto valid = options.Validate(); !valid) return std::unexpected(valid.error());
  if (auto valid = ValidateCells(cells); !valid) return std::unexpected(valid.error());
  const CellTable table = MakeCellTable(cells);
  const BetaBernoulli prior = mean_prior.value_or(BetaBernoulli());
  const double prior_alpha = prior.alpha();
  const double prior_beta = prior.beta();

  const double log_min = std::log(options.min_concentration);
  const double log_max = std::log(options.max_concentration);
  const double theta_start = std::clamp(options.log_concentration_mean, log_min, log_max);
  // Start μ at the complete-pooling posterior mean: always inside (0, 1).
  const double pooled_alpha = prior_alpha + table.total_successes;
  const double pooled_beta = prior_beta + table.total_failures;
  const double eta_start = std::log(pooled_alpha) - std::log(pooled_beta);
  if (table.cells_used < 2) {
    return NothingToPoolFit(table.cells_used, pooled_alpha, pooled_beta, theta_start,
                            options);
  }

  BetaBinomialFit fit;
  fit.cells_used = table.cells_used;
  const double start[2] = {eta_start, theta_start};
  double x[2] = {start[0], start[1]};
  const MinimizerRun run =
      Minimize(new JointCost(&table, prior_alpha, prior_beta, &options), x,
               options.max_iterations);
  fit.converged = run.converged;
  fit.iterations = run.iterations;
  fit.message = run.message;
  if (run.converged && std::isfinite(x[0]) && std::isfinite(x[1]) &&
      !(PolishJoint(table.groups, prior_alpha, prior_beta, options, x) <=
        kGradientTolerance)) {
    fit.converged = false;
    fit.message =
        fmt::format("the gradient stays above {} at the optimum", kGradientTolerance);
  }
  ClampJointOptimum(start, log_min, log_max, options, x, fit);
  fit.mean = std::exp(-Softplus(-x[0]));
  fit.concentration = std::exp(x[1]);

  // Laplace: covariance = inverse of the negative Hessian (central differences of the
  // analytic gradient, symmetrized).
  const std::array<std::array<double, 2>, 2> hessian =
      JointNegativeHessian(table.groups, prior_alpha, prior_beta, x, options);
  const double off_diagonal = 0.5 * (hessian[0][1] + hessian[1][0]);
  const double determinant = hessian[0][0] * hessian[1][1] - off_diagonal * off_diagonal;
  if (std::isfinite(determinant) && determinant > 0.0 && hessian[0][0] > 0.0) {
    fit.logit_mean_sd = std::sqrt(hessian[1][1] / determinant);
    fit.log_concentration_sd = std::sqrt(hessian[0][0] / determinant);
  } else {
    fit.logit_mean_sd = std::sqrt(Trigamma(pooled_alpha) + Trigamma(pooled_beta));
    fit.log_concentration_sd = options.log_concentration_sd;
    fit.converged = false;
    AppendMessage(fit.message,
                  "log posterior not concave at the optimum; reporting the "
                  "pooled and hyperprior sds");
  }
  return fit;
}

}  // namespace selfassess
