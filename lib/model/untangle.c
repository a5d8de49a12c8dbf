/* A ring that crosses or touches itself cut into simple loops there (a figure eight: its two lobes). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "footprints_internal.h"

typedef struct {
  double t, x, y; /* where along the segment (0..1), and the point */
  size_t id;      /* the crossing's number: the same on both segments */
} cut;

static int cmp_cut(const void *a, const void *b) {
  const cut *p = a, *q = b;
  return p->t < q->t ? -1 : p->t > q->t ? 1 : p->id < q->id ? -1 : p->id > q->id;
}

/* Where segments a0-a1 and b0-b1 cross strictly inside both: *s, *t along them. */
static int crossing(const double *a0, const double *a1, const double *b0, const double *b1, double *s, double *t) {
  double dx = a1[0] - a0[0], dy = a1[1] - a0[1], ex = b1[0] - b0[0], ey = b1[1] - b0[1];
  double den = dx * ey - dy * ex;
  if (den == 0) return 0;
  double fx = b0[0] - a0[0], fy = b0[1] - a0[1];
  *s = (fx * ey - fy * ex) / den, *t = (fx * dy - fy * dx) / den;
  return *s > 0 && *s < 1 && *t > 0 && *t < 1;
}

/* Room for need cuts. */
static int grow(cut **c, size_t **seg, size_t *cap, size_t need) {
  void **const p[] = {(void **)c, (void **)seg};
  const size_t elem[] = {sizeof **c, sizeof **seg};
  return tbld__grow_arrays(cap, need, p, elem, 2);
}

int tbld__ring_loops(const double *p, size_t n, double **out, size_t **sizes, size_t *nloops) {
  *out = NULL, *sizes = NULL, *nloops = 0;
  size_t ncut = 0, cap = 8, nx = 0; /* cuts; crossings */
  cut *c = malloc(cap * sizeof *c);
  size_t *seg = malloc(cap * sizeof *seg); /* the segment each cut lies on */
  int rc = c && seg ? TBLD_OK : TBLD_ENOMEM;
  for (size_t i = 0; rc == TBLD_OK && i < n; i++)
    for (size_t j = i + 2; rc == TBLD_OK && j < n; j++) {
      if (i == 0 && j == n - 1) continue; /* neighbours across the ring's start */
      double s, t;
      if (!crossing(p + 2 * i, p + 2 * ((i + 1) % n), p + 2 * j, p + 2 * ((j + 1) % n), &s, &t)) continue;
      if (!grow(&c, &seg, &cap, ncut + 2)) {
        rc = TBLD_ENOMEM;
        break;
      }
      double x = p[2 * i] + s * (p[2 * ((i + 1) % n)] - p[2 * i]), y = p[2 * i + 1] + s * (p[2 * ((i + 1) % n) + 1] - p[2 * i + 1]);
      size_t id = n + nx++;
      c[ncut] = (cut){s, x, y, id}, seg[ncut++] = i;
      c[ncut] = (cut){t, x, y, id}, seg[ncut++] = j;
    }
  /* a vertex on another segment (a touch) cuts it there; equal vertices are one point */
  for (size_t v = 0; rc == TBLD_OK && v < n; v++)
    for (size_t j = 0; rc == TBLD_OK && j < n; j++) {
      const double *a = p + 2 * j, *b = p + 2 * ((j + 1) % n), *q = p + 2 * v;
      if (j == v || (j + 1) % n == v) continue;
      double dx = b[0] - a[0], dy = b[1] - a[1], t = ((q[0] - a[0]) * dx + (q[1] - a[1]) * dy) / (dx * dx + dy * dy);
      if (!((q[0] - a[0]) * dy - (q[1] - a[1]) * dx == 0 && t > 0 && t < 1)) continue;
      if (!grow(&c, &seg, &cap, ncut + 1)) rc = TBLD_ENOMEM;
      else c[ncut] = (cut){t, q[0], q[1], v}, seg[ncut++] = j;
    }
  /* the ring with its cuts: ids n + k for crossing k (met twice), a touching vertex's own id */
  size_t m = n + ncut, top = 0, used = 0, *walk = NULL, *stack = NULL, *where = NULL;
  double *xy = NULL;
  if (rc == TBLD_OK) {
    walk = malloc(m * sizeof *walk), stack = malloc((m + 1) * sizeof *stack), where = malloc((n + nx + 1) * sizeof *where);
    xy = malloc(2 * (n + nx + 1) * sizeof *xy);
    *out = malloc(2 * (m + 1) * sizeof **out), *sizes = malloc((ncut + 2) * sizeof **sizes);
    if (!walk || !stack || !where || !xy || !*out || !*sizes) rc = TBLD_ENOMEM;
  }
  if (rc == TBLD_OK) {
    memcpy(xy, p, 2 * n * sizeof *xy);
    for (size_t k = 0; k < ncut; k++) xy[2 * c[k].id] = c[k].x, xy[2 * c[k].id + 1] = c[k].y;
    size_t w = 0;
    for (size_t i = 0; i < n; i++) { /* segment i's cuts in order along it; equal vertices one id */
      size_t same = i;
      for (size_t j = 0; j < i && same == i; j++)
        if (p[2 * j] == p[2 * i] && p[2 * j + 1] == p[2 * i + 1]) same = j;
      walk[w++] = same;
      size_t first = w;
      for (size_t k = 0; k < ncut; k++)
        if (seg[k] == i) walk[w] = k, w++;
      cut *tmp = malloc((w - first + 1) * sizeof *tmp);
      if (!tmp) {
        rc = TBLD_ENOMEM;
        break;
      }
      for (size_t k = first; k < w; k++) tmp[k - first] = c[walk[k]];
      qsort(tmp, w - first, sizeof *tmp, cmp_cut);
      for (size_t k = first; k < w; k++) walk[k] = tmp[k - first].id;
      free(tmp);
    }
    for (size_t v = 0; v < n + nx; v++) where[v] = SIZE_MAX;
    /* a point met again closes the loop since its first visit */
    for (size_t k = 0; rc == TBLD_OK && k <= m; k++) {
      size_t v = walk[k % m];
      if (k == m) v = walk[0];
      if (where[v] != SIZE_MAX) {
        size_t from = where[v], len = top - from;
        if (len >= 3) {
          for (size_t q = 0; q < len; q++) memcpy(*out + 2 * (used + q), xy + 2 * stack[from + q], 2 * sizeof(double));
          (*sizes)[(*nloops)++] = len, used += len;
        }
        for (size_t q = from + 1; q < top; q++) where[stack[q]] = SIZE_MAX;
        top = from + 1;
        continue;
      }
      where[v] = top, stack[top++] = v;
    }
  }
  free(c), free(seg), free(walk), free(stack), free(where), free(xy);
  if (rc != TBLD_OK) free(*out), free(*sizes), *out = NULL, *sizes = NULL, *nloops = 0;
  return rc;
}
