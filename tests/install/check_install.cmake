# The installed toolkit works on its own: `cmake --install` into a fresh
# prefix, then
#  1. every installed header includes only the standard library, Eigen and
#     other installed stsp headers (no SUNDIALS, Ceres, ODE, Boost, fmt);
#  2. examples/ configures against the installed CMake package alone, builds,
#     runs and prints exactly its stored output;
#  3. the prefix moved elsewhere still works: the installed stsp binary finds
#     its library and the installed data without environment variables (a
#     missing preset table is reported at the moved prefix's share/stsp),
#     $STSP_DATA_DIR still overrides it;
#     and so does the installed Python module;
#  4. pkg-config's flags build and run a program against it.
#
# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -P check_install.cmake
cmake_minimum_required(VERSION 3.24)
foreach(v BUILD_DIR SOURCE_DIR WORK_DIR CXX)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "check_install.cmake: ${v} is not set")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(moved ${WORK_DIR}/moved-prefix)
set(examples ${WORK_DIR}/examples)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# 1. Public headers.
set(std_headers algorithm any array atomic bit bitset cassert cctype cerrno cfloat chrono
    climits cmath complex concepts condition_variable cstddef cstdint cstdio cstdlib cstring
    deque exception filesystem fstream functional initializer_list iomanip iosfwd iostream
    istream iterator limits list map memory mutex numbers numeric optional ostream queue random
    ratio set span sstream stdexcept string string_view system_error thread tuple type_traits
    typeinfo unordered_map unordered_set utility variant vector)
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/stsp/*)
if(NOT headers)
  message(FATAL_ERROR "no headers installed under ${prefix}/include/stsp")
endif()
set(bad "")
foreach(h ${headers})
  file(STRINGS ${prefix}/include/${h} lines REGEX "^[ \t]*#[ \t]*include")
  foreach(line ${lines})
    if(line MATCHES "<([^>]+)>")
      set(inc ${CMAKE_MATCH_1})
      if(NOT inc IN_LIST std_headers AND NOT inc MATCHES "^Eigen/")
        string(APPEND bad "  ${h}: <${inc}>\n")
      endif()
    elseif(line MATCHES "\"([^\"]+)\"")
      if(NOT EXISTS ${prefix}/include/${CMAKE_MATCH_1})
        string(APPEND bad "  ${h}: \"${CMAKE_MATCH_1}\" is not installed\n")
      endif()
    endif()
  endforeach()
endforeach()
if(bad)
  message(FATAL_ERROR "installed headers include what a user of the package does not get:\n${bad}")
endif()

# 2. The examples against the installed package only.
run("configuring examples/" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples -B ${examples}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
file(STRINGS ${examples}/CMakeCache.txt found REGEX "^stsp_DIR:")
if(NOT found MATCHES "^stsp_DIR:PATH=${prefix}/")
  message(FATAL_ERROR "examples/ found another stsp package: ${found}")
endif()
run("building examples/" ${CMAKE_COMMAND} --build ${examples})
run("cycle_multipliers" ${CMAKE_COMMAND} -E env --unset=STSP_DATA_DIR ${examples}/cycle_multipliers)
file(READ ${SOURCE_DIR}/examples/cycle_multipliers.out expected)
if(NOT out STREQUAL expected)
  message(FATAL_ERROR "cycle_multipliers printed\n${out}\nexpected (examples/cycle_multipliers.out)\n${expected}")
endif()

# 3. A moved installation.
file(RENAME ${prefix} ${moved})
run("the installed stsp --version" ${CMAKE_COMMAND} -E env --unset=STSP_DATA_DIR
    ${moved}/bin/stsp --version)
file(STRINGS ${SOURCE_DIR}/CMakeLists.txt project_line REGEX "^project\\(stsp VERSION")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" version "${project_line}")
if(NOT out MATCHES "^stsp ${version}\n")
  message(FATAL_ERROR "the installed stsp --version printed '${out}', expected stsp ${version}")
endif()
run("the installed stsp at a preset" ${CMAKE_COMMAND} -E env --unset=STSP_DATA_DIR
    ${moved}/bin/stsp simulate --preset C1 --t-end 0.1 --format csv)
# The installed Python module: its library and data from the moved prefix.
if(PYTHON)
  run("importing the installed module" ${CMAKE_COMMAND} -E env --unset=STSP_DATA_DIR
      PYTHONPATH=${moved}/${PYTHON_DIR} ${PYTHON} -c
      "import stsp\nprint(stsp.__file__)\nprint(stsp.data_directory())\nprint(len(stsp.presets()))")
  if(NOT out MATCHES "^${moved}/${PYTHON_DIR}/stsp[^\n/]*\\.so\n${moved}/share/stsp\n9\n$")
    message(FATAL_ERROR "the installed module printed\n${out}")
  endif()
endif()

file(RENAME ${moved}/share/stsp/presets.csv ${WORK_DIR}/presets.csv)
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=STSP_DATA_DIR
                ${moved}/bin/stsp simulate --preset C1 --t-end 0.1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "cannot read preset table '${moved}/share/stsp/presets.csv'")
  message(FATAL_ERROR "without its preset table the moved installation said (${rc}): ${err}")
endif()
run("STSP_DATA_DIR overriding the installed data" ${CMAKE_COMMAND} -E env
    STSP_DATA_DIR=${WORK_DIR} ${moved}/bin/stsp simulate --preset C1 --t-end 0.1 --format csv)

# 4. pkg-config.
find_program(PKG_CONFIG pkg-config REQUIRED)
set(ENV{PKG_CONFIG_PATH} ${moved}/${LIBDIR}/pkgconfig)
run("pkg-config" ${PKG_CONFIG} --cflags --libs stsp)
separate_arguments(flags UNIX_COMMAND "${out}")
if(NOT "${flags}" MATCHES "-I${moved}/")
  message(FATAL_ERROR "pkg-config --cflags does not point into the installation: ${flags}")
endif()
file(WRITE ${WORK_DIR}/version.cpp
  "#include <stsp/core/version.hpp>\n#include <cstdio>\n"
  "int main() { std::printf(\"%s\\n\", stsp::version().c_str()); }\n")
run("building with pkg-config's flags" ${CXX} ${WORK_DIR}/version.cpp -o ${WORK_DIR}/version
    ${flags} -Wl,-rpath,${moved}/${LIBDIR})
run("the pkg-config program" ${WORK_DIR}/version)
if(NOT out STREQUAL "${version}\n")
  message(FATAL_ERROR "the pkg-config program printed '${out}', expected ${version}")
endif()
message(STATUS "installed, moved and used: ok")
