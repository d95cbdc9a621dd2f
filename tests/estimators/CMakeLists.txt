selfassess_test(estimators_test
  SOURCES
    censored_duration_fit_test.cc
    duration_estimator_test.cc
    empirical_bayes_test.cc
    logistic_context_test.cc
    plan_builder_test.cc
    plan_exact_test.cc
    plan_monte_carlo_test.cc
    positive_polynomial_test.cc
    random_test.cc
    small_pod_vector_test.cc
    success_estimator_test.cc
  LIBS selfassess::estimators
)
