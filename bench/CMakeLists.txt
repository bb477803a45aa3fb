# Google Benchmark targets. Each has a companion script in bench/ that runs
# the same work in SciPy (Debian's python3-scipy) and prints the ratio.
function(stsp_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stsp benchmark::benchmark stsp_warnings)
endfunction()

stsp_benchmark(bench_integrate bench_integrate.cpp)
stsp_benchmark(bench_robot bench_robot.cpp)
stsp_benchmark(bench_lyapunov bench_lyapunov.cpp)
stsp_benchmark(bench_orbit bench_orbit.cpp)
stsp_benchmark(bench_network bench_network.cpp)
