# Build helpers: warning flags, sanitizers, and the one function that registers a cmocka test.

macro(tbld_setup_warnings_and_sanitizers)
  set(TBLD_WARN_FLAGS -Wall -Wextra)
  if(TBLD_WERROR)
    list(APPEND TBLD_WARN_FLAGS -Werror)
  endif()
  if(TBLD_FUZZ)
    # libFuzzer's coverage and AddressSanitizer in the C sources (the parsers); the CGAL shim is built plain.
    if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "TBLD_FUZZ needs clang (CC=clang CXX=clang++; scripts/fuzz does this)")
    endif()
    add_compile_options($<$<COMPILE_LANGUAGE:C>:-fsanitize=fuzzer-no-link,address,undefined>
                        $<$<COMPILE_LANGUAGE:C>:-fno-sanitize-recover=undefined> -fno-omit-frame-pointer)
    set(TBLD_BUILD_STATIC ON)
  endif()
  if(TBLD_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    # CGAL's arrangement iterators downcast DCEL base records by design, which the vptr check reports;
    # everything else of UBSan stays on for the C++ shim.
    add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize=vptr>)
    add_link_options(-fsanitize=address,undefined)
  endif()
endmacro()

# tbld_add_unit_test(NAME) builds tests/unit/test_NAME.c into test_NAME and registers it with ctest, plus a
# valgrind twin (label "valgrind") when valgrind is found and the build is not sanitized.
function(tbld_add_unit_test name)
  add_executable(test_${name} ${PROJECT_SOURCE_DIR}/tests/unit/test_${name}.c)
  target_link_libraries(test_${name} PRIVATE terrabld::terrabld PkgConfig::CMOCKA m)
  target_compile_options(test_${name} PRIVATE ${TBLD_WARN_FLAGS})
  target_compile_definitions(test_${name} PRIVATE _POSIX_C_SOURCE=200809L TBLD_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data"
                             TBLD_SHARED_DATA="${PROJECT_SOURCE_DIR}/../shared/data/real")
  add_test(NAME ${name} COMMAND test_${name})
  set_tests_properties(${name} PROPERTIES LABELS "unit" ENVIRONMENT "TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp")
  if(TBLD_VALGRIND AND NOT TBLD_SANITIZE)
    add_test(NAME ${name}_valgrind COMMAND ${TBLD_VALGRIND} --error-exitcode=99 --leak-check=full
             --errors-for-leak-kinds=definite,indirect --quiet $<TARGET_FILE:test_${name}>)
    # valgrind runs SSE arithmetic in the default rounding mode only, so CGAL's interval filters can go
    # wrong under it: tests may skip what depends on near-degenerate predicates (TBLD_UNDER_VALGRIND).
    set_tests_properties(${name}_valgrind PROPERTIES LABELS "valgrind"
                         ENVIRONMENT "TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_UNDER_VALGRIND=1")
  endif()
endfunction()
