# Benchmarks (Google Benchmark) and side-by-side baselines. Timings are reported,
# never asserted. scripts/run-benchmarks runs them all with their baselines.
foreach(bench empirical_bayes library_load plan_exact plan_monte_carlo query_latency
              rebuild)
  add_executable(bench_${bench} bench_${bench}.cc)
  target_include_directories(bench_${bench} PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
  target_link_libraries(bench_${bench} PRIVATE selfassess::plans selfassess::data fmt::fmt
                        benchmark::benchmark)
endforeach()
