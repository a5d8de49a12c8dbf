# The Python ctypes package `terrabld`: its tests run under ctest; installed beside the library.
if(TBLD_BUILD_PYTHON)
  install(DIRECTORY terrabld DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages
          FILES_MATCHING PATTERN "*.py")
endif()
if(TBLD_BUILD_TESTS)
  set(_env "TERRABLD_LIBRARY=$<TARGET_FILE:terrabld>;PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR};TBLD_TMPDIR=${PROJECT_BINARY_DIR}/tmp;TBLD_STRUCT_SIZES=$<TARGET_FILE:tbld_struct_sizes>")
  if(TBLD_SANITIZE)
    # the interpreter is not instrumented: preload the sanitizer runtimes, and ignore its own leaks
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libubsan.so OUTPUT_VARIABLE _ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _env "LD_PRELOAD=${_asan}:${_ubsan}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python COMMAND ${TBLD_PYTHON} -m unittest -v test_terrabld WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python PROPERTIES ENVIRONMENT "${_env}" LABELS "python")
endif()
