# goalmgr/: goals, arbitration, the action execution tree, the executor, introspection.
add_library(selfassess_goalmgr
  action_selector.cc
  action_selector.h
  clock.cc
  clock.h
  control_steps.cc
  execution_tree.cc
  execution_tree.h
  executor.cc
  executor.h
  goal.cc
  goal.h
  goal_manager.cc
  goal_manager.h
  observer.h
  robot.h
)
add_library(selfassess::goalmgr ALIAS selfassess_goalmgr)
target_link_libraries(selfassess_goalmgr
  PUBLIC selfassess::estimators selfassess::model Threads::Threads
)
