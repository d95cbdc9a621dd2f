// Internal to the empirical-Bayes fits (empirical_bayes.cc): the beta-binomial
// objectives they maximize, over cells grouped by their (successes, failures), with the
// analytic gradients. Plain functions of the data; the optimizers and the Newton polish
// stay in empirical_bayes.cc.
#ifndef SELFASSESS_ESTIMATORS_BETA_BINOMIAL_OBJECTIVE_H_
#define SELFASSESS_ESTIMATORS_BETA_BINOMIAL_OBJECTIVE_H_

#include <span>
#include <vector>

#include "estimators/empirical_bayes.h"
#include "model/error.h"

namespace selfassess::internal {

// log(1 + e^x) without overflow.
double Softplus(double x);

// A distinct (successes, failures) pair and how many cells have it.
struct GroupedCell {
  double successes;
  double failures;
  double trials;
  double weight;
};

// The cells with data, grouped: the per-cell constants of the objective.
struct CellTable {
  std::vector<GroupedCell> groups;
  int cells_used = 0;
  double total_successes = 0.0;
  double total_failures = 0.0;
};

// A finite count of at least 0.
bool ValidCount(double count);

// Every count valid and at most 1e12 (kInvalidArgument naming the cell otherwise).
[[nodiscard]] Result<void> ValidateCells(std::span<const BinomialCounts> cells);

// The cells with data, grouped. REQUIRES: cells validated.
CellTable MakeCellTable(std::span<const BinomialCounts> cells);

// log posterior of theta = log kappa (up to a constant) at a fixed mean, and its
// derivative when `gradient` is not null; NaN when kappa = e^theta under- or overflows.
double ConcentrationObjective(const std::vector<GroupedCell>& groups, double mean,
                              double theta, const EmpiricalBayesOptions& options,
                              double* gradient);

// log posterior density of (eta = logit mean, theta = log kappa) up to a constant, with a
// Beta(prior_alpha, prior_beta) hyperprior on the mean, and its gradient (2 values) when
// `gradient` is not null; NaN outside the double range.
double JointObjective(const std::vector<GroupedCell>& groups, double prior_alpha,
                      double prior_beta, double eta, double theta,
                      const EmpiricalBayesOptions& options, double* gradient);

}  // namespace selfassess::internal

#endif  // SELFASSESS_ESTIMATORS_BETA_BINOMIAL_OBJECTIVE_H_
