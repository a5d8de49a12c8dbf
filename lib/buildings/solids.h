/* Internal: the growing arrays the extrusion writes solids into (lib/buildings/extrude.c, merge.c). */
#ifndef TBLD_BUILDINGS_SOLIDS_H
#define TBLD_BUILDINGS_SOLIDS_H

#include "../core/builder.h"
#include "../model/footprints_internal.h"
#include "../shim/shim.h"
#include "overlay.h"


/* Snaps n footprint copies (their xy and sizes arrays are replaced): points within tol of another
 * footprint's point move onto it, points within tol of another footprint's edge are inserted into it.
 * Returns 0 on out of memory. Rings may come out with fewer than 3 points (the overlay ignores them). */
int tbld__snap_footprints(tbld__footprint *fs, size_t n, double tol);

/* Solids of blocks of touching or overlapping footprints (those listed in which, n of them): one closed
 * shell per block, a roof per overlay cell at the highest covering roof (roof[f]), a flat base at the
 * lowest zlow[f] of the block minus margin, walls only where heights differ; neighbouring cells whose roofs
 * differ by less than roof_tol share the highest roof of such a group. clip (NULL: none) is a rectangle (xmin,
 * ymin, xmax, ymax): only the blocks' parts inside it are built, closed by walls on its sides. */
int tbld__extrude_blocks(tbld_context *ctx, const tbld_footprints *fp, const size_t *which, size_t n,
                         const double *roof, const double *zlow, double margin, double snap, double roof_tol,
                         const double *clip, tbld__lmesh *b);

/* The overlay o cut by rect (xmin, ymin, xmax, ymax), with the roofs zc of its faces: *out the parts (new
 * vertices, rings, triangles and edges; free with tbld__overlay_free), *zc_out their roofs. */
int tbld__overlay_cut(tbld_context *ctx, const tbld__overlay *o, const double *zc, const double rect[4],
                      tbld__overlay *out, double **zc_out);

#endif
