add_library(stsp
  model.cpp
  stsp_network.cpp
  reference_models.cpp
  model_factory.cpp
  parse.cpp
  presets.cpp
  sundials.cpp
  integrator.cpp
  cvode_integrator.cpp
  odeint_integrator.cpp
  table.cpp
  equilibria.cpp
  arclength.cpp
  continuation.cpp
  robot/environment.cpp
  robot/world.cpp
  robot/summary.cpp
  orbit_flow.cpp
  orbit_shooting.cpp
  orbit_floquet.cpp
  orbit_transient.cpp
  orbit_character.cpp
  orbit_attractor.cpp
  scan.cpp
  lyapunov.cpp
  lyapunov_cvode.cpp
  lyapunov_odeint.cpp
)
# Continuation, cycle continuation and phase-diagram scans (issue 5).
target_sources(stsp PRIVATE cycle_continuation.cpp phase_scan.cpp)
add_library(stsp::stsp ALIAS stsp)
# Boost 1.74's uBLAS (the state type of odeint's Rosenbrock stepper) calls
# std::allocator::construct, which C++20 removed; this one file is C++17.
set_source_files_properties(odeint_integrator.cpp PROPERTIES COMPILE_OPTIONS "-std=gnu++17")
target_compile_features(stsp PUBLIC cxx_std_20)
target_include_directories(stsp PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(stsp PRIVATE STSP_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
target_link_libraries(stsp
  PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads stsp_sanitize
  PRIVATE
    SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
    SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
    Ceres::ceres Boost::headers PkgConfig::ODE nlohmann_json::nlohmann_json
    stsp_warnings)
