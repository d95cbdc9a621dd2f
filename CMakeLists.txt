# selfassess: a Bayesian self-assessment engine for autonomous robots.
# One library target per module folder (cmake/module_targets.cmake). The one-way order
# of DESIGN.md section 1 is written once, in cmake/modules.cmake, and enforced by the
# build: each module links, and sees the headers of, only the modules it may use:
#   model <- estimators <- plans <- goalmgr <- nao ; goalmgr <- dialogue ; model <- data
#   data, plans <- reports ; cli -> everything
cmake_minimum_required(VERSION 3.25)
project(selfassess VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(SELFASSESS_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SELFASSESS_SANITIZE "Build with -fsanitize=address,undefined" OFF)
option(SELFASSESS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SELFASSESS_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The libFuzzer harnesses of tests/fuzz instead of the tests and benchmarks (make fuzz,
# in build-fuzz/): needs clang 16 or later (clang 14 cannot compile libstdc++ 12's
# std::expected; clang 16 needs tests/fuzz/concepts_shim.h for it).
option(SELFASSESS_FUZZ "Build the libFuzzer harnesses (clang; make fuzz)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(SELFASSESS_WERROR)
  add_compile_options(-Werror)
endif()
if(SELFASSESS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(SELFASSESS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SELFASSESS_FUZZ needs clang (make fuzz uses clang++-16)")
  endif()
  # Every module instrumented for coverage; any sanitizer report stops the fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined
                      -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  if(CMAKE_CXX_COMPILER_VERSION VERSION_LESS 19)
    add_compile_options(-include "${PROJECT_SOURCE_DIR}/tests/fuzz/concepts_shim.h")
  endif()
endif()

find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(SQLiteCpp REQUIRED)
# libyaml has no CMake package of its own: cmake/FindLibYAML.cmake.
list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
find_package(LibYAML REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# Includes are written from the repository root: #include "model/term.h". Each module
# sees only the folders it may use (cmake/module_targets.cmake).
include(cmake/module_targets.cmake)

add_subdirectory(model)
add_subdirectory(estimators)
add_subdirectory(plans)
add_subdirectory(goalmgr)
add_subdirectory(data)
add_subdirectory(nao)
add_subdirectory(dialogue)
add_subdirectory(notebooks-free-reports)
add_subdirectory(cli)

# The CMake package of `make install`: find_package(selfassess) in another project
# imports the module libraries as selfassess::NAME (the program's own library,
# selfassess::cli, is not installed), with their headers and third-party dependencies.
# CMake refuses to generate when an exported module links one that is not exported.
include(CMakePackageConfigHelpers)
set(SELFASSESS_PACKAGE_DIR lib/cmake/selfassess)
install(EXPORT selfassessTargets NAMESPACE selfassess:: DESTINATION ${SELFASSESS_PACKAGE_DIR})
configure_package_config_file(cmake/selfassessConfig.cmake.in
  "${PROJECT_BINARY_DIR}/selfassessConfig.cmake"
  INSTALL_DESTINATION ${SELFASSESS_PACKAGE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/selfassessConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/selfassessConfig.cmake"
              "${PROJECT_BINARY_DIR}/selfassessConfigVersion.cmake"
              cmake/FindLibYAML.cmake
        DESTINATION ${SELFASSESS_PACKAGE_DIR})

# The fuzzing build holds the harnesses only: no test suite, no benchmark.
if(SELFASSESS_FUZZ)
  add_subdirectory(tests/fuzz)
  return()
endif()
if(SELFASSESS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SELFASSESS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
