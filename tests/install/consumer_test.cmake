# A project of its own against the installed tree: configures tests/install/consumer
# with CMAKE_PREFIX_PATH=PREFIX and the compiler of the build, builds it and runs it.
# It sees selfassess only through find_package(selfassess): a header, a library, a
# target or a dependency missing from the install makes one of the steps fail.
#   cmake -DPREFIX=... -DCONSUMER_SOURCE_DIR=... -DCONSUMER_BUILD_DIR=...
#         -DCXX_COMPILER=... -DGENERATOR=... [-DBUILD_TYPE=...] [-DCXX_FLAGS=...]
#         -P consumer_test.cmake
include("${CMAKE_CURRENT_LIST_DIR}/install_test_common.cmake")
install_test_require(PREFIX CONSUMER_SOURCE_DIR CONSUMER_BUILD_DIR CXX_COMPILER GENERATOR)

file(REMOVE_RECURSE "${CONSUMER_BUILD_DIR}")
install_test_run(STEP "configuring the consumer project against ${PREFIX}"
                 COMMAND "${CMAKE_COMMAND}" -S "${CONSUMER_SOURCE_DIR}" -B "${CONSUMER_BUILD_DIR}"
                         -G "${GENERATOR}" "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}"
                         "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}" "-DCMAKE_PREFIX_PATH=${PREFIX}"
                         "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}" "-DCMAKE_EXE_LINKER_FLAGS=${CXX_FLAGS}")

# The package must be the one just installed, not one installed elsewhere (a
# `make install` into /usr/local).
file(STRINGS "${CONSUMER_BUILD_DIR}/CMakeCache.txt" found REGEX "^selfassess_DIR:")
string(REGEX REPLACE "^selfassess_DIR:[A-Z]+=" "" found "${found}")
file(REAL_PATH "${PREFIX}/lib/cmake/selfassess" expected)
if(NOT EXISTS "${found}")
  message(FATAL_ERROR "install test: the consumer found no selfassess package ('${found}')")
endif()
file(REAL_PATH "${found}" found)
if(NOT found STREQUAL expected)
  message(FATAL_ERROR "install test: the consumer found the package in ${found}, "
                      "not in ${expected}")
endif()

install_test_run(STEP "building the consumer project against ${PREFIX}"
                 COMMAND "${CMAKE_COMMAND}" --build "${CONSUMER_BUILD_DIR}")

install_test_run(STEP "running the consumer program" OUTPUT_VARIABLE output
                 COMMAND "${CONSUMER_BUILD_DIR}/app")
if(NOT output STREQUAL "mean 0.8\n")
  message(FATAL_ERROR "install test: the consumer printed '${output}', "
                      "expected 'mean 0.8' (the prior mean of its library)")
endif()
