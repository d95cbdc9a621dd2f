# goalmgr/: goals, arbitration, the action execution tree, the executor, introspection.
add_library(selfassess_goalmgr
  clock.cc
  clock.h
  robot.h
)
add_library(selfassess::goalmgr ALIAS selfassess_goalmgr)
target_link_libraries(selfassess_goalmgr
  PUBLIC selfassess::model Threads::Threads
)
