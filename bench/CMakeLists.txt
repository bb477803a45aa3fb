# Google Benchmark targets. Each has a companion script in bench/ that runs
# the same work in SciPy (Debian's python3-scipy) and prints the ratio.
function(stsp_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stsp benchmark::benchmark fmt::fmt stsp_warnings)
endfunction()

stsp_benchmark(bench_integrate bench_integrate.cpp)
stsp_benchmark(bench_robot bench_robot.cpp)
stsp_benchmark(bench_lyapunov bench_lyapunov.cpp)
stsp_benchmark(bench_orbit bench_orbit.cpp)
stsp_benchmark(bench_continuation bench_continuation.cpp)
stsp_benchmark(bench_network bench_network.cpp)

# The plumbing of bench/run_all.sh on its quick jobs (about a minute of
# SciPy and benchmarks): labelled long, outside the default suite.
if(EXISTS /usr/bin/python3)
  add_test(NAME bench_run_all_quick
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_run_all.py ${CMAKE_BINARY_DIR})
  set_tests_properties(bench_run_all_quick PROPERTIES LABELS "bench;long" TIMEOUT 900)
endif()
