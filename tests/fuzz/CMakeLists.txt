# libFuzzer targets of the readers, each run for a bounded time as a CTest
# test with the label "fuzz": new inputs go to a scratch corpus in the build
# tree, the seeds (tests/fuzz/corpus/<target>/) are read only. A crash, a
# leak, a sanitizer finding or an exception other than stsp::Error fails the
# test and leaves the input as crash-* in the build directory.
set(STSP_FUZZ_SECONDS 20 CACHE STRING "seconds of each fuzz test")
foreach(target presets maze scan_file robot_state)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE stsp stsp_warnings)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/corpus/${target})
  file(MAKE_DIRECTORY ${scratch})
  add_test(NAME fuzz_${target}
           COMMAND fuzz_${target} -max_total_time=${STSP_FUZZ_SECONDS} -max_len=16384
                   -rss_limit_mb=2048 -print_final_stats=1
                   ${scratch} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set_tests_properties(fuzz_${target} PROPERTIES LABELS fuzz
                       TIMEOUT 300 WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
