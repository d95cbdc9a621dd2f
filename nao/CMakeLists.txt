# nao/: the simulated Nao body (joints, kinematics, ground truth), its action library
# (library/nao.yaml) and the paper's demonstration script (demo.script).
selfassess_module(nao
  SOURCES
    ground_truth.cc
    ground_truth.h
    joints.cc
    joints.h
    manipulation.cc
    manipulation.h
    motion.cc
    motion.h
    sim_nao.cc
    sim_nao.h
    sim_options.cc
    sim_options.h
    sim_random.cc
    sim_random.h
    whole_body_motion.cc
    whole_body_motion.h
  PRIVATE_LIBS fmt::fmt
)
