# A consumer project of the installed libterrabld: find_package(terrabld) and link terrabld::terrabld.
cmake_minimum_required(VERSION 3.20)
project(tbld_install_test C)
find_package(terrabld 0.1 REQUIRED)
add_executable(minimal ${TBLD_SOURCE_DIR}/examples/minimal.c)
target_link_libraries(minimal PRIVATE terrabld::terrabld)
