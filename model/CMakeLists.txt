# model/: terms, beliefs, action scripts, the action library, performance statistics.
set(model_sources
  action_library.cc
  action_library.h
  action_script.cc
  action_script.h
  belief_store.cc
  belief_store.h
  beta_bernoulli.cc
  beta_bernoulli.h
  context.cc
  context.h
  error.cc
  error.h
  performance_model.cc
  performance_model.h
  signature.cc
  signature.h
  term.cc
  term.h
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
