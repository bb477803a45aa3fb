include(GoogleTest)

# One executable per area keeps rebuilds small; every test is discovered by
# CTest. Tests that take long carry the label "long" and are not in the
# default run (ctest -LE long).
function(stsp_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE stsp GTest::gtest_main stsp_warnings)
  target_compile_definitions(${name} PRIVATE
    STSP_CLI_PATH="$<TARGET_FILE:stsp_tool>"
    STSP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

stsp_test(test_models test_models.cpp)
stsp_test(test_integrators test_integrators.cpp)
stsp_test(test_io test_io.cpp)
stsp_test(test_cli test_cli.cpp)
add_dependencies(test_cli stsp_tool)
