// The options every fit of estimators/ gives Ceres' gradient solver (empirical Bayes,
// the logistic context model, the censored duration fit): L-BFGS, silent, at most
// `max_iterations`, and each fit's own tolerances (each fit says why its are what they
// are). Internal to estimators/: it includes Ceres, so only the fits' .cc files do.
#ifndef SELFASSESS_ESTIMATORS_GRADIENT_SOLVER_H_
#define SELFASSESS_ESTIMATORS_GRADIENT_SOLVER_H_

#include <ceres/ceres.h>

namespace selfassess::internal {

struct GradientTolerances {
  double function = 1e-12;
  double gradient = 1e-9;
  double parameter = 1e-12;
};

inline ceres::GradientProblemSolver::Options SilentGradientSolver(
    int max_iterations, const GradientTolerances& tolerances) {
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::LBFGS;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = tolerances.function;
  options.gradient_tolerance = tolerances.gradient;
  options.parameter_tolerance = tolerances.parameter;
  return options;
}

}  // namespace selfassess::internal

#endif  // SELFASSESS_ESTIMATORS_GRADIENT_SOLVER_H_
