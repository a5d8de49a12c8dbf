/* Every public struct's _init() from one table: defaults for the version the caller was built against. */
#include <stddef.h>
#include <string.h>

#include "internal.h"

/* The structs: name (tbld_NAME, TBLD_MACRO_INIT / _VERSION), then the struct's size at each version, oldest
 * first: when a field is appended (the version goes up), the row gains offsetof(that field) before sizeof. */
#define TBLD__STRUCTS(X)                                                                                   \
  X(check_options, CHECK_OPTIONS, sizeof(tbld_check_options))                                              \
  X(check_report, CHECK_REPORT, sizeof(tbld_check_report))                                                 \
  X(read_options, READ_OPTIONS, sizeof(tbld_read_options))                                                 \
  X(write_options, WRITE_OPTIONS, sizeof(tbld_write_options))                                              \
  X(grid_read_options, GRID_READ_OPTIONS, sizeof(tbld_grid_read_options))                                  \
  X(grid_geometry, GRID_GEOMETRY, sizeof(tbld_grid_geometry))                                              \
  X(terrain_options, TERRAIN_OPTIONS, sizeof(tbld_terrain_options))                                        \
  X(grid_deviation, GRID_DEVIATION, sizeof(tbld_grid_deviation))                                           \
  X(contours_read_options, CONTOURS_READ_OPTIONS, sizeof(tbld_contours_read_options))                      \
  X(contours_grid_options, CONTOURS_GRID_OPTIONS, sizeof(tbld_contours_grid_options))                      \
  X(contours_grid_report, CONTOURS_GRID_REPORT, sizeof(tbld_contours_grid_report))                         \
  X(contour_terrain_options, CONTOUR_TERRAIN_OPTIONS, sizeof(tbld_contour_terrain_options))                \
  X(contour_terrain_report, CONTOUR_TERRAIN_REPORT, sizeof(tbld_contour_terrain_report))                   \
  X(footprints_read_options, FOOTPRINTS_READ_OPTIONS, sizeof(tbld_footprints_read_options))                \
  X(extrude_options, EXTRUDE_OPTIONS, sizeof(tbld_extrude_options))                                        \
  X(solid_options, SOLID_OPTIONS, sizeof(tbld_solid_options))                                              \
  X(solid_report, SOLID_REPORT, sizeof(tbld_solid_report))                                                 \
  X(ustar_report, USTAR_REPORT, sizeof(tbld_ustar_report))                                                 \
  X(union_options, UNION_OPTIONS, sizeof(tbld_union_options))                                              \
  X(union_report, UNION_REPORT, sizeof(tbld_union_report))                                                 \
  X(cluster_options, CLUSTER_OPTIONS, sizeof(tbld_cluster_options))                                        \
  X(triangulate_options, TRIANGULATE_OPTIONS, sizeof(tbld_triangulate_options))                            \
  X(simplify_report, SIMPLIFY_REPORT, sizeof(tbld_simplify_report))                                        \
  X(simplify_options, SIMPLIFY_OPTIONS, sizeof(tbld_simplify_options))

/* tbld_NAME_init(s, version): 1 <= version <= the current one; the defaults of that version's fields, with
 * version set; TBLD_EINVAL else (s untouched). */
#define TBLD__INIT_FN(NAME, MACRO, ...)                                                                  \
  static const size_t NAME##_sizes[] = {__VA_ARGS__};                                                    \
  _Static_assert(sizeof NAME##_sizes / sizeof(size_t) == TBLD_##MACRO##_VERSION,                         \
                 "tbld_" #NAME ": one size per version");                                               \
  int tbld_##NAME##_init(tbld_##NAME *s, unsigned int version) {                                         \
    if (!s || version < 1 || version > TBLD_##MACRO##_VERSION) return TBLD_EINVAL;                       \
    tbld_##NAME d = TBLD_##MACRO##_INIT;                                                                 \
    d.version = version;                                                                                 \
    memcpy(s, &d, NAME##_sizes[version - 1]);                                                            \
    return TBLD_OK;                                                                                      \
  }
TBLD__STRUCTS(TBLD__INIT_FN)
