# The Python module `stsp` (pybind11): the library's analyses as functions
# returning NumPy arrays and dicts keyed by the CLI's column names. Built into
# <build>/python, so PYTHONPATH=<build>/python imports it from the build tree.
# NO_EXTRAS: no link-time optimisation of the bindings (they only convert).
pybind11_add_module(stsp_python NO_EXTRAS stsp_module.cpp)
set_target_properties(stsp_python PROPERTIES
  OUTPUT_NAME stsp
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(stsp_python PRIVATE stsp fmt::fmt Threads::Threads stsp_warnings)

set(STSP_PYTHON_INSTALL_DIR
    lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "where the Python module is installed, relative to the prefix (Debian's python3 searches it under /usr and /usr/local)")
file(RELATIVE_PATH _stsp_py_to_lib "${CMAKE_INSTALL_PREFIX}/${STSP_PYTHON_INSTALL_DIR}"
     "${CMAKE_INSTALL_FULL_LIBDIR}")
set_target_properties(stsp_python PROPERTIES INSTALL_RPATH "$ORIGIN/${_stsp_py_to_lib}")
install(TARGETS stsp_python LIBRARY DESTINATION ${STSP_PYTHON_INSTALL_DIR})

if(STSP_BUILD_TESTS)
  # pytest against the build tree: the module next to the binary it is
  # compared with.
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES LABELS python TIMEOUT 900
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};STSP_BIN=$<TARGET_FILE:stsp_tool>")
endif()
