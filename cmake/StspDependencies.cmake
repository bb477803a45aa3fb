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

if(STSP_PYTHON)
  # Debian's interpreter: its NumPy is the one the module is tested with (a
  # pyenv python3 earlier on PATH may lack it).
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python of the module and its tests")
  endif()
  stsp_require(Python3 python3-dev COMPONENTS Interpreter Development.Module)
  stsp_require(pybind11 "pybind11-dev python3-pybind11" CONFIG)
endif()

# A Python module that the tests import; a missing one stops configure.
macro(stsp_require_python_module module debian_package)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import ${module}"
                  RESULT_VARIABLE _stsp_rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT _stsp_rc EQUAL 0)
    message(FATAL_ERROR "missing Python module ${module} for ${Python3_EXECUTABLE}: apt-get install ${debian_package}")
  endif()
endmacro()

if(STSP_BUILD_TESTS)
  stsp_require(GTest libgtest-dev)
  if(STSP_PYTHON)
    stsp_require_python_module(numpy python3-numpy)
    stsp_require_python_module(pytest python3-pytest)
    stsp_require_python_module(matplotlib python3-matplotlib)
    stsp_require_python_module(nbclient python3-nbclient)
    stsp_require_python_module(ipykernel python3-ipykernel)
  endif()
endif()
if(STSP_BUILD_BENCHMARKS)
  stsp_require(benchmark libbenchmark-dev)
endif()
