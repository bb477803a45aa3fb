cmake_minimum_required(VERSION 3.24)
project(stsp VERSION 0.2.0 LANGUAGES C CXX
        DESCRIPTION "Dynamics of small STSP neural controllers, isolated and embodied")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STSP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STSP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(STSP_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(STSP_BUILD_PYTHON "Build the Python module (pybind11)" ON)
option(STSP_FUZZ "Build the libFuzzer targets of the readers (clang only; tests/fuzz)" OFF)

# A sanitized libstsp.so can be loaded only by a sanitized executable:
# python3 is not one, nor is the example built against the installation.
if(STSP_SANITIZE OR STSP_FUZZ)
  set(STSP_PYTHON OFF)
else()
  set(STSP_PYTHON ${STSP_BUILD_PYTHON})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(StspDependencies)
include(StspWarnings)

if(STSP_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(src)
add_subdirectory(tools)
if(STSP_PYTHON)
  add_subdirectory(python)
endif()
include(StspInstall)
if(STSP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(STSP_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
