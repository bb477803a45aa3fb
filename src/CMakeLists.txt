# One library, its sources in folders by pipeline stage (the same folders as
# include/stsp/): model -> integrate -> equilibria / orbit -> lyapunov ->
# continuation -> scan -> robot, with core, io and signal beside them.
add_library(stsp
  core/stability.cpp
  core/version.cpp
  model/model.cpp
  model/stsp_network.cpp
  model/reference_models.cpp
  model/factory.cpp
  model/presets.cpp
  io/parse.cpp
  io/table.cpp
  integrate/sundials.cpp
  integrate/integrator.cpp
  integrate/cvode_integrator.cpp
  integrate/odeint_integrator.cpp
  integrate/flow_map.cpp
  integrate/tangent_flow_cvode.cpp
  integrate/tangent_flow_odeint.cpp
  equilibria/equilibria.cpp
  equilibria/equilibrium.cpp
  orbit/shooting.cpp
  orbit/periodic_qr.cpp
  orbit/floquet.cpp
  orbit/transient.cpp
  orbit/character.cpp
  orbit/attractor.cpp
  lyapunov/spectrum.cpp
  continuation/arclength.cpp
  continuation/equilibrium_branch.cpp
  continuation/cycle_branch.cpp
  scan/engine.cpp
  scan/phase_scan.cpp
  robot/environment.cpp
  robot/world.cpp
  robot/summary.cpp
  signal/msd.cpp
  signal/period.cpp
  signal/waveform.cpp
  report/vocabulary.cpp
  report/record.cpp
  report/orbit.cpp
  report/tables.cpp
  report/scan.cpp
  report/analyse.cpp
  report/continuation.cpp
  pipeline/analyse.cpp
)
add_library(stsp::stsp ALIAS stsp)
# Boost 1.74's uBLAS (the state type of odeint's Rosenbrock stepper) calls
# std::allocator::construct, which C++20 removed; this one file is C++17.
set_source_files_properties(integrate/odeint_integrator.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
target_compile_features(stsp PUBLIC cxx_std_20)
target_include_directories(stsp PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(stsp PRIVATE STSP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
set_source_files_properties(core/version.cpp PROPERTIES COMPILE_DEFINITIONS
  "STSP_VERSION=\"${PROJECT_VERSION}\";STSP_ODE_VERSION=\"${ODE_VERSION}\"")
target_link_libraries(stsp
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads stsp_sanitize
  PRIVATE
    SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
    SUNDIALS::sunlinsolspgmr_shared
    Ceres::ceres Boost::headers PkgConfig::ODE nlohmann_json::nlohmann_json
    stsp_warnings)
