# Tests: cmocka unit tests (one per module), header and ABI checks, the installed tree, the CLI drivers.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CMOCKA REQUIRED IMPORTED_TARGET cmocka)
find_program(TBLD_VALGRIND valgrind)
find_program(TBLD_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT TBLD_PYTHON)
  find_program(TBLD_PYTHON python3 REQUIRED)
endif()
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/tmp)

foreach(module version context mesh check io scene grid terrain contours buildings ustar simplify tiles)
  tbld_add_unit_test(${module})
endforeach()

# The public headers alone, as C99 -pedantic and as C++, warnings as errors.
add_executable(test_header_c header/header_c.c)
set_source_files_properties(header/header_c.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic;-Wall;-Wextra;-Werror")
target_link_libraries(test_header_c PRIVATE terrabld::terrabld)
add_executable(test_header_cpp header/header_cpp.cpp)
set_source_files_properties(header/header_cpp.cpp PROPERTIES COMPILE_OPTIONS "-std=c++11;-pedantic;-Wall;-Wextra;-Werror")
target_link_libraries(test_header_cpp PRIVATE terrabld::terrabld)
add_test(NAME header_c COMMAND test_header_c)
add_test(NAME header_cpp COMMAND test_header_cpp)
add_test(NAME header_all_inits COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/header/all_inits.sh ${PROJECT_SOURCE_DIR}/include
         ${CMAKE_CURRENT_SOURCE_DIR}/header/header_c.c)

add_test(NAME abi_symbols COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_symbols.sh $<TARGET_FILE:terrabld>
         ${CMAKE_CURRENT_SOURCE_DIR}/abi/symbols.txt)
# The public types and functions against the committed libabigail baseline (needs the build's debug info).
add_test(NAME abi_types COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_abi.sh $<TARGET_FILE:terrabld>
         ${CMAKE_CURRENT_SOURCE_DIR}/abi/libterrabld.abi ${PROJECT_SOURCE_DIR}/include)
set_tests_properties(abi_types PROPERTIES LABELS "abi")

# Every entry point with version-1 structs, against the library built as a later version (lib/CMakeLists.txt).
if(TBLD_ABI_APPEND_TEST)
  add_executable(test_appended abi/test_appended.c)
  target_link_libraries(test_appended PRIVATE terrabld_appended PkgConfig::CMOCKA m)
  target_compile_options(test_appended PRIVATE ${TBLD_WARN_FLAGS})
  target_compile_definitions(test_appended PRIVATE _POSIX_C_SOURCE=200809L _DEFAULT_SOURCE)
  set_target_properties(test_appended PROPERTIES LINKER_LANGUAGE CXX)
  add_test(NAME abi_appended COMMAND test_appended)
  set_tests_properties(abi_appended PROPERTIES LABELS "unit" ENVIRONMENT "TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp")
endif()

# Every versioned struct's size, for the Python binding's test of its ctypes mirrors (bindings/python).
add_executable(tbld_struct_sizes abi/struct_sizes.c)
target_link_libraries(tbld_struct_sizes PRIVATE terrabld::terrabld)

# Build examples/minimal.c against the installed tree, with find_package and with pkg-config.
set(_tbld_san "")
if(TBLD_SANITIZE)
  set(_tbld_san "-fsanitize=address,undefined")
endif()
add_test(NAME install_tree COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} "${_tbld_san}")
set_tests_properties(install_tree PROPERTIES TIMEOUT 600)

# The command-line drivers, and agreement with the independent checker in ../shared/tools/meshcheck.
add_test(NAME cli COMMAND ${TBLD_PYTHON} -m unittest -v test_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# The grid drivers on Fuji and every real DEM of ../shared/data/real, and their bad input.
add_test(NAME cli_terrain COMMAND ${TBLD_PYTHON} -m unittest -v test_terrain_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_terrain PROPERTIES TIMEOUT 1800 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# tbld-ustar on seeded random scenes: every output valid, tbld-check and meshcheck agree.
add_test(NAME cli_ustar COMMAND ${TBLD_PYTHON} -m unittest -v test_ustar_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_ustar PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# tbld-solids on the Sionna Munich buildings, then on a terrain by tbld-ustar; bad input.
add_test(NAME cli_solids COMMAND ${TBLD_PYTHON} -m unittest -v test_solids_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_solids PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# tbld-simplify on the demo shell and Fuji: valid, same borders, meshcheck and its Hausdorff distance; bad input.
add_test(NAME cli_simplify COMMAND ${TBLD_PYTHON} -m unittest -v test_simplify_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_simplify PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# The ray-tracer hand-off: Sionna RT scenes of the demo and of Munich's buildings on a terrain, read back.
add_test(NAME cli_scene COMMAND ${TBLD_PYTHON} -m unittest -v test_scene_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_scene PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# tbld-buildings on the real footprints (and meshcheck's verdict), and its bad input.
add_test(NAME cli_buildings COMMAND ${TBLD_PYTHON} -m unittest -v test_buildings_cli
         WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_buildings PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# tbld-terrain --contours on OS Terrain 50 SK00 (DXF, Shapefile, GML), and bad contour files.
add_test(NAME cli_contours COMMAND ${TBLD_PYTHON} -m unittest -v test_contours_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_contours PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# Seeded random scenes through tbld-scene (tests/scenes/random_scenes.py; scripts/soak N runs any number):
# each valid with the expected borders or a clean input error, the same bytes on one thread.
add_test(NAME random_scenes COMMAND ${TBLD_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scenes/random_scenes.py 0 240
         --bin ${PROJECT_BINARY_DIR}/bin --tmp ${PROJECT_BINARY_DIR}/tmp --jobs 2)
set_tests_properties(random_scenes PROPERTIES TIMEOUT 900 LABELS "scenes")

# The same bytes on every run and thread count (the union's constructed points); release build only: label scenes.
add_test(NAME cli_same_bytes COMMAND ${TBLD_PYTHON} -m unittest -v test_same_bytes_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_same_bytes PROPERTIES TIMEOUT 900 LABELS "scenes" ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp")

# The reproductions of failures found on random scenes (tests/data/repro, from ../shared/data/repro).
add_test(NAME cli_repro COMMAND ${TBLD_PYTHON} -m unittest -v test_repro_cli WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/cli)
set_tests_properties(cli_repro PROPERTIES TIMEOUT 900 ENVIRONMENT
  "TBLD_BIN=${PROJECT_BINARY_DIR}/bin;TBLD_DATA=${CMAKE_CURRENT_SOURCE_DIR}/data;TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_SHARED=${PROJECT_SOURCE_DIR}/../shared")

# The fuzz targets over their corpora (tests/fuzz; scripts/fuzz runs them under libFuzzer).
add_subdirectory(fuzz)

# The examples of docs/cli.md, run on the bundled data: the numbers there must be what the tools print now.
add_test(NAME docs_examples COMMAND ${TBLD_PYTHON} ${PROJECT_SOURCE_DIR}/docs/make_examples.py --check
         --bin ${PROJECT_BINARY_DIR}/bin)
set_tests_properties(docs_examples PROPERTIES LABELS "docs" TIMEOUT 600)
