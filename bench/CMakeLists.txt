# Benchmarks (Google Benchmark) and side-by-side baselines. Timings are reported,
# never asserted. scripts/run-benchmarks runs them all with their baselines.
foreach(bench empirical_bayes library_load plan_exact plan_monte_carlo query_latency
              rebuild)
  add_executable(bench_${bench} bench_${bench}.cc)
  target_include_directories(bench_${bench} PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
  target_link_libraries(bench_${bench} PRIVATE selfassess::plans selfassess::data fmt::fmt
                        benchmark::benchmark)
endforeach()

# The paper's (DIARC's) estimator beside ours on simulated missions with known truth
# (issue 14, item 2): prints a Markdown table; not a Google Benchmark program.
add_executable(paper_estimator_study paper_estimator_study.cc diarc_assessment.cc
               diarc_assessment.h nao_library_path.h)
target_include_directories(paper_estimator_study PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
target_link_libraries(paper_estimator_study PRIVATE selfassess::nao CLI11::CLI11 fmt::fmt)

# One dialogue turn through the real Conversation over a chat session on the simulated
# Nao (the goal manager, its self-assessment and the dialogue on top).
add_executable(bench_dialogue_turn bench_dialogue_turn.cc nao_library_path.h)
target_include_directories(bench_dialogue_turn PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
target_link_libraries(bench_dialogue_turn PRIVATE selfassess::dialogue selfassess::nao
                      benchmark::benchmark)
