/* The table of every public versioned struct (options, reports, descriptions), for their _init() and for
 * reading and writing them at the caller's version. */
#ifndef TBLD_CORE_STRUCTS_H
#define TBLD_CORE_STRUCTS_H

#include <stddef.h>

#include "terrabld.h"

/* The structs: name (tbld_NAME, TBLD_MACRO_INIT / _VERSION), then the struct's size at each version older than
 * the current one, oldest first, each followed by a comma: when a field is appended (the version goes up), the
 * row gains "offsetof(tbld_NAME, that field),". TBLD__SIZES gives all the sizes, the current one last. */
#define TBLD__STRUCTS(X)                                                        \
  X(check_options, CHECK_OPTIONS, )                                             \
  X(check_report, CHECK_REPORT, )                                               \
  X(read_options, READ_OPTIONS, )                                               \
  X(write_options, WRITE_OPTIONS, )                                             \
  X(edges_options, EDGES_OPTIONS, )                                             \
  X(preview_options, PREVIEW_OPTIONS, )                                         \
  X(scene_options, SCENE_OPTIONS, )                                             \
  X(grid_read_options, GRID_READ_OPTIONS, )                                     \
  X(grid_geometry, GRID_GEOMETRY, )                                             \
  X(terrain_options, TERRAIN_OPTIONS, )                                         \
  X(grid_deviation, GRID_DEVIATION, )                                           \
  X(contours_read_options, CONTOURS_READ_OPTIONS, )                             \
  X(contours_grid_options, CONTOURS_GRID_OPTIONS, )                             \
  X(contours_grid_report, CONTOURS_GRID_REPORT, )                               \
  X(contour_terrain_options, CONTOUR_TERRAIN_OPTIONS, )                         \
  X(contour_terrain_report, CONTOUR_TERRAIN_REPORT, )                           \
  X(footprints_read_options, FOOTPRINTS_READ_OPTIONS, )                         \
  X(extrude_options, EXTRUDE_OPTIONS, )                                         \
  X(solid_options, SOLID_OPTIONS, )                                             \
  X(solid_report, SOLID_REPORT, )                                               \
  X(ustar_report, USTAR_REPORT, )                                               \
  X(union_options, UNION_OPTIONS, )                                             \
  X(union_report, UNION_REPORT, )                                               \
  X(cluster_options, CLUSTER_OPTIONS, )                                         \
  X(triangulate_options, TRIANGULATE_OPTIONS, )                                 \
  X(simplify_report, SIMPLIFY_REPORT, )                                         \
  X(simplify_options, SIMPLIFY_OPTIONS, )                                       \
  X(tiling_options, TILING_OPTIONS, )

/* The test build appends one field to every struct (TBLD_ABI_TEST_APPEND, see terrabld/common.h): its
 * previous version ends where that field starts. */
#ifdef TBLD_ABI_TEST_APPEND
#define TBLD__APPENDED_SIZE(T) offsetof(T, tbld_abi_test_appended),
#define TBLD__APPENDED_VERSIONS 1
#else
#define TBLD__APPENDED_SIZE(T)
#define TBLD__APPENDED_VERSIONS 0
#endif
/* The version of tbld_NAME this library reads and writes (the header's, but in the test build) */
#define TBLD__CURRENT(MACRO) (TBLD_##MACRO##_VERSION + TBLD__APPENDED_VERSIONS)
#define TBLD__SIZES(NAME, ...) {__VA_ARGS__ TBLD__APPENDED_SIZE(tbld_##NAME) sizeof(tbld_##NAME)}

#endif /* TBLD_CORE_STRUCTS_H */
