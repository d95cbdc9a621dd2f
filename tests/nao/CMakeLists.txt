selfassess_test(nao_test
  SOURCES
    ground_truth_primitives_test.cc
    ground_truth_test.cc
    joints_test.cc
    library_scripts_test.cc
    library_test.cc
    manipulation_test.cc
    manipulation_truth_test.cc
    motion_test.cc
    sim_nao_primitives_test.cc
    sim_nao_test.cc
    sim_random_test.cc
    whole_body_motion_test.cc
  LIBS selfassess::nao
)
