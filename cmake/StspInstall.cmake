# What `cmake --install` puts beside the library and the binary: the data,
# an exported CMake package (find_package(stsp) gives stsp::stsp) and a
# pkg-config file.
include(CMakePackageConfigHelpers)

set(STSP_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/stsp CACHE STRING
    "where the CMake package files are installed, relative to the prefix")

install(FILES ${PROJECT_SOURCE_DIR}/data/presets.csv ${PROJECT_SOURCE_DIR}/data/maze.txt
        DESTINATION ${CMAKE_INSTALL_DATADIR}/stsp)

install(EXPORT stspTargets NAMESPACE stsp:: DESTINATION ${STSP_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/stspConfig.cmake.in
  ${PROJECT_BINARY_DIR}/stspConfig.cmake INSTALL_DESTINATION ${STSP_INSTALL_CMAKEDIR})
# 0.x: a different minor version may break the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/stspConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/stspConfig.cmake ${PROJECT_BINARY_DIR}/stspConfigVersion.cmake
        DESTINATION ${STSP_INSTALL_CMAKEDIR})

# pkg-config: prefix-relative paths, so the file stays right after a move.
file(RELATIVE_PATH STSP_PC_PREFIX_FROM_PCDIR "${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig"
     "${CMAKE_INSTALL_PREFIX}")
configure_file(${PROJECT_SOURCE_DIR}/cmake/stsp.pc.in ${PROJECT_BINARY_DIR}/stsp.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/stsp.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
