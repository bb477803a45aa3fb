# One library, its sources in folders by pipeline stage (the same folders as
# include/stsp/): model -> integrate -> equilibria / orbit -> lyapunov ->
# continuation -> scan -> robot, with core, io and signal beside them.
# Shared: consumers of the installed package (and the Python module) then
# link one copy and need only its public dependency, Eigen; SUNDIALS, Ceres,
# ODE and Boost stay private to libstsp.so.
add_library(stsp SHARED
  core/data.cpp
  core/stability.cpp
  core/random.cpp
  core/version.cpp
  core/limits.cpp
  model/model.cpp
  model/stsp_network.cpp
  model/reference_models.cpp
  model/factory.cpp
  model/presets.cpp
  io/parse.cpp
  io/csv.cpp
  io/table.cpp
  io/output_file.cpp
  io/progress.cpp
  integrate/sundials.cpp
  integrate/integrator.cpp
  integrate/cvode_integrator.cpp
  integrate/odeint_integrator.cpp
  integrate/variational_flow.cpp
  integrate/variational_cvodes.cpp
  integrate/variational_odeint.cpp
  equilibria/newton.cpp
  equilibria/spectrum.cpp
  equilibria/symmetry.cpp
  equilibria/equilibrium.cpp
  equilibria/search.cpp
  orbit/shooting.cpp
  orbit/krylov_shooting.cpp
  orbit/periodic_qr.cpp
  orbit/floquet.cpp
  orbit/transient.cpp
  orbit/character.cpp
  orbit/attractor.cpp
  lyapunov/spectrum.cpp
  continuation/arclength.cpp
  continuation/equilibrium_branch.cpp
  continuation/collocation.cpp
  continuation/cycle_engine.cpp
  continuation/cycle_branch.cpp
  continuation/curve.cpp
  continuation/curve_system.cpp
  continuation/cycle_curve.cpp
  continuation/second_variation.cpp
  continuation/curve_normal_form.cpp
  scan/engine.cpp
  scan/phase_scan.cpp
  robot/environment.cpp
  robot/world.cpp
  robot/state.cpp
  robot/summary.cpp
  robot/mode.cpp
  robot/lyapunov.cpp
  robot/measure.cpp
  robot/starts.cpp
  robot/continuation.cpp
  robot/noise_ramp.cpp
  signal/msd.cpp
  signal/period.cpp
  signal/waveform.cpp
  signal/returns.cpp
  report/vocabulary.cpp
  report/record.cpp
  report/orbit.cpp
  report/tables.cpp
  report/scan.cpp
  report/analyse.cpp
  report/continuation.cpp
  report/curve.cpp
  report/robot.cpp
  pipeline/analyse.cpp
  pipeline/compare.cpp
  pipeline/floquet_check.cpp
)
add_library(stsp::stsp ALIAS stsp)
# Boost 1.74's uBLAS (the state type of odeint's Rosenbrock stepper) calls
# std::allocator::construct, which C++20 removed; this one file is C++17.
set_source_files_properties(integrate/odeint_integrator.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
# Random draws must not depend on whether the compiler fuses a * b + c into
# one instruction (it does on some targets and not on others).
set_source_files_properties(core/random.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
target_compile_features(stsp PUBLIC cxx_std_20)
set_target_properties(stsp PROPERTIES
  VERSION ${PROJECT_VERSION}
  # 0.x: every minor version may change the ABI.
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# Without it GCC treats every exported function as interposable and stops
# inlining calls between the library's own functions.
target_compile_options(stsp PRIVATE $<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
target_include_directories(stsp PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The data directory (core/data.cpp): the source tree's data/ for the library
# in its build folder, else share/stsp found relative to the library file.
file(RELATIVE_PATH STSP_LIBRARY_TO_DATA "${CMAKE_INSTALL_FULL_LIBDIR}"
     "${CMAKE_INSTALL_FULL_DATADIR}/stsp")
set_source_files_properties(core/data.cpp PROPERTIES COMPILE_DEFINITIONS
  "STSP_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\";STSP_BUILD_LIBRARY_DIR=\"$<TARGET_FILE_DIR:stsp>\";STSP_LIBRARY_TO_DATA=\"${STSP_LIBRARY_TO_DATA}\"")
set_source_files_properties(core/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "STSP_VERSION=\"${PROJECT_VERSION}\";STSP_ODE_VERSION=\"${ODE_VERSION}\"")
target_link_libraries(stsp
  PUBLIC Eigen3::Eigen $<BUILD_INTERFACE:stsp_sanitize>
  PRIVATE
    SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
    SUNDIALS::sunlinsolspgmr_shared
    Ceres::ceres Boost::headers PkgConfig::ODE nlohmann_json::nlohmann_json
    fmt::fmt Threads::Threads ${CMAKE_DL_LIBS}
    stsp_warnings)

install(TARGETS stsp EXPORT stspTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/stsp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
