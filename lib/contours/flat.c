/* Flat faces of the contour triangulation (all three corners on one level) removed: a point in each, inserted
 * in place, its height from the levels around it; again for what is left. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/topo.h"
#include "../shim/shim.h"
#include "ctin.h"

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

/* Points for the flat faces cand[0..n), largest circumcircle first, into xy (room for n points) and face (the
 * face each lies in), ordered by face (near in the plane, near in memory, for the insertion). Faces whose
 * circumcircle holds a point chosen already (found by walking out from the face across free edges) will go when
 * it is inserted, and are skipped. Reads the faces and the points' places only. Returns how many were chosen,
 * SIZE_MAX on OOM. */
static size_t choose(const tbld__ctin *T, const uint32_t *cand, size_t n, double *xy, uint32_t *face) {
  tbld__hekey *F = tbld__malloc(n + 1, sizeof *F), *tmp = tbld__malloc(n + 1, sizeof *tmp); /* key: the bits of
                                                           the squared circumradius, inverted (largest first) */
  uint32_t *stack = tbld__malloc(T->nt + 1, sizeof *stack);
  uint8_t *taken = tbld__calloc(T->nt + 1, 1);
  double *pxy = tbld__malloc(2 * n + 1, sizeof *pxy);
  int ok = F && tmp && stack && taken && pxy;
  size_t m = 0;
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
    double *p = pxy + 2 * m;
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
        if (!tbld_shim_in_circle(T->xy + 2 * (size_t)w[0], T->xy + 2 * (size_t)w[1], T->xy + 2 * (size_t)w[2], p)) continue;
        taken[g] = 1;
        stack[sp++] = (uint32_t)g;
      }
    }
    F[m++].key = t; /* F[0..m) is read already: it holds the faces now */
  }
  if (ok) { /* in face order */
    for (size_t i = 0; i < m; i++) tmp[i] = (tbld__hekey){F[i].key, (uint32_t)i};
    ok = tbld__radix_sort(tmp, F, m) == TBLD_OK;
    for (size_t i = 0; ok && i < m; i++) {
      uint32_t j = tmp[i].he;
      face[i] = (uint32_t)tmp[i].key, xy[2 * i] = pxy[2 * j], xy[2 * i + 1] = pxy[2 * j + 1];
    }
  }
  free(F), free(tmp), free(stack), free(taken), free(pxy);
  return ok ? m : SIZE_MAX;
}

/* The chosen points into the triangulation, each in its face's region. 0: out of memory. */
static int add_chosen(tbld__ctin *T, const double *xy, const uint32_t *face, size_t m) {
  for (size_t i = 0; i < m; i++) {
    if (!tbld__ctin_add_point(T, xy[2 * i], xy[2 * i + 1], NAN, TBLD__PT_INSERTED)) return 0;
    T->vreg[T->np - 1] = T->region[face[i]];
  }
  return 1;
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

/* Appends t to a growing face list. 0: out of memory. */
static int push(uint32_t **list, size_t *n, size_t *cap, uint32_t t) {
  if (!tbld__grow((void **)list, cap, *n + 1, sizeof **list)) return 0;
  (*list)[(*n)++] = t;
  return 1;
}

int tbld__ctin_flat_first(const tbld__ctin *T, int remove, tbld__flat_first *F) {
  memset(F, 0, sizeof *F);
  size_t capo = 0;
  for (size_t t = 0; t < T->nt; t++) {
    const uint32_t *v = T->tri + 3 * t;
    int open = T->kind[v[0]] == TBLD__PT_BOUNDARY || T->kind[v[1]] == TBLD__PT_BOUNDARY ||
               T->kind[v[2]] == TBLD__PT_BOUNDARY; /* its height comes with the regions */
    int ok = 1;
    if (open) ok = push(&F->open, &F->nopen, &capo, (uint32_t)t);
    else if (flat(T, t)) ok = push(&F->cand, &F->n, &F->cap, (uint32_t)t);
    if (!ok) return TBLD_ENOMEM;
  }
  if (!remove || !F->n) return TBLD_OK;
  F->xy = tbld__malloc(2 * F->n, sizeof *F->xy);
  F->face = tbld__malloc(F->n, sizeof *F->face);
  if (!F->xy || !F->face || (F->m = choose(T, F->cand, F->n, F->xy, F->face)) == SIZE_MAX) return TBLD_ENOMEM;
  return TBLD_OK;
}

void tbld__flat_first_free(tbld__flat_first *F) {
  free(F->cand), free(F->open), free(F->xy), free(F->face);
  memset(F, 0, sizeof *F);
}

int tbld__ctin_remove_flat(tbld_context *ctx, tbld__ctin *T, const tbld__seg_index *ix, int remove,
                           tbld__flat_first *F, tbld_contour_terrain_report *r) {
  uint32_t *cand = F->cand, *face = NULL;
  size_t n = F->n, cap = F->cap;
  F->cand = NULL, F->n = F->cap = 0;
  uint8_t *touched = NULL, *left = NULL;
  double *hint = NULL, *xy = NULL;
  int rc = TBLD_OK;
  for (size_t i = 0; i < F->nopen && rc == TBLD_OK; i++) /* flat with the boundary's heights: next round */
    if (flat(T, F->open[i]) && !push(&cand, &n, &cap, F->open[i])) rc = TBLD_ENOMEM;
  r->flat_found = r->flat_left = n;
  for (int round = 0; rc == TBLD_OK && remove && n && round < 4; round++) { /* points, heights, what is left */
    size_t first = T->np, added, skipped = 0;
    if (round == 0 && F->m) { /* chosen beside the regions */
      added = F->m;
      free(face), free(xy);
      face = F->face, xy = F->xy, F->face = NULL, F->xy = NULL;
    } else {
      uint32_t *q = realloc(face, n * sizeof *q);
      double *w = q ? realloc(xy, 2 * n * sizeof *w) : NULL;
      if (q) face = q;
      if (w) xy = w;
      added = q && w ? choose(T, cand, n, xy, face) : SIZE_MAX;
    }
    if (added == SIZE_MAX || !add_chosen(T, xy, face, added)) rc = TBLD_ENOMEM;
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
    for (size_t t = 0; t < T->nt && rc == TBLD_OK; t++)
      if (touched[t] && flat(T, t) && !push(&cand, &m, &cap, (uint32_t)t)) rc = TBLD_ENOMEM;
    r->flat_left = n = m;
  }
  free(cand), free(face), free(xy), free(touched), free(left), free(hint);
  return rc;
}
