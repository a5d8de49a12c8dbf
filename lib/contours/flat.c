/* Flat faces of the contour triangulation (all three corners on one level) removed: a point in each, inserted
 * in place, its height from the levels around it; again for what is left. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/topo.h"
#include "tin_internal.h"

static int flat(const tbld__ctin *T, size_t t) {
  const uint32_t *v = T->tri + 3 * t;
  return T->z[v[0]] == T->z[v[1]] && T->z[v[1]] == T->z[v[2]];
}

/* Where the point for flat face t goes: its circumcentre when that is well inside it, else the midpoint of its
 * longest free edge, else its centroid. */
static void flat_point(const tbld__ctin *T, size_t t, double *p) {
  const uint32_t *v = T->tri + 3 * t;
  const double *P[3] = {T->xy + 2 * (size_t)v[0], T->xy + 2 * (size_t)v[1], T->xy + 2 * (size_t)v[2]};
  double bx = P[1][0] - P[0][0], by = P[1][1] - P[0][1], cx = P[2][0] - P[0][0], cy = P[2][1] - P[0][1];
  double d = 2 * (bx * cy - by * cx);
  if (d > 0) { /* well inside: a barycentric coordinate of at least 0.1 each, so no sliver is made */
    double b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    p[0] = P[0][0] + (cy * b2 - by * c2) / d, p[1] = P[0][1] + (bx * c2 - cx * b2) / d;
    int inside = 1;
    for (int k = 0; k < 3 && inside; k++) {
      const double *u = P[(k + 1) % 3], *w = P[(k + 2) % 3];
      inside = (w[0] - u[0]) * (p[1] - u[1]) - (w[1] - u[1]) * (p[0] - u[0]) > 0.1 * d / 2;
    }
    if (inside) return;
  }
  int best = -1;
  double len = -1;
  for (int k = 0; k < 3; k++) {
    if (T->cons[t] >> k & 1) continue;
    const double *u = P[(k + 1) % 3], *w = P[(k + 2) % 3];
    double l = (u[0] - w[0]) * (u[0] - w[0]) + (u[1] - w[1]) * (u[1] - w[1]);
    if (l > len) len = l, best = k;
  }
  if (best >= 0) {
    const double *u = P[(best + 1) % 3], *w = P[(best + 2) % 3];
    p[0] = 0.5 * (u[0] + w[0]), p[1] = 0.5 * (u[1] + w[1]);
  } else {
    p[0] = (P[0][0] + P[1][0] + P[2][0]) / 3.0, p[1] = (P[0][1] + P[1][1] + P[2][1]) / 3.0;
  }
}

/* Points for the flat faces cand[0..n), largest circumcircle first. Faces whose circumcircle holds a point
 * chosen already (found by walking out from the face across free edges) will go when it is inserted, and are
 * skipped. face[i]: the face point i lies in (room for n); the points are in the order of their faces.
 * Returns how many were added, SIZE_MAX on OOM. */
static size_t pick(tbld__ctin *T, const uint32_t *cand, size_t n, uint32_t *face) {
  size_t before = T->np;
  tbld__hekey *F = tbld__malloc(n + 1, sizeof *F), *tmp = tbld__malloc(n + 1, sizeof *tmp); /* key: the bits of
                                                           the squared circumradius, inverted (largest first) */
  uint32_t *stack = tbld__malloc(T->nt + 1, sizeof *stack);
  uint8_t *taken = tbld__calloc(T->nt + 1, 1);
  int ok = F && tmp && stack && taken;
  for (size_t i = 0; ok && i < n; i++) {
    const uint32_t *v = T->tri + 3 * (size_t)cand[i];
    const double *a = T->xy + 2 * (size_t)v[0], *b = T->xy + 2 * (size_t)v[1], *c = T->xy + 2 * (size_t)v[2];
    double ab = (b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]);
    double bc = (c[0] - b[0]) * (c[0] - b[0]) + (c[1] - b[1]) * (c[1] - b[1]);
    double ca = (a[0] - c[0]) * (a[0] - c[0]) + (a[1] - c[1]) * (a[1] - c[1]);
    double area2 = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    double r2 = area2 != 0 ? ab * bc * ca / (4 * area2 * area2) : INFINITY; /* >= 0: its bits sort as it does */
    uint64_t bits;
    memcpy(&bits, &r2, sizeof bits);
    F[i] = (tbld__hekey){~bits, cand[i]};
  }
  ok = ok && tbld__radix_sort(F, tmp, n) == TBLD_OK;
  for (size_t i = 0; ok && i < n; i++) {
    size_t t = F[i].he;
    if (taken[t]) continue;
    double p[2];
    flat_point(T, t, p);
    size_t sp = 0; /* the faces this point will remove */
    taken[t] = 1;
    stack[sp++] = (uint32_t)t;
    while (sp) {
      uint32_t f = stack[--sp];
      for (int k = 0; k < 3; k++) {
        int64_t g = T->nbr[3 * (size_t)f + k];
        if (g < 0 || (T->cons[f] >> k & 1) || taken[g]) continue;
        const uint32_t *w = T->tri + 3 * (size_t)g;
        if (!tbld__in_circle(T->xy + 2 * (size_t)w[0], T->xy + 2 * (size_t)w[1], T->xy + 2 * (size_t)w[2], p)) continue;
        taken[g] = 1;
        stack[sp++] = (uint32_t)g;
      }
    }
    if (!tbld__ctin_add_point(T, p[0], p[1], NAN, TBLD__PT_INSERTED)) {
      ok = 0;
      break;
    }
    T->vreg[T->np - 1] = T->region[t];
    face[T->np - 1 - before] = (uint32_t)t;
  }
  size_t m = T->np - before; /* in face order (near in the plane, near in memory) for the insertion */
  if (ok && m > 1) {
    tbld__hekey *O = F; /* room for n >= m */
    double *xy = tbld__malloc(2 * m, sizeof *xy);
    uint32_t *vr = tbld__malloc(m, sizeof *vr);
    ok = xy && vr;
    for (size_t i = 0; ok && i < m; i++) O[i] = (tbld__hekey){face[i], (uint32_t)i};
    ok = ok && tbld__radix_sort(O, tmp, m) == TBLD_OK;
    if (ok) {
      memcpy(xy, T->xy + 2 * before, 2 * m * sizeof *xy), memcpy(vr, T->vreg + before, m * sizeof *vr);
      for (size_t i = 0; i < m; i++) {
        uint32_t j = O[i].he;
        face[i] = (uint32_t)O[i].key;
        T->xy[2 * (before + i)] = xy[2 * j], T->xy[2 * (before + i) + 1] = xy[2 * j + 1], T->vreg[before + i] = vr[j];
      }
    }
    free(xy), free(vr);
  }
  free(F), free(tmp), free(stack), free(taken);
  return ok ? m : SIZE_MAX;
}

/* For point first + i, in flat face face[i]: the face's level and the distance to its nearest corner on a
 * contour (a point of that level), which bounds the search for the level's nearest segment. */
static void hints(const tbld__ctin *T, size_t first, size_t n, const uint32_t *face, double *hint) {
  for (size_t i = 0; i < n; i++) {
    const uint32_t *v = T->tri + 3 * (size_t)face[i];
    const double *p = T->xy + 2 * (first + i);
    double b = INFINITY;
    for (int k = 0; k < 3; k++)
      if (T->kind[v[k]] >= 0) b = fmin(b, hypot(T->xy[2 * (size_t)v[k]] - p[0], T->xy[2 * (size_t)v[k] + 1] - p[1]));
    hint[2 * i] = T->z[v[0]], hint[2 * i + 1] = b;
  }
}

typedef struct {
  tbld__ctin *T;
  size_t first;
  const uint32_t *face;
  uint8_t *touched, *left;
} insert_job;

static int run_insert(void *u) {
  insert_job *j = u;
  return tbld__ctin_insert(j->T, j->first, j->face, j->touched, j->left);
}

int tbld__ctin_remove_flat(tbld_context *ctx, tbld__ctin *T, const tbld__seg_index *ix, int remove,
                           tbld_contour_terrain_report *r) {
  size_t n = 0, cap = 1024;
  uint32_t *cand = tbld__malloc(cap, sizeof *cand), *face = NULL;
  uint8_t *touched = NULL, *left = NULL;
  double *hint = NULL;
  int rc = cand ? TBLD_OK : TBLD_ENOMEM;
  for (size_t t = 0; rc == TBLD_OK && t < T->nt; t++) { /* the flat faces */
    if (!flat(T, t)) continue;
    if (n == cap) {
      uint32_t *q = realloc(cand, 2 * cap * sizeof *q);
      if (!q) rc = TBLD_ENOMEM;
      else cand = q, cap *= 2;
    }
    if (rc == TBLD_OK) cand[n++] = (uint32_t)t;
  }
  r->flat_found = r->flat_left = n;
  for (int round = 0; rc == TBLD_OK && remove && n && round < 4; round++) { /* points, heights, what is left */
    uint32_t *q = realloc(face, n * sizeof *q);
    if (!q) {
      rc = TBLD_ENOMEM;
      break;
    }
    face = q;
    size_t first = T->np, added = pick(T, cand, n, face), skipped = 0;
    if (added == SIZE_MAX) rc = TBLD_ENOMEM;
    if (rc != TBLD_OK || !added) break;
    free(touched), free(left);
    touched = tbld__calloc(T->nt + 2 * added + 1, 1), left = tbld__calloc(added + 1, 1);
    if (!touched || !left) rc = TBLD_ENOMEM;
    double *h = rc == TBLD_OK ? realloc(hint, 2 * added * sizeof *h) : NULL;
    if (!h) rc = TBLD_ENOMEM;
    else hint = h, hints(T, first, added, face, hint); /* before the insertion changes the faces */
    insert_job ij = {T, first, face, touched, left};
    if (rc == TBLD_OK) rc = tbld__ctin_heights(ctx, T, ix, first, hint, run_insert, &ij); /* side by side */
    if (rc != TBLD_OK) break;
    for (size_t i = 0; i < added; i++)
      if (left[i]) T->kind[first + i] = TBLD__PT_UNUSED, T->vreg[first + i] = UINT32_MAX, skipped++;
    r->inserted += added - skipped;
    size_t m = 0; /* flat now: old ones no point reached, and new ones (rounding, or points left out) */
    for (size_t i = 0; i < n; i++)
      if (!touched[cand[i]] && flat(T, cand[i])) cand[m++] = cand[i];
    for (size_t t = 0; t < T->nt && rc == TBLD_OK; t++) {
      if (!touched[t] || !flat(T, t)) continue;
      if (m == cap) {
        uint32_t *g = realloc(cand, 2 * cap * sizeof *g);
        if (!g) rc = TBLD_ENOMEM;
        else cand = g, cap *= 2;
      }
      if (rc == TBLD_OK) cand[m++] = (uint32_t)t;
    }
    r->flat_left = n = m;
  }
  free(cand), free(face), free(touched), free(left), free(hint);
  return rc;
}
