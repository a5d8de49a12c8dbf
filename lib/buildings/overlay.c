/* The footprint overlay: the exact arrangement of every footprint ring (shim), the footprints covering each
 * of its faces, the one whose roof is highest, blocks of covered faces joined through edges, and each
 * covered face's rings and exact triangulation. */
#include <stdlib.h>
#include <string.h>

#include "overlay.h"

static int cmp_i32(const void *a, const void *b) {
  int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
  return (x > y) - (x < y);
}

/* The footprints covering each face, as sorted lists in one pool. */
typedef struct {
  size_t *off, *len;
  int32_t *pool;
  size_t n, cap;
} covers;

/* Appends to C the symmetric difference of the sorted lists a (na) and b (nb, no repeats); 0: no memory. */
static int append_toggle(covers *C, size_t a_off, size_t na, const int32_t *b, size_t nb) {
  if (!tbld__grow((void **)&C->pool, &C->cap, C->n + na + nb, sizeof *C->pool)) return 0;
  const int32_t *a = C->pool + a_off;
  size_t i = 0, j = 0;
  while (i < na || j < nb) {
    if (j == nb || (i < na && a[i] < b[j])) C->pool[C->n++] = a[i++];
    else if (i == na || b[j] < a[i]) C->pool[C->n++] = b[j++];
    else i++, j++;
  }
  return 1;
}

/* The tags of edge e, sorted, repeats dropped, into ids; returns how many. */
static size_t edge_tags(const tbld_shim_dcel *d, size_t e, int32_t *ids) {
  size_t n = d->tag_off[e + 1] - d->tag_off[e], m = 0;
  memcpy(ids, d->tags + d->tag_off[e], n * sizeof *ids);
  qsort(ids, n, sizeof *ids, cmp_i32);
  for (size_t i = 0; i < n; i++)
    if (m == 0 || ids[m - 1] != ids[i]) ids[m++] = ids[i];
  return m;
}

/* The faces across the boundary cycle through h0 of face f not seen yet: their covers (f's, toggled by the
 * edge's tags), queued. */
static int cross_ccb(const tbld_shim_dcel *d, covers *C, uint32_t f, uint32_t h0, uint32_t *queue, size_t *nq,
                     uint8_t *seen, int32_t *ids) {
  uint32_t h = h0;
  do {
    uint32_t g = d->hface[h ^ 1u];
    if (!seen[g]) {
      size_t nb = edge_tags(d, h >> 1, ids), at = C->n;
      if (!append_toggle(C, C->off[f], C->len[f], ids, nb)) return 0;
      C->off[g] = at, C->len[g] = C->n - at, seen[g] = 1, queue[(*nq)++] = g;
    }
  } while ((h = d->hnext[h]) != h0);
  return 1;
}

/* Walking from the unbounded face, crossing an edge toggles the footprints whose rings hold it: the cover of
 * every face. queue and seen are scratch of nf entries, ids of the most tags of an edge. */
static int walk_covers(const tbld_shim_dcel *d, covers *C, uint32_t *queue, uint8_t *seen, int32_t *ids) {
  size_t nq = 0;
  queue[nq++] = (uint32_t)d->unbounded, seen[d->unbounded] = 1;
  C->off[d->unbounded] = C->len[d->unbounded] = 0;
  for (size_t qi = 0; qi < nq; qi++) {
    uint32_t f = queue[qi];
    if (f != d->unbounded && !cross_ccb(d, C, f, d->fouter[f], queue, &nq, seen, ids)) return 0;
    for (size_t c = d->finner_off[f]; c < d->finner_off[f + 1]; c++)
      if (!cross_ccb(d, C, f, d->finner[c], queue, &nq, seen, ids)) return 0;
  }
  return 1;
}

/* The coverage of A's faces: their bounded indices, and per bounded face its footprint with the highest
 * roof (the first in footprint order among equals). */
static int cover_faces(tbld__arr_cover *A, const double *roof) {
  const tbld_shim_dcel *d = &A->d;
  size_t nf = d->nf, maxtags = 0;
  for (size_t e = 0; e < d->ne; e++)
    if (d->tag_off[e + 1] - d->tag_off[e] > maxtags) maxtags = d->tag_off[e + 1] - d->tag_off[e];
  covers C = {tbld__calloc(nf + 1, sizeof(size_t)), tbld__calloc(nf + 1, sizeof(size_t)), NULL, 0, 0};
  uint32_t *queue = tbld__malloc(nf + 1, sizeof *queue);
  uint8_t *seen = tbld__calloc(nf + 1, 1);
  int32_t *ids = tbld__malloc(maxtags + 1, sizeof *ids);
  A->bid = tbld__malloc(nf + 1, sizeof *A->bid);
  A->fp = tbld__malloc(nf + 1, sizeof *A->fp);
  int ok = C.off && C.len && queue && seen && ids && A->bid && A->fp && walk_covers(d, &C, queue, seen, ids);
  A->nb = 0;
  for (size_t f = 0; ok && f < nf; f++) {
    if (f == d->unbounded) {
      A->bid[f] = UINT32_MAX;
      continue;
    }
    int32_t best = -1;
    for (size_t i = 0; i < C.len[f]; i++) {
      int32_t c = C.pool[C.off[f] + i];
      if (best < 0 || roof[c] > roof[best]) best = c;
    }
    A->bid[f] = (uint32_t)A->nb, A->fp[A->nb++] = best;
  }
  free(C.off), free(C.len), free(C.pool), free(queue), free(seen), free(ids);
  return ok;
}

static void arr_cover_free(tbld__arr_cover *A) {
  tbld_shim_dcel_free(&A->d);
  free(A->bid), free(A->fp);
  memset(A, 0, sizeof *A);
}

/* The arrangement of the rings added to arr so far, with its coverage. */
static int arrange(tbld_context *ctx, tbld_shim_arr *arr, const double *roof, tbld__arr_cover *A) {
  arr_cover_free(A);
  int rc = tbld_shim_arr_build(ctx, arr, &A->d);
  if (rc == TBLD_OK && !cover_faces(A, roof)) rc = tbld__error(ctx, TBLD_ENOMEM, "footprint overlay: out of memory");
  return rc;
}

/* Every footprint ring into arr, tagged with its footprint. */
static int add_rings(tbld_context *ctx, tbld_shim_arr *arr, size_t nfp, const double *const *xy,
                     const size_t *const *sizes, const size_t *nrings) {
  tbld_shim_arr_point *p = NULL;
  size_t cap = 0;
  int rc = TBLD_OK;
  for (size_t f = 0; rc == TBLD_OK && f < nfp; ++f)
    for (size_t r = 0, off = 0; rc == TBLD_OK && r < nrings[f]; off += sizes[f][r], ++r) {
      if (!tbld__grow((void **)&p, &cap, sizes[f][r], sizeof *p)) {
        rc = tbld__error(ctx, TBLD_ENOMEM, "footprint overlay: out of memory");
        break;
      }
      for (size_t k = 0; k < sizes[f][r]; ++k)
        p[k] = (tbld_shim_arr_point){xy[f][2 * (off + k)], xy[f][2 * (off + k) + 1], -1, -1, 0};
      rc = tbld_shim_arr_add_ring(ctx, arr, sizes[f][r], p, (int32_t)f);
    }
  free(p);
  return rc;
}

/* The boundary cycle through h0, as the vertex ids face fid uses, appended to out's ring_v at *k. */
static void ccb_ring(const tbld__arr_cover *A, const tbld__vcopies *V, uint32_t h0, uint32_t fid, tbld__overlay *out,
                     size_t *k) {
  const tbld_shim_dcel *d = &A->d;
  uint32_t h = h0;
  do out->ring_v[(*k)++] = tbld__vcopy_id(V, d->htarget[h ^ 1u], fid);
  while ((h = d->hnext[h]) != h0);
}

/* The length of the boundary cycle through h0. */
static size_t ccb_size(const tbld_shim_dcel *d, uint32_t h0) {
  size_t n = 0;
  uint32_t h = h0;
  do n++;
  while ((h = d->hnext[h]) != h0);
  return n;
}

/* Room for the rings of the covered faces and the per-face arrays of out. */
static int alloc_faces(const tbld__arr_cover *A, tbld__overlay *out) {
  const tbld_shim_dcel *d = &A->d;
  size_t nr = 0, nrv = 0, nb = A->nb;
  for (uint32_t f = 0; f < d->nf; f++) {
    if (!tbld__arr_covered(A, f)) continue;
    nr += 1 + d->finner_off[f + 1] - d->finner_off[f];
    nrv += ccb_size(d, d->fouter[f]);
    for (size_t c = d->finner_off[f]; c < d->finner_off[f + 1]; c++) nrv += ccb_size(d, d->finner[c]);
  }
  out->face_fp = tbld__malloc(nb + 1, sizeof(int32_t)), out->face_block = tbld__malloc(nb + 1, sizeof(int32_t));
  out->face_rings = tbld__calloc(nb + 2, sizeof(size_t)), out->ring_off = tbld__calloc(nr + 2, sizeof(size_t));
  out->ring_v = tbld__malloc(nrv + 1, sizeof(uint32_t)), out->face_tris = tbld__calloc(nb + 2, sizeof(size_t));
  return out->face_fp && out->face_block && out->face_rings && out->ring_off && out->ring_v && out->face_tris;
}

/* The rings and the exact CDT of every covered face, in face order. */
static int covered_faces(tbld_context *ctx, const tbld_shim_arr *arr, const tbld__arr_cover *A,
                         const tbld__vcopies *V, tbld__overlay *out) {
  const tbld_shim_dcel *d = &A->d;
  size_t ri = 0, k = 0, ntri = 0, cap = 0;
  for (uint32_t f = 0; f < d->nf; f++) {
    if (f == d->unbounded) continue;
    uint32_t fid = A->bid[f];
    if (tbld__arr_covered(A, f)) {
      ccb_ring(A, V, d->fouter[f], fid, out, &k), out->ring_off[++ri] = k;
      for (size_t c = d->finner_off[f]; c < d->finner_off[f + 1]; c++)
        ccb_ring(A, V, d->finner[c], fid, out, &k), out->ring_off[++ri] = k;
      uint32_t *t = NULL;
      size_t nt = 0;
      int rc = tbld_shim_arr_face_cdt(ctx, arr, f, &t, &nt);
      if (rc == TBLD_OK && !tbld__grow((void **)&out->tri, &cap, 3 * (ntri + nt) + 1, sizeof *out->tri))
        rc = tbld__error(ctx, TBLD_ENOMEM, "footprint overlay: out of memory");
      for (size_t i = 0; rc == TBLD_OK && i < 3 * nt; i++) out->tri[3 * ntri + i] = tbld__vcopy_id(V, t[i], fid);
      free(t);
      if (rc != TBLD_OK) return rc;
      ntri += nt;
    }
    out->face_rings[fid + 1] = ri;
    out->face_tris[fid + 1] = ntri;
  }
  if (!out->tri && !(out->tri = tbld__malloc(1, sizeof *out->tri)))
    return tbld__error(ctx, TBLD_ENOMEM, "footprint overlay: out of memory");
  return TBLD_OK;
}

/* The edges with a covered side, and the blocks: covered faces joined through edges (union-find in up). */
static int covered_edges(const tbld__arr_cover *A, const tbld__vcopies *V, size_t *up, tbld__overlay *out) {
  const tbld_shim_dcel *d = &A->d;
  size_t cap = 0;
  for (size_t e = 0; e < d->ne; e++) {
    uint32_t h = (uint32_t)(2 * e), lf = d->hface[h], rf = d->hface[h ^ 1u];
    int32_t l = A->bid[lf] == UINT32_MAX ? -1 : (int32_t)A->bid[lf], r = A->bid[rf] == UINT32_MAX ? -1 : (int32_t)A->bid[rf];
    int cl = l >= 0 && A->fp[l] >= 0, cr = r >= 0 && A->fp[r] >= 0;
    if (cl && cr) {
      size_t a = tbld__uf_find(up, (size_t)l), b = tbld__uf_find(up, (size_t)r);
      if (a != b) up[a] = b;
    }
    if (!cl && !cr) continue;
    void **const grow[] = {(void **)&out->edge_uv, (void **)&out->edge_lr};
    const size_t elem[] = {2 * sizeof *out->edge_uv, 2 * sizeof *out->edge_lr};
    if (!tbld__grow_arrays(&cap, out->ne + 1, grow, elem, 2)) return 0;
    uint32_t side = (uint32_t)(cl ? l : r);
    out->edge_uv[2 * out->ne] = tbld__vcopy_id(V, d->htarget[h ^ 1u], side);
    out->edge_uv[2 * out->ne + 1] = tbld__vcopy_id(V, d->htarget[h], side);
    out->edge_lr[2 * out->ne] = cl ? l : -1, out->edge_lr[2 * out->ne + 1] = cr ? r : -1;
    out->ne++;
  }
  void **const grow[] = {(void **)&out->edge_uv, (void **)&out->edge_lr};
  const size_t elem[] = {2 * sizeof *out->edge_uv, 2 * sizeof *out->edge_lr};
  return tbld__grow_arrays(&cap, out->ne + 1, grow, elem, 2);
}

/* Per bounded face its footprint (through its alias) and its block, numbered in face order. */
static int name_blocks(const tbld__arr_cover *A, const int32_t *alias, size_t *up, tbld__overlay *out) {
  int32_t *block = tbld__malloc(A->nb + 1, sizeof *block);
  if (!block) return 0;
  for (size_t i = 0; i < A->nb; i++) block[i] = -1;
  out->nblocks = 0;
  for (size_t i = 0; i < A->nb; i++) {
    out->face_fp[i] = A->fp[i] >= 0 ? alias[A->fp[i]] : -1;
    out->face_block[i] = -1;
    if (A->fp[i] < 0) continue;
    size_t root = tbld__uf_find(up, i);
    if (block[root] < 0) block[root] = (int32_t)out->nblocks++;
    out->face_block[i] = block[root];
  }
  free(block);
  return 1;
}

/* Faces, edges and blocks of the final arrangement into out; the vertices (with their corner copies) are
 * moved out of V. */
static int emit(tbld_context *ctx, const tbld_shim_arr *arr, const tbld__arr_cover *A, tbld__vcopies *V,
                const int32_t *alias, tbld__overlay *out) {
  size_t *up = tbld__malloc(A->nb + 1, sizeof *up);
  int rc = up && alloc_faces(A, out) ? TBLD_OK : TBLD_ENOMEM;
  for (size_t i = 0; up && i < A->nb; i++) up[i] = i;
  out->nf = A->nb;
  if (rc == TBLD_OK) rc = covered_faces(ctx, arr, A, V, out);
  if (rc == TBLD_OK && (!covered_edges(A, V, up, out) || !name_blocks(A, alias, up, out))) rc = TBLD_ENOMEM;
  if (rc == TBLD_OK) out->xy = V->xy, out->nv = V->nxy / 2, V->xy = NULL;
  free(up);
  return rc;
}

int tbld__overlay_build(tbld_context *ctx, size_t nfp, const double *const *xy, const size_t *const *sizes,
                        const size_t *nrings, const double *roof, tbld__overlay *out) {
  memset(out, 0, sizeof *out);
  tbld_shim_arr *arr = tbld_shim_arr_new();
  tbld__arr_cover A;
  memset(&A, 0, sizeof A);
  tbld__vcopies V;
  memset(&V, 0, sizeof V);
  size_t nroof = nfp, added = 0;
  double *roofs = tbld__malloc(nfp + 1, sizeof *roofs);
  int32_t *alias = tbld__malloc(nfp + 1, sizeof *alias);
  int rc = arr && roofs && alias ? TBLD_OK : TBLD_ENOMEM;
  for (size_t f = 0; rc == TBLD_OK && f < nfp; f++) roofs[f] = roof[f], alias[f] = (int32_t)f;
  if (rc == TBLD_OK) rc = add_rings(ctx, arr, nfp, xy, sizes, nrings);
  if (rc == TBLD_OK) rc = arrange(ctx, arr, roofs, &A);
  if (rc == TBLD_OK) rc = tbld__overlay_pinch_cells(ctx, arr, &A, &roofs, &alias, &nroof, &added);
  if (rc == TBLD_OK && added) rc = arrange(ctx, arr, roofs, &A); /* again, with the pinch cells */
  if (rc == TBLD_OK && !tbld__overlay_corner_copies(&A, &V)) rc = TBLD_ENOMEM;
  if (rc == TBLD_OK) rc = emit(ctx, arr, &A, &V, alias, out);
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "footprint overlay: out of memory");
  if (rc != TBLD_OK) tbld__overlay_free(out);
  arr_cover_free(&A);
  tbld_shim_arr_free(arr);
  free(roofs), free(alias), free(V.head), free(V.c), free(V.xy);
  return rc;
}

void tbld__overlay_free(tbld__overlay *o) {
  free(o->xy), free(o->face_fp), free(o->face_block), free(o->face_rings), free(o->ring_off), free(o->ring_v);
  free(o->edge_uv), free(o->edge_lr), free(o->face_tris), free(o->tri);
  memset(o, 0, sizeof *o);
}
