/* Blocks of touching buildings: the footprint overlay turned into one closed shell per block, with roofs
 * per cell, one base, outer walls, and inner walls only between cells of different heights. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../shim/shim.h"
#include "solids.h"

/* The copies of overlay vertex v, one per (block, height): a small list per vertex. */
typedef struct {
  int32_t block;
  double z;
  uint32_t index;
  int32_t next;
} vcopy;

typedef struct {
  const tbld__overlay *o;
  tbld__lmesh *b;
  int32_t *head;
  vcopy *c;
  size_t nc, capc;
  double *zs;  /* scratch for a vertical chain */
} blocks;

/* Index of the copy of v at (block, z), made on first use; UINT32_MAX on out of memory. */
static uint32_t copy_of(blocks *B, uint32_t v, int32_t block, double z) {
  for (int32_t k = B->head[v]; k >= 0; k = B->c[k].next)
    if (B->c[k].block == block && B->c[k].z == z) return B->c[k].index;
  if (!tbld__grow((void **)&B->c, &B->capc, B->nc + 1, sizeof *B->c)) return UINT32_MAX;
  if (!tbld__lmesh_reserve(B->b, 1, 0)) return UINT32_MAX;
  vcopy *e = B->c + B->nc;
  e->block = block, e->z = z, e->index = (uint32_t)B->b->nv, e->next = B->head[v];
  B->head[v] = (int32_t)B->nc++;
  double *p = B->b->xyz + 3 * B->b->nv++;
  p[0] = B->o->xy[2 * v], p[1] = B->o->xy[2 * v + 1], p[2] = z;
  return e->index;
}

/* The heights of block's copies of v within [z0, z1], ascending, into out; returns how many. */
static size_t chain(blocks *B, uint32_t v, int32_t block, double z0, double z1, double *out) {
  size_t n = 0;
  for (int32_t k = B->head[v]; k >= 0; k = B->c[k].next)
    if (B->c[k].block == block && B->c[k].z >= z0 && B->c[k].z <= z1) out[n++] = B->c[k].z;
  qsort(out, n, sizeof *out, tbld__cmp_double);
  return n;
}

/* A vertical wall on a->b (the solid on its left) from z0 to z1, split at every height of the block at
 * either end so it shares its vertical edges exactly; outward is on the right of a->b. */
static int wall(blocks *B, uint32_t a, uint32_t b, int32_t block, double z0, double z1, int32_t object, size_t maxc) {
  double *A = B->zs, *C = B->zs + maxc;
  size_t p = chain(B, a, block, z0, z1, A), q = chain(B, b, block, z0, z1, C);
  if (p < 2 || q < 2) return TBLD_EINTERNAL;
  if (!tbld__lmesh_reserve(B->b, 0, p + q)) return TBLD_ENOMEM;
  size_t i = 0, j = 0;
  while (i + 1 < p || j + 1 < q) {
    uint32_t ai = copy_of(B, a, block, A[i]), bj = copy_of(B, b, block, C[j]);
    if (j + 1 < q && (i + 1 == p || C[j + 1] <= A[i + 1])) {
      tbld__lmesh_face(B->b, ai, bj, copy_of(B, b, block, C[j + 1]), TBLD_LABEL_WALL, object);
      j++;
    } else {
      tbld__lmesh_face(B->b, ai, bj, copy_of(B, a, block, A[i + 1]), TBLD_LABEL_WALL, object);
      i++;
    }
  }
  return TBLD_OK;
}

/* The roof of every overlay cell (NaN where uncovered): its footprint's, then across edges between cells whose
 * roofs differ by less than tol, the highest of each group so joined. NULL on out of memory. */
static double *cell_roofs(const tbld__overlay *o, const size_t *which, const double *roof, double tol) {
  double *zc = tbld__malloc(o->nf + 1, sizeof(double));
  size_t *up = tbld__malloc(o->nf + 1, sizeof(size_t));
  if (!zc || !up) {
    free(zc), free(up);
    return NULL;
  }
  for (size_t f = 0; f < o->nf; f++) up[f] = f, zc[f] = o->face_fp[f] >= 0 ? roof[which[o->face_fp[f]]] : NAN;
  for (size_t e = 0; e < o->ne; e++) {
    int32_t L = o->edge_lr[2 * e], R = o->edge_lr[2 * e + 1];
    if (L < 0 || R < 0 || o->face_fp[L] < 0 || o->face_fp[R] < 0) continue;
    if (!(fabs(roof[which[o->face_fp[L]]] - roof[which[o->face_fp[R]]]) < tol)) continue; /* their own roofs */
    size_t a = tbld__uf_find(up, (size_t)L), c = tbld__uf_find(up, (size_t)R);
    if (a != c) up[a] = c, zc[c] = fmax(zc[c], zc[a]);
  }
  for (size_t f = 0; f < o->nf; f++) zc[f] = zc[tbld__uf_find(up, f)];
  free(up);
  return zc;
}

int tbld__extrude_blocks(tbld_context *ctx, const tbld_footprints *fp, const size_t *which, size_t n,
                         const double *roof, const double *zlow, double margin, double snap, double roof_tol,
                         const double *clip, tbld__lmesh *b) {
  if (!n) return TBLD_OK;
  const double **xy = tbld__malloc(n, sizeof *xy);
  const size_t **sizes = tbld__malloc(n, sizeof *sizes);
  size_t *nrings = tbld__malloc(n, sizeof *nrings);
  double *rz = tbld__malloc(n, sizeof *rz);
  tbld__footprint *work = tbld__calloc(n, sizeof *work); /* snapped copies of the rings */
  tbld__overlay o;
  memset(&o, 0, sizeof o);
  blocks B;
  memset(&B, 0, sizeof B);
  double *base = NULL, *zc = NULL;
  int rc = TBLD_ENOMEM;
  if (!xy || !sizes || !nrings || !rz || !work) goto done;
  for (size_t i = 0; i < n; i++) {
    const tbld__footprint *f = fp->items + which[i];
    size_t m = tbld__footprint_npoints(f);
    work[i].nrings = f->nrings;
    work[i].xy = tbld__malloc(2 * m, sizeof(double));
    work[i].sizes = tbld__malloc(f->nrings, sizeof(size_t));
    if (!work[i].xy || !work[i].sizes) goto done;
    memcpy(work[i].xy, f->xy, 2 * m * sizeof(double));
    memcpy(work[i].sizes, f->sizes, f->nrings * sizeof(size_t));
  }
  if (!tbld__snap_footprints(work, n, snap)) goto done;
  for (size_t i = 0; i < n; i++) {
    size_t keep = 0; /* rings snapped below 3 points are dropped (a hole narrower than the tolerance) */
    for (size_t r = 0, off = 0, w = 0; r < work[i].nrings; off += work[i].sizes[r], r++)
      if (work[i].sizes[r] >= 3) {
        memmove(work[i].xy + 2 * w, work[i].xy + 2 * off, 2 * work[i].sizes[r] * sizeof(double));
        w += work[i].sizes[r];
        work[i].sizes[keep++] = work[i].sizes[r];
      } else if (r == 0) {
        keep = 0;
        break;
      }
    xy[i] = work[i].xy, sizes[i] = work[i].sizes, nrings[i] = keep, rz[i] = roof[which[i]];
  }
  /* the sampling before: 20 %; the snapping: 5 %; the overlay: most of the rest */
  if ((rc = tbld__progress(ctx, 0.25)) != TBLD_OK || (rc = tbld__overlay_build(ctx, n, xy, sizes, nrings, rz, &o)) != TBLD_OK ||
      (rc = tbld__progress(ctx, 0.85)) != TBLD_OK)
    goto done;
  rc = TBLD_ENOMEM;
  base = tbld__malloc(o.nblocks + 1, sizeof(double));
  zc = cell_roofs(&o, which, roof, roof_tol);
  if (!base || !zc) goto done;
  for (size_t k = 0; k < o.nblocks; k++) base[k] = INFINITY;
  for (size_t f = 0; f < o.nf; f++)
    if (o.face_fp[f] >= 0) base[o.face_block[f]] = fmin(base[o.face_block[f]], zlow[which[o.face_fp[f]]] - margin);
  if (clip) { /* the whole blocks' roofs and bases, then their parts inside the tile */
    tbld__overlay cut;
    double *zcut = NULL;
    if ((rc = tbld__overlay_cut(ctx, &o, zc, clip, &cut, &zcut)) != TBLD_OK) goto done;
    tbld__overlay_free(&o), free(zc);
    o = cut, zc = zcut;
    rc = TBLD_ENOMEM;
  }
  B.o = &o, B.b = b;
  B.head = tbld__malloc(o.nv + 1, sizeof(int32_t));
  if (!B.head) goto done;
  for (size_t v = 0; v < o.nv; v++) B.head[v] = -1;
  /* Copies at the base and at each roof around every vertex, then the roofs and bases of the cells. */
  size_t maxc = 2;
  for (size_t f = 0; f < o.nf; f++) {
    if (o.face_fp[f] < 0) continue;
    int32_t blk = o.face_block[f];
    double zr = zc[f];
    for (size_t r = o.face_rings[f]; r < o.face_rings[f + 1]; r++) {
      for (size_t k = o.ring_off[r]; k < o.ring_off[r + 1]; k++)
        if (copy_of(&B, o.ring_v[k], blk, base[blk]) == UINT32_MAX || copy_of(&B, o.ring_v[k], blk, zr) == UINT32_MAX)
          goto done;
    }
  }
  for (size_t v = 0; v < o.nv; v++) {
    size_t k = 0;
    for (int32_t e = B.head[v]; e >= 0; e = B.c[e].next) k++;
    if (k > maxc) maxc = k;
  }
  B.zs = tbld__malloc(2 * maxc, sizeof(double));
  if (!B.zs) goto done;
  for (size_t f = 0; f < o.nf; f++) {
    if (o.face_fp[f] < 0) continue;
    int32_t blk = o.face_block[f], obj = (int32_t)which[o.face_fp[f]];
    double zr = zc[f];
    size_t t0 = o.face_tris[f], nct = o.face_tris[f + 1] - t0;
    if (!tbld__lmesh_reserve(b, 0, 2 * nct)) goto done;
    for (size_t t = 0; t < nct; t++) {
      const uint32_t *c = o.tri + 3 * (t0 + t);
      uint32_t u = c[0], v = c[1], w = c[2];
      tbld__lmesh_face(b, copy_of(&B, u, blk, zr), copy_of(&B, v, blk, zr), copy_of(&B, w, blk, zr), TBLD_LABEL_ROOF, obj);
      tbld__lmesh_face(b, copy_of(&B, u, blk, base[blk]), copy_of(&B, w, blk, base[blk]), copy_of(&B, v, blk, base[blk]),
                         TBLD_LABEL_BASE, obj);
    }
  }
  /* Walls: outer ones from the base, inner ones between different roofs, facing the lower side. */
  for (size_t e = 0; e < o.ne; e++) {
    uint32_t u = o.edge_uv[2 * e], v = o.edge_uv[2 * e + 1];
    int32_t L = o.edge_lr[2 * e], R = o.edge_lr[2 * e + 1];
    double zl = L >= 0 ? zc[L] : NAN, zr = R >= 0 ? zc[R] : NAN;
    int32_t blk = L >= 0 ? o.face_block[L] : o.face_block[R];
    if (L >= 0 && R < 0) rc = wall(&B, u, v, blk, base[blk], zl, (int32_t)which[o.face_fp[L]], maxc);
    else if (R >= 0 && L < 0) rc = wall(&B, v, u, blk, base[blk], zr, (int32_t)which[o.face_fp[R]], maxc);
    else if (zl < zr) rc = wall(&B, v, u, blk, zl, zr, (int32_t)which[o.face_fp[R]], maxc);
    else if (zr < zl) rc = wall(&B, u, v, blk, zr, zl, (int32_t)which[o.face_fp[L]], maxc);
    else rc = TBLD_OK;
    if (rc == TBLD_EINTERNAL) rc = tbld__error(ctx, rc, "overlay wall without its heights (a bug)");
    if (rc != TBLD_OK) goto done;
  }
  tbld__log(ctx, TBLD_LOG_INFO, "%zu footprints overlaid into %zu cells and %zu blocks", n, o.nf, o.nblocks);
  rc = TBLD_OK;
done:
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "out of memory building the blocks of %zu footprints", n);
  for (size_t i = 0; work && i < n; i++) free(work[i].xy), free(work[i].sizes);
  free(work);
  free(xy), free(sizes), free(nrings), free(rz), free(base), free(zc);
  free(B.head), free(B.c), free(B.zs);
  tbld__overlay_free(&o);
  return rc;
}
