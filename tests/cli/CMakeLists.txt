selfassess_test(cli_test
  SOURCES cli_test.cc
  LIBS nlohmann_json::nlohmann_json
)
target_compile_definitions(cli_test PRIVATE SELFASSESS_CLI_BINARY="$<TARGET_FILE:selfassess>")
add_dependencies(cli_test selfassess)

# The store observer's group commit, over a real SQLite file (the cli module's library).
selfassess_test(store_observer_test
  SOURCES store_observer_test.cc
  LIBS selfassess::cli SQLite::SQLite3
)
