/* Contour cleaning before triangulation: repeated points, fragments joined end to end, ends snapped onto
 * the boundary, long segments split. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ctin.h"

void tbld__clean_free(tbld__clean *k) {
  free(k->off), free(k->xy), free(k->elev), free(k->closed), free(k->src), free(k->poly), free(k->on);
  memset(k, 0, sizeof *k);
}

double tbld__poly_nearest(const double *poly, size_t n, double x, double y, size_t *edge, double *t) {
  double best = INFINITY;
  for (size_t i = 0; i < n; i++) {
    const double *a = poly + 2 * i, *b = poly + 2 * ((i + 1) % n);
    double ux = b[0] - a[0], uy = b[1] - a[1], l2 = ux * ux + uy * uy;
    double s = l2 > 0 ? ((x - a[0]) * ux + (y - a[1]) * uy) / l2 : 0.0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    double d = hypot(a[0] + s * ux - x, a[1] + s * uy - y);
    if (d < best) best = d, *edge = i, *t = s;
  }
  return best;
}

/* Moves p onto edge e at t (exactly on an axis-parallel edge) and records it; t == 1 is the next corner. */
static void put_on_edge(const double *poly, size_t n, size_t e, double t, double *p) {
  const double *a = poly + 2 * e, *b = poly + 2 * ((e + 1) % n);
  p[0] = a[0] == b[0] ? a[0] : a[0] + t * (b[0] - a[0]);
  p[1] = a[1] == b[1] ? a[1] : a[1] + t * (b[1] - a[1]);
}

/* One polyline being assembled. */
typedef struct {
  double *xy;
  size_t n, cap;
} line;

static int line_push(line *l, double x, double y) {
  if (!tbld__grow((void **)&l->xy, &l->cap, l->n + 1, 2 * sizeof(double))) return 0;
  l->xy[2 * l->n] = x, l->xy[2 * l->n + 1] = y;
  l->n++;
  return 1;
}

/* Records cleaned point `point` as lying on boundary edge e at t (t == 1 is the next edge's corner); 0 on OOM. */
static int record_on(tbld__clean *out, size_t *cap, size_t point, size_t e, double t) {
  if (!tbld__grow((void **)&out->on, cap, out->non + 1, sizeof *out->on)) return 0;
  if (t >= 1) e = (e + 1) % out->npoly, t = 0;
  out->on[out->non++] = (tbld__on_edge){(uint32_t)point, (uint32_t)e, t};
  return 1;
}

static double dist(const double *a, const double *b) { return hypot(a[0] - b[0], a[1] - b[1]); }

/* An end of an open polyline, for joining. */
typedef struct {
  double x, y, elev;
  size_t line;
  int end; /* 0 start, 1 end */
} endp;

static int endp_cmp(const void *a, const void *b) {
  const endp *p = a, *q = b;
  return p->x < q->x ? -1 : p->x > q->x ? 1 : (p->line < q->line ? -1 : p->line > q->line);
}

static void box_add(double *box, const double *p) {
  box[0] = fmin(box[0], p[0]), box[1] = fmin(box[1], p[1]), box[2] = fmax(box[2], p[0]), box[3] = fmax(box[3], p[1]);
}

/* The boundary into out->poly (counter-clockwise; the caller's polygon, else the rectangle bounds, else the
 * bounding rectangle of c) and its bounding rectangle into box. */
static int boundary(tbld_context *ctx, const tbld_contours *c, const double *bounds, const double *poly, size_t npoly,
                    tbld__clean *out, double box[4]) {
  box[0] = box[1] = INFINITY, box[2] = box[3] = -INFINITY;
  for (size_t k = 0; k < c->off[c->n]; k++) {
    const double *p = c->xyz + 3 * k;
    if (!isfinite(p[0]) || !isfinite(p[1])) {
      size_t i = 0;
      while (c->off[i + 1] <= k) i++;
      return tbld__error(ctx, TBLD_EINVAL, "contour %zu, point %zu: coordinate is not finite", i, k - c->off[i]);
    }
    box_add(box, p);
  }
  for (size_t s = 0; s < c->nspots; s++) box_add(box, c->spots + 3 * s);
  if (bounds) memcpy(box, bounds, 4 * sizeof(double));
  size_t m_poly = npoly >= 3 ? npoly : 4;
  out->poly = tbld__malloc(2 * m_poly, sizeof(double));
  if (!out->poly) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the boundary");
  out->npoly = m_poly, out->user_poly = npoly >= 3;
  if (npoly >= 3) { /* counter-clockwise, and its bounding rectangle */
    double area2 = 0;
    for (size_t i = 0; i < npoly; i++)
      area2 += poly[2 * i] * poly[2 * ((i + 1) % npoly) + 1] - poly[2 * ((i + 1) % npoly)] * poly[2 * i + 1];
    for (size_t i = 0; i < npoly; i++) {
      size_t j = area2 > 0 ? i : npoly - 1 - i;
      out->poly[2 * i] = poly[2 * j], out->poly[2 * i + 1] = poly[2 * j + 1];
    }
    box[0] = box[1] = INFINITY, box[2] = box[3] = -INFINITY;
    for (size_t i = 0; i < npoly; i++) box_add(box, poly + 2 * i);
  } else {
    const double rect[8] = {box[0], box[1], box[2], box[1], box[2], box[3], box[0], box[3]};
    memcpy(out->poly, rect, sizeof rect);
  }
  return TBLD_OK;
}

/* Step 1: each contour's points without repeats (within snap) into L[i], closing points folded into closed[i];
 * a contour with no length is dropped (L[i].n = 0). */
static int dedupe(tbld_context *ctx, const tbld_contours *c, double snap, line *L, uint8_t *closed,
                  tbld_contour_terrain_report *r) {
  for (size_t i = 0; i < c->n; i++) {
    for (size_t k = c->off[i]; k < c->off[i + 1]; k++) {
      const double *p = c->xyz + 3 * k;
      if (L[i].n && dist(L[i].xy + 2 * (L[i].n - 1), p) <= snap) {
        r->duplicates++;
        continue;
      }
      if (!line_push(L + i, p[0], p[1])) return TBLD_ENOMEM;
    }
    closed[i] = c->closed[i];
    while (L[i].n > 2 && dist(L[i].xy, L[i].xy + 2 * (L[i].n - 1)) <= snap) L[i].n--, closed[i] = 1;
    if ((closed[i] && L[i].n < 3) || L[i].n < 2) {
      tbld__log(ctx, TBLD_LOG_WARNING, "contour %zu (elevation %g) has no length; dropped", i, c->elev[i]);
      L[i].n = 0;
    }
  }
  return TBLD_OK;
}

/* Step 2: the open ends of one level that meet (within snap): mate[2 * line + end] is the partner end, or
 * SIZE_MAX (three ends at one point are left to the crossing check). */
static int find_mates(const tbld_contours *c, const line *L, const uint8_t *closed, double snap, size_t *mate) {
  size_t n = c->n, ne = 0;
  endp *E = tbld__malloc(2 * n + 1, sizeof *E);
  if (!E) return TBLD_ENOMEM;
  for (size_t i = 0; i < n; i++) {
    mate[2 * i] = mate[2 * i + 1] = SIZE_MAX;
    if (!L[i].n || closed[i]) continue;
    for (int e = 0; e < 2; e++) {
      const double *p = L[i].xy + (e ? 2 * (L[i].n - 1) : 0);
      E[ne++] = (endp){p[0], p[1], c->elev[i], i, e};
    }
  }
  qsort(E, ne, sizeof *E, endp_cmp);
  for (size_t a = 0; a < ne; a++)
    for (size_t b = a + 1; b < ne && E[b].x - E[a].x <= snap; b++) {
      size_t ka = 2 * E[a].line + (size_t)E[a].end, kb = 2 * E[b].line + (size_t)E[b].end;
      if (E[a].line == E[b].line || E[a].elev != E[b].elev || fabs(E[a].y - E[b].y) > snap) continue;
      if (mate[ka] != SIZE_MAX || mate[kb] != SIZE_MAX) continue;
      mate[ka] = kb, mate[kb] = ka;
    }
  free(E);
  return TBLD_OK;
}

/* The joined polylines, closed flags and first fragments (M, mclosed, msrc, m of them). */
typedef struct {
  line *M;
  uint8_t *mclosed;
  size_t *msrc, m;
} joined;

/* Step 3: chains of fragments in order, then the closed ones, into J. */
static int assemble(size_t n, const line *L, const uint8_t *closed, const size_t *mate, double snap, joined *J,
                    tbld_contour_terrain_report *r) {
  uint8_t *used = tbld__calloc(n ? n : 1, 1);
  if (!used) return TBLD_ENOMEM;
  int rc = TBLD_OK;
  for (int pass = 0; pass < 2 && rc == TBLD_OK; pass++)
    for (size_t i = 0; i < n && rc == TBLD_OK; i++) {
      if (used[i] || !L[i].n) continue;
      if (!closed[i] && pass == 0 && mate[2 * i] != SIZE_MAX && mate[2 * i + 1] != SIZE_MAX) continue; /* mid-chain */
      if (closed[i] && pass == 0) continue;
      line *o = J->M + J->m;
      J->msrc[J->m] = i;
      size_t cur = i;
      int fwd = !(!closed[i] && pass == 0 && mate[2 * i] != SIZE_MAX); /* enter at the start, or at the free end */
      for (;;) {
        used[cur] = 1;
        for (size_t k = 0; k < L[cur].n && rc == TBLD_OK; k++) {
          size_t q = fwd ? k : L[cur].n - 1 - k;
          if (o->n && k == 0) continue; /* the joint point is there already */
          if (!line_push(o, L[cur].xy[2 * q], L[cur].xy[2 * q + 1])) rc = TBLD_ENOMEM;
        }
        if (closed[cur]) {
          J->mclosed[J->m] = 1;
          break;
        }
        size_t exit_end = 2 * cur + (fwd ? 1u : 0u), nx = mate[exit_end];
        if (nx == SIZE_MAX) break;
        size_t nl = nx / 2;
        if (nl == i && used[nl]) { /* back at the first fragment: a loop */
          J->mclosed[J->m] = 1;
          o->n--; /* the joint with the first point */
          break;
        }
        if (used[nl]) break;
        r->joined++;
        cur = nl, fwd = (nx % 2) == 0;
      }
      if (rc != TBLD_OK) break;
      if (!J->mclosed[J->m] && o->n > 2 && dist(o->xy, o->xy + 2 * (o->n - 1)) <= snap) J->mclosed[J->m] = 1, o->n--;
      J->m++;
    }
  free(used);
  return rc;
}

/* What step 4 shares between the polylines: the boundary, the points so far (all) and their records. */
typedef struct {
  tbld_context *ctx;
  const tbld_contours *c;
  tbld__clean *out;
  const double *box;
  double snap, densify;
  line all;
  size_t on_cap;
  tbld_contour_terrain_report *r;
} emitter;

/* Step 4 for joined polyline i: points outside the boundary within snap, open ends near it and points on it put
 * onto it (farther outside: an error), open ends away from it counted; then the points into all, segments longer
 * than densify split (along a boundary edge: on it too). at, at_edge, at_t: room for o->n + 1, zeroed. */
static int emit_line(emitter *W, const joined *J, size_t i, uint8_t *at, size_t *at_edge, double *at_t) {
  tbld__clean *out = W->out;
  const double *P = out->poly, *box = W->box;
  size_t m_poly = out->npoly;
  double snap = W->snap;
  line *o = J->M + i;
  size_t src = J->msrc[i];
  int closed = J->mclosed[i];
  for (size_t k = 0; k < o->n; k++) {
    double *p = o->xy + 2 * k, t;
    size_t e;
    int ext = k == 0 || k + 1 == o->n;
    if (!out->user_poly && p[0] > box[0] + snap && p[0] < box[2] - snap && p[1] > box[1] + snap &&
        p[1] < box[3] - snap)
      continue; /* well inside the rectangle: the common case, quickly */
    if (!ext && m_poly > 8 && tbld__point_in_ring(P, m_poly, p[0], p[1])) continue;
    double d = tbld__poly_nearest(P, m_poly, p[0], p[1], &e, &t);
    int inside = tbld__point_in_ring(P, m_poly, p[0], p[1]);
    if (!inside && d > snap)
      return tbld__error(W->ctx, TBLD_EINVAL, "contour %zu (elevation %g): point (%.17g, %.17g) lies outside the "
                         "boundary (bounding rectangle [%g, %g] x [%g, %g])", src, W->c->elev[src], p[0], p[1], box[0],
                         box[2], box[1], box[3]);
    /* onto the boundary: a point outside within snap, an open end within snap, a point exactly on it */
    int onto = (!inside && d > 0) || (!closed && ext && d <= snap) || d == 0;
    if (!onto) continue;
    put_on_edge(P, m_poly, e, t, p);
    at[k] = 1, at_edge[k] = e, at_t[k] = t;
  }
  for (int e = 0; e < 2 && !closed; e++) {
    size_t k = e ? o->n - 1 : 0;
    if (at[k]) continue;
    const double *p = o->xy + 2 * k;
    if (W->r->dangling < 5)
      tbld__log(W->ctx, TBLD_LOG_WARNING, "contour %zu (elevation %g) ends at (%.10g, %.10g), away from the "
                "boundary; kept open", src, W->c->elev[src], p[0], p[1]);
    W->r->dangling++;
  }
  for (size_t k = 0; k < o->n; k++) {
    const double *p = o->xy + 2 * k;
    if (at[k] && !record_on(out, &W->on_cap, W->all.n, at_edge[k], at_t[k])) return TBLD_ENOMEM; /* its place */
    if (!line_push(&W->all, p[0], p[1])) return TBLD_ENOMEM;
    size_t nk = k + 1 < o->n ? k + 1 : (closed ? 0 : SIZE_MAX);
    if (!(W->densify > 0) || nk == SIZE_MAX) continue;
    const double *q = o->xy + 2 * nk;
    size_t parts = (size_t)ceil(dist(p, q) / W->densify);
    int along = at[k] && at[nk]; /* a segment along a boundary edge: its new points are on it too, recorded so */
    for (size_t j = 1; j < parts; j++) {
      double t = (double)j / (double)parts, np[2] = {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}, te;
      size_t e;
      if (along && tbld__poly_nearest(P, m_poly, np[0], np[1], &e, &te) <= snap) {
        put_on_edge(P, m_poly, e, te, np);
        if (!record_on(out, &W->on_cap, W->all.n, e, te)) return TBLD_ENOMEM;
      }
      if (!line_push(&W->all, np[0], np[1])) return TBLD_ENOMEM;
    }
  }
  return TBLD_OK;
}

/* Step 4 for every joined polyline, into out's arrays. */
static int emit(emitter *W, const joined *J) {
  tbld__clean *out = W->out;
  size_t m = J->m;
  out->off = tbld__malloc(m + 1, sizeof(size_t));
  out->elev = tbld__malloc(m + 1, sizeof(double));
  out->closed = tbld__malloc(m + 1, 1);
  out->src = tbld__malloc(m + 1, sizeof(size_t));
  if (!out->off || !out->elev || !out->closed || !out->src) return TBLD_ENOMEM;
  out->off[0] = 0;
  int rc = TBLD_OK;
  for (size_t i = 0; i < m && rc == TBLD_OK; i++) {
    size_t n = J->M[i].n;
    uint8_t *at = tbld__calloc(n + 1, 1); /* points put on the boundary, with their edge and parameter */
    size_t *at_edge = tbld__calloc(n + 1, sizeof(size_t));
    double *at_t = tbld__calloc(n + 1, sizeof(double));
    rc = at && at_edge && at_t ? emit_line(W, J, i, at, at_edge, at_t) : TBLD_ENOMEM;
    free(at), free(at_edge), free(at_t);
    if (rc != TBLD_OK) break;
    out->elev[i] = W->c->elev[J->msrc[i]], out->closed[i] = J->mclosed[i], out->src[i] = J->msrc[i];
    out->off[i + 1] = W->all.n;
    if (J->mclosed[i]) W->r->closed++;
    else W->r->open++;
  }
  return rc;
}

int tbld__contours_clean(tbld_context *ctx, const tbld_contours *c, const double *bounds, const double *poly,
                         size_t npoly, double snap, double densify, tbld__clean *out, tbld_contour_terrain_report *r) {
  memset(out, 0, sizeof *out);
  size_t n = c->n;
  double box[4];
  int rc = boundary(ctx, c, bounds, poly, npoly, out, box);
  if (rc != TBLD_OK) {
    tbld__clean_free(out);
    return rc;
  }
  if (!(snap > 0)) snap = 1e-9 * hypot(box[2] - box[0], box[3] - box[1]);
  line *L = tbld__calloc(n ? n : 1, sizeof *L);
  uint8_t *closed = tbld__calloc(n ? n : 1, 1);
  size_t *mate = tbld__malloc(2 * n + 1, sizeof *mate); /* partner end: 2*line+end, or SIZE_MAX */
  size_t n1 = n ? n : 1;
  joined J = {tbld__calloc(n1, sizeof(line)), tbld__calloc(n1, 1), tbld__malloc(n1, sizeof(size_t)), 0};
  emitter W = {ctx, c, out, box, snap, densify, {0}, 0, r};
  rc = L && closed && mate && J.M && J.mclosed && J.msrc ? TBLD_OK : TBLD_ENOMEM;
  if (rc == TBLD_OK) rc = dedupe(ctx, c, snap, L, closed, r);
  if (rc == TBLD_OK) rc = find_mates(c, L, closed, snap, mate);
  if (rc == TBLD_OK) rc = assemble(n, L, closed, mate, snap, &J, r);
  if (rc == TBLD_OK) rc = emit(&W, &J);
  for (size_t i = 0; L && i < n; i++) free(L[i].xy);
  for (size_t i = 0; J.M && i < n; i++) free(J.M[i].xy);
  free(L), free(closed), free(mate), free(J.M), free(J.mclosed), free(J.msrc);
  if (rc != TBLD_OK) {
    free(W.all.xy);
    tbld__clean_free(out); /* frees the polygon and the boundary records too */
    return rc == TBLD_ENOMEM ? tbld__error(ctx, rc, "out of memory cleaning %zu contours", n) : rc;
  }
  out->n = J.m, out->np = W.all.n, out->xy = W.all.xy ? W.all.xy : tbld__malloc(2, sizeof(double));
  memcpy(out->box, box, sizeof box);
  out->snap = snap;
  r->contours = J.m;
  return TBLD_OK;
}
