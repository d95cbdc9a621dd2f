# model/: terms, beliefs, action scripts, the action library, performance statistics.
add_library(selfassess_model
  action_library.cc
  action_library.h
  action_library_loader.cc
  action_library_loader.h
  action_library_syntax.cc
  action_library_syntax.h
  action_library_validation.cc
  action_library_validation.h
  action_script.cc
  action_script.h
  action_step_reader.cc
  action_step_reader.h
  belief_store.cc
  belief_store.h
  beta_bernoulli.cc
  beta_bernoulli.h
  context.cc
  context.h
  duration_model.cc
  duration_model.h
  error.cc
  error.h
  golden_section.h
  performance_model.cc
  performance_model.h
  signature.cc
  signature.h
  term.cc
  term.h
  yaml_field_reader.cc
  yaml_field_reader.h
  yaml_flow_escape.cc
  yaml_flow_escape.h
)
add_library(selfassess::model ALIAS selfassess_model)
target_link_libraries(selfassess_model
  PUBLIC fmt::fmt
  PRIVATE Boost::headers yaml-cpp
)
