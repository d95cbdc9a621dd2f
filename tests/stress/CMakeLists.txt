# The crash stress test (crash_stress.py): writers killed with SIGKILL at random
# moments, then integrity, acknowledged records and closed missions checked. ctest runs
# a short version (30 trials, a few seconds); `make stress` the long one (STRESS_TRIALS,
# default 1000).
find_program(SELFASSESS_PYTHON3 python3)
if(SELFASSESS_PYTHON3)
  add_test(NAME Stress.CrashShort
           COMMAND ${SELFASSESS_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/crash_stress.py
                   --binary $<TARGET_FILE:selfassess> --trials 30 --quiet)
  set_tests_properties(Stress.CrashShort PROPERTIES TIMEOUT 300)
else()
  message(STATUS "python3 not found: the crash stress test is not registered")
endif()
