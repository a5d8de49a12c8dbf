/* libterrabld: terrain shells from elevation grids (full resolution or adaptive with a true error bound). */
#ifndef TERRABLD_TERRAIN_H
#define TERRABLD_TERRAIN_H

#include "common.h"
#include "context.h"
#include "grid.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** What to do with void samples. \since 0.1 */
enum {
  TBLD_VOIDS_HOLES = 0, /**< a cell with a void corner is left out: each void is a hole with its own border */
  TBLD_VOIDS_FILL = 1   /**< voids are filled first (smooth, from the surrounding samples): one border */
};

/** Options of tbld_terrain_from_grid(). \since 0.1 */
typedef struct tbld_terrain_options {
  unsigned int version;  /**< TBLD_TERRAIN_OPTIONS_VERSION */
  double max_error;      /**< 0: full resolution; > 0: adaptive, every sample within this vertical distance */
  size_t max_triangles;  /**< adaptive: stop when the triangulation has this many triangles (0: no budget) */
  int voids;             /**< TBLD_VOIDS_HOLES or TBLD_VOIDS_FILL */
  int use_window;        /**< 1: keep only the samples inside window */
  double window[4];      /**< xmin, ymin, xmax, ymax in the grid's coordinates (inclusive) */
  int keep_border;       /**< adaptive: 1 keeps every sample on the sides of the grid (or window) as a vertex, so a
                              neighbouring tile's terrain has the very same vertices on the seam (0: default) \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_terrain_options;
#define TBLD_TERRAIN_OPTIONS_VERSION 1
#define TBLD_TERRAIN_OPTIONS_INIT {TBLD_TERRAIN_OPTIONS_VERSION, 0.0, 0, TBLD_VOIDS_HOLES, 0, {0.0, 0.0, 0.0, 0.0}, 0}
/** Sets *opts to the defaults of the given version. \since 0.1 */
TBLD_API int tbld_terrain_options_init(tbld_terrain_options *opts, unsigned int version);

/** Triangulates a grid into a terrain shell: label TERRAIN, object -1, normals up, vertices at the samples.
 *
 *  Full resolution (max_error == 0 and max_triangles == 0): two triangles per cell, split along the diagonal
 *  whose end heights differ least (ties: south-west to north-east). Adaptive: greedy insertion of the sample
 *  of largest vertical error into a Delaunay triangulation, until every sample is within max_error of its
 *  triangle (a true bound over all samples) or the triangulation has max_triangles triangles; void borders
 *  are kept exactly as at full resolution. Where two voids touch at a corner only, one of the two cells at
 *  that corner is left out too, so the shell is a 2-manifold that never touches itself. A grid in a geographic CRS (degrees) is refused with TBLD_EINVAL:
 *  reproject it first (tbld_grid_reproject()). opts may be NULL (defaults). The caller frees *out. \since 0.1 */
TBLD_API int tbld_terrain_from_grid(tbld_context *ctx, const tbld_grid *grid, const tbld_terrain_options *opts,
                                    tbld_mesh **out);

/** How far a terrain mesh is from a grid, measured at every non-void sample: the vertical distance to the
 *  mesh triangle whose xy projection contains the sample. \since 0.1 */
typedef struct tbld_grid_deviation {
  unsigned int version;  /**< TBLD_GRID_DEVIATION_VERSION */
  double max_error;      /**< largest vertical distance over the covered samples */
  double rms_error;      /**< root mean square over the covered samples */
  size_t worst_sample;   /**< index (row-major, southern row first) of the sample with max_error */
  size_t covered;        /**< samples inside some triangle */
  size_t uncovered;      /**< non-void samples inside no triangle */
  TBLD_ABI_TEST_FIELD
} tbld_grid_deviation;
#define TBLD_GRID_DEVIATION_VERSION 1
#define TBLD_GRID_DEVIATION_INIT {TBLD_GRID_DEVIATION_VERSION, 0.0, 0.0, 0, 0, 0}
/** Sets *s to TBLD_GRID_DEVIATION_INIT for version (1 <= version <= TBLD_GRID_DEVIATION_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_grid_deviation_init(tbld_grid_deviation *s, unsigned int version);

/** Measures *out (whose version must be set) by rasterising every triangle of mesh over the grid, so every
 *  sample is checked, independently of how the mesh was made. Triangles facing down are refused. \since 0.1 */
TBLD_API int tbld_grid_deviation_measure(tbld_context *ctx, const tbld_grid *grid, const tbld_mesh *mesh,
                                         tbld_grid_deviation *out);

TBLD_END_DECLS

#endif /* TERRABLD_TERRAIN_H */
