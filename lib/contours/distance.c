/* Distance from a point to the nearest contour segment of a given level: per level a bucket grid over its
 * segments, searched ring by ring until no nearer segment can be left. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ctin.h"

typedef struct {
  double level;
  uint32_t s;
} lseg;

static int lseg_cmp(const void *a, const void *b) {
  const lseg *p = a, *q = b;
  return p->level < q->level ? -1 : p->level > q->level ? 1 : (p->s < q->s ? -1 : p->s > q->s);
}

static int grid_build(tbld__level_grid *g, const double *ends) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t s = g->first; s < g->first + g->nseg; s++)
    for (int e = 0; e < 2; e++)
      for (int a = 0; a < 2; a++) {
        double c = ends[TBLD__SEG_STRIDE * s + 2 * e + a];
        lo[a] = fmin(lo[a], c), hi[a] = fmax(hi[a], c);
      }
  double w = fmax(hi[0] - lo[0], 1e-300), h = fmax(hi[1] - lo[1], 1e-300);
  double cell = fmax(sqrt(w * h / (double)g->nseg), fmax(w, h) / 1024.0); /* a few segments per cell */
  g->cell = cell, g->x0 = lo[0], g->y0 = lo[1];
  g->nx = (size_t)(w / cell) + 1, g->ny = (size_t)(h / cell) + 1;
  size_t nc = g->nx * g->ny;
  g->start = tbld__calloc(nc + 1, sizeof(size_t));
  if (!g->start) return TBLD_ENOMEM;
  for (int pass = 0; pass < 2; pass++) {
    for (size_t s = g->first; s < g->first + g->nseg; s++) {
      const double *a = ends + TBLD__SEG_STRIDE * s, *b = a + 2;
      size_t i0 = (size_t)((fmin(a[0], b[0]) - g->x0) / cell), i1 = (size_t)((fmax(a[0], b[0]) - g->x0) / cell);
      size_t j0 = (size_t)((fmin(a[1], b[1]) - g->y0) / cell), j1 = (size_t)((fmax(a[1], b[1]) - g->y0) / cell);
      if (i1 >= g->nx) i1 = g->nx - 1;
      if (j1 >= g->ny) j1 = g->ny - 1;
      for (size_t j = j0; j <= j1; j++)
        for (size_t i = i0; i <= i1; i++) {
          size_t c = j * g->nx + i;
          if (pass == 0) g->start[c + 1]++;
          else g->items[g->start[c]++] = (uint32_t)s;
        }
    }
    if (pass == 0) {
      for (size_t c = 0; c < nc; c++) g->start[c + 1] += g->start[c];
      g->items = tbld__malloc(g->start[nc] ? g->start[nc] : 1, sizeof(uint32_t));
      if (!g->items) return TBLD_ENOMEM;
    } else { /* start[c] was advanced to the start of c + 1: shift back */
      memmove(g->start + 1, g->start, nc * sizeof(size_t));
      g->start[0] = 0;
    }
  }
  return TBLD_OK;
}

int tbld__seg_index_build(tbld__seg_index *ix, const double *xy, const uint32_t *seg, const double *level,
                          size_t nseg) {
  memset(ix, 0, sizeof *ix);
  lseg *L = tbld__malloc(nseg + 1, sizeof *L);
  ix->ends = tbld__malloc(TBLD__SEG_STRIDE * (nseg + 1), sizeof(double));
  ix->lev = tbld__calloc(nseg + 1, sizeof *ix->lev);
  if (!L || !ix->ends || !ix->lev) {
    free(L);
    return TBLD_ENOMEM;
  }
  /* by level: runs of one level (the contours) sorted, then copied run by run */
  size_t nrun = 0;
  for (size_t s = 0; s < nseg; s++)
    if (!s || level[s] != level[s - 1]) L[nrun++] = (lseg){level[s], (uint32_t)s};
  qsort(L, nrun, sizeof *L, lseg_cmp);
  lseg *R = tbld__malloc(nseg + 1, sizeof *R);
  if (!R) {
    free(L);
    return TBLD_ENOMEM;
  }
  size_t k = 0;
  for (size_t r = 0; r < nrun; r++) {
    size_t s = L[r].s;
    do R[k++] = (lseg){level[s], (uint32_t)s};
    while (++s < nseg && level[s] == level[s - 1]);
  }
  free(L);
  L = R;
  ix->nseg = nseg;
  for (size_t i = 0; i < nseg; i++) {
    double *e = ix->ends + TBLD__SEG_STRIDE * i;
    memcpy(e, xy + 2 * (size_t)seg[2 * L[i].s], 2 * sizeof(double));
    memcpy(e + 2, xy + 2 * (size_t)seg[2 * L[i].s + 1], 2 * sizeof(double));
    double l2 = (e[2] - e[0]) * (e[2] - e[0]) + (e[3] - e[1]) * (e[3] - e[1]);
    e[4] = l2 > 0 ? 1 / l2 : 0; /* no division per distance */
    if (!i || L[i].level != L[i - 1].level) ix->lev[ix->nlev++] = (tbld__level_grid){L[i].level, 0, 0, 0, 0, 0, i, 0, NULL, NULL};
    ix->lev[ix->nlev - 1].nseg++;
  }
  free(L);
  for (size_t k = 0; k < ix->nlev; k++)
    if (grid_build(ix->lev + k, ix->ends) != TBLD_OK) return TBLD_ENOMEM;
  ix->all = (tbld__level_grid){0, 0, 0, 0, 0, 0, 0, nseg, NULL, NULL};
  if (nseg && grid_build(&ix->all, ix->ends) != TBLD_OK) return TBLD_ENOMEM;
  return TBLD_OK;
}

static double seg_dist2(const double *a, double x, double y) {
  double ux = a[2] - a[0], uy = a[3] - a[1];
  double t = ((x - a[0]) * ux + (y - a[1]) * uy) * a[4];
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  double dx = a[0] + t * ux - x, dy = a[1] + t * uy - y;
  return dx * dx + dy * dy;
}

static inline double min2(double a, double b) { return a < b ? a : b; }

/* How far f lies outside the cell [c, c + 1] (0 inside), in cells. */
static inline double outside(double c, double f) { return f < c ? c - f : f > c + 1 ? f - c - 1 : 0.0; }

/* The nearest segment of grid g to (x, y): its distance, and its index in *which (SIZE_MAX if none nearer than
 * bound, a known upper bound on the distance: bound is returned then). */
static double nearest_seg(const tbld__level_grid *g, const double *ends, double x, double y, double bound,
                          size_t *which) {
  double best = bound * bound; /* squared */
  *which = SIZE_MAX;
  long nx = (long)g->nx, ny = (long)g->ny;
  double fx = (x - g->x0) / g->cell, fy = (y - g->y0) / g->cell;
  long ci = (long)floor(fx), cj = (long)floor(fy);
  /* rings start where the grid does: a point outside it skips the empty rings */
  long dx = ci < 0 ? -ci : ci >= nx ? ci - nx + 1 : 0, dy = cj < 0 ? -cj : cj >= ny ? cj - ny + 1 : 0;
  long r0 = dx > dy ? dx : dy, rmax = r0 + (nx > ny ? nx : ny) + 1;
  for (long r = r0; r <= rmax; r++) {
    if (r > r0) { /* the cells left lie outside the square of rings up to r - 1: stop when none can be nearer */
      double gap = min2(min2(fx - (double)(ci - r + 1), (double)(ci + r) - fx),
                        min2(fy - (double)(cj - r + 1), (double)(cj + r) - fy)) * g->cell;
      if (gap > 0 && best <= gap * gap) break;
    }
    for (long j = cj - r; j <= cj + r; j++) {
      if (j < 0 || j >= ny) continue;
      double ey = outside((double)j, fy) * g->cell;
      if (ey * ey >= best) continue;
      long step = (r == 0 || j == cj - r || j == cj + r) ? 1 : 2 * r;
      for (long i = ci - r; i <= ci + r; i += step) {
        if (i < 0 || i >= nx) continue;
        double ex = outside((double)i, fx) * g->cell;
        if (ex * ex + ey * ey >= best) continue; /* the whole cell is farther than the best so far */
        size_t c = (size_t)j * g->nx + (size_t)i;
        for (size_t q = g->start[c]; q < g->start[c + 1]; q++) {
          double e = seg_dist2(ends + TBLD__SEG_STRIDE * (size_t)g->items[q], x, y);
          if (e < best) best = e, *which = g->items[q];
        }
      }
    }
  }
  return sqrt(best);
}

double tbld__seg_index_nearest_any(const tbld__seg_index *ix, double x, double y, double *level) {
  size_t s;
  double d = ix->nseg ? nearest_seg(&ix->all, ix->ends, x, y, INFINITY, &s) : INFINITY;
  *level = NAN;
  if (!ix->nseg || s == SIZE_MAX) return INFINITY;
  size_t lo = 0, hi = ix->nlev; /* the level whose run holds segment s */
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (ix->lev[mid].first <= s) lo = mid;
    else hi = mid;
  }
  *level = ix->lev[lo].level;
  return d;
}

void tbld__seg_index_nearest(const tbld__seg_index *ix, double x, double y, const double *levels, int nl,
                             const double *bound, tbld__seg_cache *cache, double *d) {
  for (int k = 0; k < nl; k++) {
    d[k] = INFINITY;
    size_t lo = 0, hi = ix->nlev; /* the level's grid by binary search */
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (ix->lev[mid].level < levels[k]) lo = mid + 1;
      else hi = mid;
    }
    if (lo == ix->nlev || ix->lev[lo].level != levels[k]) continue;
    double b = bound ? bound[k] : INFINITY;
    int c = -1; /* the segment nearest to the last point asked about at this level bounds the search too */
    for (int q = 0; cache && q < cache->n && c < 0; q++)
      if (cache->level[q] == levels[k]) c = q;
    if (c >= 0) b = fmin(b, sqrt(seg_dist2(ix->ends + TBLD__SEG_STRIDE * cache->seg[c], x, y)));
    size_t which;
    d[k] = nearest_seg(ix->lev + lo, ix->ends, x, y, b, &which);
    if (!cache || which == SIZE_MAX) continue; /* none nearer than the bound: a cached segment stays */
    if (c < 0) {
      c = cache->n < TBLD__SEG_CACHE ? cache->n++ : cache->next;
      cache->next = (c + 1) % TBLD__SEG_CACHE;
    }
    cache->level[c] = levels[k], cache->seg[c] = which;
  }
}

void tbld__seg_index_free(tbld__seg_index *ix) {
  for (size_t k = 0; ix->lev && k < ix->nlev; k++) free(ix->lev[k].start), free(ix->lev[k].items);
  free(ix->all.start), free(ix->all.items);
  free(ix->lev), free(ix->ends);
  memset(ix, 0, sizeof *ix);
}
