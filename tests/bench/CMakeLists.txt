# The benchmark tooling's own checks (timings are never asserted):
#  - scripts/run-benchmarks --self-test: its summary of canned Google Benchmark JSON and
#    compare-script output, every issue figure, the load warning and "not built".
find_program(SELFASSESS_PYTHON python3 REQUIRED)
add_test(NAME Bench.RunBenchmarksSummarizesCannedOutput
         COMMAND ${SELFASSESS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/run-benchmarks --self-test)
set_tests_properties(Bench.RunBenchmarksSummarizesCannedOutput PROPERTIES
  PASS_REGULAR_EXPRESSION "run-benchmarks self-test: ok")

