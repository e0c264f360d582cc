# libFuzzer targets, one per input the tools read. Two roles:
#  - in the fuzz build (VIGO_FUZZ=ON, clang, its own build directory): the fuzz_* programs,
#    under AddressSanitizer + UndefinedBehaviorSanitizer;
#  - in the main build: ctest entries (label fuzz) that make that build (fixture fuzz_build)
#    and run each target a bounded number of times over its corpus.
set(VIGO_FUZZ_TARGETS suite environment method sweep store problems)

if(VIGO_FUZZ)
  # Each target links the lowest library holding its reader.
  set(VIGO_FUZZ_LIB_suite vigo_sim)
  set(VIGO_FUZZ_LIB_environment vigo_sim)
  set(VIGO_FUZZ_LIB_store vigo_results)
  foreach(t ${VIGO_FUZZ_TARGETS})
    if(NOT VIGO_FUZZ_LIB_${t})
      set(VIGO_FUZZ_LIB_${t} vigo_runner)
    endif()
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_link_libraries(fuzz_${t} PRIVATE ${VIGO_FUZZ_LIB_${t}} vigo_warnings)
    target_compile_definitions(fuzz_${t} PRIVATE VIGO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endforeach()
  return()
endif()

# Where the fuzz build lives (the fixture configures and builds it there).
set(VIGO_FUZZ_BUILD_DIR ${PROJECT_SOURCE_DIR}/build-fuzz CACHE PATH "Build directory of the libFuzzer targets")
# Per target: at most this many executions, capped at this many seconds (all six: about a minute).
set(VIGO_FUZZ_RUNS 3000 CACHE STRING "libFuzzer -runs per target in ctest")
set(VIGO_FUZZ_SECONDS 10 CACHE STRING "libFuzzer -max_total_time per target in ctest")

add_test(NAME fuzz_build
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/build_fuzz.sh ${PROJECT_SOURCE_DIR} ${VIGO_FUZZ_BUILD_DIR})
set_tests_properties(fuzz_build PROPERTIES LABELS fuzz FIXTURES_SETUP fuzz_build TIMEOUT 3600)
foreach(t ${VIGO_FUZZ_TARGETS})
  add_test(NAME fuzz_${t}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh ${VIGO_FUZZ_BUILD_DIR}/tests/fuzz/fuzz_${t}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} ${CMAKE_CURRENT_BINARY_DIR}/${t}
                   ${VIGO_FUZZ_RUNS} ${VIGO_FUZZ_SECONDS})
  set_tests_properties(fuzz_${t} PROPERTIES LABELS fuzz FIXTURES_REQUIRED fuzz_build TIMEOUT 300)
endforeach()
