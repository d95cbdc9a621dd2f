# The libFuzzer harnesses (README.md, "Fuzzing"). Each harness NAME is one source,
# NAME_fuzz.cc, defining LLVMFuzzerTestOneInput, built in one of two ways:
#  - the fuzzing build (SELFASSESS_FUZZ=ON, clang, make fuzz): fuzz_NAME, linked with
#    -fsanitize=fuzzer; scripts/run-fuzzers runs it on corpus/NAME;
#  - the ordinary build (make test): fuzz_NAME_replay, linked with replay_main.cc, and
#    the ctest test Fuzz.NAME, which replays every input of corpus/NAME (the seeds) and
#    of crashes/NAME (every finding, kept as a regression). known/NAME holds inputs of
#    findings being fixed elsewhere; they are not replayed.
# A harness links the module targets it exercises, as a test does.

# selfassess_fuzz_harness(NAME LIBS selfassess::model ...)
function(selfassess_fuzz_harness name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(SELFASSESS_FUZZ)
    set(target fuzz_${name})
    add_executable(${target} ${name}_fuzz.cc fuzz_target.h)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(target fuzz_${name}_replay)
    add_executable(${target} ${name}_fuzz.cc fuzz_target.h replay_main.cc)
    add_test(NAME Fuzz.${name}
             COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
                     ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${name})
    set_tests_properties(Fuzz.${name} PROPERTIES TIMEOUT 300)
  endif()
  target_include_directories(${target} PRIVATE ${SELFASSESS_SOURCE_INCLUDE})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS})
  target_compile_definitions(${target} PRIVATE SELFASSESS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             $<$<BOOL:${SELFASSESS_FUZZ}>:SELFASSESS_FUZZ>)
endfunction()

selfassess_fuzz_harness(term LIBS selfassess::model)
selfassess_fuzz_harness(library LIBS selfassess::model)
selfassess_fuzz_harness(chat_script LIBS selfassess::dialogue)
selfassess_fuzz_harness(utterance LIBS selfassess::dialogue)
# The store harness reads the schema of its input with SQLite itself (store_fuzz.cc).
selfassess_fuzz_harness(store LIBS selfassess::data SQLite::SQLite3)
