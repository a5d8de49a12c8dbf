/* Solids of a union touching along an edge or at a corner only, set apart: each fan of faces around such a
 * vertex gets its own copy of it, moved a little into its solid. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "ustar_internal.h"

#define RADIAL_MAX 8

/* The half-edges of one edge, paired: two opposite ones; around an edge four or more faces meet (solids
 * touching along it), each face running b -> a with the next one counter-clockwise around a -> b, which
 * runs a -> b: the wedge of solid between them. Returns the pairs (0 when they do not fit that pattern). */
static size_t radial_pairs(const tbld_mesh *m, const tbld__hekey *he, size_t n, uint32_t *pair) {
  if (n == 2) {
    uint32_t h = he[0].he, g = he[1].he;
    if (tbld__he_from(m, h) != tbld__he_to(m, g)) return 0;
    pair[0] = h, pair[1] = g;
    return 1;
  }
  if (n % 2 || n > RADIAL_MAX) return 0;
  uint32_t a = (uint32_t)(he[0].key >> 32), b = (uint32_t)he[0].key;
  double d[3], e1[3] = {1, 0, 0}, e2[3], ang[RADIAL_MAX];
  tbld__sub(m->xyz + 3 * (size_t)b, m->xyz + 3 * (size_t)a, d);
  tbld__normalize(d);
  if (fabs(d[0]) > 0.9) e1[0] = 0, e1[1] = 1;
  tbld__cross(d, e1, e2), tbld__normalize(e2), tbld__cross(e2, d, e1);
  uint32_t h[RADIAL_MAX];
  for (size_t k = 0; k < n; k++) {
    h[k] = he[k].he;
    uint32_t f = h[k] / 3, w = m->tri[3 * f] + m->tri[3 * f + 1] + m->tri[3 * f + 2] - a - b; /* the third corner */
    double r[3];
    tbld__sub(m->xyz + 3 * (size_t)w, m->xyz + 3 * (size_t)a, r);
    ang[k] = atan2(tbld__dot(r, e2), tbld__dot(r, e1));
  }
  for (size_t i = 1; i < n; i++) /* by angle around a -> b */
    for (size_t j = i; j > 0 && ang[j] < ang[j - 1]; j--) {
      double t = ang[j];
      ang[j] = ang[j - 1], ang[j - 1] = t;
      uint32_t u = h[j];
      h[j] = h[j - 1], h[j - 1] = u;
    }
  size_t np = 0;
  for (size_t k = 0; k < n; k++) {
    if (tbld__he_from(m, h[k]) != b) continue;
    uint32_t next = h[(k + 1) % n];
    if (tbld__he_from(m, next) != a) return 0;
    pair[2 * np] = h[k], pair[2 * np + 1] = next, np++;
  }
  return 2 * np == n ? np : 0;
}

/* Where two solids of a union touch along an edge or at a corner only, the union is not a 2-manifold: the
 * fans of faces around such a vertex (faces linked through edges with two opposite faces) each get their own
 * copy of it, moved gap into their solid (against the fan's angle-weighted normal). *moved: copies made. */
int tbld__unpinch(const tbld_mesh *m, double gap, tbld_mesh **out, size_t *moved) {
  *out = NULL, *moved = 0;
  tbld__edges e;
  size_t nc = 3 * m->nt, *up = tbld__malloc(nc + 1, sizeof(size_t)), *first = tbld__malloc(m->nv + 1, sizeof(size_t));
  uint32_t *copy = tbld__malloc(nc + 1, sizeof(uint32_t)), *nfans = tbld__calloc(m->nv + 1, sizeof(uint32_t));
  double *nrm = tbld__calloc(3 * nc + 1, sizeof(double));
  int rc = up && first && copy && nfans && nrm ? tbld__edges_build(m, &e) : TBLD_ENOMEM;
  if (rc != TBLD_OK) goto done;
  for (size_t c = 0; c < nc; c++) up[c] = c;
  for (size_t i = 0; i < e.nedges; i++) { /* corners across an edge, paired as below, are one fan at each end */
    size_t n = e.start[i + 1] - e.start[i];
    uint32_t pair[2 * RADIAL_MAX];
    size_t np = radial_pairs(m, e.he + e.start[i], n, pair);
    for (size_t q = 0; q < np; q++) {
      uint32_t h = pair[2 * q], g = pair[2 * q + 1];
      uint32_t hn = h - h % 3 + (h % 3 + 1) % 3, gn = g - g % 3 + (g % 3 + 1) % 3; /* corners at the far ends */
      size_t ends[2][2] = {{h, gn}, {hn, g}};
      for (int k = 0; k < 2; k++) {
        size_t x = tbld__uf_find(up, ends[k][0]), y = tbld__uf_find(up, ends[k][1]);
        if (x != y) up[x] = y;
      }
    }
  }
  tbld__edges_free(&e);
  for (size_t v = 0; v < m->nv; v++) first[v] = SIZE_MAX;
  for (size_t c = 0; c < nc; c++) { /* count the fans of each vertex; sum each fan's normal at its root */
    size_t r = tbld__uf_find(up, c), v = m->tri[c];
    if (r == c) nfans[v]++;
    double ang[3], n[3];
    tbld__tri_angles(m, c / 3, ang);
    tbld__tri_normal(m, c / 3, n);
    for (int k = 0; k < 3; k++) nrm[3 * r + k] += ang[c % 3] * n[k];
  }
  size_t nv = m->nv;
  for (size_t c = 0; c < nc; c++) /* the first fan of a vertex keeps its index, the others get new ones */
    if (tbld__uf_find(up, c) == c && nfans[m->tri[c]] > 1) {
      if (first[m->tri[c]] == SIZE_MAX) first[m->tri[c]] = c, copy[c] = m->tri[c];
      else copy[c] = (uint32_t)nv++;
    }
  tbld_mesh *o = nv <= UINT32_MAX ? tbld__mesh_alloc(nv, m->nt) : NULL;
  if (!o) {
    rc = TBLD_ENOMEM;
    goto done;
  }
  memcpy(o->xyz, m->xyz, 3 * m->nv * sizeof(double));
  tbld__faces_copy(o, 0, m, 0, m->nt);
  for (size_t c = 0; c < nc; c++) {
    size_t r = tbld__uf_find(up, c);
    uint32_t v = m->tri[c];
    if (nfans[v] < 2) {
      o->tri[c] = v;
      continue;
    }
    o->tri[c] = copy[r];
    if (r != c) continue;
    double *n = nrm + 3 * r;
    tbld__normalize(n);
    for (int k = 0; k < 3; k++) o->xyz[3 * (size_t)copy[r] + k] = m->xyz[3 * (size_t)v + k] - gap * n[k];
    ++*moved;
  }
  *out = o;
done:
  free(up), free(first), free(copy), free(nfans), free(nrm);
  return rc;
}

