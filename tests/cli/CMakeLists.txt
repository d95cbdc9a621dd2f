selfassess_test(cli_test
  SOURCES cli_test.cc
  LIBS nlohmann_json::nlohmann_json
)
target_compile_definitions(cli_test PRIVATE SELFASSESS_CLI_BINARY="$<TARGET_FILE:selfassess>")
add_dependencies(cli_test selfassess)
