/* Shared-chain simplification: contour vertices between corners dropped where the chain stays within tol. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "polyset.h"

/* Distance from p to the segment a b. */
static double seg_dist(const double *p, const double *a, const double *b) {
  double ab[3], ap[3];
  tbld__sub(b, a, ab), tbld__sub(p, a, ap);
  double l2 = tbld__dot(ab, ab), t = l2 > 0 ? tbld__dot(ap, ab) / l2 : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  double d[3] = {ap[0] - t * ab[0], ap[1] - t * ab[1], ap[2] - t * ab[2]};
  return tbld__norm(d);
}

/* Douglas-Peucker over chain v[0..n) (ends kept): keep[v[k]] = 0 for the vertices it drops. stack has room
 * for 2 n entries. */
static void simplify_chain(const tbld_mesh *m, const uint32_t *v, size_t n, double tol, uint8_t *keep, size_t *stack) {
  for (size_t k = 1; k + 1 < n; k++) keep[v[k]] = 0;
  size_t top = 0;
  stack[top++] = 0, stack[top++] = n - 1;
  while (top) {
    size_t hi = stack[--top], lo = stack[--top], worst = lo;
    double dmax = -1;
    const double *a = m->xyz + 3 * (size_t)v[lo], *b = m->xyz + 3 * (size_t)v[hi];
    for (size_t k = lo + 1; k < hi; k++) {
      double d = seg_dist(m->xyz + 3 * (size_t)v[k], a, b);
      if (d > dmax) dmax = d, worst = k;
    }
    if (dmax > tol) {
      keep[v[worst]] = 1;
      stack[top++] = lo, stack[top++] = worst, stack[top++] = worst, stack[top++] = hi;
    }
  }
}

int tbld__polyset_chains(const tbld_polyset *ps, const tbld_mesh *mesh, uint8_t *keep) {
  size_t nv = mesh->nv, total = ps->pt_off[ps->ncontours];
  uint32_t *occ = tbld__calloc(nv + 1, sizeof(uint32_t)), *npoly = tbld__calloc(nv + 1, sizeof(uint32_t));
  size_t *last = tbld__calloc(nv + 1, sizeof(size_t)), *stack = tbld__malloc(2 * total + 4, sizeof(size_t));
  uint8_t *fixed = tbld__calloc(nv + 1, 1), *done = tbld__calloc(nv + 1, 1);
  uint32_t *chain = tbld__malloc(total + 2, sizeof(uint32_t));
  double *vtol = tbld__malloc(nv + 1, sizeof(double)); /* the smallest tolerance of the polygons at a vertex */
  tbld__edges e;
  int rc = occ && npoly && last && stack && fixed && done && chain && vtol ? tbld__edges_build(mesh, &e) : TBLD_ENOMEM;
  if (rc != TBLD_OK) goto out;
  for (size_t k = 0; k < e.nedges; k++) /* the mesh border stays as it is */
    if (e.start[k + 1] - e.start[k] == 1) fixed[e.he[e.start[k]].key >> 32] = fixed[(uint32_t)e.he[e.start[k]].key] = 1;
  tbld__edges_free(&e);
  for (size_t v = 0; v < nv; v++) vtol[v] = INFINITY;
  for (size_t i = 0; i < ps->n; i++)
    for (size_t q = ps->pt_off[ps->contour_off[i]]; q < ps->pt_off[ps->contour_off[i + 1]]; q++) {
      uint32_t v = ps->pts[q];
      occ[v]++;
      vtol[v] = fmin(vtol[v], ps->tol[i]);
      if (last[v] != i + 1) last[v] = i + 1, npoly[v]++;
    }
  /* a vertex between exactly two polygons, once on each, may go; the others are corners */
  for (size_t v = 0; v < nv; v++) {
    keep[v] = 1;
    if (occ[v] && !(occ[v] == 2 && npoly[v] == 2)) fixed[v] = 1;
  }
  for (size_t c = 0; c < ps->ncontours; c++) {
    const uint32_t *p = ps->pts + ps->pt_off[c];
    size_t n = ps->pt_off[c + 1] - ps->pt_off[c], first = SIZE_MAX;
    for (size_t k = 0; k < n && first == SIZE_MAX; k++)
      if (fixed[p[k]]) first = k;
    if (first == SIZE_MAX) { /* a loop without corners: three of its points become ones (the first, the
                              * farthest from it and the farthest from the line of those two), so it stays a polygon */
      if (done[p[0]]) continue;
      size_t far = 0, third = 0;
      double dmax = -1;
      for (size_t k = 1; k < n; k++) {
        double d[3];
        tbld__sub(mesh->xyz + 3 * (size_t)p[k], mesh->xyz + 3 * (size_t)p[0], d);
        if (tbld__dot(d, d) > dmax) dmax = tbld__dot(d, d), far = k;
      }
      dmax = -1;
      for (size_t k = 1; k < n; k++) {
        double d = seg_dist(mesh->xyz + 3 * (size_t)p[k], mesh->xyz + 3 * (size_t)p[0], mesh->xyz + 3 * (size_t)p[far]);
        if (k != far && d > dmax) dmax = d, third = k;
      }
      fixed[p[0]] = fixed[p[far]] = fixed[p[third]] = 1;
      first = 0;
    }
    /* the chains between consecutive corners, each simplified once (its first inner vertex marks it) */
    for (size_t s = 0; s < n;) {
      size_t a = (first + s) % n, len = 1;
      chain[0] = p[a];
      while (s + len <= n) {
        uint32_t v = p[(first + s + len) % n];
        chain[len++] = v;
        if (fixed[v]) break;
      }
      if (len > 2 && !done[chain[1]]) {
        double tol = INFINITY;
        for (size_t k = 1; k + 1 < len; k++) tol = fmin(tol, vtol[chain[k]]);
        simplify_chain(mesh, chain, len, tol, keep, stack);
        for (size_t k = 1; k + 1 < len; k++) done[chain[k]] = 1;
      }
      s += len - 1;
    }
  }
out:
  free(occ), free(npoly), free(last), free(stack), free(fixed), free(done), free(chain), free(vtol);
  return rc;
}
