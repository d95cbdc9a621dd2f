# model/: terms, beliefs, action scripts, the action library, performance statistics.
set(model_sources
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
# Bootstrap: sources still being written are skipped until they exist.
set(present_sources)
foreach(source ${model_sources})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${source})
    list(APPEND present_sources ${source})
  endif()
endforeach()
add_library(selfassess_model ${present_sources})
add_library(selfassess::model ALIAS selfassess_model)
target_link_libraries(selfassess_model
  PUBLIC fmt::fmt
  PRIVATE Boost::headers yaml-cpp
)
