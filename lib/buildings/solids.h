/* Internal: the growing arrays the extrusion writes solids into (lib/buildings/extrude.c, merge.c). */
#ifndef TBLD_BUILDINGS_SOLIDS_H
#define TBLD_BUILDINGS_SOLIDS_H

#include "buildings_internal.h"

typedef struct {
  double *xyz;
  uint32_t *tri;
  uint8_t *lab;
  int32_t *obj;
  size_t nv, nt, capv, capt;
} tbld__builder;

/* Room for nv more vertices and nt more faces; 0 on out of memory. */
int tbld__builder_reserve(tbld__builder *b, size_t nv, size_t nt);
/* Appends a face (room reserved). */
void tbld__builder_face(tbld__builder *b, uint32_t u, uint32_t v, uint32_t w, uint8_t label, int32_t object);

/* Snaps n footprint copies (their xy and sizes arrays are replaced): points within tol of another
 * footprint's point move onto it, points within tol of another footprint's edge are inserted into it.
 * Returns 0 on out of memory. Rings may come out with fewer than 3 points (the overlay ignores them). */
int tbld__snap_footprints(tbld__footprint *fs, size_t n, double tol);

/* Solids of blocks of touching or overlapping footprints (those listed in which, n of them): one closed
 * shell per block, a roof per overlay cell at the highest covering roof (roof[f]), a flat base at the
 * lowest zlow[f] of the block minus margin, walls only where heights differ; neighbouring cells whose roofs
 * differ by less than roof_tol share the highest roof of such a group. */
int tbld__extrude_blocks(tbld_context *ctx, const tbld_footprints *fp, const size_t *which, size_t n,
                         const double *roof, const double *zlow, double margin, double snap, double roof_tol,
                         tbld__builder *b);

#endif
