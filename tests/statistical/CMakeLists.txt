# Statistical tests of the estimators against known truth: fixed seeds, tolerances
# derived in each file. One executable per estimator family.
foreach(suite beta_coverage pooling logistic duration)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}_test.cc)
    selfassess_test(statistical_${suite}_test
      SOURCES ${suite}_test.cc
      LIBS selfassess::estimators
    )
  endif()
endforeach()
