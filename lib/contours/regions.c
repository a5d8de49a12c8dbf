/* Regions between contours in the contour TIN: labelling, levels, up or down for one-level regions, and
 * the heights of the points that are not on a contour. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ctin.h"

int tbld__ctin_is_segment(const tbld__ctin *T, const tbld__clean *K, uint32_t a, uint32_t b) {
  if (a >= K->np || b >= K->np || T->kind[a] != T->kind[b] || T->kind[a] < 0) return 0;
  size_t i = (size_t)T->kind[a], lo = a < b ? a : b, hi = a < b ? b : a;
  return hi == lo + 1 || (K->closed[i] && lo == K->off[i] && hi == K->off[i + 1] - 1);
}

typedef struct {
  uint32_t a, b; /* regions */
  double level;
} link;

/* The direction region a must have, given neighbour b across level L; 0 if b tells nothing yet. */
static int implied(const tbld__ctin *T, uint32_t b, double L) {
  if (T->lo[b] < T->hi[b]) return T->lo[b] == L ? -1 : T->hi[b] == L ? +1 : 0;
  return -T->dir[b];
}

int tbld__ctin_regions(tbld_context *ctx, tbld__ctin *T, const tbld__clean *K, tbld_contour_terrain_report *r) {
  size_t nt = T->nt;
  free(T->region), free(T->lo), free(T->hi), free(T->dir), free(T->dmax), free(T->border), free(T->multi);
  T->region = tbld__malloc(nt ? nt : 1, sizeof(uint32_t));
  uint32_t *up = tbld__malloc(nt ? nt : 1, sizeof(uint32_t)); /* union-find: each component's smallest face */
  if (!T->region || !up) {
    free(up);
    return TBLD_ENOMEM;
  }
  for (size_t t = 0; t < nt; t++) up[t] = (uint32_t)t;
  for (size_t t = 0; t < nt; t++) /* faces joined across edges that are not constraints, in one sweep */
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * t + k];
      if (n <= (int64_t)t || (T->cons[t] >> k & 1)) continue;
      uint32_t a = (uint32_t)t, b = (uint32_t)n;
      while (up[a] != a) a = up[a] = up[up[a]];
      while (up[b] != b) b = up[b] = up[up[b]];
      if (a < b) up[b] = a;
      else if (b < a) up[a] = b;
    }
  size_t nreg = 0; /* numbered by their smallest face */
  for (size_t t = 0; t < nt; t++) {
    uint32_t a = up[t];
    while (up[a] != a) a = up[a];
    T->region[t] = a == t ? (uint32_t)nreg++ : T->region[a];
  }
  free(up);
  T->nreg = nreg;
  for (size_t v = K->np; v < T->np; v++) /* take_faces left a face per point off the contours: its region */
    if (T->vreg[v] != UINT32_MAX) T->vreg[v] = T->region[T->vreg[v]];
  T->lo = tbld__malloc(nreg + 1, sizeof(double));
  T->hi = tbld__malloc(nreg + 1, sizeof(double));
  T->dir = tbld__calloc(nreg + 1, 1);
  T->dmax = tbld__calloc(nreg + 1, sizeof(double));
  T->border = tbld__calloc(nreg + 1, 1);
  T->multi = tbld__calloc(nreg + 1, 1);
  size_t nl = 0, capl = 0;
  link *L = NULL;
  if (!T->lo || !T->hi || !T->dir || !T->dmax || !T->border || !T->multi) return TBLD_ENOMEM;
  for (size_t g = 0; g < nreg; g++) T->lo[g] = T->hi[g] = NAN;
  for (size_t t = 0; t < nt; t++) {
    uint32_t g = T->region[t];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * t + k];
      if (n < 0) T->border[g] = 1;
      if (!(T->cons[t] >> k & 1)) continue;
      uint32_t a = T->tri[3 * t + (k + 1) % 3], b = T->tri[3 * t + (k + 2) % 3];
      if (!tbld__ctin_is_segment(T, K, a, b)) continue;
      double lv = T->z[a];
      if (T->lo[g] < T->hi[g] && lv != T->lo[g] && lv != T->hi[g]) T->multi[g] = 1; /* a third level */
      if (isnan(T->lo[g]) || lv < T->lo[g]) T->lo[g] = lv;
      if (isnan(T->hi[g]) || lv > T->hi[g]) T->hi[g] = lv;
    }
  }
  /* Links across contours into one-level regions (the only ones whose side is to be found). */
  for (size_t t = 0; t < nt; t++) {
    uint32_t g = T->region[t];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * t + k];
      if (n < 0 || !(T->cons[t] >> k & 1)) continue;
      uint32_t h = T->region[n];
      if (h == g || !(T->lo[h] == T->hi[h]) || (nl && L[nl - 1].a == g && L[nl - 1].b == h)) continue;
      uint32_t a = T->tri[3 * t + (k + 1) % 3], b = T->tri[3 * t + (k + 2) % 3];
      if (!tbld__ctin_is_segment(T, K, a, b)) continue;
      if (!tbld__grow((void **)&L, &capl, nl + 1, sizeof *L)) {
        free(L);
        return TBLD_ENOMEM;
      }
      L[nl++] = (link){g, h, T->z[a]};
    }
  }
  /* Spot heights decide their region; other one-level regions follow their neighbours. */
  for (size_t v = K->np; v < T->np; v++) {
    uint32_t g = T->vreg[v];
    if (T->kind[v] != TBLD__PT_SPOT || g == UINT32_MAX || !(T->lo[g] == T->hi[g])) continue;
    if (!T->dir[g] && T->z[v] != T->lo[g]) T->dir[g] = T->z[v] > T->lo[g] ? 1 : -1;
  }
  size_t *first = tbld__calloc(nreg + 2, sizeof(size_t));
  uint32_t *queue = tbld__malloc(nreg + 1, sizeof(uint32_t));
  link *S = tbld__malloc(nl + 1, sizeof *S);
  if (!first || !queue || !S) {
    free(L), free(first), free(queue), free(S);
    return TBLD_ENOMEM;
  }
  for (size_t i = 0; i < nl; i++) first[L[i].a + 2]++; /* grouped by region (a counting sort) */
  for (size_t g = 0; g < nreg; g++) first[g + 2] += first[g + 1];
  for (size_t i = 0; i < nl; i++) S[first[L[i].a + 1]++] = L[i];
  free(L);
  L = S;
  size_t conflicts = 0, summits = 0, ambiguous = 0;
  for (size_t g = 0; g < nreg; g++) summits += T->lo[g] == T->hi[g];
  for (;;) {
    size_t qh = 0, qt = 0;
    for (size_t g = 0; g < nreg; g++)
      if (T->lo[g] < T->hi[g] || T->dir[g]) queue[qt++] = (uint32_t)g;
    while (qh < qt) { /* a region that knows its side tells its one-level neighbours theirs */
      uint32_t s = queue[qh++];
      for (size_t i = first[s]; i < first[s + 1]; i++) {
        uint32_t g = L[i].b;
        if (!(T->lo[g] == T->hi[g])) continue;
        int d = implied(T, s, L[i].level);
        if (!d) continue;
        if (!T->dir[g]) T->dir[g] = (int8_t)d, queue[qt++] = g;
        else if (T->dir[g] != d) conflicts++;
      }
    }
    size_t pick = SIZE_MAX; /* the rule: a region touching the boundary is below its level, else above */
    for (size_t g = 0; g < nreg && pick == SIZE_MAX; g++)
      if (T->lo[g] == T->hi[g] && !T->dir[g] && T->border[g]) pick = g;
    for (size_t g = 0; g < nreg && pick == SIZE_MAX; g++)
      if (T->lo[g] == T->hi[g] && !T->dir[g]) pick = g;
    if (pick == SIZE_MAX) break;
    T->dir[pick] = T->border[pick] ? -1 : 1;
    ambiguous++;
  }
  if (conflicts)
    tbld__log(ctx, TBLD_LOG_WARNING, "contours: %zu region neighbours disagree on up and down (a missing or wrong "
              "contour level?)", conflicts);
  r->regions = nreg, r->summits = summits, r->ambiguous = ambiguous;
  free(L), free(first), free(queue);
  return TBLD_OK;
}

typedef struct {
  tbld__ctin *T;
  const tbld__seg_index *ix;
  size_t first, n;
  double *dl;
  const double *hint;
  int (*beside)(void *);
  void *user;
} heights_job;

/* Upper bounds on the distances to levels lv[0..n) of point i: the hint's, for its level. */
static void bounds(const heights_job *H, size_t i, const double *lv, int n, double *b) {
  for (int k = 0; k < n; k++) b[k] = H->hint && H->hint[2 * i] == lv[k] ? H->hint[2 * i + 1] : INFINITY;
}

#define HEIGHTS_CHUNK 1024

/* Points of two-level regions get their height; one-level regions' points their distance to the level. */
static int distances(tbld_context *wctx, size_t job, void *user) {
  (void)wctx;
  heights_job *H = user;
  if (H->beside && job-- == 0) return H->beside(H->user); /* job 0: the caller's work beside */
  tbld__ctin *T = H->T;
  size_t end = (job + 1) * HEIGHTS_CHUNK < H->n ? (job + 1) * HEIGHTS_CHUNK : H->n;
  tbld__seg_cache cache; /* the points come in the order of their faces: neighbours one after the other */
  memset(&cache, 0, sizeof cache);
  for (size_t i = job * HEIGHTS_CHUNK; i < end; i++) {
    size_t v = H->first + i;
    uint32_t g = T->vreg[v];
    double x = T->xy[2 * v], y = T->xy[2 * v + 1];
    H->dl[i] = 0;
    if (T->kind[v] == TBLD__PT_SPOT || g == UINT32_MAX || isnan(T->lo[g])) continue;
    if (T->lo[g] < T->hi[g]) {
      double lv[2] = {T->lo[g], T->hi[g]}, d[2];
      if (T->multi[g]) { /* many levels (open contours end inside): the nearest contour and the nearer of
                            the levels next to it */
        double L1, d1 = tbld__seg_index_nearest_any(H->ix, x, y, &L1);
        double nb[2] = {L1 - T->interval, L1 + T->interval}, dn[2], bn[2];
        bounds(H, i, nb, 2, bn);
        tbld__seg_index_nearest(H->ix, x, y, nb, 2, bn, &cache, dn);
        int k = dn[1] < dn[0];
        if (isfinite(d1) && isfinite(dn[k]) && d1 + dn[k] > 0) {
          T->z[v] = L1 + (nb[k] - L1) * d1 / (d1 + dn[k]);
          continue;
        }
      }
      double b[2];
      bounds(H, i, lv, 2, b);
      tbld__seg_index_nearest(H->ix, x, y, lv, 2, b, &cache, d);
      double s = d[0] + d[1];
      T->z[v] = s > 0 && isfinite(s) ? lv[0] + (lv[1] - lv[0]) * d[0] / s : 0.5 * (lv[0] + lv[1]);
    } else {
      double b;
      bounds(H, i, &T->lo[g], 1, &b);
      tbld__seg_index_nearest(H->ix, x, y, &T->lo[g], 1, &b, &cache, &H->dl[i]);
    }
  }
  return TBLD_OK;
}

int tbld__ctin_heights(tbld_context *ctx, tbld__ctin *T, const tbld__seg_index *ix, size_t first,
                       const double *hint, int (*beside)(void *), void *user) {
  size_t n = T->np - first, ns = 0;
  double *dl = tbld__malloc(n ? n : 1, sizeof(double));
  uint32_t *spot = tbld__malloc(T->np + 1, sizeof(uint32_t));
  if (!dl || !spot) {
    free(dl), free(spot);
    return TBLD_ENOMEM;
  }
  for (size_t w = 0; w < T->np; w++)
    if (T->kind[w] == TBLD__PT_SPOT) spot[ns++] = (uint32_t)w;
  heights_job H = {T, ix, first, n, dl, hint, beside, user};
  int rc = tbld__parallel(ctx, (n + HEIGHTS_CHUNK - 1) / HEIGHTS_CHUNK + (beside != NULL), distances, &H);
  if (rc != TBLD_OK) {
    free(dl), free(spot);
    return rc;
  }
  for (size_t i = 0; i < n; i++) { /* one-level regions: the cap's extent */
    uint32_t g = T->vreg[first + i];
    if (g != UINT32_MAX && T->lo[g] == T->hi[g] && isfinite(dl[i]) && dl[i] > T->dmax[g]) T->dmax[g] = dl[i];
  }
  for (size_t i = 0; i < n; i++) {
    size_t v = first + i;
    uint32_t g = T->vreg[v];
    if (T->kind[v] == TBLD__PT_SPOT) continue;
    if (g == UINT32_MAX || isnan(T->lo[g])) { /* no contour around it (cannot happen with a contour inside) */
      T->z[v] = 0;
      continue;
    }
    if (T->lo[g] < T->hi[g]) continue;
    double x = T->xy[2 * v], y = T->xy[2 * v + 1], L = T->lo[g], best = INFINITY, zs = NAN;
    for (size_t q = 0; q < ns; q++) /* the nearest spot height in the region */
      if (T->vreg[spot[q]] == g) {
        size_t w = spot[q];
        double e = hypot(T->xy[2 * w] - x, T->xy[2 * w + 1] - y);
        if (e < best) best = e, zs = T->z[w];
      }
    if (!isnan(zs) && zs != L) {
      T->z[v] = L + (zs - L) * dl[i] / (dl[i] + best);
    } else {
      double u = T->dmax[g] > 0 ? fmin(1.0, dl[i] / T->dmax[g]) : 1.0;
      T->z[v] = L + (T->dir[g] ? T->dir[g] : 1) * 0.5 * T->interval * (2 * u - u * u);
    }
  }
  free(dl), free(spot);
  return TBLD_OK;
}
