/* Internal: the footprint overlay (lib/buildings/overlay.c): the planar subdivision of all footprint rings,
 * each cell with the footprint giving it its roof and its block. */
#ifndef TBLD_BUILDINGS_OVERLAY_H
#define TBLD_BUILDINGS_OVERLAY_H

#include "../core/internal.h"
#include "../shim/shim.h"
#include "corners.h"

/* The overlay: vertices, bounded faces (the footprint giving each covered face its roof, -1 when uncovered;
 * its block), the rings of covered faces (outer CCW, then holes CW, as vertex ids), and the edges with a
 * covered side (u, v; the face on the left of u->v and on the right, -1 when not covered). */
typedef struct {
  size_t nv, nf, ne, nblocks;
  double *xy;
  int32_t *face_fp, *face_block;
  size_t *face_rings; /* nf+1 offsets into the rings */
  size_t *ring_off;   /* ring r: ring_v[ring_off[r] .. ring_off[r+1]) */
  uint32_t *ring_v;
  uint32_t *edge_uv;
  int32_t *edge_lr;
  size_t *face_tris;  /* nf+1 offsets into tri: the exact CDT of each covered face, in triangles */
  uint32_t *tri;      /* 3 vertex ids per triangle, counter-clockwise */
} tbld__overlay;

/* Footprint f has nrings[f] rings of sizes[f][r] points in xy[f]; roof[f] ranks overlapping footprints.
 * On failure the partial result is freed by tbld__overlay_free too. */
int tbld__overlay_build(tbld_context *ctx, size_t nfp, const double *const *xy, const size_t *const *sizes,
                        const size_t *nrings, const double *roof, tbld__overlay *out);
void tbld__overlay_free(tbld__overlay *o);

#endif
