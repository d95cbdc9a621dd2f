selfassess_test(goalmgr_test
  SOURCES
    goal_manager_test.cc
  LIBS selfassess::goalmgr
)
