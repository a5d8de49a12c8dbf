/* Snapping neighbouring footprints before the overlay: a point within tol of another footprint's point
 * takes its position, and one within tol of another footprint's edge is inserted into that edge, so
 * touching buildings share their walls exactly instead of leaving slivers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "solids.h"

typedef struct {
  double t, x, y;
  size_t at; /* index of the edge's first point in the footprint's copy */
} insertion;

typedef struct {
  size_t f;          /* footprint (in the copy) */
  size_t k;          /* point index in it */
} ref;

/* A uniform grid of cells holding references; CSR built in two passes. */
typedef struct {
  double x0, y0, cell;
  size_t nx, ny, *off;
  ref *items;
} hgrid;

static size_t clampi(double v, size_t n) { return v < 0 ? 0 : v >= (double)n ? n - 1 : (size_t)v; }

static void cells_of(const hgrid *g, double xa, double ya, double xb, double yb, size_t c[4]) {
  c[0] = clampi(floor((xa - g->x0) / g->cell), g->nx), c[1] = clampi(floor((ya - g->y0) / g->cell), g->ny);
  c[2] = clampi(floor((xb - g->x0) / g->cell), g->nx), c[3] = clampi(floor((yb - g->y0) / g->cell), g->ny);
}


/* The grid over all footprints' edges (by their first point), each in every cell its box grown by tol touches;
 * 0 on out of memory (g then holds nothing). */
static int grid_build(const tbld__footprint *fs, size_t n, double tol, hgrid *g) {
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  size_t total = 0;
  for (size_t f = 0; f < n; f++) {
    size_t m = tbld__footprint_npoints(fs + f);
    for (size_t k = 0; k < m; k++) {
      x0 = fmin(x0, fs[f].xy[2 * k]), x1 = fmax(x1, fs[f].xy[2 * k]);
      y0 = fmin(y0, fs[f].xy[2 * k + 1]), y1 = fmax(y1, fs[f].xy[2 * k + 1]);
    }
    total += m;
  }
  *g = (hgrid){x0 - tol, y0 - tol, fmax(tol * 200.0, sqrt((x1 - x0 + 1) * (y1 - y0 + 1) / (double)total) * 2), 0, 0,
               NULL, NULL};
  g->nx = (size_t)((x1 - x0 + 2 * tol) / g->cell) + 1, g->ny = (size_t)((y1 - y0 + 2 * tol) / g->cell) + 1;
  if (g->nx * g->ny > 4 * total + 64)
    g->cell *= sqrt((double)(g->nx * g->ny) / (double)(4 * total + 64)) + 1,
        g->nx = (size_t)((x1 - x0 + 2 * tol) / g->cell) + 1, g->ny = (size_t)((y1 - y0 + 2 * tol) / g->cell) + 1;
  g->off = tbld__calloc(g->nx * g->ny + 1, sizeof(size_t));
  if (!g->off) return 0;
  size_t *fill = NULL;
  for (int pass = 0; pass < 2; pass++) {
    for (size_t f = 0; f < n; f++) {
      size_t off = 0;
      for (size_t r = 0; r < fs[f].nrings; off += fs[f].sizes[r], r++)
        for (size_t k = 0; k < fs[f].sizes[r]; k++) {
          const double *a = fs[f].xy + 2 * (off + k), *b = fs[f].xy + 2 * (off + (k + 1) % fs[f].sizes[r]);
          size_t c[4];
          cells_of(g, fmin(a[0], b[0]) - tol, fmin(a[1], b[1]) - tol, fmax(a[0], b[0]) + tol, fmax(a[1], b[1]) + tol,
                   c);
          for (size_t cy = c[1]; cy <= c[3]; cy++)
            for (size_t cx = c[0]; cx <= c[2]; cx++) {
              size_t i = cy * g->nx + cx;
              if (pass == 0) g->off[i + 1]++;
              else g->items[fill[i]++] = (ref){f, off + k};
            }
        }
    }
    if (pass == 0) {
      for (size_t i = 0; i < g->nx * g->ny; i++) g->off[i + 1] += g->off[i];
      g->items = tbld__malloc(g->off[g->nx * g->ny] + 1, sizeof(ref));
      fill = tbld__malloc(g->nx * g->ny + 1, sizeof(size_t));
      if (!g->items || !fill) {
        free(g->off), free(g->items), free(fill);
        g->off = NULL, g->items = NULL;
        return 0;
      }
      memcpy(fill, g->off, g->nx * g->ny * sizeof(size_t));
    }
  }
  free(fill);
  return 1;
}

/* The references in the cell of point p. */
static const ref *cell_refs(const hgrid *g, const double *p, const ref **end) {
  size_t c[4];
  cells_of(g, p[0], p[1], p[0], p[1], c);
  *end = g->items + g->off[c[1] * g->nx + c[0] + 1];
  return g->items + g->off[c[1] * g->nx + c[0]];
}

/* Step 1: points onto nearby points of other footprints (the earlier footprint's position wins). */
static void snap_points(tbld__footprint *fs, size_t n, double tol, const hgrid *g) {
  for (size_t f = 1; f < n; f++) {
    size_t m = tbld__footprint_npoints(fs + f);
    for (size_t k = 0; k < m; k++) {
      double *p = fs[f].xy + 2 * k;
      const ref *end, *it = cell_refs(g, p, &end);
      for (; it < end; it++) {
        if (it->f >= f) continue;
        const double *q = fs[it->f].xy + 2 * it->k;
        if (fabs(q[0] - p[0]) <= tol && fabs(q[1] - p[1]) <= tol && hypot(q[0] - p[0], q[1] - p[1]) <= tol) {
          p[0] = q[0], p[1] = q[1];
          break;
        }
      }
    }
  }
}

/* The points to insert into other footprints' edges, and each one's footprint (insf). */
typedef struct {
  insertion *ins;
  size_t *insf, n, cap;
} insertions;

static int insertion_add(insertions *I, insertion x, size_t f) {
  void **const p[] = {(void **)&I->ins, (void **)&I->insf};
  const size_t elem[] = {sizeof *I->ins, sizeof *I->insf};
  if (!tbld__grow_arrays(&I->cap, I->n + 1, p, elem, 2)) return 0;
  I->ins[I->n] = x, I->insf[I->n++] = f;
  return 1;
}

/* Step 2: points within tol of another footprint's edge (away from its ends) found; 0 on out of memory. */
static int find_insertions(const tbld__footprint *fs, size_t n, double tol, const hgrid *g, insertions *I) {
  for (size_t f = 0; f < n; f++) {
    size_t m = tbld__footprint_npoints(fs + f);
    for (size_t k = 0; k < m; k++) {
      const double *p = fs[f].xy + 2 * k;
      const ref *end, *it = cell_refs(g, p, &end);
      for (; it < end; it++) {
        if (it->f == f) continue;
        const tbld__footprint *o = fs + it->f;
        size_t off = 0, r = 0;
        while (it->k >= off + o->sizes[r]) off += o->sizes[r++];
        const double *a = o->xy + 2 * it->k, *b = o->xy + 2 * (off + (it->k - off + 1) % o->sizes[r]);
        double ux = b[0] - a[0], uy = b[1] - a[1], L2 = ux * ux + uy * uy;
        if (L2 == 0) continue;
        double t = ((p[0] - a[0]) * ux + (p[1] - a[1]) * uy) / L2, L = sqrt(L2);
        if (t * L <= tol || (1 - t) * L <= tol) continue; /* near an end: step 1's business */
        double d = fabs((p[0] - a[0]) * uy - (p[1] - a[1]) * ux) / L;
        if (d > tol) continue;
        if (!insertion_add(I, (insertion){t, p[0], p[1], it->k}, it->f)) return 0;
      }
    }
  }
  return 1;
}

/* Rebuilds footprint f's rings with its insertions (cnt of them), each edge's in order along it; 0 on out of
 * memory. */
static int insert_into(tbld__footprint *fp, size_t f, insertions *I, size_t cnt) {
  size_t m = tbld__footprint_npoints(fp);
  double *nxy = tbld__malloc(2 * (m + cnt), sizeof(double));
  if (!nxy) return 0;
  size_t w = 0, off = 0;
  for (size_t r = 0; r < fp->nrings; r++) {
    size_t start = w, old = fp->sizes[r]; /* the ring's size before its insertions */
    for (size_t k = off; k < off + old; k++) {
      nxy[2 * w] = fp->xy[2 * k], nxy[2 * w + 1] = fp->xy[2 * k + 1], w++;
      for (;;) { /* the next insertion on edge k by increasing t */
        size_t best = SIZE_MAX;
        double bt = 2;
        for (size_t i = 0; i < I->n; i++)
          if (I->insf[i] == f && I->ins[i].at == k && I->ins[i].t < bt) bt = I->ins[i].t, best = i;
        if (best == SIZE_MAX) break;
        const double *prev = nxy + 2 * (w - 1);
        if (prev[0] != I->ins[best].x || prev[1] != I->ins[best].y)
          nxy[2 * w] = I->ins[best].x, nxy[2 * w + 1] = I->ins[best].y, w++;
        I->ins[best].at = SIZE_MAX;
      }
    }
    fp->sizes[r] = w - start;
    off += old;
  }
  free(fp->xy);
  fp->xy = nxy;
  return 1;
}

/* Points snapped together within one ring: one kept (the ring's closing repeat too). */
static void drop_repeats(tbld__footprint *fp) {
  size_t w = 0, off = 0;
  for (size_t r = 0; r < fp->nrings; r++) {
    size_t start = w, old = fp->sizes[r];
    for (size_t k = off; k < off + old; k++) {
      const double *p = fp->xy + 2 * k;
      if (w > start && fp->xy[2 * (w - 1)] == p[0] && fp->xy[2 * (w - 1) + 1] == p[1]) continue;
      fp->xy[2 * w] = p[0], fp->xy[2 * w + 1] = p[1], w++;
    }
    const double *first = fp->xy + 2 * start;
    while (w - start > 1 && fp->xy[2 * (w - 1)] == first[0] && fp->xy[2 * (w - 1) + 1] == first[1]) w--;
    fp->sizes[r] = w - start;
    off += old;
  }
}

int tbld__snap_footprints(tbld__footprint *fs, size_t n, double tol) {
  if (n < 2 || !(tol > 0)) return 1;
  hgrid g;
  if (!grid_build(fs, n, tol, &g)) return 0;
  snap_points(fs, n, tol, &g);
  insertions I = {NULL, NULL, 0, 0};
  int ok = find_insertions(fs, n, tol, &g, &I);
  for (size_t f = 0; f < n && ok; f++) {
    size_t cnt = 0;
    for (size_t i = 0; i < I.n; i++) cnt += I.insf[i] == f;
    if (cnt) ok = insert_into(fs + f, f, &I, cnt);
  }
  free(I.ins), free(I.insf), free(g.off), free(g.items);
  for (size_t f = 0; f < n && ok; f++) drop_repeats(fs + f);
  return ok;
}
