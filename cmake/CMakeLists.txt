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
set(TBLD_PC_GDAL "")
if(TBLD_WITH_GDAL)
  set(TBLD_PC_GDAL "-lgdal ") # a static link needs every dependency
endif()
configure_file(terrabld.pc.in ${PROJECT_BINARY_DIR}/terrabld.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/terrabld.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The licence, the notices and the documentation, for the installed tree.
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/NOTICE ${PROJECT_SOURCE_DIR}/README.md
        ${PROJECT_SOURCE_DIR}/CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs FILES_MATCHING PATTERN "*.md"
        PATTERN "*.png")
install(FILES ${PROJECT_SOURCE_DIR}/bindings/python/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME python.md)
