selfassess_test(model_test
  SOURCES
    beta_bernoulli_test.cc
    context_test.cc
    performance_model_test.cc
    term_test.cc
  LIBS selfassess::model
)
