/* Contour files: the plain text reader (our format and bare "x y z" blocks) and the reader dispatcher. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/contours_internal.h"
#include "io_internal.h"
#include "locale_c.h"
#include "../core/versioned.h"

/* The numbers of one line (up to 3 wanted): count read, -1 if something else is on the line. */
static int numbers(tbld__lex *L, double v[4]) {
  int n = 0;
  for (;;) {
    tbld__lex_blank(L, 1);
    while (L->p < L->end && *L->p == ',') L->p++, tbld__lex_blank(L, 1);
    if (tbld__lex_eol(L)) return n;
    if (n == 4) return -1;
    char *e;
    v[n] = strtod(L->p, &e);
    if (e == L->p || e > L->end || (e < L->end && !isspace((unsigned char)*e) && *e != ',')) return -1;
    L->p = e;
    n++;
  }
}

typedef struct {
  size_t n, expect, line;   /* points so far, points announced (0: a bare block), line of the block's start */
  double elev;
  int closed, header;
} block;

static int end_block(tbld_context *ctx, const char *path, tbld__cbuild *b, block *k) {
  int rc = TBLD_OK;
  if (k->header && k->n != k->expect)
    rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: the polyline announces %zu points and has %zu", path, k->line,
                     k->expect, k->n);
  else if (!k->header && k->n == 1) { /* a lone point is a spot height */
    const double *p = b->c->xyz + 3 * b->c->off[b->c->n];
    double x = p[0], y = p[1], z = p[2];
    tbld__cb_cancel(b);
    rc = tbld__cb_spot(ctx, b, x, y, z);
  } else if (k->n) rc = tbld__cb_end(ctx, b, k->elev, k->closed);
  memset(k, 0, sizeof *k);
  return rc;
}

int tbld__read_contours_text(tbld_context *ctx, const char *path, const char *data, size_t size, tbld__cbuild *b) {
  tbld__lex L = {data, data + size, 1};
  block k = {0};
  int rc = TBLD_OK;
  while (rc == TBLD_OK && L.p < L.end) {
    tbld__lex_blank(&L, 1);
    size_t line = L.line;
    if (tbld__lex_eol(&L)) { /* a blank line ends a bare block */
      if (!k.header) rc = end_block(ctx, path, b, &k);
      tbld__lex_skip_line(&L);
      continue;
    }
    if (isalpha((unsigned char)*L.p) && strncasecmp(L.p, "nan", 3) && strncasecmp(L.p, "inf", 3)) {
      const char *t;
      size_t n;
      tbld__lex_token(&L, 1, &t, &n);
      double v[4];
      if (tbld__tok_is(t, n, "END") || tbld__tok_is(t, n, "end")) {
        rc = end_block(ctx, path, b, &k);
      } else if (tbld__tok_is(t, n, "polyline")) {
        if ((rc = end_block(ctx, path, b, &k)) != TBLD_OK) break;
        long long np;
        const char *w = NULL;
        size_t wn = 0;
        if (!tbld__lex_int(&L, &np) || np < 2 || !tbld__lex_double(&L, &k.elev) || !isfinite(k.elev) ||
            !tbld__lex_token(&L, 1, &w, &wn) || !(tbld__tok_is(w, wn, "open") || tbld__tok_is(w, wn, "closed")))
          rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: want 'polyline <points >= 2> <elevation> open|closed'", path, line);
        k.header = 1, k.expect = (size_t)np, k.closed = w && tbld__tok_is(w, wn, "closed"), k.line = line;
      } else if (tbld__tok_is(t, n, "spot")) {
        if (numbers(&L, v) != 3 || !isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]))
          rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: want 'spot x y z' with finite numbers", path, line);
        else rc = tbld__cb_spot(ctx, b, v[0], v[1], v[2]);
      } else {
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: unexpected '%.*s' (want x y z, polyline, spot or END)", path,
                         line, (int)(n > 40 ? 40 : n), t);
      }
      tbld__lex_skip_line(&L);
      continue;
    }
    double v[4];
    int got = numbers(&L, v);
    if (got != 3) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: want three numbers 'x y z'", path, line);
      break;
    }
    if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2])) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a coordinate is not a finite number", path, line);
      break;
    }
    if (k.header && k.n == k.expect) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: more points than the polyline of line %zu announces", path,
                       line, k.line);
      break;
    }
    if (!k.n && !k.header) k.elev = v[2], k.line = line;
    if (!k.header && v[2] != k.elev) {
      rc = tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: z = %.17g differs from %.17g, the elevation of the contour "
                       "started on line %zu (one contour, one elevation)", path, line, v[2], k.elev, k.line);
      break;
    }
    rc = tbld__cb_point(ctx, b, v[0], v[1], k.header ? k.elev : v[2]);
    k.n++;
    tbld__lex_skip_line(&L);
  }
  if (rc == TBLD_OK) rc = end_block(ctx, path, b, &k);
  return rc;
}

static int format_of(const char *path) {
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return TBLD_CONTOURS_AUTO;
  if (!strcasecmp(dot, ".dxf")) return TBLD_CONTOURS_DXF;
  if (!strcasecmp(dot, ".txt") || !strcasecmp(dot, ".xyz")) return TBLD_CONTOURS_TEXT;
  return TBLD_CONTOURS_OGR;
}

static int contours_body(tbld_context *ctx, const char *path, const tbld_contours_read_options *opts,
                         tbld_contours **out) {
  TBLD_CHECK_ARG(ctx, path && out, "path or out is NULL");
  *out = NULL;
  tbld_contours_read_options o;
  if (tbld__take_contours_read_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  int fmt = o.format == TBLD_CONTOURS_AUTO ? format_of(path) : o.format;
  if (fmt == TBLD_CONTOURS_GEOJSON) fmt = TBLD_CONTOURS_OGR;
  if (fmt == TBLD_CONTOURS_AUTO)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: no extension to tell the contour format by (name it .dxf, .txt, or a "
                       "vector file GDAL reads: .shp, .gpkg, .gml, .geojson)", path);
  if (fmt != TBLD_CONTOURS_DXF && fmt != TBLD_CONTOURS_TEXT && fmt != TBLD_CONTOURS_OGR)
    return tbld__error(ctx, TBLD_EINVAL, "%s: contour format %d is none of TBLD_CONTOURS_DXF, _TEXT, _OGR, _GEOJSON",
                       path, fmt);
  tbld__cbuild b;
  int rc = tbld__cb_init(ctx, &b);
  if (rc != TBLD_OK) return rc;
  if (fmt == TBLD_CONTOURS_OGR) {
    rc = tbld__read_contours_ogr(ctx, path, o.layer, o.elev_attr, &b);
  } else {
    tbld__blob blob;
    rc = tbld__load_file(ctx, path, &blob);
    if (rc == TBLD_OK) {
      locale_t old = tbld__use_c_locale();
      rc = fmt == TBLD_CONTOURS_DXF ? tbld__read_contours_dxf(ctx, path, blob.data, blob.size, o.layer, &b)
                                    : tbld__read_contours_text(ctx, path, blob.data, blob.size, &b);
      tbld__restore_locale(old);
      free(blob.data);
    }
  }
  if (rc == TBLD_OK && !b.c->n)
    rc = tbld__error(ctx, TBLD_EFORMAT, "%s: no contour line in the file%s", path, b.c->nspots ? " (only spot heights)" : "");
  if (rc != TBLD_OK) {
    tbld__cb_abort(&b);
    return rc;
  }
  *out = tbld__cb_finish(&b);
  if (!*out) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", path);
  if (fmt != TBLD_CONTOURS_OGR) { /* a .prj beside the file gives the CRS, as for ASCII grids */
    (*out)->crs = tbld__read_prj(ctx, path);
  }
  return tbld__ok(ctx);
}

int tbld_contours_read(tbld_context *ctx, const char *path, const tbld_contours_read_options *opts,
                       tbld_contours **out) {
  return TBLD__STAGE(ctx, "contours", contours_body(ctx, path, opts, out));
}
