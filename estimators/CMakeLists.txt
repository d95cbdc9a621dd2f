# estimators/: success and duration estimates by the back-off chain, composition over
# plans, calibration metrics and fits (Ceres; kept out of public headers).
add_library(selfassess_estimators
  censored_duration_fit.cc
  censored_duration_fit.h
  duration_estimate.cc
  duration_estimate.h
  duration_estimator.cc
  duration_estimator.h
  empirical_bayes.cc
  empirical_bayes.h
  logistic_context.cc
  logistic_context.h
  monte_carlo_summary.cc
  monte_carlo_summary.h
  plan.cc
  plan.h
  plan_assessor.cc
  plan_assessor.h
  plan_builder.cc
  plan_builder.h
  plan_exact.cc
  plan_exact.h
  plan_monte_carlo.cc
  plan_monte_carlo.h
  plan_program.cc
  plan_program.h
  positive_polynomial.cc
  positive_polynomial.h
  small_pod_vector.h
  random.cc
  random.h
  success_estimate.cc
  success_estimate.h
  success_estimator.cc
  success_estimator.h
)
add_library(selfassess::estimators ALIAS selfassess_estimators)
target_link_libraries(selfassess_estimators
  PUBLIC selfassess::model
  PRIVATE Boost::headers Ceres::ceres Eigen3::Eigen
)
# The Monte Carlo sampler's hot loop: std::sqrt without the errno branch (a libm call
# on a negative argument, which would spill every live floating-point value around it).
set_source_files_properties(plan_monte_carlo.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
