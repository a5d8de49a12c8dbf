# The command-line drivers (build/bin/tbld-*) and the minimal API example.
add_library(tbld_cli STATIC cli.c cli_stages.c cli_tile.c)
target_link_libraries(tbld_cli PUBLIC terrabld::terrabld)
target_compile_options(tbld_cli PRIVATE ${TBLD_WARN_FLAGS})

foreach(prog check convert terrain contour grid buildings ustar scene solids simplify preview)
  add_executable(tbld-${prog} tbld-${prog}.c)
  target_link_libraries(tbld-${prog} PRIVATE tbld_cli m)
  target_compile_options(tbld-${prog} PRIVATE ${TBLD_WARN_FLAGS})
  # installed tools find the installed library beside them, without LD_LIBRARY_PATH
  set_target_properties(tbld-${prog} PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS tbld-${prog} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()

add_executable(tbld-minimal minimal.c)
target_link_libraries(tbld-minimal PRIVATE terrabld::terrabld)
target_compile_options(tbld-minimal PRIVATE ${TBLD_WARN_FLAGS})
# tbld-scene --demo finds the bundled sample in the source tree, or where it is installed.
target_compile_definitions(tbld-scene PRIVATE TBLD_DEMO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/capetown")
