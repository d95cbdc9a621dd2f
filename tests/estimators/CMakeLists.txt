selfassess_test(estimators_test
  SOURCES
    censored_duration_fit_test.cc
    duration_estimator_test.cc
    empirical_bayes_test.cc
    logistic_context_test.cc
    success_estimator_test.cc
  LIBS selfassess::estimators
)
