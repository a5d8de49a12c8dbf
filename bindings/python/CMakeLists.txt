# The Python ctypes package `terrabld`: its tests run under ctest; installed beside the library.
if(TBLD_BUILD_PYTHON)
  # where the target Python looks under the prefix (Debian: lib/python3.11/dist-packages, on sys.path for
  # /usr/local), and the library's folder relative to the installed package, which finds it from there
  find_program(TBLD_PYTHON_EXE NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT TBLD_PYTHON_EXE)
    find_program(TBLD_PYTHON_EXE python3)
  endif()
  set(TBLD_PYTHON_VERSION 3)
  if(TBLD_PYTHON_EXE)
    execute_process(COMMAND ${TBLD_PYTHON_EXE} -c "import sys; print('%d.%d' % sys.version_info[:2])"
                    OUTPUT_VARIABLE TBLD_PYTHON_VERSION OUTPUT_STRIP_TRAILING_WHITESPACE)
  endif()
  set(TBLD_PYTHON_INSTALL_DIR "lib/python${TBLD_PYTHON_VERSION}/dist-packages" CACHE STRING
      "Where the Python package goes, relative to the prefix")
  file(RELATIVE_PATH TBLD_PY_TO_LIB "/${TBLD_PYTHON_INSTALL_DIR}/terrabld" "/${CMAKE_INSTALL_LIBDIR}")
  configure_file(_install.py.in ${CMAKE_CURRENT_BINARY_DIR}/_install.py @ONLY)
  install(DIRECTORY terrabld DESTINATION ${TBLD_PYTHON_INSTALL_DIR} FILES_MATCHING PATTERN "*.py")
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_install.py DESTINATION ${TBLD_PYTHON_INSTALL_DIR}/terrabld)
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
  # tiles: the seams, the stitched shell, the runner on a Dask LocalCluster (tbld-scene beside the library)
  add_test(NAME python_tiles COMMAND ${TBLD_PYTHON} -m unittest -v test_tiles WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python_tiles PROPERTIES ENVIRONMENT "${_env}" LABELS "python" TIMEOUT 900)
endif()
