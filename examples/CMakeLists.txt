# Programs built on the installed toolkit, as a user of it would build them:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-examples && build-examples/cycle_multipliers C1
# The test suite builds them against a fresh installation and compares their
# output with the *.out files beside them.
cmake_minimum_required(VERSION 3.24)
project(stsp_examples LANGUAGES CXX)

find_package(stsp 0.2 REQUIRED)

add_executable(cycle_multipliers cycle_multipliers.cpp)
target_link_libraries(cycle_multipliers PRIVATE stsp::stsp)
