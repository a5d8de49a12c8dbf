# Installed package files: CMake config (find_package(terrabld) -> terrabld::terrabld) and terrabld.pc.
include(CMakePackageConfigHelpers)
set(TBLD_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/terrabld)
install(EXPORT terrabldTargets NAMESPACE terrabld:: DESTINATION ${TBLD_CMAKE_DIR})
configure_package_config_file(terrabldConfig.cmake.in ${PROJECT_BINARY_DIR}/terrabldConfig.cmake
  INSTALL_DESTINATION ${TBLD_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/terrabldConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/terrabldConfig.cmake ${PROJECT_BINARY_DIR}/terrabldConfigVersion.cmake
  DESTINATION ${TBLD_CMAKE_DIR})

# pkg-config: paths relative to the prefix so the installed tree can move.
file(RELATIVE_PATH TBLD_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" TBLD_PC_TO_PREFIX "${TBLD_PC_TO_PREFIX}")
configure_file(terrabld.pc.in ${PROJECT_BINARY_DIR}/terrabld.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/terrabld.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
