# The benchmark tooling's own checks (timings are never asserted):
#  - scripts/run-benchmarks --self-test: its summary of canned Google Benchmark JSON and
#    compare-script output, every issue figure, the load warning and "not built";
#  - bench/paper_estimator_study: the facts of the DIARC re-implementation, and a tiny
#    run of the study that must print its Markdown table.
find_program(SELFASSESS_PYTHON python3 REQUIRED)
add_test(NAME Bench.RunBenchmarksSummarizesCannedOutput
         COMMAND ${SELFASSESS_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/run-benchmarks --self-test)
set_tests_properties(Bench.RunBenchmarksSummarizesCannedOutput PROPERTIES
  PASS_REGULAR_EXPRESSION "run-benchmarks self-test: ok")

if(SELFASSESS_BUILD_BENCH)
  add_test(NAME Bench.DiarcReimplementationKeepsThePapersRules
           COMMAND paper_estimator_study --self-test)
  set_tests_properties(Bench.DiarcReimplementationKeepsThePapersRules PROPERTIES
    PASS_REGULAR_EXPRESSION "paper_estimator_study self-test: ok")
  # Both the exit status and the table's row count (a pass regular expression alone
  # would ignore a crash after the table was printed).
  add_test(NAME Bench.PaperEstimatorStudyPrintsItsTable
           COMMAND sh -c "out=$($0 --seeds 2 --lengths 7 --missions 3,10 --no-dance) || exit 1; printf '%s\\n' \"$out\"; printf '%s\\n' \"$out\" | grep -Eq '[|] 7 steps [|] 10 [|] 0[.][0-9]+ [|]'"
                   $<TARGET_FILE:paper_estimator_study>)
  set_tests_properties(Bench.PaperEstimatorStudyPrintsItsTable PROPERTIES TIMEOUT 300)
endif()
