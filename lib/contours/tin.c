/* tbld_terrain_from_contours: cleaned contours and the boundary into a constrained Delaunay triangulation,
 * heights for the points off the contours, flat triangles removed, the terrain shell out. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../shim/shim.h"
#include "ctin.h"
#include "../core/versioned.h"

static int dbl_cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The most common step between consecutive distinct levels (spot heights count when there is one level). */
static int find_interval(tbld_context *ctx, const tbld__clean *K, const tbld_contours *c, double *out) {
  double *lv = tbld__malloc(K->n + 1, sizeof(double));
  if (!lv) return TBLD_ENOMEM;
  memcpy(lv, K->elev, K->n * sizeof(double));
  qsort(lv, K->n, sizeof(double), dbl_cmp);
  size_t m = 0;
  for (size_t i = 0; i < K->n; i++)
    if (!m || lv[i] != lv[m - 1]) lv[m++] = lv[i];
  double best = NAN;
  size_t best_count = 0;
  for (size_t i = 1; i < m; i++) { /* steps in increasing order of size; count those equal within 1e-9 */
    double d = lv[i] - lv[i - 1];
    size_t count = 0;
    for (size_t j = 1; j < m; j++) count += fabs(lv[j] - lv[j - 1] - d) <= 1e-9 * fmax(1.0, d);
    if (count > best_count || (count == best_count && d < best)) best = d, best_count = count;
  }
  if (m == 1)
    for (size_t s = 0; s < c->nspots; s++) {
      double d = fabs(c->spots[3 * s + 2] - lv[0]);
      if (d > 0 && !(d >= best)) best = d;
    }
  double one = m ? lv[0] : NAN;
  free(lv);
  if (!(best > 0)) {
    if (!m) return tbld__error(ctx, TBLD_EINVAL, "no contour left after cleaning");
    return tbld__error(ctx, TBLD_EINVAL, "all %zu contours are at elevation %g and no spot height differs: a surface "
                       "needs two levels", K->n, one);
  }
  *out = best;
  return TBLD_OK;
}

typedef struct {
  double t;
  uint32_t v;
} bpt;

static int bpt_cmp(const void *a, const void *b) {
  const bpt *p = a, *q = b;
  return p->t < q->t ? -1 : p->t > q->t ? 1 : (p->v < q->v ? -1 : p->v > q->v);
}

/* True if a-b is a boundary segment (neighbours around the boundary). */
static int boundary_edge(const tbld__ctin *T, uint32_t a, uint32_t b) {
  uint32_t pa = T->bpos[a], pb = T->bpos[b];
  return pa != UINT32_MAX && pb != UINT32_MAX && (pb == (pa + 1) % T->nb || pa == (pb + 1) % T->nb);
}

/* Drops the faces outside the caller's boundary polygon (the triangulation covers its convex hull): those
 * reached from the hull without crossing a boundary segment. */
static int drop_outside(tbld__ctin *T) {
  size_t nt = T->nt, sp = 0, kept = 0;
  uint8_t *out = tbld__calloc(nt + 1, 1);
  uint32_t *stack = tbld__malloc(nt + 1, sizeof(uint32_t));
  int64_t *idx = tbld__malloc(nt + 1, sizeof(int64_t));
  if (!out || !stack || !idx) {
    free(out), free(stack), free(idx);
    return TBLD_ENOMEM;
  }
  for (size_t t = 0; t < nt; t++)
    for (int k = 0; k < 3 && !out[t]; k++)
      if (T->nbr[3 * t + k] < 0 && !boundary_edge(T, T->tri[3 * t + (k + 1) % 3], T->tri[3 * t + (k + 2) % 3]))
        out[t] = 1, stack[sp++] = (uint32_t)t;
  while (sp) {
    uint32_t t = stack[--sp];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * (size_t)t + k];
      if (n < 0 || out[n] || boundary_edge(T, T->tri[3 * (size_t)t + (k + 1) % 3], T->tri[3 * (size_t)t + (k + 2) % 3]))
        continue;
      out[n] = 1, stack[sp++] = (uint32_t)n;
    }
  }
  for (size_t t = 0; t < nt; t++) idx[t] = out[t] ? -1 : (int64_t)kept++;
  for (size_t t = 0; t < nt; t++) {
    if (out[t]) continue;
    size_t u = (size_t)idx[t];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * t + k];
      T->tri[3 * u + k] = T->tri[3 * t + k];
      T->nbr[3 * u + k] = n < 0 ? -1 : idx[n];
    }
    T->cons[u] = T->cons[t];
  }
  T->nt = kept;
  free(out), free(stack), free(idx);
  return TBLD_OK;
}

/* The faces of the triangulation, with their neighbours and constrained edges, and the face of each point
 * off the contours. */
static int take_faces(tbld_context *ctx, tbld__ctin *T, tbld_shim_cdt *cdt) {
  free(T->tri), free(T->nbr), free(T->cons);
  tbld_shim_cdt_faces_out F;
  int rc = tbld_shim_cdt_faces(ctx, cdt, &F);
  T->tri = F.tri, T->nbr = F.nbr, T->cons = F.cons, T->nt = F.nt;
  if (rc == TBLD_OK && T->drop_outside) rc = drop_outside(T);
  if (rc == TBLD_OK)
    for (size_t t = 0; t < T->nt; t++) /* the region of each point off the contours */
      for (int k = 0; k < 3; k++)
        if (T->kind[T->tri[3 * t + k]] < 0) T->vreg[T->tri[3 * t + k]] = (uint32_t)t;
  return rc;
}

/* Names the contours behind a crossing the triangulation refused. */
static int crossing_error(tbld_context *ctx, const tbld__ctin *T, const tbld__clean *K, const tbld_contours *c,
                          const uint32_t *seg_in, size_t nseg, size_t ncs, const uint32_t *kept) {
  size_t f[2];
  double w[2];
  uint32_t *seg = tbld__malloc(2 * nseg + 1, sizeof(uint32_t)); /* over the points kept (equal points merged) */
  if (!seg) return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  for (size_t k = 0; k < 2 * nseg; k++) seg[k] = kept[seg_in[k]];
  int rc = tbld_shim_segments_cross(ctx, T->xy, seg, ncs, f, w); /* the contours among themselves first */
  if (rc == TBLD_OK && f[0] == (size_t)-1) rc = tbld_shim_segments_cross(ctx, T->xy, seg, nseg, f, w);
  free(seg);
  if (rc != TBLD_OK) return rc;
  if (f[0] == (size_t)-1)
    return tbld__error(ctx, TBLD_ESELFINTERSECT, "a spot height or boundary point lies on a contour segment");
  int32_t a = f[0] < ncs ? T->kind[seg_in[2 * f[0]]] : -1, b = f[1] < ncs ? T->kind[seg_in[2 * f[1]]] : -1;
  if (a < 0 || b < 0) {
    int32_t i = a >= 0 ? a : b;
    if (i < 0) return tbld__error(ctx, TBLD_ESELFINTERSECT, "boundary segments meet at (%.10g, %.10g)", w[0], w[1]);
    return tbld__error(ctx, TBLD_ESELFINTERSECT, "contour %zu (elevation %g) runs along or across the boundary at "
                       "(%.10g, %.10g)", K->src[i], c->elev[K->src[i]], w[0], w[1]);
  }
  if (a == b)
    return tbld__error(ctx, TBLD_ESELFINTERSECT, "contour %zu (elevation %g) crosses itself at (%.10g, %.10g)",
                       K->src[a], K->elev[a], w[0], w[1]);
  int at_end = 0; /* meeting at a point of one of them: they touch; else they cross */
  for (int i = 0; i < 2; i++)
    for (int e = 0; e < 2; e++) {
      const double *p = T->xy + 2 * (size_t)seg_in[2 * f[i] + (size_t)e];
      at_end |= p[0] == w[0] && p[1] == w[1];
    }
  return tbld__error(ctx, TBLD_ESELFINTERSECT, "contours %zu (elevation %g) and %zu (elevation %g) %s at (%.10g, "
                     "%.10g)", K->src[a], K->elev[a], K->src[b], K->elev[b], at_end ? "touch" : "cross", w[0], w[1]);
}

/* Two independent pieces of work on two threads (one after the other with one thread). */
typedef struct {
  int (*fn[2])(tbld_context *ctx, void *user);
  void *user[2];
} pair_job;

static int pair_run(tbld_context *wctx, size_t i, void *u) {
  pair_job *p = u;
  return p->fn[i](wctx, p->user[i]);
}

typedef struct {
  const tbld__ctin *T;
  const uint32_t *seg;
  size_t nseg;
  uint32_t *kept;
  tbld_shim_cdt *cdt;
  tbld__seg_index *ix;
  const double *lvl;
  size_t ncs;
} build_job;

static int job_cdt_head(tbld_context *ctx, void *u) { /* the first points sorted and in */
  build_job *b = u;
  return tbld_shim_cdt_part(ctx, b->cdt, 0, b->kept);
}

static int job_cdt_tail(tbld_context *ctx, void *u) { /* the other points sorted meanwhile */
  build_job *b = u;
  return tbld_shim_cdt_part(ctx, b->cdt, 1, b->kept);
}

static int job_cdt_finish(tbld_context *ctx, void *u) { /* the other points and the constraints */
  build_job *b = u;
  return tbld_shim_cdt_finish(ctx, b->cdt, b->seg, b->nseg, b->kept);
}

static int job_index(tbld_context *ctx, void *u) {
  build_job *b = u;
  if (tbld__seg_index_build(b->ix, b->T->xy, b->seg, b->lvl, b->ncs) != TBLD_OK)
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the contour distance index");
  return TBLD_OK;
}

typedef struct {
  tbld__ctin *T;
  const tbld__clean *K;
  const tbld__seg_index *ix;
  tbld_contour_terrain_report *r;
  tbld__flat_first *F;
  int remove;
} regions_job;

static int job_regions(tbld_context *ctx, void *u) { /* then the heights of the boundary's points */
  regions_job *j = u;
  int rc = tbld__ctin_regions(ctx, j->T, j->K, j->r);
  return rc == TBLD_OK ? tbld__ctin_heights(ctx, j->T, j->ix, j->K->np, NULL, NULL, NULL) : rc;
}

static int job_flat_first(tbld_context *ctx, void *u) {
  regions_job *j = u;
  if (tbld__ctin_flat_first(j->T, j->remove, j->F) != TBLD_OK)
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory finding flat faces");
  return TBLD_OK;
}

/* Cleans the contours and triangulates them with the boundary into T (the CGAL triangulation is freed once
 * its faces are taken); builds the distance index beside it. */
static int build(tbld_context *ctx, const tbld_contours *c, const tbld_contour_terrain_options *o, tbld__clean *K,
                 tbld__ctin *T, tbld__seg_index *ix, tbld_contour_terrain_report *r) {
  double t0 = tbld__now();
  tbld_shim_cdt *cdt = NULL;
  int rc = tbld__contours_clean(ctx, c, o->use_bounds ? o->bounds : NULL, o->boundary, o->boundary_points, o->snap,
                                o->densify, K, r);
  if (rc != TBLD_OK) return rc;
  if ((rc = find_interval(ctx, K, c, &T->interval)) != TBLD_OK) return rc;
  r->interval = T->interval;
  for (size_t i = 0; i < K->n; i++)
    for (size_t k = K->off[i]; k < K->off[i + 1]; k++)
      if (!tbld__ctin_add_point(T, K->xy[2 * k], K->xy[2 * k + 1], K->elev[i], (int32_t)i)) return TBLD_ENOMEM;
  size_t corner0 = T->np;
  for (size_t q = 0; q < K->npoly; q++)
    if (!tbld__ctin_add_point(T, K->poly[2 * q], K->poly[2 * q + 1], NAN, TBLD__PT_BOUNDARY)) return TBLD_ENOMEM;
  for (size_t s = 0; s < c->nspots; s++) {
    const double *p = c->spots + 3 * s;
    size_t e;
    double t;
    if (!tbld__point_in_ring(K->poly, K->npoly, p[0], p[1]) || tbld__poly_nearest(K->poly, K->npoly, p[0], p[1], &e, &t) <= K->snap) {
      r->spots_outside++;
      continue;
    }
    if (!tbld__ctin_add_point(T, p[0], p[1], p[2], TBLD__PT_SPOT)) return TBLD_ENOMEM;
    r->spots++;
  }
  if (r->spots_outside)
    tbld__log(ctx, TBLD_LOG_WARNING, "contours: %zu spot height(s) outside the boundary ignored", r->spots_outside);
  /* Segments: the contours, then the boundary through its corners and every contour point on it, in order. */
  size_t nb = 0, nseg = 0;
  bpt *B = tbld__malloc(K->npoly + K->non + 1, sizeof *B);
  uint32_t *seg = tbld__malloc(2 * (K->np + T->np + 4), sizeof(uint32_t));
  uint32_t *kept = tbld__malloc(T->np + 1, sizeof(uint32_t));
  if (!B || !seg || !kept) {
    free(B), free(seg), free(kept);
    return TBLD_ENOMEM;
  }
  for (size_t i = 0; i < K->n; i++)
    for (size_t k = K->off[i]; k + 1 < K->off[i + 1] || (K->closed[i] && k < K->off[i + 1]); k++) {
      seg[2 * nseg] = (uint32_t)k;
      seg[2 * nseg + 1] = (uint32_t)(k + 1 < K->off[i + 1] ? k + 1 : K->off[i]);
      nseg++;
    }
  size_t ncs = nseg;
  for (size_t q = 0; q < K->npoly; q++) B[nb++] = (bpt){(double)q, (uint32_t)(corner0 + q)};
  for (size_t i = 0; i < K->non; i++) B[nb++] = (bpt){(double)K->on[i].edge + K->on[i].t, K->on[i].point};
  qsort(B, nb, sizeof *B, bpt_cmp);
  size_t nbu = 0; /* one entry per place on the boundary: a contour point before a corner at the same place */
  for (size_t i = 0; i < nb; i++) {
    const double *p = T->xy + 2 * (size_t)B[i].v, *q = nbu ? T->xy + 2 * (size_t)B[nbu - 1].v : NULL;
    if (!q || p[0] != q[0] || p[1] != q[1]) B[nbu++] = B[i];
  }
  nb = nbu;
  if (nb > 1 && T->xy[2 * B[0].v] == T->xy[2 * B[nb - 1].v] && T->xy[2 * B[0].v + 1] == T->xy[2 * B[nb - 1].v + 1]) nb--;
  uint32_t *bpos = tbld__malloc(T->np + 1, sizeof(uint32_t)); /* place of a point around the boundary */
  if (!bpos) rc = TBLD_ENOMEM;
  for (size_t v = 0; bpos && v < T->np; v++) bpos[v] = UINT32_MAX;
  for (size_t i = 0; i < nb; i++) {
    seg[2 * nseg] = B[i].v, seg[2 * nseg + 1] = B[(i + 1) % nb].v;
    nseg++;
    if (bpos) bpos[B[i].v] = (uint32_t)i;
  }
  free(B);
  T->bpos = bpos, T->nb = nb, T->drop_outside = K->user_poly;
  double *lvl = tbld__malloc(ncs + 1, sizeof(double));
  if (!lvl) rc = TBLD_ENOMEM;
  for (size_t s = 0; s < ncs && lvl; s++) lvl[s] = T->z[seg[2 * s]];
  r->seconds_clean = tbld__now() - t0;
  t0 = tbld__now();
  /* the CDT in two steps of two jobs: its first points in while the rest are sorted, then the rest and the
   * constraints while the distance index is built */
  if (rc == TBLD_OK) rc = tbld_shim_cdt_begin(ctx, T->xy, T->np, &cdt);
  build_job bj = {T, seg, nseg, kept, cdt, ix, lvl, ncs};
  pair_job sort = {{job_cdt_head, job_cdt_tail}, {&bj, &bj}}, finish = {{job_cdt_finish, job_index}, {&bj, &bj}};
  if (rc == TBLD_OK) rc = tbld__parallel(ctx, 2, pair_run, &sort);
  if (rc == TBLD_OK) rc = tbld__parallel(ctx, 2, pair_run, &finish);
  if (rc == TBLD_ESELFINTERSECT) rc = crossing_error(ctx, T, K, c, seg, nseg, ncs, kept);
  for (size_t v = 0; v < K->np && rc == TBLD_OK; v++) /* contours that meet at a point */
    if (kept[v] != v && T->kind[kept[v]] >= 0) {
      int32_t a = T->kind[kept[v]], b = T->kind[v];
      if (a == b)
        rc = tbld__error(ctx, TBLD_ESELFINTERSECT, "contour %zu (elevation %g) touches itself at (%.10g, %.10g)",
                         K->src[a], K->elev[a], T->xy[2 * v], T->xy[2 * v + 1]);
      else
        rc = tbld__error(ctx, TBLD_ESELFINTERSECT, "contours %zu (elevation %g) and %zu (elevation %g) touch at "
                         "(%.10g, %.10g)", K->src[a], K->elev[a], K->src[b], K->elev[b], T->xy[2 * v], T->xy[2 * v + 1]);
    }
  for (size_t v = K->np; v < T->np && rc == TBLD_OK; v++)
    if (kept[v] != v) T->kind[v] = TBLD__PT_UNUSED; /* a corner or spot on another point */
  if (rc == TBLD_OK) rc = take_faces(ctx, T, cdt);
  if (cdt) tbld_shim_cdt_free(cdt);
  if (rc == TBLD_OK) { /* a point lying on another contour's segment splits it: more constrained edges */
    size_t sides = 0, hull = 0;
    for (size_t t = 0; t < T->nt; t++)
      for (int k = 0; k < 3; k++) sides += T->cons[t] >> k & 1, hull += T->nbr[3 * t + k] < 0;
    size_t u = nseg; /* distinct segments: a contour segment between neighbours on the boundary is a boundary one */
    for (size_t s = 0; s < ncs; s++) u -= boundary_edge(T, seg[2 * s], seg[2 * s + 1]);
    if ((sides + hull) / 2 != u) rc = crossing_error(ctx, T, K, c, seg, nseg, ncs, kept);
  }
  r->seconds_cdt = tbld__now() - t0; /* with the checks and the distance index */
  free(seg), free(lvl), free(kept);
  return rc;
}

/* A boundary polygon: 3 or more finite points, an area, edges that meet only at their shared corners. */
static int check_polygon(tbld_context *ctx, const double *p, size_t n) {
  if (!p || n < 3) return tbld__error(ctx, TBLD_EINVAL, "boundary polygon: %zu points (3 or more wanted)", n);
  double area2 = 0;
  for (size_t i = 0; i < n; i++) {
    if (!isfinite(p[2 * i]) || !isfinite(p[2 * i + 1]))
      return tbld__error(ctx, TBLD_EINVAL, "boundary polygon: point %zu is not finite", i);
    area2 += p[2 * i] * p[2 * ((i + 1) % n) + 1] - p[2 * ((i + 1) % n)] * p[2 * i + 1];
  }
  if (!(fabs(area2) > 0)) return tbld__error(ctx, TBLD_EINVAL, "boundary polygon: no area");
  uint32_t *seg = tbld__malloc(2 * n, sizeof(uint32_t));
  if (!seg) return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  for (size_t i = 0; i < n; i++) seg[2 * i] = (uint32_t)i, seg[2 * i + 1] = (uint32_t)((i + 1) % n);
  size_t f[2];
  double w[2];
  int rc = tbld_shim_segments_cross(ctx, p, seg, n, f, w);
  free(seg);
  if (rc == TBLD_OK && f[0] != (size_t)-1)
    rc = tbld__error(ctx, TBLD_EINVAL, "boundary polygon: edges %zu and %zu meet at (%.10g, %.10g)", f[0], f[1], w[0], w[1]);
  return rc;
}

static int contour_terrain_body(tbld_context *ctx, const tbld_contours *c, const tbld_contour_terrain_options *opts,
                                tbld_mesh **out, tbld_contour_terrain_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, c, "contours is NULL");
  tbld_contour_terrain_options o;
  if (tbld__check_contour_terrain_report(ctx, report) != TBLD_OK ||
      tbld__take_contour_terrain_options(ctx, opts, &o) != TBLD_OK)
    return TBLD_EINVAL;
  if (!(o.snap >= 0) || isinf(o.snap) || !(o.densify >= 0) || isinf(o.densify))
    return tbld__error(ctx, TBLD_EINVAL, "tbld_terrain_from_contours: snap %g and densify %g must be finite and >= 0",
                       o.snap, o.densify);
  if (o.use_bounds && !(o.bounds[0] < o.bounds[2] && o.bounds[1] < o.bounds[3] && isfinite(o.bounds[0]) &&
                        isfinite(o.bounds[1]) && isfinite(o.bounds[2]) && isfinite(o.bounds[3])))
    return tbld__error(ctx, TBLD_EINVAL, "tbld_terrain_from_contours: bounds [%g, %g] x [%g, %g] are not a rectangle",
                       o.bounds[0], o.bounds[2], o.bounds[1], o.bounds[3]);
  if (o.boundary_points) {
    int rc = check_polygon(ctx, o.boundary, o.boundary_points);
    if (rc != TBLD_OK) return rc;
  }
  if (!c->n) return tbld__error(ctx, TBLD_EINVAL, "tbld_terrain_from_contours: no contour");
  if (c->crs && tbld__crs_is_geographic(c->crs))
    return tbld__error(ctx, TBLD_EINVAL, "tbld_terrain_from_contours: the contours are in degrees; reproject them");
  tbld_contour_terrain_report r;
  memset(&r, 0, sizeof r);
  r.version = TBLD_CONTOUR_TERRAIN_REPORT_VERSION;
  r.contours_in = c->n;
  tbld__clean K;
  tbld__ctin T;
  memset(&K, 0, sizeof K), memset(&T, 0, sizeof T);
  tbld__seg_index ix;
  memset(&ix, 0, sizeof ix);
  int rc = build(ctx, c, &o, &K, &T, &ix, &r);
  double t0 = tbld__now();
  tbld__flat_first F;
  memset(&F, 0, sizeof F);
  regions_job rj = {&T, &K, &ix, &r, &F, o.remove_flat}; /* the regions and the first flat faces side by side */
  pair_job pj = {{job_regions, job_flat_first}, {&rj, &rj}};
  if (rc == TBLD_OK) rc = tbld__parallel(ctx, 2, pair_run, &pj);
  if (rc == TBLD_OK) rc = tbld__ctin_remove_flat(ctx, &T, &ix, o.remove_flat, &F, &r);
  tbld__flat_first_free(&F);
  r.seconds_heights = tbld__now() - t0;
  if (rc == TBLD_OK) { /* the shell: the points the faces use, in order */
    uint32_t *map = tbld__malloc(T.np + 1, sizeof(uint32_t));
    size_t nv = 0;
    if (!map) rc = TBLD_ENOMEM;
    for (size_t v = 0; map && v < T.np; v++) map[v] = UINT32_MAX;
    for (size_t t = 0; map && t < 3 * T.nt; t++)
      if (map[T.tri[t]] == UINT32_MAX) map[T.tri[t]] = 0;
    for (size_t v = 0; map && v < T.np; v++)
      if (map[v] == 0) map[v] = (uint32_t)nv++;
    tbld_mesh *m = map ? tbld__mesh_alloc(nv, T.nt) : NULL;
    if (map && !m) rc = TBLD_ENOMEM;
    if (m) {
      for (size_t v = 0; v < T.np; v++)
        if (map[v] != UINT32_MAX) {
          double *p = m->xyz + 3 * (size_t)map[v];
          p[0] = T.xy[2 * v], p[1] = T.xy[2 * v + 1], p[2] = T.z[v];
        }
      for (size_t t = 0; t < 3 * T.nt; t++) m->tri[t] = map[T.tri[t]];
      for (size_t t = 0; t < T.nt; t++) m->label[t] = TBLD_LABEL_TERRAIN, m->object[t] = -1;
      *out = m;
    }
    free(map);
  }
  tbld__seg_index_free(&ix);
  tbld__ctin_free(&T);
  tbld__clean_free(&K);
  if (rc == TBLD_ENOMEM) return tbld__error(ctx, rc, "out of memory building a terrain from %zu contours", c->n);
  if (rc != TBLD_OK) return rc;
  if (r.ambiguous)
    tbld__log(ctx, TBLD_LOG_WARNING, "contours: %zu region(s) could go up or down; chosen by the rule (a region on "
              "the boundary is below its level, one inside is above)", r.ambiguous);
  tbld__log(ctx, TBLD_LOG_INFO, "contours: %zu in, %zu after cleaning (%zu joined, %zu closed, %zu open, %zu dangling), "
            "interval %g, %zu regions (%zu one-level), %zu flat faces -> %zu left, %zu points inserted; %.3f + %.3f + "
            "%.3f s", r.contours_in, r.contours, r.joined, r.closed, r.open, r.dangling, r.interval, r.regions,
            r.summits, r.flat_found, r.flat_left, r.inserted, r.seconds_clean, r.seconds_cdt, r.seconds_heights);
  tbld__give_contour_terrain_report(report, &r);
  return tbld__ok(ctx);
}

int tbld_terrain_from_contours(tbld_context *ctx, const tbld_contours *c, const tbld_contour_terrain_options *opts,
                               tbld_mesh **out, tbld_contour_terrain_report *report) {
  return TBLD__STAGE(ctx, "terrain from contours", contour_terrain_body(ctx, c, opts, out, report));
}
