# cli/: the `selfassess` program. Thin: parses flags and wires the modules together.
add_library(selfassess_cli_lib STATIC
  commands.h
  estimate_output.cc
  estimate_output.h
  library_commands.cc
  paths.cc
  paths.h
  robot_commands.cc
  session.cc
  simulate_command.cc
  session.h
  snapshots.cc
  snapshots.h
  store_observer.cc
  store_observer.h
)
target_compile_definitions(selfassess_cli_lib PRIVATE SELFASSESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(selfassess_cli_lib
  PUBLIC
    selfassess::data selfassess::dialogue selfassess::estimators selfassess::goalmgr
    selfassess::model selfassess::nao selfassess::reports
  PRIVATE CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json
)
add_executable(selfassess main.cc)
target_link_libraries(selfassess PRIVATE selfassess_cli_lib CLI11::CLI11 fmt::fmt)
