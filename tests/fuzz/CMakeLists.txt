# Fuzz targets, one per parser and array entry point: libFuzzer binaries in a TBLD_FUZZ build (clang;
# scripts/fuzz), and in every other build the same targets over replay.c, run on their corpus by ctest.
set(TBLD_FUZZ_TARGETS ply obj off stl asc contours dxf footprints mesh_arrays)
set(TBLD_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus)

foreach(name ${TBLD_FUZZ_TARGETS})
  if(TBLD_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.c)
    # the library's objects linked in, so that libFuzzer sees the coverage of every C file
    target_link_libraries(fuzz_${name} PRIVATE terrabld_static)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    set_target_properties(fuzz_${name} PROPERTIES LINKER_LANGUAGE CXX)
  else()
    add_executable(fuzz_${name} fuzz_${name}.c replay.c)
    target_link_libraries(fuzz_${name} PRIVATE terrabld::terrabld m)
    add_test(NAME fuzz_${name} COMMAND fuzz_${name} ${TBLD_FUZZ_CORPUS}/${name})
    set_tests_properties(fuzz_${name} PROPERTIES LABELS "fuzz" ENVIRONMENT "TMPDIR=${PROJECT_BINARY_DIR}/tmp")
  endif()
  target_compile_options(fuzz_${name} PRIVATE ${TBLD_WARN_FLAGS})
  target_compile_definitions(fuzz_${name} PRIVATE _POSIX_C_SOURCE=200809L)
endforeach()
