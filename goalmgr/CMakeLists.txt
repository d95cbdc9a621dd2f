# goalmgr/: goals, arbitration, the action execution tree, the executor and its control-step
# runners (control/), introspection, and the self-assessment facade beside the goal manager.
selfassess_module(goalmgr
  SOURCES
    action_selector.cc
    action_selector.h
    clock.cc
    clock.h
    condition_check.cc
    condition_check.h
    control/choose_runner.cc
    control/choose_runner.h
    control/control_runner.cc
    control/control_runner.h
    control/if_runner.cc
    control/loop_runner.cc
    control/loop_runner.h
    control/repeat_runner.cc
    control/retry_runner.cc
    control/runners.h
    execution_tree.cc
    execution_tree.h
    goal.cc
    goal.h
    goal_executor.cc
    goal_executor.h
    goal_executor_conditions.cc
    goal_executor_control.cc
    goal_introspection.cc
    goal_manager.cc
    goal_manager.h
    observer.h
    robot.h
    self_assessment.cc
    self_assessment.h
  PUBLIC_LIBS Threads::Threads
  PRIVATE_LIBS fmt::fmt
)
