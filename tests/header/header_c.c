/* Header test: terrabld.h alone compiles as C99 -pedantic -Werror, every struct's INIT macro instantiates, and
 * each _init() gives that struct's version and refuses versions it does not know. */
#include <terrabld.h>

#define TBLD_EACH_STRUCT(X)                                                                                     \
  X(check_options, CHECK_OPTIONS) X(check_report, CHECK_REPORT) X(read_options, READ_OPTIONS)                  \
  X(write_options, WRITE_OPTIONS) X(scene_options, SCENE_OPTIONS) X(grid_read_options, GRID_READ_OPTIONS)    \
  X(grid_geometry, GRID_GEOMETRY) X(edges_options, EDGES_OPTIONS) X(preview_options, PREVIEW_OPTIONS)       \
  X(terrain_options, TERRAIN_OPTIONS) X(grid_deviation, GRID_DEVIATION)                                        \
  X(contours_read_options, CONTOURS_READ_OPTIONS) X(contours_grid_options, CONTOURS_GRID_OPTIONS)             \
  X(contours_grid_report, CONTOURS_GRID_REPORT) X(contour_terrain_options, CONTOUR_TERRAIN_OPTIONS)          \
  X(contour_terrain_report, CONTOUR_TERRAIN_REPORT) X(footprints_read_options, FOOTPRINTS_READ_OPTIONS)      \
  X(extrude_options, EXTRUDE_OPTIONS) X(solid_options, SOLID_OPTIONS) X(solid_report, SOLID_REPORT)          \
  X(ustar_report, USTAR_REPORT) X(union_options, UNION_OPTIONS) X(union_report, UNION_REPORT)                \
  X(cluster_options, CLUSTER_OPTIONS) X(triangulate_options, TRIANGULATE_OPTIONS)                            \
  X(simplify_report, SIMPLIFY_REPORT) X(simplify_options, SIMPLIFY_OPTIONS)\
  X(tiling_options, TILING_OPTIONS)

#define TBLD_CHECK_STRUCT(name, NAME)                                                                  \
  {                                                                                                    \
    tbld_##name a = TBLD_##NAME##_INIT, b = TBLD_##NAME##_INIT;                                        \
    b.version = 0;                                                                                     \
    bad += a.version != TBLD_##NAME##_VERSION;                                                         \
    bad += tbld_##name##_init(&b, TBLD_##NAME##_VERSION) != TBLD_OK || b.version != a.version;         \
    bad += tbld_##name##_init(&b, 0) != TBLD_EINVAL || tbld_##name##_init(&b, a.version + 1) != TBLD_EINVAL; \
    bad += tbld_##name##_init(NULL, a.version) != TBLD_EINVAL;                                         \
    structs++;                                                                                         \
  }

int main(void) {
  int bad = 0, structs = 0;
  TBLD_EACH_STRUCT(TBLD_CHECK_STRUCT)
  return bad == 0 && structs == 28 && TBLD_AT_LEAST_VERSION(0, 1, 0) ? 0 : 1;
}
