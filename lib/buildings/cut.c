/* The footprint overlay cut by a tile's rectangle: every covered cell clipped (lib/buildings/clip.c), its parts
 * triangulated again, vertices shared by exact position, edges paired, so the blocks are built as before and
 * a block crossing a side gets a wall there, the same section as its neighbour tile's. */
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "../shim/shim.h"
#include "clip.h"
#include "solids.h"

/* The parts of every covered cell, with the cell each came from. */
static int cut_cells(const tbld__overlay *o, const double rect[4], tbld__polys *parts, size_t **cell) {
  size_t cap = 0;
  double *xy = NULL;
  size_t *sizes = NULL, capr = 0, capc = 0;
  int rc = TBLD_OK;
  for (size_t f = 0; f < o->nf && rc == TBLD_OK; f++) {
    if (o->face_fp[f] < 0) continue;
    size_t nr = o->face_rings[f + 1] - o->face_rings[f], n = 0;
    if (!tbld__grow((void **)&sizes, &capr, nr, sizeof *sizes)) rc = TBLD_ENOMEM;
    for (size_t r = 0; rc == TBLD_OK && r < nr; r++) {
      size_t a = o->ring_off[o->face_rings[f] + r], b = o->ring_off[o->face_rings[f] + r + 1];
      sizes[r] = b - a;
      if (!tbld__grow((void **)&xy, &cap, 2 * (n + b - a), sizeof *xy)) rc = TBLD_ENOMEM;
      for (size_t k = a; rc == TBLD_OK && k < b; k++, n++)
        xy[2 * n] = o->xy[2 * (size_t)o->ring_v[k]], xy[2 * n + 1] = o->xy[2 * (size_t)o->ring_v[k] + 1];
    }
    size_t before = parts->n;
    if (rc == TBLD_OK) rc = tbld__clip_rect(xy, sizes, nr, rect, parts);
    if (rc == TBLD_OK && !tbld__grow((void **)cell, &capc, parts->n, sizeof **cell)) rc = TBLD_ENOMEM;
    for (size_t q = before; rc == TBLD_OK && q < parts->n; q++) (*cell)[q] = f;
  }
  free(xy), free(sizes);
  return rc;
}

/* Vertex ids of the parts' points (one per position, tbld__weld_map), into id (in gathering order); the
 * positions into out. */
static int share_points(const tbld__polys *parts, uint32_t *id, tbld__overlay *out) {
  size_t n = 0, nv = 0;
  for (size_t q = 0; q < parts->n; q++) n += parts->p[q].npts;
  double *xyz = tbld__malloc(3 * n + 3, sizeof(double));
  out->xy = tbld__malloc(2 * n + 2, sizeof(double));
  int rc = xyz && out->xy ? TBLD_OK : TBLD_ENOMEM;
  for (size_t q = 0, k = 0; rc == TBLD_OK && q < parts->n; q++)
    for (size_t i = 0; i < parts->p[q].npts; i++, k++)
      xyz[3 * k] = parts->p[q].xy[2 * i], xyz[3 * k + 1] = parts->p[q].xy[2 * i + 1], xyz[3 * k + 2] = 0;
  if (rc == TBLD_OK && n) rc = tbld__weld_map(xyz, n, id, &nv);
  for (size_t k = 0; rc == TBLD_OK && k < n; k++) out->xy[2 * id[k]] = xyz[3 * k], out->xy[2 * id[k] + 1] = xyz[3 * k + 1];
  out->nv = nv;
  free(xyz);
  return rc;
}

/* The edges of the parts' rings: each directed edge with the part on its left, paired with its reverse. */
static int pair_edges(tbld__overlay *out) {
  size_t n = out->ring_off[out->face_rings[out->nf]];
  tbld__hekey *k = tbld__malloc(n + 1, sizeof *k), *tmp = tbld__malloc(n + 1, sizeof *tmp);
  out->edge_uv = tbld__malloc(2 * n + 2, sizeof(uint32_t));
  out->edge_lr = tbld__malloc(2 * n + 2, sizeof(int32_t));
  int rc = k && tmp && out->edge_uv && out->edge_lr ? TBLD_OK : TBLD_ENOMEM;
  size_t m = 0;
  for (size_t f = 0; rc == TBLD_OK && f < out->nf; f++)
    for (size_t r = out->face_rings[f]; r < out->face_rings[f + 1]; r++)
      for (size_t i = out->ring_off[r]; i < out->ring_off[r + 1]; i++) {
        size_t j = i + 1 < out->ring_off[r + 1] ? i + 1 : out->ring_off[r];
        uint32_t u = out->ring_v[i], v = out->ring_v[j];
        if (u == v) continue;
        k[m].key = (uint64_t)(u < v ? u : v) << 32 | (u < v ? v : u);
        k[m++].he = (uint32_t)f << 1 | (u < v); /* the part, and whether it runs from the smaller end */
      }
  if (rc == TBLD_OK && m) rc = tbld__radix_sort(k, tmp, m) == TBLD_OK ? TBLD_OK : TBLD_ENOMEM;
  size_t ne = 0;
  for (size_t q = 0; rc == TBLD_OK && q < m; q++) {
    uint32_t a = (uint32_t)(k[q].key >> 32), b = (uint32_t)k[q].key, h = k[q].he;
    int paired = q + 1 < m && k[q + 1].key == k[q].key;
    uint32_t h2 = paired ? k[q + 1].he : 0;
    if (paired && !(h & 1)) { /* the left part is the one running a -> b */
      uint32_t t = h;
      h = h2, h2 = t;
    }
    out->edge_uv[2 * ne] = h & 1 ? a : b, out->edge_uv[2 * ne + 1] = h & 1 ? b : a;
    out->edge_lr[2 * ne] = (int32_t)(h >> 1), out->edge_lr[2 * ne + 1] = paired ? (int32_t)(h2 >> 1) : -1;
    ne++;
    q += paired;
  }
  out->ne = ne;
  free(k), free(tmp);
  return rc;
}

int tbld__overlay_cut(tbld_context *ctx, const tbld__overlay *o, const double *zc, const double rect[4],
                      tbld__overlay *out, double **zc_out) {
  memset(out, 0, sizeof *out);
  *zc_out = NULL;
  tbld__polys parts;
  memset(&parts, 0, sizeof parts);
  size_t *cell = NULL, npts = 0, nrings = 0;
  uint32_t *id = NULL;
  int rc = cut_cells(o, rect, &parts, &cell);
  if (rc == TBLD_EDEGENERATE)
    tbld__error(ctx, rc, "a building corner lies on a side of the tile (%.17g, %.17g, %.17g, %.17g): move the tiling "
                "by a little", rect[0], rect[1], rect[2], rect[3]);
  for (size_t q = 0; q < parts.n; q++) npts += parts.p[q].npts, nrings += parts.p[q].nrings;
  size_t nf = parts.n;
  if (rc == TBLD_OK) {
    id = tbld__malloc(npts + 1, sizeof *id);
    out->face_fp = tbld__malloc(nf + 1, sizeof(int32_t)), out->face_block = tbld__malloc(nf + 1, sizeof(int32_t));
    out->face_rings = tbld__malloc(nf + 1, sizeof(size_t)), out->ring_off = tbld__malloc(nrings + 1, sizeof(size_t));
    out->ring_v = tbld__malloc(npts + 1, sizeof(uint32_t)), out->face_tris = tbld__malloc(nf + 1, sizeof(size_t));
    *zc_out = tbld__malloc(nf + 1, sizeof(double));
    if (!id || !out->face_fp || !out->face_block || !out->face_rings || !out->ring_off || !out->ring_v ||
        !out->face_tris || !*zc_out)
      rc = TBLD_ENOMEM;
  }
  if (rc == TBLD_OK) rc = share_points(&parts, id, out);
  size_t ntri = 0, captri = 0, r = 0, k = 0;
  for (size_t q = 0; rc == TBLD_OK && q < nf; q++) {
    const tbld__poly *P = parts.p + q;
    out->face_fp[q] = o->face_fp[cell[q]], out->face_block[q] = o->face_block[cell[q]], (*zc_out)[q] = zc[cell[q]];
    out->face_rings[q] = r, out->face_tris[q] = ntri;
    size_t k0 = k;
    for (size_t j = 0; j < P->nrings; j++, r++) {
      out->ring_off[r] = k;
      for (size_t i = 0; i < P->sizes[j]; i++, k++) out->ring_v[k] = id[k];
    }
    uint32_t *t = NULL;
    size_t nt = 0;
    rc = tbld_shim_polygon_cdt(ctx, P->xy, P->sizes, P->nrings, &t, &nt);
    if (rc == TBLD_OK && !tbld__grow((void **)&out->tri, &captri, 3 * (ntri + nt), sizeof(uint32_t))) rc = TBLD_ENOMEM;
    for (size_t i = 0; rc == TBLD_OK && i < 3 * nt; i++) out->tri[3 * ntri + i] = id[k0 + t[i]];
    ntri += rc == TBLD_OK ? nt : 0;
    free(t);
  }
  if (rc == TBLD_OK) {
    out->nf = nf, out->nblocks = o->nblocks;
    out->face_rings[nf] = r, out->ring_off[r] = k, out->face_tris[nf] = ntri;
    rc = pair_edges(out);
  }
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "out of memory cutting the blocks at the tile's sides");
  if (rc != TBLD_OK) tbld__overlay_free(out), free(*zc_out), *zc_out = NULL;
  tbld__polys_free(&parts);
  free(cell), free(id);
  return rc;
}
