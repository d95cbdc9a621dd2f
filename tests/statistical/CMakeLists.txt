# Statistical tests of the estimators against known truth: fixed seeds, tolerances
# derived in each file. One executable per estimator family.
foreach(suite beta_coverage duration duration_pooling logistic pooling)
  selfassess_test(statistical_${suite}_test
    SOURCES ${suite}_test.cc
    LIBS selfassess::estimators
  )
endforeach()
