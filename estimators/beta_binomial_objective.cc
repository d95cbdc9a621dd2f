#include "estimators/beta_binomial_objective.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <utility>

#include "estimators/gamma_differences.h"
#include "model/number_format.h"

namespace selfassess::internal {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double Softplus(double x) {
  return x > 0.0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
}

bool ValidCount(double count) { return std::isfinite(count) && count >= 0.0; }

// Counts beyond this are rejected by the fits: in double precision n + κ must still
// resolve κ to well below min_concentration (1e12 * 2.2e-16 = 2e-4). No robot gets near.
constexpr double kMaxCount = 1e12;

Result<void> ValidateCells(std::span<const BinomialCounts> cells) {
  for (size_t i = 0; i < cells.size(); ++i) {
    for (auto [name, count] : {std::pair{"successes", cells[i].successes},
                               std::pair{"failures", cells[i].failures}}) {
      if (!ValidCount(count) || count > kMaxCount) {
        return MakeError(
            ErrorCode::kInvalidArgument,
            fmt::format("empirical Bayes: cell {}: {} {} must be finite, >= 0 and "
                        "<= {}",
                        i, name, count, WrittenNumber(kMaxCount)));
      }
    }
  }
  return Ok();
}

// REQUIRES: cells validated.
CellTable MakeCellTable(std::span<const BinomialCounts> cells) {
  CellTable table;
  std::vector<std::pair<double, double>> pairs;
  pairs.reserve(cells.size());
  for (const BinomialCounts& cell : cells) {
    if (cell.successes + cell.failures <= 0.0) continue;
    pairs.emplace_back(cell.successes, cell.failures);
    table.total_successes += cell.successes;
    table.total_failures += cell.failures;
  }
  table.cells_used = static_cast<int>(pairs.size());
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [successes, failures] : pairs) {
    if (!table.groups.empty() && table.groups.back().successes == successes &&
        table.groups.back().failures == failures) {
      table.groups.back().weight += 1.0;
    } else {
      table.groups.push_back({successes, failures, successes + failures, 1.0});
    }
  }
  return table;
}

// ℓ = Σ_c log P(s_c | n_c, a, b) without the binomial coefficients, and the digamma sums
//   A = Σ_c Δψ(a, s_c),  B = Σ_c Δψ(b, f_c),  K = Σ_c Δψ(κ, n_c)
// from which dℓ/da = A - K, dℓ/db = B - K, hence dℓ/dκ = μA + (1-μ)B - K, dℓ/dμ = κ(A -
// B).
struct LikelihoodSums {
  double log_likelihood = 0.0;
  double digamma_alpha = 0.0;
  double digamma_beta = 0.0;
  double digamma_kappa = 0.0;
};

static LikelihoodSums SumLikelihood(const std::vector<GroupedCell>& groups, double alpha,
                                    double beta, bool with_gradient) {
  const double kappa = alpha + beta;
  LikelihoodSums sums;
  for (const GroupedCell& group : groups) {
    sums.log_likelihood += group.weight * (LogGammaRatio(alpha, group.successes) +
                                           LogGammaRatio(beta, group.failures) -
                                           LogGammaRatio(kappa, group.trials));
    if (with_gradient) {
      sums.digamma_alpha += group.weight * DigammaDifference(alpha, group.successes);
      sums.digamma_beta += group.weight * DigammaDifference(beta, group.failures);
      sums.digamma_kappa += group.weight * DigammaDifference(kappa, group.trials);
    }
  }
  return sums;
}

// log posterior of θ = log κ (up to a constant) and its derivative; NaN when κ = e^θ
// under- or overflows.
double ConcentrationObjective(const std::vector<GroupedCell>& groups, double mean,
                              double theta, const EmpiricalBayesOptions& options,
                              double* gradient) {
  const double kappa = std::exp(theta);
  const double alpha = mean * kappa;
  const double beta = (1.0 - mean) * kappa;
  if (!std::isfinite(kappa) || !(alpha > 0.0) || !(beta > 0.0)) return kNaN;
  const LikelihoodSums sums = SumLikelihood(groups, alpha, beta, gradient != nullptr);
  const double sd = options.log_concentration_sd;
  const double z = (theta - options.log_concentration_mean) / sd;
  if (gradient != nullptr) {
    *gradient = kappa * (mean * sums.digamma_alpha + (1.0 - mean) * sums.digamma_beta -
                         sums.digamma_kappa) -
                z / sd;
  }
  return sums.log_likelihood - 0.5 * z * z;
}

// log posterior density of (η = logit μ, θ = log κ) up to a constant, and its gradient.
double JointObjective(const std::vector<GroupedCell>& groups, double prior_alpha,
                      double prior_beta, double eta, double theta,
                      const EmpiricalBayesOptions& options, double* gradient) {
  const double kappa = std::exp(theta);
  const double log_mean = -Softplus(-eta);
  const double log_complement = -Softplus(eta);
  const double mean = std::exp(log_mean);
  const double complement = std::exp(log_complement);  // 1 - μ without cancellation
  const double alpha = mean * kappa;
  const double beta = complement * kappa;
  if (!std::isfinite(kappa) || !std::isfinite(eta) || !(alpha > 0.0) || !(beta > 0.0) ||
      !std::isfinite(alpha) || !std::isfinite(beta)) {
    return kNaN;
  }
  const LikelihoodSums sums = SumLikelihood(groups, alpha, beta, gradient != nullptr);
  const double sd = options.log_concentration_sd;
  const double z = (theta - options.log_concentration_mean) / sd;
  if (gradient != nullptr) {
    gradient[0] = mean * complement * kappa * (sums.digamma_alpha - sums.digamma_beta) +
                  prior_alpha * complement - prior_beta * mean;
    gradient[1] = kappa * (mean * sums.digamma_alpha + complement * sums.digamma_beta -
                           sums.digamma_kappa) -
                  z / sd;
  }
  return sums.log_likelihood + prior_alpha * log_mean + prior_beta * log_complement -
         0.5 * z * z;
}

}  // namespace selfassess::internal
