# cli/: the `selfassess` program. Thin: parses flags and wires the modules together.
selfassess_module(cli INTERNAL
  SOURCES
    commands.h
    estimate_output.cc
    estimate_output.h
    library_commands.cc
    number_flags.cc
    number_flags.h
    paths.cc
    paths.h
    robot_commands.cc
    session.cc
    session.h
    simulate_command.cc
    snapshots.cc
    snapshots.h
    store_observer.cc
    store_observer.h
  PRIVATE_LIBS CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
)

# The program's data: installed under PREFIX/share/selfassess, where the installed
# program finds them from its own location (PREFIX/bin/selfassess, cli/paths.cc); the
# program of a build tree, which has no such copy, reads those of this source tree.
set(SELFASSESS_INSTALL_DATA_DIR share/selfassess)
install(FILES "${PROJECT_SOURCE_DIR}/nao/library/nao.yaml"
        DESTINATION ${SELFASSESS_INSTALL_DATA_DIR}/nao/library)
install(FILES "${PROJECT_SOURCE_DIR}/nao/demo.script"
        DESTINATION ${SELFASSESS_INSTALL_DATA_DIR}/nao)
target_compile_definitions(selfassess_cli PRIVATE
  SELFASSESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SELFASSESS_INSTALL_DATA_DIR="${SELFASSESS_INSTALL_DATA_DIR}")

add_executable(selfassess main.cc)
target_include_directories(selfassess PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
target_link_libraries(selfassess PRIVATE selfassess::cli CLI11::CLI11 fmt::fmt)
install(TARGETS selfassess RUNTIME DESTINATION bin)
