selfassess_test(nao_test
  SOURCES
    ground_truth_test.cc
    joints_test.cc
    library_test.cc
    motion_test.cc
    sim_nao_test.cc
    sim_random_test.cc
  LIBS selfassess::nao yaml-cpp
)
