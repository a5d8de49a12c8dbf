/* The contour set: creation from arrays, the growable builder the readers use, accessors and the CRS. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/builder.h"
#include "contours_internal.h"

void tbld_contours_free(tbld_contours *c) {
  if (!c) return;
  free(c->off), free(c->xyz), free(c->elev), free(c->closed), free(c->spots), free(c->crs);
  free(c);
}

size_t tbld_contours_count(tbld_context *ctx, const tbld_contours *c) {
  (void)ctx;
  return c ? c->n : 0;
}

const double *tbld_contours_points(tbld_context *ctx, const tbld_contours *c, size_t i, size_t *npoints) {
  (void)ctx;
  if (npoints) *npoints = 0;
  if (!c || i >= c->n) return NULL;
  if (npoints) *npoints = c->off[i + 1] - c->off[i];
  return c->xyz + 3 * c->off[i];
}

double tbld_contours_elevation(tbld_context *ctx, const tbld_contours *c, size_t i) {
  (void)ctx;
  return c && i < c->n ? c->elev[i] : NAN;
}

int tbld_contours_is_closed(tbld_context *ctx, const tbld_contours *c, size_t i) {
  (void)ctx;
  return c && i < c->n ? c->closed[i] : 0;
}

const double *tbld_contours_spots(tbld_context *ctx, const tbld_contours *c, size_t *nspots) {
  (void)ctx;
  if (nspots) *nspots = c ? c->nspots : 0;
  return c && c->nspots ? c->spots : NULL;
}

const char *tbld_contours_crs(tbld_context *ctx, const tbld_contours *c) {
  (void)ctx;
  return c ? c->crs : NULL;
}

int tbld_contours_set_crs(tbld_context *ctx, tbld_contours *c, const char *crs) {
  TBLD_CHECK_ARG(ctx, c, "contours is NULL");
  int rc = tbld__crs_replace(ctx, &c->crs, crs);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

/* ---- builder ---- */

int tbld__cb_init(tbld_context *ctx, tbld__cbuild *b) {
  memset(b, 0, sizeof *b);
  b->c = tbld__calloc(1, sizeof *b->c);
  if (!b->c || !tbld__grow((void **)&b->c->off, &b->cap_off, 1, sizeof(size_t))) {
    free(b->c);
    b->c = NULL;
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a contour set");
  }
  b->c->off[0] = 0; /* off has one entry more than elev and closed */
  return TBLD_OK;
}

int tbld__cb_point(tbld_context *ctx, tbld__cbuild *b, double x, double y, double z) {
  size_t at = b->c->off[b->c->n] + b->start;
  if (!tbld__grow((void **)&b->c->xyz, &b->cap_pts, at + 1, 3 * sizeof(double)))
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu contour points", at + 1);
  double *p = b->c->xyz + 3 * at;
  p[0] = x, p[1] = y, p[2] = z;
  b->start++;
  return TBLD_OK;
}

int tbld__cb_end(tbld_context *ctx, tbld__cbuild *b, double elev, int closed) {
  tbld_contours *c = b->c;
  if (!b->start) return TBLD_OK;
  void **const lines[] = {(void **)&c->elev, (void **)&c->closed};
  const size_t elem[] = {sizeof *c->elev, sizeof *c->closed};
  if (!tbld__grow((void **)&c->off, &b->cap_off, c->n + 2, sizeof *c->off) ||
      !tbld__grow_arrays(&b->cap_lines, c->n + 1, lines, elem, 2))
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu contours", c->n + 1);
  c->elev[c->n] = elev;
  c->closed[c->n] = (uint8_t)(closed != 0);
  c->off[c->n + 1] = c->off[c->n] + b->start;
  c->n++;
  b->start = 0;
  return TBLD_OK;
}

void tbld__cb_cancel(tbld__cbuild *b) { b->start = 0; }

int tbld__cb_spot(tbld_context *ctx, tbld__cbuild *b, double x, double y, double z) {
  tbld_contours *c = b->c;
  if (!tbld__grow((void **)&c->spots, &b->cap_spots, c->nspots + 1, 3 * sizeof(double)))
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu spot heights", c->nspots + 1);
  double *p = c->spots + 3 * c->nspots++;
  p[0] = x, p[1] = y, p[2] = z;
  return TBLD_OK;
}

tbld_contours *tbld__cb_finish(tbld__cbuild *b) {
  tbld_contours *c = b->c;
  b->c = NULL;
  if (!c->n) { /* elev/closed may never have been allocated */
    free(c->elev), free(c->closed);
    c->elev = tbld__malloc(1, sizeof(double));
    c->closed = tbld__malloc(1, 1);
  }
  if (!c->xyz) c->xyz = tbld__malloc(3, sizeof(double));
  if (!c->elev || !c->closed || !c->xyz) {
    tbld_contours_free(c);
    return NULL;
  }
  return c;
}

void tbld__cb_abort(tbld__cbuild *b) {
  tbld_contours_free(b->c);
  b->c = NULL;
}

int tbld_contours_new(tbld_context *ctx, size_t n, const size_t *npoints, const double *xy, const double *elev,
                      const uint8_t *closed, size_t nspots, const double *spots, tbld_contours **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, !n || (npoints && xy && elev), "npoints, xy or elev is NULL");
  TBLD_CHECK_ARG(ctx, !nspots || spots, "spots is NULL");
  tbld__cbuild b;
  int rc = tbld__cb_init(ctx, &b);
  size_t k = 0;
  for (size_t i = 0; i < n && rc == TBLD_OK; i++) {
    if (!isfinite(elev[i])) rc = tbld__error(ctx, TBLD_EINVAL, "contour %zu: elevation is not finite", i);
    if (rc == TBLD_OK && npoints[i] < 2)
      rc = tbld__error(ctx, TBLD_EINVAL, "contour %zu: %zu point(s); a contour needs 2 or more", i, npoints[i]);
    for (size_t j = 0; j < npoints[i] && rc == TBLD_OK; j++, k++) {
      if (!isfinite(xy[2 * k]) || !isfinite(xy[2 * k + 1]))
        rc = tbld__error(ctx, TBLD_EINVAL, "contour %zu, point %zu: coordinate is not finite", i, j);
      else rc = tbld__cb_point(ctx, &b, xy[2 * k], xy[2 * k + 1], elev[i]);
    }
    if (rc == TBLD_OK) rc = tbld__cb_end(ctx, &b, elev[i], closed ? closed[i] : 0);
  }
  for (size_t s = 0; s < nspots && rc == TBLD_OK; s++) {
    if (!isfinite(spots[3 * s]) || !isfinite(spots[3 * s + 1]) || !isfinite(spots[3 * s + 2]))
      rc = tbld__error(ctx, TBLD_EINVAL, "spot height %zu: a coordinate is not finite", s);
    else rc = tbld__cb_spot(ctx, &b, spots[3 * s], spots[3 * s + 1], spots[3 * s + 2]);
  }
  if (rc != TBLD_OK) {
    tbld__cb_abort(&b);
    return rc;
  }
  *out = tbld__cb_finish(&b);
  return *out ? tbld__ok(ctx) : tbld__error(ctx, TBLD_ENOMEM, "out of memory for a contour set");
}
