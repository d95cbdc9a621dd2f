# The installed program on its own: with no $SELFASSESS_LIBRARY it must read the Nao
# library installed beside it (PREFIX/share/selfassess/nao/library/nao.yaml), not the
# source tree's, and answer from it (the dance's prior mean 0.9).
#   cmake -DPREFIX=... -P program_test.cmake
include("${CMAKE_CURRENT_LIST_DIR}/install_test_common.cmake")
install_test_require(PREFIX)

set(program "${PREFIX}/bin/selfassess")
set(database "${PREFIX}/x.db")
file(REMOVE "${database}")

install_test_run(STEP "listing the actions of the installed program's default library"
                 OUTPUT_VARIABLE actions
                 COMMAND "${CMAKE_COMMAND}" -E env --unset=SELFASSESS_LIBRARY
                         "${program}" actions --db "${database}")
# The program names its library by its own real path (/proc/self/exe).
file(REAL_PATH "${PREFIX}" real_prefix)
set(installed_library "${real_prefix}/share/selfassess/nao/library/nao.yaml")
string(FIND "${actions}" "(${installed_library})" position)
if(position EQUAL -1)
  message(FATAL_ERROR "install test: the installed program's default library is not "
                      "${installed_library}; it printed:\n${actions}")
endif()

install_test_run(STEP "querying the dance with the installed program" OUTPUT_VARIABLE query
                 COMMAND "${CMAKE_COMMAND}" -E env --unset=SELFASSESS_LIBRARY
                         "${program}" query dance --db "${database}")
if(NOT query MATCHES "P\\(success\\) +mean 0\\.9,")
  message(FATAL_ERROR "install test: 'selfassess query dance' did not print "
                      "'mean 0.9' (the dance's prior in the installed library); it printed:\n"
                      "${query}")
endif()
