/* The ESRI ASCII grid reader (.asc): tolerant header, strict data, errors naming the line and the cell. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/grid_internal.h"
#include "io_internal.h"
#include "locale_c.h"

static int key_is(const char *t, size_t n, const char *key) { return strlen(key) == n && !strncasecmp(t, key, n); }

static int parse(tbld_context *ctx, const char *path, const tbld__blob *b, tbld_grid **out) {
  tbld__lex L = {b->data, b->data + b->size, 1};
  double ncols = -1, nrows = -1, x = NAN, y = NAN, cell = NAN, nodata = NAN;
  int xcenter = 0, ycenter = 0, have_nodata = 0;
  for (;;) { /* header lines: KEY VALUE, until the first line that starts with a number */
    tbld__lex_skip_empty(&L);
    if (L.p >= L.end) break;
    if (isdigit((unsigned char)*L.p) || *L.p == '-' || *L.p == '+' || *L.p == '.') break;
    const char *t;
    size_t n;
    size_t line = L.line;
    tbld__lex_token(&L, 0, &t, &n);
    double v;
    if (!tbld__lex_double(&L, &v) || !isfinite(v))
      return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: header key '%.*s' needs a finite number", path, line,
                         (int)(n > 40 ? 40 : n), t);
    if (key_is(t, n, "ncols")) ncols = v;
    else if (key_is(t, n, "nrows")) nrows = v;
    else if (key_is(t, n, "xllcorner")) x = v;
    else if (key_is(t, n, "xllcenter")) x = v, xcenter = 1;
    else if (key_is(t, n, "yllcorner")) y = v;
    else if (key_is(t, n, "yllcenter")) y = v, ycenter = 1;
    else if (key_is(t, n, "cellsize")) cell = v;
    else if (key_is(t, n, "nodata_value")) nodata = v, have_nodata = 1;
    else return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: unknown header key '%.*s'", path, line, (int)(n > 40 ? 40 : n), t);
    tbld__lex_skip_line(&L);
  }
  if (ncols < 0 || nrows < 0 || isnan(x) || isnan(y) || isnan(cell))
    return tbld__error(ctx, TBLD_EFORMAT, "%s: the header lacks one of ncols, nrows, xllcorner/xllcenter, "
                                          "yllcorner/yllcenter, cellsize", path);
  if (ncols != floor(ncols) || nrows != floor(nrows) || ncols < 2 || nrows < 2)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: ncols %g, nrows %g: need whole numbers, at least 2 x 2 samples", path,
                       ncols, nrows);
  if (ncols * nrows >= 4294967296.0) /* what a grid holds (tbld_grid_new) */
    return tbld__error(ctx, TBLD_EFORMAT, "%s: ncols %g x nrows %g = %.0f samples: a grid holds fewer than 2^32 "
                       "(4294967296)", path, ncols, nrows, ncols * nrows);
  if (!(cell > 0)) return tbld__error(ctx, TBLD_EFORMAT, "%s: cellsize %g must be positive", path, cell);
  tbld_grid_geometry geom = TBLD_GRID_GEOMETRY_INIT;
  geom.nx = (size_t)ncols;
  geom.ny = (size_t)nrows;
  geom.dx = geom.dy = cell;
  geom.x0 = xcenter ? x : x + 0.5 * cell;
  geom.y0 = ycenter ? y : y + 0.5 * cell;
  /* the data is nrows lines of ncols values: refuse a count that the file cannot hold before allocating */
  if (geom.nx * geom.ny > (b->size - (size_t)(L.p - b->data)) / 2 + 1)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: the header declares %zu x %zu values but the file is too short for them",
                       path, geom.nx, geom.ny);
  tbld_grid *g = NULL;
  int rc = tbld__grid_alloc(ctx, &geom, &g);
  if (rc == TBLD_EINVAL) { /* the header's geometry: name the file */
    char why[512];
    snprintf(why, sizeof why, "%s", tbld_context_errmsg(ctx));
    return tbld__error(ctx, TBLD_EFORMAT, "%s: %s", path, why);
  }
  if (rc != TBLD_OK) return rc;
  for (size_t r = 0; r < geom.ny; r++) { /* file rows run north to south */
    double *dst = g->z + (geom.ny - 1 - r) * geom.nx;
    for (size_t i = 0; i < geom.nx; i++) {
      tbld__lex_skip_empty(&L);
      double v;
      if (L.p >= L.end || !tbld__lex_double(&L, &v)) {
        tbld_grid_free(g);
        if (L.p >= L.end)
          return tbld__error(ctx, TBLD_EFORMAT, "%s: the data ends at row %zu, column %zu (%zu x %zu declared)", path,
                             r, i, geom.ny, geom.nx);
        return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: row %zu, column %zu is not a number", path, L.line, r, i);
      }
      if (have_nodata && v == nodata) {
        v = NAN;
        g->nvoid++;
      } else if (!isfinite(v) || fabs(v) > TBLD__MAX_ELEVATION) {
        tbld_grid_free(g);
        return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: row %zu, column %zu is %s (use NODATA_value for voids)",
                           path, L.line, r, i, isnan(v) ? "NaN" : isinf(v) ? "infinite" : "absurd for a height (beyond 1e7)");
      }
      dst[i] = v;
    }
  }
  tbld__lex_skip_empty(&L);
  if (L.p < L.end) {
    tbld_grid_free(g);
    return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: more values than the %zu x %zu the header declares", path,
                       L.line, geom.ny, geom.nx);
  }
  *out = g;
  return TBLD_OK;
}

int tbld_grid_read_asc(tbld_context *ctx, const char *path, tbld_grid **out) {
  TBLD_CHECK_ARG(ctx, path && out, "path or out is NULL");
  *out = NULL;
  tbld__blob b;
  int rc = tbld__load_file(ctx, path, &b);
  if (rc != TBLD_OK) return rc;
  locale_t old = tbld__use_c_locale();
  rc = parse(ctx, path, &b, out);
  tbld__restore_locale(old);
  free(b.data);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}
