/* Polygons with holes cut by a rectangle, one side at a time: each ring cut into the chains inside, the chains
 * joined along the side in the order the crossings lie on it, whole rings kept or dropped, holes given to
 * the part that holds them. */
#include <stdlib.h>
#include <string.h>

#include "clip.h"
#include "../model/footprints_internal.h"

typedef struct {
  double along; /* the crossing's place along the line, times the direction the cut runs on it */
  size_t chain;
  int exit;     /* 1: where the chain leaves the half-plane (its last point); 0: where it enters */
} crossing;

typedef struct {
  double *xy;                  /* the chains' points, one after another */
  size_t n, cap;
  size_t *start, nch, capch;   /* chain k: points start[k] .. start[k + 1] */
  crossing *x;
  size_t nx, capx;
} chains;

void tbld__polys_free(tbld__polys *ps) {
  for (size_t i = 0; i < ps->n; i++) free(ps->p[i].xy), free(ps->p[i].sizes);
  free(ps->p);
  memset(ps, 0, sizeof *ps);
}

/* The point where segment p q meets coordinate a = c, from the segment's ends in (x, y) order. */
static void cross_point(const double *p, const double *q, int a, double c, double *out) {
  const double *u = p, *w = q;
  if (q[0] < p[0] || (q[0] == p[0] && q[1] < p[1])) u = q, w = p;
  double t = (c - u[a]) / (w[a] - u[a]);
  out[a] = c;
  out[1 - a] = u[1 - a] + t * (w[1 - a] - u[1 - a]);
}

static int push_point(chains *C, const double *p) {
  if (!tbld__grow((void **)&C->xy, &C->cap, 2 * (C->n + 1), sizeof(double))) return 0;
  C->xy[2 * C->n] = p[0], C->xy[2 * C->n + 1] = p[1];
  C->n++;
  return 1;
}

static int push_crossing(chains *C, double along, int exit) {
  if (!tbld__grow((void **)&C->x, &C->capx, C->nx + 1, sizeof *C->x)) return 0;
  C->x[C->nx++] = (crossing){along, C->nch, exit};
  return 1;
}

/* The chains of ring p (n points, d its sides: < 0 inside, > 0 outside, none 0) inside the half-plane. */
static int ring_chains(const double *p, const double *d, size_t n, int a, double c, double dir, chains *C) {
  size_t k0 = 0;
  while (d[k0] < 0) k0++;
  for (size_t j = 1; j <= n; j++) {
    size_t k = (k0 + j) % n, prev = (k0 + j - 1) % n;
    double q[2];
    if (d[prev] > 0 && d[k] < 0) { /* enters: a new chain */
      if (!tbld__grow((void **)&C->start, &C->capch, C->nch + 2, sizeof(size_t))) return 0;
      C->start[C->nch] = C->n;
      cross_point(p + 2 * prev, p + 2 * k, a, c, q);
      if (!push_crossing(C, dir * q[1 - a], 0) || !push_point(C, q) || !push_point(C, p + 2 * k)) return 0;
    } else if (d[prev] < 0 && d[k] < 0) {
      if (!push_point(C, p + 2 * k)) return 0;
    } else if (d[prev] < 0 && d[k] > 0) { /* leaves: the chain ends */
      cross_point(p + 2 * prev, p + 2 * k, a, c, q);
      if (!push_crossing(C, dir * q[1 - a], 1) || !push_point(C, q)) return 0;
      C->start[++C->nch] = C->n;
    }
  }
  return 1;
}

static int cmp_crossing(const void *x, const void *y) {
  const crossing *a = x, *b = y;
  return a->along < b->along ? -1 : a->along > b->along;
}

/* Appends a polygon with one ring of n points to out. */
static int add_piece(tbld__polys *out, const double *xy, size_t n) {
  if (!tbld__grow((void **)&out->p, &out->cap, out->n + 1, sizeof *out->p)) return 0;
  tbld__poly *q = out->p + out->n;
  q->xy = tbld__malloc(2 * n, sizeof(double));
  q->sizes = tbld__malloc(1, sizeof(size_t));
  if (!q->xy || !q->sizes) {
    free(q->xy), free(q->sizes);
    return 0;
  }
  memcpy(q->xy, xy, 2 * n * sizeof(double));
  q->sizes[0] = n, q->nrings = 1, q->npts = n;
  out->n++;
  return 1;
}

static int add_hole(tbld__poly *q, const double *xy, size_t n) {
  double *nxy = realloc(q->xy, 2 * (q->npts + n) * sizeof(double));
  if (!nxy) return 0;
  q->xy = nxy;
  size_t *ns = realloc(q->sizes, (q->nrings + 1) * sizeof(size_t));
  if (!ns) return 0;
  q->sizes = ns;
  memcpy(q->xy + 2 * q->npts, xy, 2 * n * sizeof(double));
  q->sizes[q->nrings++] = n, q->npts += n;
  return 1;
}

/* The loops made of the chains joined along the line: each exit goes on to the next crossing, an entry. */
static int join_chains(chains *C, tbld__polys *out) {
  qsort(C->x, C->nx, sizeof *C->x, cmp_crossing);
  size_t *next = tbld__malloc(C->nch + 1, sizeof(size_t));
  uint8_t *seen = tbld__calloc(C->nch + 1, 1);
  double *loop = tbld__malloc(2 * C->n + 2, sizeof(double));
  int rc = next && seen && loop ? TBLD_OK : TBLD_ENOMEM;
  for (size_t i = 0; rc == TBLD_OK && i < C->nx; i += 2) {
    if (i + 1 >= C->nx || !C->x[i].exit || C->x[i + 1].exit || !(C->x[i].along < C->x[i + 1].along) ||
        (i + 2 < C->nx && !(C->x[i + 1].along < C->x[i + 2].along)))
      rc = TBLD_EDEGENERATE;
    else
      next[C->x[i].chain] = C->x[i + 1].chain;
  }
  for (size_t s = 0; rc == TBLD_OK && s < C->nch; s++) {
    if (seen[s]) continue;
    size_t n = 0, k = s;
    do {
      seen[k] = 1;
      size_t len = C->start[k + 1] - C->start[k];
      memcpy(loop + 2 * n, C->xy + 2 * C->start[k], 2 * len * sizeof(double));
      n += len;
      k = next[k];
    } while (k != s && !seen[k]);
    if (k != s) rc = TBLD_EDEGENERATE;
    else if (n >= 3 && tbld__ring_area(loop, n) > 0 && !add_piece(out, loop, n)) rc = TBLD_ENOMEM;
  }
  free(next), free(seen), free(loop);
  return rc;
}

/* The parts of polygon P inside s * (p[a] - c) <= 0, appended to out. */
static int clip_half(const tbld__poly *P, int a, double c, int s, tbld__polys *out) {
  chains C;
  memset(&C, 0, sizeof C);
  double *d = tbld__malloc(P->npts + 1, sizeof(double));
  size_t first = out->n, nholes = 0, *holes = tbld__malloc(P->nrings + 1, sizeof(size_t));
  int rc = d && holes ? TBLD_OK : TBLD_ENOMEM;
  double dir = a == 0 ? s : -s; /* the cut runs along the line with the kept side on its left */
  size_t off = 0;
  for (size_t r = 0; rc == TBLD_OK && r < P->nrings; off += P->sizes[r], r++) {
    const double *p = P->xy + 2 * off;
    size_t n = P->sizes[r], in = 0, outside = 0;
    for (size_t k = 0; k < n; k++) {
      d[off + k] = s * (p[2 * k + a] - c);
      in += d[off + k] < 0, outside += d[off + k] > 0;
    }
    if (in + outside < n) rc = TBLD_EDEGENERATE; /* a point on the line */
    else if (outside == n && r == 0) break;       /* all of it outside */
    else if (outside == n) continue;
    else if (in == n && r == 0 && !add_piece(out, p, n)) rc = TBLD_ENOMEM;
    else if (in == n && r > 0) holes[nholes++] = r;
    else if (in < n && !ring_chains(p, d + off, n, a, c, dir, &C)) rc = TBLD_ENOMEM;
  }
  if (rc == TBLD_OK && C.nch) rc = join_chains(&C, out);
  /* the holes wholly inside go to the part that holds them */
  for (size_t h = 0; rc == TBLD_OK && h < nholes; h++) {
    size_t o = 0;
    for (size_t r = 0; r < holes[h]; r++) o += P->sizes[r];
    const double *p = P->xy + 2 * o;
    for (size_t q = first; q < out->n; q++)
      if (tbld__point_in_ring(out->p[q].xy, out->p[q].sizes[0], p[0], p[1])) {
        if (!add_hole(out->p + q, p, P->sizes[holes[h]])) rc = TBLD_ENOMEM;
        break;
      }
  }
  free(d), free(holes), free(C.xy), free(C.start), free(C.x);
  return rc;
}

int tbld__clip_rect(const double *xy, const size_t *sizes, size_t nrings, const double rect[4], tbld__polys *out) {
  tbld__polys cur, nxt;
  memset(&cur, 0, sizeof cur), memset(&nxt, 0, sizeof nxt);
  tbld__poly in = {(double *)(uintptr_t)xy, (size_t *)(uintptr_t)sizes, nrings, 0};
  for (size_t r = 0; r < nrings; r++) in.npts += sizes[r];
  static const int axis[4] = {0, 0, 1, 1}, sign[4] = {1, -1, 1, -1};
  static const int side[4] = {2, 0, 3, 1}; /* xmax, xmin, ymax, ymin */
  int rc = TBLD_OK;
  const tbld__poly *src = &in;
  size_t nsrc = 1;
  for (int l = 0; l < 4 && rc == TBLD_OK; l++) {
    for (size_t i = 0; i < nsrc && rc == TBLD_OK; i++) rc = clip_half(src + i, axis[l], rect[side[l]], sign[l], &nxt);
    tbld__polys_free(&cur);
    cur = nxt, memset(&nxt, 0, sizeof nxt);
    src = cur.p, nsrc = cur.n;
  }
  for (size_t i = 0; rc == TBLD_OK && i < cur.n; i++) {
    if (!tbld__grow((void **)&out->p, &out->cap, out->n + 1, sizeof *out->p)) rc = TBLD_ENOMEM;
    else out->p[out->n++] = cur.p[i], cur.p[i].xy = NULL, cur.p[i].sizes = NULL;
  }
  tbld__polys_free(&cur), tbld__polys_free(&nxt);
  return rc;
}
