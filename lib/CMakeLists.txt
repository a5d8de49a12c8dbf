# The library: C sources per stage (core, io) and the C++17 shim over CGAL, into libterrabld.so.0.
find_package(CGAL 5.5 REQUIRED)
find_package(Threads REQUIRED)
if(TBLD_WITH_GDAL)
  find_package(GDAL 3.0 REQUIRED)
endif()

set(TBLD_C_SOURCES
  core/builder.c core/crs.c core/versioned.c core/context.c core/mesh.c core/topo.c core/edges.c core/locator.c core/check.c core/strbuf.c
  core/parallel.c core/boxtree.c core/selfint.c
  model/grid.c model/contours.c model/footprints.c model/untangle.c
  io/atomic.c io/write.c io/write_formats.c io/read.c io/read_ply.c io/read_text.c io/read_stl.c io/lex.c
  io/locale_c.c io/read_asc.c io/prj.c io/read_gdal.c io/read_grid.c io/write_grid.c io/read_dxf.c io/read_contours.c
  io/read_contours_ogr.c io/write_contours.c io/read_footprints.c io/scene_shapes.c io/write_mitsuba.c
  io/write_gltf.c io/write_edges.c io/preview.c io/material_map.c
  terrain/terrain.c terrain/fill.c terrain/tin_greedy.c terrain/deviation.c
  contours/slice.c contours/clean.c contours/distance.c contours/regions.c contours/ctin.c contours/tin.c
  contours/insert.c contours/flat.c contours/kriging.c contours/to_grid.c
  buildings/ground.c buildings/extrude.c buildings/heights.c buildings/merge.c buildings/snap.c
  buildings/clip.c buildings/cut.c buildings/overlay.c buildings/corners.c
  tiles/tiling.c tiles/join.c tiles/stitch.c
  buildings/solid_mesh.c
  ustar/ustar.c ustar/side.c ustar/skirt.c ustar/clusters.c ustar/union.c ustar/clean.c ustar/caps.c ustar/unpinch.c
  ustar/repair.c ustar/join_check.c
  simplify/pca.c simplify/cluster.c simplify/polyset.c simplify/triangulate.c simplify/chains.c simplify/simplify.c)
# One shim file per feature, so editing one recompiles one CGAL translation unit.
set(TBLD_SHIM_SOURCES shim/selfintersect.cpp shim/polygon.cpp shim/cdt.cpp shim/arrangement.cpp
  shim/corefine.cpp shim/pmesh.cpp shim/tin_slivers.cpp shim/contour_cdt.cpp shim/wrap.cpp shim/predicates.cpp)

# The C sources and the CGAL shim as two object libraries: the ABI test builds the C part again (below).
function(tbld_library_objects target)
  add_library(${target} OBJECT ${ARGN})
  set_target_properties(${target} PROPERTIES
    POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(${target} PRIVATE TBLD_BUILDING $<$<COMPILE_LANGUAGE:C>:_POSIX_C_SOURCE=200809L>)
  target_compile_options(${target} PRIVATE ${TBLD_WARN_FLAGS})
  # CGAL's interval filters need IEEE rounding-mode control.
  target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-frounding-math>)
  target_link_libraries(${target} PRIVATE CGAL::CGAL)
  if(TBLD_WITH_GDAL)
    target_compile_definitions(${target} PRIVATE TBLD_HAVE_GDAL)
    target_link_libraries(${target} PRIVATE GDAL::GDAL)
  endif()
endfunction()
tbld_library_objects(terrabld_objects ${TBLD_C_SOURCES})
tbld_library_objects(terrabld_shim_objects ${TBLD_SHIM_SOURCES})
set(TBLD_ALL_OBJECTS $<TARGET_OBJECTS:terrabld_objects> $<TARGET_OBJECTS:terrabld_shim_objects>)

add_library(terrabld SHARED ${TBLD_ALL_OBJECTS})
add_library(terrabld::terrabld ALIAS terrabld)
if(TBLD_FUZZ) # its objects carry libFuzzer's hooks, which only the fuzz targets provide
  set_target_properties(terrabld PROPERTIES EXCLUDE_FROM_ALL ON)
endif()
target_include_directories(terrabld PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(terrabld PRIVATE CGAL::CGAL Threads::Threads m)
if(TBLD_WITH_GDAL)
  target_link_libraries(terrabld PRIVATE GDAL::GDAL)
endif()
set_target_properties(terrabld PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${TBLD_SOVERSION} LINKER_LANGUAGE CXX
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/terrabld.map)
# Only tbld_* is exported; libstdc++ and CGAL stay inside.
target_link_options(terrabld PRIVATE -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/terrabld.map
  -Wl,--no-undefined -Wl,--exclude-libs,ALL)

if(TBLD_BUILD_STATIC)
  add_library(terrabld_static STATIC ${TBLD_ALL_OBJECTS})
  set_target_properties(terrabld_static PROPERTIES OUTPUT_NAME terrabld)
  target_include_directories(terrabld_static PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_definitions(terrabld_static INTERFACE TBLD_STATIC)
  target_link_libraries(terrabld_static PRIVATE CGAL::CGAL Threads::Threads m)
  if(TBLD_WITH_GDAL)
    target_link_libraries(terrabld_static PRIVATE GDAL::GDAL)
  endif()
  install(TARGETS terrabld_static ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()

# For tests/abi/test_appended.c: the library as a later version would be, one field appended to every versioned
# struct (TBLD_ABI_TEST_APPEND in terrabld/common.h), with the same shim (which sees none of those structs).
if(TBLD_BUILD_TESTS AND TBLD_ABI_APPEND_TEST)
  tbld_library_objects(terrabld_appended_objects ${TBLD_C_SOURCES})
  target_compile_definitions(terrabld_appended_objects PRIVATE TBLD_ABI_TEST_APPEND)
  # the INIT macros do not name the appended field (a real later version would): it starts at zero
  target_compile_options(terrabld_appended_objects PRIVATE -Wno-missing-field-initializers)
  add_library(terrabld_appended STATIC $<TARGET_OBJECTS:terrabld_appended_objects>
              $<TARGET_OBJECTS:terrabld_shim_objects>)
  target_include_directories(terrabld_appended PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_compile_definitions(terrabld_appended INTERFACE TBLD_STATIC)
  target_link_libraries(terrabld_appended PUBLIC CGAL::CGAL Threads::Threads m)
  if(TBLD_WITH_GDAL)
    target_link_libraries(terrabld_appended PUBLIC GDAL::GDAL)
  endif()
  set_target_properties(terrabld_appended PROPERTIES LINKER_LANGUAGE CXX)
endif()

install(TARGETS terrabld EXPORT terrabldTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} NAMELINK_COMPONENT dev
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
