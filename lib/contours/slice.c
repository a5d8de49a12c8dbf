/* Mesh slicing into contour lines: a segment per triangle and level, joined through shared edges. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/contours_internal.h"

/* One segment: at level k, from the crossing on edge `from` to the crossing on edge `to`. */
typedef struct {
  int64_t k;
  uint64_t from, to;
  double p[2];    /* xy of the crossing on `from` */
  double q[2];    /* xy of the crossing on `to` */
} seg;

static int seg_cmp(const void *a, const void *b) {
  const seg *x = a, *y = b;
  if (x->k != y->k) return x->k < y->k ? -1 : 1;
  return x->from < y->from ? -1 : x->from > y->from;
}

static inline uint64_t edge_key(uint32_t a, uint32_t b) {
  return a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a;
}

/* Crossing of level L on edge a-b (one end below, the other at or above), computed from the lower index
 * so both faces of the edge get the same point. */
/* Where the level crosses edge a-b. A corner exactly at the level counts as above by eps (1e-4 of the
 * interval), so the crossing sits just off it: polylines never meet at a corner. */
static void crossing(const double *xyz, uint32_t a, uint32_t b, double L, double eps, double out[2]) {
  if (a > b) {
    uint32_t t = a;
    a = b, b = t;
  }
  const double *A = xyz + 3 * (size_t)a, *B = xyz + 3 * (size_t)b;
  double za = A[2] == L ? L + eps : A[2], zb = B[2] == L ? L + eps : B[2];
  double t = (L - za) / (zb - za);
  out[0] = A[0] + t * (B[0] - A[0]);
  out[1] = A[1] + t * (B[1] - A[1]);
}

static const seg *find_from(const seg *s, size_t n, int64_t k, uint64_t from) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (s[mid].k < k || (s[mid].k == k && s[mid].from < from)) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && s[lo].k == k && s[lo].from == from ? s + lo : NULL;
}

static int slice(tbld_context *ctx, const tbld_mesh *m, double z0, double dz, tbld_contours **out) {
  if (!(dz > 0) || !isfinite(dz) || !isfinite(z0))
    return tbld__error(ctx, TBLD_EINVAL, "contour interval %g must be positive and base %g finite", dz, z0);
  /* Count segments: triangle t crosses level L iff min z < L <= max z. */
  size_t nseg = 0;
  for (size_t t = 0; t < m->nt; t++) {
    const uint32_t *v = m->tri + 3 * t;
    double lo = m->xyz[3 * (size_t)v[0] + 2], hi = lo;
    for (int j = 1; j < 3; j++) {
      double z = m->xyz[3 * (size_t)v[j] + 2];
      lo = z < lo ? z : lo, hi = z > hi ? z : hi;
    }
    double kl = floor((lo - z0) / dz) + 1, kh = floor((hi - z0) / dz);
    if (kh - kl > 1e8) return tbld__error(ctx, TBLD_EINVAL, "interval %g gives more than 1e8 levels", dz);
    for (double k = kl; k <= kh; k++) nseg += z0 + k * dz > lo && z0 + k * dz <= hi;
  }
  seg *s = tbld__malloc(nseg, sizeof *s);
  uint8_t *used = tbld__calloc(nseg, 1);
  tbld_contours *c = calloc(1, sizeof *c);
  if (!s || !used || !c) goto nomem;
  size_t ns = 0;
  for (size_t t = 0; t < m->nt; t++) {
    const uint32_t *v = m->tri + 3 * t;
    double z[3], lo, hi;
    for (int j = 0; j < 3; j++) z[j] = m->xyz[3 * (size_t)v[j] + 2];
    lo = fmin(z[0], fmin(z[1], z[2])), hi = fmax(z[0], fmax(z[1], z[2]));
    double kl = floor((lo - z0) / dz) + 1, kh = floor((hi - z0) / dz);
    for (double k = kl; k <= kh; k++) {
      double L = z0 + k * dz;
      if (!(L > lo && L <= hi)) continue;
      int in = -1, outp = -1; /* CCW edges: below->above (in), above->below (out) */
      for (int j = 0; j < 3; j++) {
        int a_below = z[j] < L, b_below = z[(j + 1) % 3] < L;
        if (a_below && !b_below) in = j;
        if (!a_below && b_below) outp = j;
      }
      if (in < 0 || outp < 0) continue;
      seg *g = s + ns++;
      g->k = (int64_t)k;
      g->from = edge_key(v[outp], v[(outp + 1) % 3]);
      g->to = edge_key(v[in], v[(in + 1) % 3]);
      crossing(m->xyz, v[outp], v[(outp + 1) % 3], L, 1e-4 * dz, g->p);
      crossing(m->xyz, v[in], v[(in + 1) % 3], L, 1e-4 * dz, g->q);
    }
  }
  nseg = ns;
  qsort(s, nseg, sizeof *s, seg_cmp);
  /* A segment starts an open polyline when no segment of its level ends on its `from` edge. */
  uint8_t *has_pred = tbld__calloc(nseg, 1);
  if (!has_pred) goto nomem;
  for (size_t i = 0; i < nseg; i++) {
    const seg *n = find_from(s, nseg, s[i].k, s[i].to);
    if (n) has_pred[n - s] = 1;
  }
  c->off = tbld__malloc(nseg + 1, sizeof(size_t));
  c->elev = tbld__malloc(nseg + 1, sizeof(double));
  c->closed = tbld__malloc(nseg + 1, 1);
  c->xyz = tbld__malloc(3 * (2 * nseg + 1), sizeof(double)); /* at most one point more than segments per line */
  if (!c->off || !c->elev || !c->closed || !c->xyz) {
    free(has_pred);
    goto nomem;
  }
  size_t np = 0;
  c->off[0] = 0;
  for (int pass = 0; pass < 2; pass++) /* open polylines first, then the closed ones */
    for (size_t i = 0; i < nseg; i++) {
      if (used[i] || (pass == 0 && has_pred[i])) continue;
      double L = z0 + (double)s[i].k * dz;
      const seg *g = s + i;
      int closed = 0;
      for (;;) {
        used[g - s] = 1;
        double *p = c->xyz + 3 * np++;
        p[0] = g->p[0], p[1] = g->p[1], p[2] = L;
        const seg *n = find_from(s, nseg, g->k, g->to);
        if (n == s + i) {
          closed = 1;
          break;
        }
        if (!n || used[n - s]) {
          p = c->xyz + 3 * np++;
          p[0] = g->q[0], p[1] = g->q[1], p[2] = L;
          break;
        }
        g = n;
      }
      c->elev[c->n] = L;
      c->closed[c->n] = (uint8_t)closed;
      c->off[++c->n] = np;
    }
  free(has_pred);
  free(s), free(used);
  *out = c;
  return tbld__ok(ctx);
nomem:
  free(s), free(used);
  tbld_contours_free(c);
  return tbld__error(ctx, TBLD_ENOMEM, "out of memory slicing a mesh of %zu triangles", m->nt);
}

int tbld_mesh_slice(tbld_context *ctx, const tbld_mesh *m, double z0, double dz, tbld_contours **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, m, "mesh is NULL");
  return TBLD__STAGE(ctx, "slicing", slice(ctx, m, z0, dz, out));
}
