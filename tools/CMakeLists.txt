# Thin front ends: option parsing and output only; the science is in libstsp.
add_library(stsp_cli STATIC cli_common.cpp cli_model.cpp cmd_simulate.cpp cmd_analyse.cpp
  cmd_equilibria.cpp cmd_continue.cpp continue_options.cpp continue_cycle.cpp cmd_curve.cpp curve_options.cpp curve_cycle.cpp
  cmd_robot.cpp cmd_robot_starts.cpp cmd_robot_noise.cpp
  cmd_robot_compare.cpp robot_options.cpp robot_config.cpp robot_checks.cpp cmd_scan.cpp
  cmd_lyapunov.cpp lyapunov_options.cpp
  cmd_orbit.cpp orbit_options.cpp cmd_columns.cpp cli_scan.cpp cmd_robot_scan.cpp robot_scan_options.cpp)
target_include_directories(stsp_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(stsp_cli PUBLIC stsp CLI11::CLI11 fmt::fmt PRIVATE stsp_warnings)

add_executable(stsp_tool stsp_main.cpp)
set_target_properties(stsp_tool PROPERTIES OUTPUT_NAME stsp)
# glog (a dependency of Ceres) only to silence Ceres' own log lines.
target_link_libraries(stsp_tool PRIVATE stsp_cli glog::glog stsp_warnings)

# Relative, so a moved installation still finds its library.
file(RELATIVE_PATH _stsp_bin_to_lib "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(stsp_tool PROPERTIES INSTALL_RPATH "$ORIGIN/${_stsp_bin_to_lib}")
install(TARGETS stsp_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
