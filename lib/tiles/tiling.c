/* The tiling of a region: seams on the grid's sample lines, clear of footprint points; and the footprints a
 * tile needs (those meeting it, with every footprint they touch, transitively). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/versioned.h"
#include "../model/footprints_internal.h"
#include "../model/grid_internal.h"

struct tbld_tiling {
  size_t ni, nj;
  double *xs, *ys; /* ni + 1 and nj + 1 seam coordinates, the region's sides first and last */
};

/* Whether a value of sorted v[0..n) lies within clear of x. */
static int near_any(const double *v, size_t n, double x, double clear) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (v[mid] < x - clear) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && v[lo] <= x + clear;
}

/* The sample line nearest x that no footprint point is within clear of, searched both ways (dir 0) or only
 * towards dir; -1 when none is within 1000 lines. */
static long clear_line(double x, int dir, double g0, double gd, size_t gn, const double *pts, size_t npts,
                       double clear) {
  long i = dir > 0 ? (long)ceil((x - g0) / gd - 1e-9) : dir < 0 ? (long)floor((x - g0) / gd + 1e-9) : lround((x - g0) / gd);
  for (long step = 0; step < 1000; step++)
    for (int sgn = -1; sgn <= 1; sgn += 2) {
      if ((dir > 0 && sgn < 0 && step) || (dir < 0 && sgn > 0 && step)) continue;
      long c = i + sgn * step;
      if (c >= 0 && (size_t)c < gn && !near_any(pts, npts, g0 + (double)c * gd, clear)) return c;
    }
  return -1;
}

/* The seams of one axis: *out gets the region's sides (on sample lines, moved inwards) and the seams between. */
static int axis_seams(tbld_context *ctx, double lo, double hi, double size, double origin, double g0, double gd,
                      size_t gn, const double *pts, size_t npts, double clear, char name, double **out, size_t *n) {
  long a = clear_line(lo, 1, g0, gd, gn, pts, npts, clear), b = clear_line(hi, -1, g0, gd, gn, pts, npts, clear);
  if (a < 0 || b < 0 || b <= a)
    return tbld__error(ctx, TBLD_EINVAL, "the region's %c range %.3f to %.3f holds no two sample lines clear of the "
                       "footprints' corners (by %g m)", name, lo, hi, clear);
  lo = g0 + (double)a * gd, hi = g0 + (double)b * gd;
  double k0 = ceil((lo - origin) / size), k1 = floor((hi - origin) / size);
  size_t cap = (k1 >= k0 ? (size_t)(k1 - k0) + 1 : 0) + 2, m = 0;
  double *s = tbld__malloc(cap, sizeof(double));
  if (!s) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the seams");
  s[m++] = lo;
  for (double k = k0; k <= k1; k++) {
    double x = origin + k * size;
    if (!(x > lo + 0.5 * gd && x < hi - 0.5 * gd)) continue; /* on a side of the region: not a seam */
    long c = clear_line(x, 0, g0, gd, gn, pts, npts, clear);
    if (c < 0) {
      free(s);
      return tbld__error(ctx, TBLD_EINVAL, "no sample line near %c = %.3f is clear of the footprints' corners (by %g m)",
                         name, x, clear);
    }
    double cx = g0 + (double)c * gd;
    if (cx > s[m - 1] && cx < hi) s[m++] = cx;
  }
  s[m++] = hi;
  *out = s, *n = m - 1;
  return TBLD_OK;
}

static int tiling_body(tbld_context *ctx, const tbld_tiling_options *opts, const tbld_grid *grid,
                       const tbld_footprints *fp, tbld_tiling **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, grid, "grid is NULL: the seams lie on its sample lines");
  tbld_tiling_options o;
  int rc = tbld__take_tiling_options(ctx, opts, &o);
  if (rc != TBLD_OK) return rc;
  const tbld_grid_geometry *g = &grid->geom;
  double r[4] = {o.region[0], o.region[1], o.region[2], o.region[3]};
  if (r[0] == 0 && r[1] == 0 && r[2] == 0 && r[3] == 0)
    r[0] = g->x0, r[1] = g->y0, r[2] = g->x0 + (double)(g->nx - 1) * g->dx, r[3] = g->y0 + (double)(g->ny - 1) * g->dy;
  if (!(r[0] < r[2] && r[1] < r[3]) || !isfinite(r[0] + r[1] + r[2] + r[3]))
    return tbld__error(ctx, TBLD_EINVAL, "region (%g, %g, %g, %g) is empty or not finite", r[0], r[1], r[2], r[3]);
  if (!(o.tile_size > 0) || !isfinite(o.tile_size) || !isfinite(o.origin[0]) || !isfinite(o.origin[1]))
    return tbld__error(ctx, TBLD_EINVAL, "tile size %g m or origin (%g, %g) is not usable", o.tile_size, o.origin[0],
                       o.origin[1]);
  if (!(o.clearance >= 0)) return tbld__error(ctx, TBLD_EINVAL, "clearance %g m is negative", o.clearance);
  if ((r[2] - r[0]) / o.tile_size > 1e6 || (r[3] - r[1]) / o.tile_size > 1e6)
    return tbld__error(ctx, TBLD_EINVAL, "tile size %g m makes more than a million tiles along a side", o.tile_size);
  size_t np = 0;
  for (size_t i = 0; fp && i < fp->n; i++) np += tbld__footprint_npoints(fp->items + i);
  double *px = tbld__malloc(np + 1, sizeof(double)), *py = tbld__malloc(np + 1, sizeof(double));
  tbld_tiling *t = calloc(1, sizeof *t);
  if (!px || !py || !t) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for the tiling");
  for (size_t i = 0, k = 0; rc == TBLD_OK && fp && i < fp->n; i++)
    for (size_t q = 0; q < tbld__footprint_npoints(fp->items + i); q++, k++)
      px[k] = fp->items[i].xy[2 * q], py[k] = fp->items[i].xy[2 * q + 1];
  if (rc == TBLD_OK) qsort(px, np, sizeof *px, tbld__cmp_double), qsort(py, np, sizeof *py, tbld__cmp_double);
  if (rc == TBLD_OK)
    rc = axis_seams(ctx, r[0], r[2], o.tile_size, o.origin[0], g->x0, g->dx, g->nx, px, np, o.clearance, 'x', &t->xs, &t->ni);
  if (rc == TBLD_OK)
    rc = axis_seams(ctx, r[1], r[3], o.tile_size, o.origin[1], g->y0, g->dy, g->ny, py, np, o.clearance, 'y', &t->ys, &t->nj);
  free(px), free(py);
  if (rc != TBLD_OK) {
    tbld_tiling_free(t);
    return rc;
  }
  *out = t;
  return tbld__ok(ctx);
}

int tbld_tiling_new(tbld_context *ctx, const tbld_tiling_options *opts, const tbld_grid *grid, const tbld_footprints *fp,
                    tbld_tiling **out) {
  return TBLD__STAGE(ctx, "tiling", tiling_body(ctx, opts, grid, fp, out));
}

void tbld_tiling_free(tbld_tiling *t) {
  if (!t) return;
  free(t->xs), free(t->ys), free(t);
}

int tbld_tiling_count(tbld_context *ctx, const tbld_tiling *t, size_t *ni, size_t *nj) {
  TBLD_CHECK_ARG(ctx, t && ni && nj, "tiling, ni or nj is NULL");
  *ni = t->ni, *nj = t->nj;
  return tbld__ok(ctx);
}

int tbld_tiling_rect(tbld_context *ctx, const tbld_tiling *t, size_t i, size_t j, double rect[4]) {
  TBLD_CHECK_ARG(ctx, t && rect, "tiling or rect is NULL");
  if (i >= t->ni || j >= t->nj)
    return tbld__error(ctx, TBLD_EINVAL, "tile (%zu, %zu) is outside the tiling's %zu x %zu tiles", i, j, t->ni, t->nj);
  rect[0] = t->xs[i], rect[1] = t->ys[j], rect[2] = t->xs[i + 1], rect[3] = t->ys[j + 1];
  return tbld__ok(ctx);
}

typedef struct {
  double b[4];
  size_t i;
} box;

static int cmp_box(const void *a, const void *b) {
  const box *p = a, *q = b;
  return p->b[0] < q->b[0] ? -1 : p->b[0] > q->b[0] ? 1 : p->i < q->i ? -1 : p->i > q->i;
}

static size_t root(size_t *up, size_t a) {
  while (up[a] != a) a = up[a] = up[up[a]];
  return a;
}

int tbld_footprints_select(tbld_context *ctx, const tbld_footprints *fp, const double rect[4], double margin,
                           tbld_footprints **out, size_t *index) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, fp && rect, "footprints or rect is NULL");
  TBLD_CHECK_ARG(ctx, margin >= 0 && isfinite(margin), "margin must be a distance");
  size_t n = fp->n;
  box *B = tbld__malloc(n + 1, sizeof *B);
  size_t *up = tbld__malloc(n + 1, sizeof *up);
  uint8_t *want = tbld__calloc(n + 1, 1);
  tbld_footprints *s = NULL;
  int rc = B && up && want ? tbld_footprints_new(ctx, NULL, &s) : tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  for (size_t i = 0; rc == TBLD_OK && i < n; i++) {
    const tbld__footprint *f = fp->items + i;
    B[i].b[0] = B[i].b[1] = INFINITY, B[i].b[2] = B[i].b[3] = -INFINITY, B[i].i = i, up[i] = i;
    for (size_t k = 0; k < f->sizes[0]; k++) {
      const double *p = f->xy + 2 * k;
      B[i].b[0] = fmin(B[i].b[0], p[0] - margin), B[i].b[1] = fmin(B[i].b[1], p[1] - margin);
      B[i].b[2] = fmax(B[i].b[2], p[0] + margin), B[i].b[3] = fmax(B[i].b[3], p[1] + margin);
    }
  }
  if (rc == TBLD_OK) qsort(B, n, sizeof *B, cmp_box);
  for (size_t a = 0; rc == TBLD_OK && a < n; a++) /* boxes that meet: one group */
    for (size_t c = a + 1; c < n && B[c].b[0] <= B[a].b[2]; c++)
      if (B[c].b[1] <= B[a].b[3] && B[c].b[3] >= B[a].b[1]) up[root(up, B[a].i)] = root(up, B[c].i);
  for (size_t a = 0; rc == TBLD_OK && a < n; a++)
    if (B[a].b[0] <= rect[2] && B[a].b[2] >= rect[0] && B[a].b[1] <= rect[3] && B[a].b[3] >= rect[1])
      want[root(up, B[a].i)] = 1;
  for (size_t i = 0; rc == TBLD_OK && i < n; i++) {
    if (!want[root(up, i)]) continue;
    if (index) index[s->n] = i;
    if (tbld__footprints_append(s, fp->items + i) != TBLD_OK) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  if (rc == TBLD_OK && fp->crs && !(s->crs = tbld__strdup(fp->crs))) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  free(B), free(up), free(want);
  if (rc != TBLD_OK) {
    tbld_footprints_free(s);
    return rc;
  }
  *out = s;
  return tbld__ok(ctx);
}
