/* The built-in DXF contour reader (ASCII DXF R12 to 2018): LWPOLYLINE, POLYLINE/VERTEX (2D and 3D), LINE,
 * SPLINE (control polygon, flagged) and POINT (spot heights) in the ENTITIES section, with a layer filter. */
#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/contours_internal.h"
#include "io_internal.h"

/* A group: its code, its value (trimmed, not NUL-terminated) and the line of the code. */
typedef struct {
  const char *p, *end;
  size_t line;
  int code;
  const char *v;
  size_t vn;
  size_t vline;
} dxf;

static const char *line_end(const char *p, const char *end) {
  const char *e = memchr(p, '\n', (size_t)(end - p));
  return e ? e : end;
}

/* Next group; 0 at the end of the data, -1 when the code line is not a number. */
static int next(dxf *d) {
  if (d->p >= d->end) return 0;
  const char *e = line_end(d->p, d->end);
  d->line++;
  const char *s = d->p;
  while (s < e && isspace((unsigned char)*s)) s++;
  char *stop;
  long code = strtol(s, &stop, 10);
  const char *t = stop;
  while (t < e && isspace((unsigned char)*t)) t++;
  if (stop == s || t != e) return -1;
  d->code = (int)code;
  d->p = e < d->end ? e + 1 : e;
  if (d->p >= d->end) return -2; /* a code without a value: truncated */
  e = line_end(d->p, d->end);
  d->vline = ++d->line;
  s = d->p;
  const char *q = e;
  while (s < q && (*s == ' ' || *s == '\t')) s++;
  while (q > s && isspace((unsigned char)q[-1])) q--;
  d->v = s, d->vn = (size_t)(q - s);
  d->p = e < d->end ? e + 1 : e;
  return 1;
}

static int is(const dxf *d, const char *w) { return strlen(w) == d->vn && !strncasecmp(d->v, w, d->vn); }

static int num(const dxf *d, double *out) {
  char buf[64];
  if (d->vn == 0 || d->vn >= sizeof buf) return 0;
  memcpy(buf, d->v, d->vn);
  buf[d->vn] = 0;
  char *e;
  *out = strtod(buf, &e);
  return *e == 0 && isfinite(*out);
}

/* One entity's groups, up to the next code 0. */
typedef struct {
  char type[32], handle[24], layer[256];
  size_t line;
  int flags;
  double elev;     /* LWPOLYLINE 38, POLYLINE 30 */
  int have_elev;
  double *pts;     /* x, y, z (NAN when absent) */
  size_t np, cap;
  double *fit;     /* SPLINE fit points */
  size_t nfit, capfit;
  int bulge;       /* a nonzero bulge was seen */
} entity;

static int push(double **a, size_t *n, size_t *cap, double x, double y, double z) {
  if (!tbld__grow((void **)a, cap, *n + 1, 3 * sizeof(double))) return 0;
  (*a)[3 * *n] = x, (*a)[3 * *n + 1] = y, (*a)[3 * *n + 2] = z;
  (*n)++;
  return 1;
}

static void copy_value(const dxf *d, char *dst, size_t cap) {
  size_t n = d->vn < cap - 1 ? d->vn : cap - 1;
  memcpy(dst, d->v, n);
  dst[n] = 0;
}

typedef struct {
  tbld_context *ctx;
  const char *path;
  tbld__cbuild *b;
  const char *layer;
  size_t kept, skipped_layer, splines, bulges, points;
  char ignored[256]; /* names of the ignored entity types */
  size_t nignored;
} reader;

static int bad_number(reader *r, const dxf *d, const entity *e) {
  return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: %s%s%s: group %d wants a finite number, got '%.*s'", r->path,
                     d->vline, e->type, *e->handle ? " " : "", e->handle, d->code, (int)(d->vn > 40 ? 40 : d->vn), d->v);
}

/* Reads the groups of the entity whose type was just read, up to (not past) the next code 0. */
static int read_entity(reader *r, dxf *d, entity *e) {
  copy_value(d, e->type, sizeof e->type);
  for (char *c = e->type; *c; c++) *c = (char)toupper((unsigned char)*c);
  e->line = d->vline, e->handle[0] = 0, e->layer[0] = 0, e->flags = 0, e->elev = 0, e->have_elev = 0;
  e->np = 0, e->nfit = 0, e->bulge = 0;
  double x = NAN;
  int lw = !strcmp(e->type, "LWPOLYLINE"), poly = !strcmp(e->type, "POLYLINE");
  for (;;) {
    const char *save = d->p;
    size_t sline = d->line;
    int k = next(d);
    if (k == 0) return TBLD_OK;
    if (k == -1) return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: a group code must be an integer", r->path, d->line);
    if (k == -2) return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: truncated (a group code without its value)", r->path, d->line);
    if (d->code == 0) {
      d->p = save, d->line = sline;
      return TBLD_OK;
    }
    double v;
    switch (d->code) {
      case 5: copy_value(d, e->handle, sizeof e->handle); break;
      case 8: copy_value(d, e->layer, sizeof e->layer); break;
      case 70: {
        if (!num(d, &v)) return bad_number(r, d, e);
        if (v != floor(v) || fabs(v) > 65535) /* a 16-bit integer in DXF */
          return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: %s%s%s: the flags (group 70) must be an integer "
                             "below 65536, got '%.*s'", r->path, d->vline, e->type, *e->handle ? " " : "", e->handle,
                             (int)(d->vn > 40 ? 40 : d->vn), d->v);
        e->flags = (int)v;
        break;
      }
      case 38: case 30: case 31: case 10: case 20: case 11: case 21: case 42: {
        if (!num(d, &v)) return bad_number(r, d, e);
        if (d->code == 38 || (poly && d->code == 30)) e->elev = v, e->have_elev = 1; /* POLYLINE: 10/20/30 is its elevation */
        else if (poly) continue;
        else if (d->code == 42) e->bulge |= v != 0;
        else if (d->code == 10 || d->code == 11) x = v;
        else if (d->code == 20 || d->code == 21) {
          if (isnan(x))
            return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: %s %s: a y (group %d) without its x", r->path,
                               d->vline, e->type, e->handle, d->code);
          int ok = d->code == 20 ? push(&e->pts, &e->np, &e->cap, x, v, NAN) : push(&e->fit, &e->nfit, &e->capfit, x, v, NAN);
          if (!ok) return tbld__error(r->ctx, TBLD_ENOMEM, "%s: out of memory", r->path);
          x = NAN;
        } else if (d->code == 30) {
          if (e->np) e->pts[3 * e->np - 1] = v;
          else if (!lw) e->elev = v, e->have_elev = 1;
        } else if (d->code == 31) {
          if (e->nfit) e->fit[3 * e->nfit - 1] = v;
        }
        break;
      }
      default: break;
    }
  }
}

static int layer_ok(const reader *r, const entity *e) { return !r->layer || !strcasecmp(r->layer, e->layer); }

/* Adds points as one contour; their z (where given) must agree with each other and with elev. */
static int add_line(reader *r, const entity *e, const double *p, size_t n, double elev, int have_elev, int closed) {
  double zlo = INFINITY, zhi = -INFINITY;
  for (size_t i = 0; i < n; i++)
    if (!isnan(p[3 * i + 2])) zlo = fmin(zlo, p[3 * i + 2]), zhi = fmax(zhi, p[3 * i + 2]);
  if (zlo <= zhi && zhi - zlo > 1e-9 * fmax(1.0, fabs(zhi)))
    return tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: %s%s%s: z varies from %g to %g along it, so it is not a "
                       "contour line", r->path, e->line, e->type, *e->handle ? " " : "", e->handle, zlo, zhi);
  if (!have_elev && zlo <= zhi) elev = zlo;
  if (n < 2) {
    tbld__log(r->ctx, TBLD_LOG_WARNING, "%s: line %zu: %s %s has %zu point(s); skipped", r->path, e->line, e->type,
              e->handle, n);
    return TBLD_OK;
  }
  int rc = TBLD_OK;
  for (size_t i = 0; i < n && rc == TBLD_OK; i++) rc = tbld__cb_point(r->ctx, r->b, p[3 * i], p[3 * i + 1], elev);
  if (rc == TBLD_OK) rc = tbld__cb_end(r->ctx, r->b, elev, closed);
  r->kept++;
  return rc;
}

static void note_ignored(reader *r, const char *type) {
  r->nignored++;
  if (!*type) type = "(unnamed)"; /* strstr finds "" everywhere */
  size_t n = strlen(type);
  for (const char *s = r->ignored; (s = strstr(s, type)); s += n)
    if ((s == r->ignored || s[-1] == ' ') && (s[n] == ' ' || !s[n])) return;
  size_t used = strlen(r->ignored);
  if (used + n + 2 < sizeof r->ignored) snprintf(r->ignored + used, sizeof r->ignored - used, "%s%s", used ? " " : "", type);
}

static int entities(reader *r, dxf *d) {
  entity e = {0}, v = {0};
  int rc = TBLD_OK;
  for (;;) {
    int k = next(d);
    if (k <= 0) {
      rc = k == 0 ? tbld__error(r->ctx, TBLD_EFORMAT, "%s: truncated: the ENTITIES section has no ENDSEC", r->path)
                  : tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: %s", r->path, d->line,
                                k == -1 ? "a group code must be an integer" : "truncated (a group code without its value)");
      break;
    }
    if (d->code != 0) continue;
    if (is(d, "ENDSEC")) break;
    if ((rc = read_entity(r, d, &e)) != TBLD_OK) break;
    if (!strcmp(e.type, "POLYLINE")) { /* VERTEX entities follow, then SEQEND */
      double *pts = NULL;
      size_t np = 0, cap = 0;
      for (;;) {
        const char *save = d->p;
        size_t sline = d->line;
        if (next(d) != 1 || d->code != 0) {
          rc = tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: POLYLINE %s (line %zu) ends without SEQEND", r->path,
                           d->line, e.handle, e.line);
          break;
        }
        if (is(d, "SEQEND")) {
          entity s = {0};
          rc = read_entity(r, d, &s);
          free(s.pts), free(s.fit);
          break;
        }
        if (!is(d, "VERTEX")) { /* a writer that omits SEQEND: the polyline ends here */
          d->p = save, d->line = sline;
          break;
        }
        if ((rc = read_entity(r, d, &v)) != TBLD_OK) break;
        if (v.flags & (16 | 64 | 128)) continue; /* spline frame points, mesh and polyface vertices */
        if (v.np && !push(&pts, &np, &cap, v.pts[0], v.pts[1], v.pts[2])) {
          rc = tbld__error(r->ctx, TBLD_ENOMEM, "%s: out of memory", r->path);
          break;
        }
      }
      if (rc == TBLD_OK && layer_ok(r, &e)) {
        if (e.flags & (16 | 64)) tbld__log(r->ctx, TBLD_LOG_WARNING, "%s: line %zu: POLYLINE %s is a mesh; skipped", r->path, e.line, e.handle);
        else {
          if (!(e.flags & 8)) /* 2D: the elevation is the polyline's own z */
            for (size_t i = 0; i < np; i++) pts[3 * i + 2] = NAN;
          rc = add_line(r, &e, pts, np, e.have_elev ? e.elev : 0.0, (e.flags & 8) ? 0 : 1, e.flags & 1);
        }
      } else if (rc == TBLD_OK) r->skipped_layer++;
      free(pts);
      if (rc != TBLD_OK) break;
      continue;
    }
    int lw = !strcmp(e.type, "LWPOLYLINE"), line = !strcmp(e.type, "LINE"), spline = !strcmp(e.type, "SPLINE");
    int point = !strcmp(e.type, "POINT");
    if (!lw && !line && !spline && !point) {
      note_ignored(r, e.type);
      continue;
    }
    if (!layer_ok(r, &e)) {
      r->skipped_layer++;
      continue;
    }
    if (point) {
      if (!e.np || isnan(e.pts[2])) continue;
      rc = tbld__cb_spot(r->ctx, r->b, e.pts[0], e.pts[1], e.pts[2]);
      r->points++;
    } else if (lw) {
      r->bulges += e.bulge;
      rc = add_line(r, &e, e.pts, e.np, e.elev, 1, e.flags & 1);
    } else if (line) {
      if (!e.np || !e.nfit) {
        rc = tbld__error(r->ctx, TBLD_EFORMAT, "%s: line %zu: LINE %s lacks its start or end point", r->path, e.line, e.handle);
      } else {
        if (!push(&e.pts, &e.np, &e.cap, e.fit[0], e.fit[1], e.fit[2])) rc = tbld__error(r->ctx, TBLD_ENOMEM, "out of memory");
        if (rc == TBLD_OK) rc = add_line(r, &e, e.pts, 2, 0.0, 0, 0);
      }
    } else { /* SPLINE: fit points when it has them, else the control polygon */
      r->splines++;
      rc = e.nfit ? add_line(r, &e, e.fit, e.nfit, 0.0, 0, e.flags & 1) : add_line(r, &e, e.pts, e.np, 0.0, 0, e.flags & 1);
    }
    if (rc != TBLD_OK) break;
  }
  free(e.pts), free(e.fit), free(v.pts), free(v.fit);
  return rc;
}

int tbld__read_contours_dxf(tbld_context *ctx, const char *path, const char *data, size_t size, const char *layer,
                            tbld__cbuild *b) {
  if (size >= 18 && !memcmp(data, "AutoCAD Binary DXF", 18))
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: binary DXF is not supported; save it as ASCII DXF", path);
  dxf d = {data, data + size, 0, 0, NULL, 0, 0};
  reader r = {ctx, path, b, layer && *layer ? layer : NULL, 0, 0, 0, 0, 0, "", 0};
  int sections = 0, in_section = 0, k, rc = TBLD_OK, eof = 0;
  while ((k = next(&d)) == 1) {
    if (d.code == 0 && is(&d, "EOF")) {
      eof = 1;
      break;
    }
    if (d.code == 0 && is(&d, "SECTION")) {
      in_section = 1;
      sections++;
      continue;
    }
    if (d.code == 0 && is(&d, "ENDSEC")) in_section = 0;
    if (in_section == 1 && d.code == 2) {
      in_section = 2;
      if (is(&d, "ENTITIES") && (rc = entities(&r, &d)) != TBLD_OK) return rc;
      if (is(&d, "ENDSEC")) in_section = 0;
    }
  }
  if (k == -1) return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a group code must be an integer (not an ASCII DXF?)", path, d.line);
  if (k == -2) return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: truncated (a group code without its value)", path, d.line);
  if (!sections) return tbld__error(ctx, TBLD_EFORMAT, "%s: no DXF section found (empty or not a DXF file)", path);
  if (!eof) return tbld__error(ctx, TBLD_EFORMAT, "%s: truncated: no EOF at the end", path);
  if (r.bulges) tbld__log(ctx, TBLD_LOG_WARNING, "%s: %zu LWPOLYLINE(s) have arc segments (bulges); their chords are used", path, r.bulges);
  if (r.splines) tbld__log(ctx, TBLD_LOG_WARNING, "%s: %zu SPLINE(s): their fit points or control polygons are used, not the curves", path, r.splines);
  if (!r.kept) {
    if (r.skipped_layer)
      return tbld__error(ctx, TBLD_EFORMAT, "%s: no contour on layer '%s' (%zu on other layers)", path, r.layer, r.skipped_layer);
    return tbld__error(ctx, TBLD_EFORMAT, "%s: no contour entity (LWPOLYLINE, POLYLINE, LINE, SPLINE) found%s%s", path,
                       r.nignored ? "; entities seen: " : "", r.ignored);
  }
  tbld__log(ctx, TBLD_LOG_INFO, "%s: %zu contour entities, %zu spot heights%s%s", path, r.kept, r.points,
            r.nignored ? "; ignored: " : "", r.ignored);
  return TBLD_OK;
}
