# libterrabld: GIS terrain + building footprints -> one watertight, labelled triangle mesh.
cmake_minimum_required(VERSION 3.20)

# The version lives in include/terrabld/version.h only.
file(STRINGS include/terrabld/version.h _tbld_ver REGEX "^#define TBLD_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(_part MAJOR MINOR PATCH)
  string(REGEX REPLACE ".*TBLD_VERSION_${_part} ([0-9]+).*" "\\1" TBLD_VERSION_${_part} "${_tbld_ver}")
endforeach()
project(terrabld
  VERSION ${TBLD_VERSION_MAJOR}.${TBLD_VERSION_MINOR}.${TBLD_VERSION_PATCH}
  DESCRIPTION "Terrain and buildings to one watertight labelled triangle mesh for ray tracers"
  LANGUAGES C CXX)
# The ABI version (SONAME) moves apart from the library version: bump it only on an ABI break.
set(TBLD_SOVERSION 0)

option(TBLD_BUILD_TESTS "Build the tests" ON)
option(TBLD_BUILD_EXAMPLES "Build the command-line drivers in examples/" ON)
option(TBLD_BUILD_PYTHON "Install the Python ctypes package" ON)
option(TBLD_WITH_GDAL "Read rasters and vectors through GDAL (GeoTIFF, DTED, GeoJSON, reprojection)" ON)
option(TBLD_BUILD_STATIC "Also build libterrabld.a" OFF)
option(TBLD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TBLD_WERROR "Treat warnings as errors" OFF)
option(TBLD_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; scripts/fuzz) instead of the tests" OFF)
option(TBLD_ABI_APPEND_TEST "With the tests: build the library again as a later ABI version, for tests/abi" ON)

include(GNUInstallDirs)
include(cmake/TbldHelpers.cmake)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

find_program(TBLD_CCACHE ccache)
if(TBLD_CCACHE)
  set(CMAKE_C_COMPILER_LAUNCHER ${TBLD_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${TBLD_CCACHE})
endif()

tbld_setup_warnings_and_sanitizers()

add_subdirectory(lib)
if(TBLD_BUILD_EXAMPLES AND NOT TBLD_FUZZ)
  add_subdirectory(examples)
endif()
if(TBLD_FUZZ)
  add_subdirectory(tests/fuzz)
elseif(TBLD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NOT TBLD_FUZZ) # a fuzz build is its targets alone
  add_subdirectory(bindings/python)
  add_subdirectory(bench)
endif()
add_subdirectory(cmake)
