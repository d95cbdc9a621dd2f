# GoogleTest suites mirroring the module folders, end-to-end CLI tests and the
# statistical tests of the estimators. Each suite is one executable registered with
# gtest_discover_tests, so ctest runs (and reports) every TEST separately. install/
# installs the build tree and builds a project against it (CMake scripts).
include(GoogleTest)

# selfassess_test(NAME SOURCES a.cc b.cc LIBS selfassess::model ...)
function(selfassess_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_include_directories(${name} PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} fmt::fmt GTest::gmock GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    SELFASSESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SELFASSESS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

# SELFASSESS_TEST_SUITES narrows the folders built (e.g. "model;plans") while
# working on one module; empty (the default) builds every folder, so that a build
# directory configured before a folder was added still builds it.
set(SELFASSESS_ALL_TEST_SUITES
    model estimators plans goalmgr data nao dialogue reports cli statistical layering install
    stress fuzz bench)
set(SELFASSESS_TEST_SUITES "" CACHE STRING "Test folders to build (empty: all)")
set(suites ${SELFASSESS_TEST_SUITES})
if(NOT suites)
  set(suites ${SELFASSESS_ALL_TEST_SUITES})
endif()
foreach(suite ${suites})
  add_subdirectory(${suite})
endforeach()
