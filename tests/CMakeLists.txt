include(GoogleTest)

# One executable per library folder (tests/<folder> mirrors src/<folder>)
# keeps rebuilds small; every test is discovered by
# CTest. Tests that take long carry the label "long" and are not in the
# default run (ctest -LE long).
function(stsp_test name)
  cmake_parse_arguments(T "" "LABEL" "" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE stsp GTest::gtest_main fmt::fmt stsp_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${name} PRIVATE
    STSP_CLI_PATH="$<TARGET_FILE:stsp_tool>"
    STSP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(T_LABEL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1800 LABELS ${T_LABEL})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endif()
endfunction()

stsp_test(test_models model/test_models.cpp)
stsp_test(test_integrators integrate/test_integrators.cpp integrate/test_variational_flow.cpp)
# The sparse RKF78 test reaches into the private integrator headers.
target_include_directories(test_integrators PRIVATE ${PROJECT_SOURCE_DIR}/src/integrate)
stsp_test(test_core core/test_core.cpp)
stsp_test(test_io io/test_io.cpp io/test_output.cpp)
add_dependencies(test_io stsp_tool)
stsp_test(test_continuation continuation/test_continuation.cpp continuation/test_cycles.cpp
          continuation/test_curves.cpp
          continuation/test_cycle_curves.cpp)
# The collocation tests reach into the private solver.
target_include_directories(test_continuation PRIVATE ${PROJECT_SOURCE_DIR}/src/continuation)
stsp_test(test_continuation_long continuation/test_cycles_long.cpp
          continuation/test_cycle_curves_long.cpp LABEL long)
stsp_test(test_scan scan/test_scan.cpp)
add_dependencies(test_scan stsp_tool)
stsp_test(test_lyapunov lyapunov/test_lyapunov.cpp)
stsp_test(test_lyapunov_long lyapunov/test_lyapunov_long.cpp LABEL long)
stsp_test(test_cli tools/test_cli.cpp tools/test_robot_scan.cpp)
stsp_test(test_bad_inputs tools/test_bad_inputs.cpp)
stsp_test(test_golden tools/test_golden.cpp)
stsp_test(test_signals tools/test_signals.cpp)
add_dependencies(test_signals stsp_tool)
add_dependencies(test_golden stsp_tool)
add_dependencies(test_bad_inputs stsp_tool)
stsp_test(test_robot robot/test_robot.cpp robot/test_mode.cpp robot/test_lyapunov_robot.cpp
          robot/test_starts.cpp robot/test_continuation.cpp robot/test_measure.cpp)
stsp_test(test_robot_long robot/test_robot_long.cpp LABEL long)
stsp_test(test_signal signal/test_signal.cpp)
stsp_test(test_report report/test_report.cpp)
add_dependencies(test_cli stsp_tool)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_lyapunov stsp_tool)

# The notebooks run on Jupyter's executor (nbclient) as a test that every
# figure can still be drawn from the Python module; small grids and short
# runs (STSP_NOTEBOOK_QUICK=1).
if(STSP_PYTHON)
  add_test(NAME notebooks
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/notebooks/test_notebooks.py)
  set_tests_properties(notebooks PROPERTIES LABELS notebooks TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;STSP_NOTEBOOK_QUICK=1;STSP_FIGURES=${PROJECT_BINARY_DIR}/figures;MPLBACKEND=Agg;PYDEVD_DISABLE_FILE_VALIDATION=1")
endif()
stsp_test(test_orbit orbit/test_orbit.cpp)
stsp_test(test_orbit_krylov orbit/test_krylov_shooting.cpp)
add_dependencies(test_orbit stsp_tool)

if(NOT STSP_SANITIZE)
  # Installs into a prefix under the build tree, builds examples/ against it,
  # moves it and uses it again (tests/install/check_install.cmake).
  add_test(NAME install_example
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                   -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-check -DCXX=${CMAKE_CXX_COMPILER}
                   -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER} -DLIBDIR=${CMAKE_INSTALL_LIBDIR}
                   -DPYTHON=$<$<BOOL:${STSP_PYTHON}>:${Python3_EXECUTABLE}>
                   -DPYTHON_DIR=${STSP_PYTHON_INSTALL_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/check_install.cmake)
  set_tests_properties(install_example PROPERTIES LABELS install TIMEOUT 600)
endif()

if(STSP_FUZZ)
  add_subdirectory(fuzz)
endif()
