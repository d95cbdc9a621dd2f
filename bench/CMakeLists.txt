# Benchmarks (Google Benchmark) and side-by-side baselines. Timings are reported,
# never asserted. scripts/run-benchmarks runs them all with their baselines.
foreach(bench query_latency empirical_bayes rebuild plan_exact plan_monte_carlo)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench_${bench}.cc)
    add_executable(bench_${bench} bench_${bench}.cc)
    target_link_libraries(bench_${bench} PRIVATE selfassess::estimators selfassess::data
                          benchmark::benchmark)
  endif()
endforeach()
