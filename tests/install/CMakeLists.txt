# The install: `cmake --install` of this build tree into a prefix inside it, then a
# project of its own built against that prefix (find_package(selfassess),
# selfassess::plans) and the installed program run without $SELFASSESS_LIBRARY. CMake
# scripts (cmake -P), not GoogleTest: each step is a process, as a user would run it.
set(SELFASSESS_INSTALL_TEST_PREFIX "${PROJECT_BINARY_DIR}/install-test/prefix")

# A sanitized build's libraries need the sanitizer runtime in whatever links them.
set(consumer_flags "")
if(SELFASSESS_SANITIZE)
  set(consumer_flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
endif()

add_test(NAME Install.IntoPrefix
  COMMAND "${CMAKE_COMMAND}" "-DBUILD_DIR=${PROJECT_BINARY_DIR}"
          "-DPREFIX=${SELFASSESS_INSTALL_TEST_PREFIX}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/install_prefix.cmake")
set_tests_properties(Install.IntoPrefix PROPERTIES
  FIXTURES_SETUP selfassess_installed TIMEOUT 300)

add_test(NAME Install.ConsumerProjectBuildsAndRuns
  COMMAND "${CMAKE_COMMAND}" "-DPREFIX=${SELFASSESS_INSTALL_TEST_PREFIX}"
          "-DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer"
          "-DCONSUMER_BUILD_DIR=${PROJECT_BINARY_DIR}/install-test/consumer"
          "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DGENERATOR=${CMAKE_GENERATOR}"
          "-DBUILD_TYPE=${CMAKE_BUILD_TYPE}" "-DCXX_FLAGS=${consumer_flags}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake")
# Configuring finds Ceres, Boost and the rest, and compiling includes the plan
# assessor's headers: a minute or more on a loaded machine.
set_tests_properties(Install.ConsumerProjectBuildsAndRuns PROPERTIES
  FIXTURES_REQUIRED selfassess_installed TIMEOUT 900)

add_test(NAME Install.ProgramFindsInstalledLibrary
  COMMAND "${CMAKE_COMMAND}" "-DPREFIX=${SELFASSESS_INSTALL_TEST_PREFIX}"
          -P "${CMAKE_CURRENT_SOURCE_DIR}/program_test.cmake")
set_tests_properties(Install.ProgramFindsInstalledLibrary PROPERTIES
  FIXTURES_REQUIRED selfassess_installed TIMEOUT 300)
