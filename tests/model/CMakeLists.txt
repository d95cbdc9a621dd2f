selfassess_test(model_test
  SOURCES
    belief_store_test.cc
    beta_bernoulli_test.cc
    context_test.cc
    duration_model_test.cc
    enum_names_test.cc
    number_format_test.cc
    performance_model_test.cc
    term_test.cc
    text_test.cc
  LIBS selfassess::model
)
selfassess_test(model_library_test
  SOURCES action_library_test.cc yaml_document_test.cc
  LIBS selfassess::model
)
