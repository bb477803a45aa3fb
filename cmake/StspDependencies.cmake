# Every dependency is a Debian 12 package; a missing one stops configure with a
# single line that names the package, because that is the only fix a user needs.
include(FindPkgConfig)

macro(stsp_require name debian_package)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR "missing ${name}: apt-get install ${debian_package}")
  endif()
endmacro()

stsp_require(SUNDIALS libsundials-dev COMPONENTS cvodes nvecserial sunmatrixdense sunlinsoldense
  sunlinsolspgmr)
stsp_require(Eigen3 libeigen3-dev NO_MODULE)
stsp_require(Ceres libceres-dev)
stsp_require(glog libgoogle-glog-dev)  # Ceres' logger, silenced by the CLI
stsp_require(Boost libboost-dev)
stsp_require(CLI11 libcli11-dev)
stsp_require(fmt libfmt-dev)
stsp_require(nlohmann_json nlohmann-json3-dev)
stsp_require(Threads libc6-dev)

if(NOT PKG_CONFIG_FOUND)
  message(FATAL_ERROR "missing pkg-config: apt-get install pkg-config")
endif()
pkg_check_modules(ODE QUIET IMPORTED_TARGET ode)
if(NOT ODE_FOUND)
  message(FATAL_ERROR "missing ODE (Open Dynamics Engine): apt-get install libode-dev")
endif()

if(STSP_BUILD_TESTS)
  stsp_require(GTest libgtest-dev)
endif()
if(STSP_BUILD_BENCHMARKS)
  stsp_require(benchmark libbenchmark-dev)
endif()
