# The setup of the install tests: installs the build tree BUILD_DIR into a fresh
# PREFIX, as `make install PREFIX=...` does, and checks that the program, the CMake
# package and the data files are there.
#   cmake -DBUILD_DIR=... -DPREFIX=... -P install_prefix.cmake
include("${CMAKE_CURRENT_LIST_DIR}/install_test_common.cmake")
install_test_require(BUILD_DIR PREFIX)

file(REMOVE_RECURSE "${PREFIX}")
install_test_run(STEP "installing ${BUILD_DIR} into ${PREFIX}"
                 COMMAND "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${PREFIX}")

foreach(file bin/selfassess
             lib/cmake/selfassess/selfassessConfig.cmake
             lib/cmake/selfassess/selfassessConfigVersion.cmake
             lib/cmake/selfassess/selfassessTargets.cmake
             include/selfassess/plans/plan_assessor.h
             share/selfassess/nao/library/nao.yaml
             share/selfassess/nao/demo.script)
  if(NOT EXISTS "${PREFIX}/${file}")
    message(FATAL_ERROR "install test: the install did not install ${file} into ${PREFIX}")
  endif()
endforeach()
if(EXISTS "${PREFIX}/lib/libselfassess_cli.a")
  message(FATAL_ERROR "install test: the program's own library selfassess_cli was installed")
endif()
