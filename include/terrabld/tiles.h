/* libterrabld: a region cut into tiles built one by one, whose seams carry the same vertices on both sides,
 * and the tiles welded back into one shell. */
#ifndef TERRABLD_TILES_H
#define TERRABLD_TILES_H

#include "buildings.h"
#include "check.h"
#include "common.h"
#include "context.h"
#include "grid.h"
#include "mesh.h"
#include "ustar.h"

TBLD_BEGIN_DECLS

/** Options of tbld_tiling_new(). \since 0.1 */
typedef struct tbld_tiling_options {
  unsigned int version; /**< TBLD_TILING_OPTIONS_VERSION */
  double region[4];     /**< xmin, ymin, xmax, ymax in the working CRS, its sides moved inwards onto sample lines;
                             all 0: the grid's samples' extent */
  double tile_size;     /**< metres (> 0): seams at origin + k * tile_size, then moved onto the grid's sample lines */
  double origin[2];     /**< where the seams' lattice starts (default 0, 0) */
  double clearance;     /**< a seam is moved to the next sample line while a footprint point lies nearer than this to
                             it, so that no corner sits on a seam (0.01 m) */
  TBLD_ABI_TEST_FIELD
} tbld_tiling_options;
#define TBLD_TILING_OPTIONS_VERSION 1
#define TBLD_TILING_OPTIONS_INIT {TBLD_TILING_OPTIONS_VERSION, {0.0, 0.0, 0.0, 0.0}, 1000.0, {0.0, 0.0}, 0.01}
/** Sets *s to TBLD_TILING_OPTIONS_INIT for version (1 <= version <= TBLD_TILING_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_tiling_options_init(tbld_tiling_options *s, unsigned int version);

/** A region cut into ni x nj rectangular tiles along seams that lie on a grid's sample lines. \since 0.1 */
typedef struct tbld_tiling tbld_tiling;

/** Plans the tiles of a region over grid (its samples' lattice: each seam is a row or column of samples, which
 *  both neighbouring tiles keep): the seams at origin + k * tile_size strictly inside the region, each moved to
 *  the nearest sample line, then further while a point of fp (may be NULL) is within clearance of it. The
 *  caller frees *out. \since 0.1 */
TBLD_API int tbld_tiling_new(tbld_context *ctx, const tbld_tiling_options *opts, const tbld_grid *grid,
                             const tbld_footprints *fp, tbld_tiling **out);
/** Frees a tiling; NULL is ignored. \since 0.1 */
TBLD_API void tbld_tiling_free(tbld_tiling *t);
/** Number of tiles along x (*ni) and y (*nj). \since 0.1 */
TBLD_API int tbld_tiling_count(tbld_context *ctx, const tbld_tiling *t, size_t *ni, size_t *nj);
/** The rectangle (xmin, ymin, xmax, ymax) of tile (i, j), i along x from the west, j along y from the south.
 *  Neighbours share their side's coordinate bit for bit. \since 0.1 */
TBLD_API int tbld_tiling_rect(tbld_context *ctx, const tbld_tiling *t, size_t i, size_t j, double rect[4]);

/** The footprints a tile needs: every footprint whose bounding box, widened by margin, meets rect, with all the
 *  footprints it touches or overlaps (through such boxes, transitively), so a block crossing a seam is made from
 *  the same footprints in both tiles. index (NULL, or room for tbld_footprints_count(fp)) receives, for each
 *  footprint of *out, its index in fp. The caller frees *out. \since 0.1 */
TBLD_API int tbld_footprints_select(tbld_context *ctx, const tbld_footprints *fp, const double rect[4], double margin,
                                    tbld_footprints **out, size_t *index);

/** The shell of one tile: U* of the tile's terrain (a window of the grid, its sides on sample lines) and the
 *  solids cut by the tile (tbld_buildings_extrude() with use_clip), terrain kept outside, solids above; then
 *  the points U* made on the tile's sides set to their exact values (a wall's foot on the seam's terrain line)
 *  and the walls standing on the sides removed, so the shell ends on its sides in an open border that is the
 *  same on both sides of a seam. solids may have no face (the terrain alone). The caller frees *out. \since 0.1 */
TBLD_API int tbld_tile_join(tbld_context *ctx, const tbld_mesh *terrain, const tbld_mesh *solids, const double rect[4],
                            tbld_mesh **out, tbld_ustar_report *report);

/** Welds n tile shells into one: vertices at the same position (bit for bit) become one, then the result is
 *  checked (report NULL: not checked). A seam whose sides do not match shows in the report as more border
 *  loops, or as edges with more than two faces. The caller frees *out. \since 0.1 */
TBLD_API int tbld_tiles_stitch(tbld_context *ctx, const tbld_mesh *const *tiles, size_t n, tbld_mesh **out,
                               tbld_check_report *report);

TBLD_END_DECLS

#endif /* TERRABLD_TILES_H */
