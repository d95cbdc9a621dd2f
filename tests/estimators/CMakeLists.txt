set(estimators_test_sources
  censored_duration_fit_test.cc
  duration_estimator_test.cc
  empirical_bayes_test.cc
  logistic_context_test.cc
  plan_builder_test.cc
  plan_exact_test.cc
  plan_monte_carlo_test.cc
  random_test.cc
  success_estimator_test.cc
)
# Bootstrap: test files still being written are skipped until they exist.
set(present_tests)
foreach(source ${estimators_test_sources})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND present_tests ${source})
  endif()
endforeach()
selfassess_test(estimators_test
  SOURCES ${present_tests}
  LIBS selfassess::estimators
)
