# Benchmarks: programs that print a table (bench/README.md); never run as tests.
add_executable(bench_core bench_core.c)
target_link_libraries(bench_core PRIVATE terrabld::terrabld m)
target_compile_options(bench_core PRIVATE ${TBLD_WARN_FLAGS})
target_compile_definitions(bench_core PRIVATE _POSIX_C_SOURCE=200809L)
add_executable(bench_terrain bench_terrain.c)
target_link_libraries(bench_terrain PRIVATE terrabld::terrabld m)
target_compile_options(bench_terrain PRIVATE ${TBLD_WARN_FLAGS})
target_compile_definitions(bench_terrain PRIVATE _POSIX_C_SOURCE=200809L)
