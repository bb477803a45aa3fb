include(GoogleTest)

# One executable per library folder (tests/<folder> mirrors src/<folder>)
# keeps rebuilds small; every test is discovered by
# CTest. Tests that take long carry the label "long" and are not in the
# default run (ctest -LE long).
function(stsp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stsp GTest::gtest_main stsp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    STSP_CLI_PATH="$<TARGET_FILE:stsp_tool>"
    STSP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

stsp_test(test_models model/test_models.cpp)
stsp_test(test_integrators integrate/test_integrators.cpp)
stsp_test(test_core core/test_core.cpp)
stsp_test(test_io io/test_io.cpp io/test_output.cpp)
add_dependencies(test_io stsp_tool)
stsp_test(test_continuation continuation/test_continuation.cpp)
stsp_test(test_scan scan/test_scan.cpp)
add_dependencies(test_scan stsp_tool)
stsp_test(test_lyapunov lyapunov/test_lyapunov.cpp)
stsp_test(test_cli tools/test_cli.cpp)
stsp_test(test_robot robot/test_robot.cpp)
stsp_test(test_signal signal/test_signal.cpp)
add_dependencies(test_cli stsp_tool)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_lyapunov stsp_tool)

# The notebooks are executed headless as a test that every figure can still be
# drawn from the tools' output. Debian's python3 carries numpy and matplotlib
# (scripts/install-deps.sh); a pyenv python3 earlier on PATH may not.
find_program(STSP_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(STSP_SYSTEM_PYTHON)
  add_test(NAME notebooks
           COMMAND ${STSP_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/scripts/run_notebooks.py ${PROJECT_BINARY_DIR})
  set_tests_properties(notebooks PROPERTIES LABELS notebooks TIMEOUT 600
                       ENVIRONMENT "STSP_BIN=$<TARGET_FILE:stsp_tool>;STSP_FIGURES=${PROJECT_BINARY_DIR}/figures")
endif()
stsp_test(test_orbit orbit/test_orbit.cpp)
add_dependencies(test_orbit stsp_tool)
