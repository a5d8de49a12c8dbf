/* Rounding slivers of a corefined shell: edges shorter than a few ulps collapsed, the faces they flatten
 * (and pairs of faces they fold onto each other) removed. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "ustar_internal.h"

typedef struct {
  uint32_t v[3]; /* sorted corners */
  size_t f;
} tri_key;

static int cmp_key(const void *a, const void *b) {
  const tri_key *p = a, *q = b;
  for (int k = 0; k < 3; k++)
    if (p->v[k] != q->v[k]) return p->v[k] < q->v[k] ? -1 : 1;
  return p->f < q->f ? -1 : p->f > q->f;
}

/* The parity of the permutation taking face t's corners to sorted order: faces on the same three vertices
 * with different parities are opposite (a fold), with the same parity duplicates. */
static int parity(const uint32_t *t) {
  int p = 0;
  if (t[0] > t[1]) p ^= 1;
  if (t[0] > t[2]) p ^= 1;
  if (t[1] > t[2]) p ^= 1;
  return p;
}

int tbld__ustar_clean(const tbld_mesh *in, tbld_mesh **out, size_t *collapsed) {
  *out = NULL, *collapsed = 0;
  double big = 1.0;
  for (size_t i = 0; i < 3 * in->nv; i++) big = fmax(big, fabs(in->xyz[i]));
  double eps = 1024 * DBL_EPSILON * big, eps2 = eps * eps;
  size_t *up = tbld__malloc(in->nv + 1, sizeof(size_t));
  if (!up) return TBLD_ENOMEM;
  for (size_t v = 0; v < in->nv; v++) up[v] = v;
  for (size_t f = 0; f < in->nt; f++)
    for (int k = 0; k < 3; k++) {
      uint32_t a = in->tri[3 * f + k], b = in->tri[3 * f + (k + 1) % 3];
      double d[3];
      tbld__sub(in->xyz + 3 * (size_t)a, in->xyz + 3 * (size_t)b, d);
      if (a == b || tbld__dot(d, d) > eps2) continue;
      size_t x = tbld__uf_find(up, a), y = tbld__uf_find(up, b);
      if (x == y) continue;
      if (x < y) up[y] = x; /* the lower index (its position) stays */
      else up[x] = y;
      ++*collapsed;
    }
  int rc = TBLD_OK;
  uint8_t *drop = NULL;
  uint32_t *map = NULL;
  tbld_mesh *m = NULL;
  if (!*collapsed) {
    size_t bad = 0;
    for (size_t f = 0; f < in->nt; f++) {
      const uint32_t *t = in->tri + 3 * f;
      bad += t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    }
    if (!bad) goto done; /* nothing to clean: *out stays NULL */
  }
  drop = tbld__calloc(in->nt + 1, 1), map = tbld__malloc(in->nv + 1, sizeof(uint32_t));
  if (!drop || !map) {
    rc = TBLD_ENOMEM;
    goto done;
  }
  size_t nall = 0, keep = 0, nv = 0;
  for (size_t f = 0; f < in->nt; f++) { /* faces flattened by a collapse go */
    size_t a = tbld__uf_find(up, in->tri[3 * f]), b = tbld__uf_find(up, in->tri[3 * f + 1]), c = tbld__uf_find(up, in->tri[3 * f + 2]);
    if (a == b || b == c || a == c) drop[f] = 1;
    else nall++;
  }
  /* the others on the same three vertices: opposite pairs (folds) cancel, copies go */
  tri_key *all = tbld__malloc(nall + 1, sizeof(tri_key));
  if (!all) {
    rc = TBLD_ENOMEM;
    goto done;
  }
  nall = 0;
  for (size_t f = 0; f < in->nt; f++) {
    if (drop[f]) continue;
    uint32_t *t = all[nall].v;
    for (int k = 0; k < 3; k++) t[k] = (uint32_t)tbld__uf_find(up, in->tri[3 * f + k]);
    all[nall++].f = f;
  }
  /* sort each key's corners, remembering the orientation */
  uint8_t *par = tbld__malloc(in->nt + 1, 1);
  if (!par) {
    free(all);
    rc = TBLD_ENOMEM;
    goto done;
  }
  for (size_t i = 0; i < nall; i++) {
    uint32_t *t = all[i].v;
    par[all[i].f] = (uint8_t)parity(t);
    for (int a = 0; a < 2; a++)
      for (int b = 0; b < 2 - a; b++)
        if (t[b] > t[b + 1]) {
          uint32_t s = t[b];
          t[b] = t[b + 1], t[b + 1] = s;
        }
  }
  qsort(all, nall, sizeof *all, cmp_key);
  for (size_t i = 0; i < nall;) { /* a run of faces on the same vertices: opposite pairs cancel, copies go */
    size_t j = i;
    while (j < nall && !memcmp(all[j].v, all[i].v, sizeof all[i].v)) j++;
    if (j - i > 1) {
      size_t n0 = 0, n1 = 0;
      for (size_t k = i; k < j; k++) par[all[k].f] ? n1++ : n0++;
      size_t keep0 = n0 > n1 ? 1 : 0, keep1 = n1 > n0 ? 1 : 0;
      for (size_t k = i; k < j; k++) {
        size_t *left = par[all[k].f] ? &keep1 : &keep0;
        if (*left) --*left;
        else drop[all[k].f] = 1;
      }
    }
    i = j;
  }
  free(all), free(par);
  for (size_t v = 0; v < in->nv; v++) map[v] = UINT32_MAX;
  for (size_t f = 0; f < in->nt; f++) {
    if (drop[f]) continue;
    keep++;
    for (int k = 0; k < 3; k++) {
      size_t r = tbld__uf_find(up, in->tri[3 * f + k]);
      if (map[r] == UINT32_MAX) map[r] = (uint32_t)nv++;
    }
  }
  if (!(m = tbld__mesh_alloc(nv, keep))) {
    rc = TBLD_ENOMEM;
    goto done;
  }
  for (size_t v = 0; v < in->nv; v++)
    if (map[v] != UINT32_MAX) memcpy(m->xyz + 3 * (size_t)map[v], in->xyz + 3 * v, 3 * sizeof(double));
  keep = 0;
  for (size_t f = 0; f < in->nt; f++) {
    if (drop[f]) continue;
    for (int k = 0; k < 3; k++) m->tri[3 * keep + k] = map[tbld__uf_find(up, in->tri[3 * f + k])];
    tbld__face_copy(m, keep++, in, f);
  }
  *out = m;
done:
  free(up), free(drop), free(map);
  return rc;
}
