# cli/: the `selfassess` program. Thin: parses flags and wires the modules together.
selfassess_module(cli INTERNAL
  SOURCES
    commands.h
    estimate_output.cc
    estimate_output.h
    library_commands.cc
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
target_compile_definitions(selfassess_cli PRIVATE SELFASSESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(selfassess main.cc)
target_include_directories(selfassess PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
target_link_libraries(selfassess PRIVATE selfassess::cli CLI11::CLI11 fmt::fmt)
