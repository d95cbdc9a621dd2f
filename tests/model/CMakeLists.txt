if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/duration_model_test.cc)
  set(duration_model_test duration_model_test.cc)
endif()
selfassess_test(model_test
  SOURCES
    belief_store_test.cc
    beta_bernoulli_test.cc
    context_test.cc
    ${duration_model_test}
    performance_model_test.cc
    term_test.cc
  LIBS selfassess::model
)
selfassess_test(model_library_test
  SOURCES action_library_test.cc
  LIBS selfassess::model
)
