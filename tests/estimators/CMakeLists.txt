selfassess_test(estimators_test
  SOURCES
    success_estimator_test.cc
  LIBS selfassess::estimators
)
