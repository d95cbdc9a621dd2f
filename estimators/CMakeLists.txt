# estimators/: one action at a time — the success and duration back-off chains,
# empirical-Bayes pooling, the logistic context model, the censored duration fit and
# the estimate summaries. Ceres, Eigen and Boost.Math stay in the .cc files.
selfassess_module(estimators
  SOURCES
    beta_binomial_objective.cc
    beta_binomial_objective.h
    censored_duration_fit.cc
    censored_duration_fit.h
    censored_log_posterior.cc
    censored_log_posterior.h
    composed_prior.h
    duration_estimate.cc
    duration_estimate.h
    duration_estimate_memo.cc
    duration_estimate_memo.h
    duration_estimator.cc
    duration_estimator.h
    empirical_bayes.cc
    empirical_bayes.h
    gamma_differences.cc
    gamma_differences.h
    gradient_solver.h
    logistic_context.cc
    logistic_context.h
    success_estimate.cc
    success_estimate.h
    success_estimator.cc
    success_estimator.h
  PRIVATE_LIBS Boost::headers Ceres::ceres Eigen3::Eigen fmt::fmt
)
