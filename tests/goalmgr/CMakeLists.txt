selfassess_test(goalmgr_test
  SOURCES
    control_steps_test.cc
    goal_manager_test.cc
    self_assessment_test.cc
  LIBS selfassess::goalmgr
)
