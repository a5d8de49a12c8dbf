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
  if (l->n == l->cap) {
    size_t c = l->cap ? 2 * l->cap : 16;
    double *q = realloc(l->xy, 2 * c * sizeof(double));
    if (!q) return 0;
    l->xy = q, l->cap = c;
  }
  l->xy[2 * l->n] = x, l->xy[2 * l->n + 1] = y;
  l->n++;
  return 1;
}

/* Records cleaned point `point` as lying on boundary edge e at t (t == 1 is the next edge's corner); 0 on OOM. */
static int record_on(tbld__clean *out, size_t *cap, size_t point, size_t e, double t) {
  if (out->non == *cap) {
    size_t c = *cap ? 2 * *cap : 64;
    tbld__on_edge *q = realloc(out->on, c * sizeof *q);
    if (!q) return 0;
    out->on = q, *cap = c;
  }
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

int tbld__contours_clean(tbld_context *ctx, const tbld_contours *c, const double *bounds, const double *poly,
                         size_t npoly, double snap, double densify, tbld__clean *out, tbld_contour_terrain_report *r) {
  memset(out, 0, sizeof *out);
  size_t n = c->n;
  line *L = tbld__calloc(n ? n : 1, sizeof *L);
  uint8_t *closed = tbld__calloc(n ? n : 1, 1);
  int rc = TBLD_OK;
  if (!L || !closed) {
    free(L), free(closed);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory cleaning %zu contours", n);
  }
  /* The boundary: given, or the bounding rectangle of everything. */
  double box[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (size_t k = 0; k < c->off[n]; k++) {
    const double *p = c->xyz + 3 * k;
    if (!isfinite(p[0]) || !isfinite(p[1])) {
      size_t i = 0;
      while (c->off[i + 1] <= k) i++;
      free(L), free(closed);
      return tbld__error(ctx, TBLD_EINVAL, "contour %zu, point %zu: coordinate is not finite", i, k - c->off[i]);
    }
    box[0] = fmin(box[0], p[0]), box[1] = fmin(box[1], p[1]), box[2] = fmax(box[2], p[0]), box[3] = fmax(box[3], p[1]);
  }
  for (size_t s = 0; s < c->nspots; s++) {
    const double *p = c->spots + 3 * s;
    box[0] = fmin(box[0], p[0]), box[1] = fmin(box[1], p[1]), box[2] = fmax(box[2], p[0]), box[3] = fmax(box[3], p[1]);
  }
  if (bounds) memcpy(box, bounds, sizeof box);
  size_t m_poly = npoly >= 3 ? npoly : 4;
  out->poly = tbld__malloc(2 * m_poly, sizeof(double));
  if (!out->poly) {
    free(L), free(closed);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the boundary");
  }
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
    for (size_t i = 0; i < npoly; i++) {
      const double *p = poly + 2 * i;
      box[0] = fmin(box[0], p[0]), box[1] = fmin(box[1], p[1]), box[2] = fmax(box[2], p[0]), box[3] = fmax(box[3], p[1]);
    }
  } else {
    const double rect[8] = {box[0], box[1], box[2], box[1], box[2], box[3], box[0], box[3]};
    memcpy(out->poly, rect, sizeof rect);
  }
  const double *P = out->poly;
  size_t on_cap = 0;
  double extent = hypot(box[2] - box[0], box[3] - box[1]);
  if (!(snap > 0)) snap = 1e-9 * extent;
  /* 1. repeated points and closing points */
  for (size_t i = 0; i < n && rc == TBLD_OK; i++) {
    for (size_t k = c->off[i]; k < c->off[i + 1]; k++) {
      const double *p = c->xyz + 3 * k;
      if (L[i].n && dist(L[i].xy + 2 * (L[i].n - 1), p) <= snap) {
        r->duplicates++;
        continue;
      }
      if (!line_push(L + i, p[0], p[1])) rc = TBLD_ENOMEM;
    }
    closed[i] = c->closed[i];
    while (L[i].n > 2 && dist(L[i].xy, L[i].xy + 2 * (L[i].n - 1)) <= snap) L[i].n--, closed[i] = 1;
    if ((closed[i] && L[i].n < 3) || L[i].n < 2) {
      tbld__log(ctx, TBLD_LOG_WARNING, "contour %zu (elevation %g) has no length; dropped", i, c->elev[i]);
      L[i].n = 0;
    }
  }
  /* 2. fragments of one level meeting end to end */
  size_t ne = 0;
  endp *E = rc == TBLD_OK ? tbld__malloc(2 * n + 1, sizeof *E) : NULL;
  size_t *mate = E ? tbld__malloc(2 * n + 1, sizeof *mate) : NULL; /* partner end: 2*line+end, or SIZE_MAX */
  if (rc == TBLD_OK && (!E || !mate)) rc = TBLD_ENOMEM;
  if (rc == TBLD_OK) {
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
        if (mate[ka] != SIZE_MAX || mate[kb] != SIZE_MAX) continue; /* three ends at one point: left to the check */
        mate[ka] = kb, mate[kb] = ka;
      }
  }
  /* 3. assemble: chains of fragments in order, then the closed ones */
  line *M = rc == TBLD_OK ? tbld__calloc(n ? n : 1, sizeof *M) : NULL;
  uint8_t *mclosed = M ? tbld__calloc(n ? n : 1, 1) : NULL, *used = mclosed ? tbld__calloc(n ? n : 1, 1) : NULL;
  size_t *msrc = used ? tbld__malloc(n ? n : 1, sizeof *msrc) : NULL;
  size_t m = 0;
  if (rc == TBLD_OK && !msrc) rc = TBLD_ENOMEM;
  for (int pass = 0; pass < 2 && rc == TBLD_OK; pass++)
    for (size_t i = 0; i < n && rc == TBLD_OK; i++) {
      if (used[i] || !L[i].n) continue;
      if (!closed[i] && pass == 0 && mate[2 * i] != SIZE_MAX && mate[2 * i + 1] != SIZE_MAX) continue; /* mid-chain */
      if (closed[i] && pass == 0) continue;
      line *o = M + m;
      msrc[m] = i;
      size_t cur = i;
      int fwd = 1; /* enter at the start */
      if (!closed[i] && pass == 0 && mate[2 * i] != SIZE_MAX) fwd = 0;
      for (;;) {
        used[cur] = 1;
        for (size_t k = 0; k < L[cur].n && rc == TBLD_OK; k++) {
          size_t q = fwd ? k : L[cur].n - 1 - k;
          if (o->n && k == 0) continue; /* the joint point is there already */
          if (!line_push(o, L[cur].xy[2 * q], L[cur].xy[2 * q + 1])) rc = TBLD_ENOMEM;
        }
        if (closed[cur]) {
          mclosed[m] = 1;
          break;
        }
        size_t exit_end = 2 * cur + (fwd ? 1u : 0u), nx = mate[exit_end];
        if (nx == SIZE_MAX) break;
        size_t nl = nx / 2;
        if (nl == i && used[nl]) { /* back at the first fragment: a loop */
          mclosed[m] = 1;
          o->n--; /* the joint with the first point */
          break;
        }
        if (used[nl]) break;
        r->joined++;
        cur = nl, fwd = (nx % 2) == 0;
      }
      if (rc != TBLD_OK) break;
      if (!mclosed[m] && o->n > 2 && dist(o->xy, o->xy + 2 * (o->n - 1)) <= snap) mclosed[m] = 1, o->n--;
      m++;
    }
  /* 4. bounds, snapping and densification into the output arrays */
  if (rc == TBLD_OK) {
    out->off = tbld__malloc(m + 1, sizeof(size_t));
    out->elev = tbld__malloc(m + 1, sizeof(double));
    out->closed = tbld__malloc(m + 1, 1);
    out->src = tbld__malloc(m + 1, sizeof(size_t));
    if (!out->off || !out->elev || !out->closed || !out->src) rc = TBLD_ENOMEM;
  }
  line all = {0};
  if (out->off) out->off[0] = 0;
  for (size_t i = 0; i < m && rc == TBLD_OK; i++) {
    line *o = M + i;
    uint8_t *at = tbld__calloc(o->n + 1, 1); /* points put on the boundary, with their edge and parameter */
    size_t *at_edge = tbld__calloc(o->n + 1, sizeof(size_t));
    double *at_t = tbld__calloc(o->n + 1, sizeof(double));
    if (!at || !at_edge || !at_t) rc = TBLD_ENOMEM;
    for (size_t k = 0; k < o->n && rc == TBLD_OK; k++) {
      double *p = o->xy + 2 * k, t;
      size_t e;
      int ext = k == 0 || k + 1 == o->n;
      if (!out->user_poly && p[0] > box[0] + snap && p[0] < box[2] - snap && p[1] > box[1] + snap &&
          p[1] < box[3] - snap)
        continue; /* well inside the rectangle: the common case, quickly */
      if (!ext && m_poly > 8 && tbld__point_in_ring(P, m_poly, p[0], p[1])) continue;
      double d = tbld__poly_nearest(P, m_poly, p[0], p[1], &e, &t);
      int inside = tbld__point_in_ring(P, m_poly, p[0], p[1]);
      if (!inside && d > snap) {
        rc = tbld__error(ctx, TBLD_EINVAL, "contour %zu (elevation %g): point (%.17g, %.17g) lies outside the boundary "
                         "(bounding rectangle [%g, %g] x [%g, %g])", msrc[i], c->elev[msrc[i]], p[0], p[1], box[0],
                         box[2], box[1], box[3]);
        break;
      }
      /* onto the boundary: a point outside within snap, an open end within snap, a point exactly on it */
      int onto = (!inside && d > 0) || (!mclosed[i] && ext && d <= snap) || d == 0;
      if (!onto) continue;
      put_on_edge(P, m_poly, e, t, p);
      at[k] = 1, at_edge[k] = e, at_t[k] = t;
    }
    if (!mclosed[i])
      for (int e = 0; e < 2 && rc == TBLD_OK; e++) {
        size_t k = e ? o->n - 1 : 0;
        if (at[k]) continue;
        const double *p = o->xy + 2 * k;
        if (r->dangling < 5)
          tbld__log(ctx, TBLD_LOG_WARNING, "contour %zu (elevation %g) ends at (%.10g, %.10g), away from the "
                    "boundary; kept open", msrc[i], c->elev[msrc[i]], p[0], p[1]);
        r->dangling++;
      }
    for (size_t k = 0; k < o->n && rc == TBLD_OK; k++) {
      const double *p = o->xy + 2 * k;
      if (at[k] && !record_on(out, &on_cap, all.n, at_edge[k], at_t[k])) { /* with its place on the boundary */
        rc = TBLD_ENOMEM;
        break;
      }
      if (!line_push(&all, p[0], p[1])) rc = TBLD_ENOMEM;
      size_t nk = k + 1 < o->n ? k + 1 : (mclosed[i] ? 0 : SIZE_MAX);
      if (densify > 0 && nk != SIZE_MAX) {
        const double *q = o->xy + 2 * nk;
        double len = dist(p, q);
        size_t parts = (size_t)ceil(len / densify);
        /* a segment along a boundary edge: its new points are on it too, and recorded so */
        int along = at[k] && at[nk];
        for (size_t j = 1; j < parts && rc == TBLD_OK; j++) {
          double t = (double)j / (double)parts, np[2] = {p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])}, te;
          size_t e;
          if (along && tbld__poly_nearest(P, m_poly, np[0], np[1], &e, &te) <= snap) {
            put_on_edge(P, m_poly, e, te, np);
            if (!record_on(out, &on_cap, all.n, e, te)) {
              rc = TBLD_ENOMEM;
              break;
            }
          }
          if (!line_push(&all, np[0], np[1])) rc = TBLD_ENOMEM;
        }
      }
    }
    free(at), free(at_edge), free(at_t);
    if (rc != TBLD_OK) break;
    out->elev[i] = c->elev[msrc[i]], out->closed[i] = mclosed[i], out->src[i] = msrc[i];
    out->off[i + 1] = all.n;
    if (mclosed[i]) r->closed++;
    else r->open++;
  }
  for (size_t i = 0; i < n; i++) free(L[i].xy);
  if (M)
    for (size_t i = 0; i < n; i++) free(M[i].xy);
  free(L), free(closed), free(E), free(mate), free(M), free(mclosed), free(used), free(msrc);
  if (rc != TBLD_OK) {
    free(all.xy);
    tbld__clean_free(out); /* frees the polygon and the boundary records too */
    return rc == TBLD_ENOMEM ? tbld__error(ctx, rc, "out of memory cleaning %zu contours", n) : rc;
  }
  out->n = m, out->np = all.n, out->xy = all.xy ? all.xy : tbld__malloc(2, sizeof(double));
  memcpy(out->box, box, sizeof box);
  out->snap = snap;
  r->contours = m;
  return TBLD_OK;
}
