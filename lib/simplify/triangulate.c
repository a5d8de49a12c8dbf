/* Retriangulation of a polyset: each polygon meshed in its plane (terrain: a TIN in plan), chains shared. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/builder.h"
#include "../core/geom.h"
#include "../core/selfint.h"
#include "../core/topo.h"
#include "../shim/shim.h"
#include "polyset.h"

/* Two unit vectors u, v with u x v = n. */
static void frame(const double *n, double *u, double *v) {
  double a[3] = {1, 0, 0};
  if (fabs(n[0]) > 0.6) a[0] = 0, a[1] = 1;
  tbld__cross(n, a, v), tbld__normalize(v); /* v = n x a */
  tbld__cross(v, n, u);                     /* u = v x n, so u x v = n */
}

/* The points refinement put on one segment of a chain, by place t from its smaller vertex id. */
typedef struct {
  size_t n, cap;
  double *t;
  uint32_t *v;
} splits;

/* One point of a polygon's ring: its vertex, the segment the ring edge from it lies on and the places of
 * its two ends along that segment. */
typedef struct {
  uint32_t v;
  size_t seg;
  double t0, t1;
} ringpt;

/* What each polygon's meshing measured. */
typedef struct {
  double amin, err;
  size_t below, slivers, forced;
  int capped;
} polystat;

typedef struct {
  tbld_context *ctx;
  const tbld_polyset *ps;
  const tbld_mesh *mesh;
  tbld_triangulate_options o;
  uint8_t *keep; /* contour vertices the chains keep */
  double *X;     /* the mesh's vertices, then the points refinement adds */
  size_t nX, capX;
  tbld__hekey *seg; /* segments between kept contour vertices, sorted by key; .he: unused */
  size_t nseg;
  uint32_t *seg_poly; /* 2 per segment: its polygons (UINT32_MAX: none) */
  splits *sp;
  uint32_t **res; /* per polygon: its faces as vertex ids of X */
  size_t *res_n;
  polystat *stat;
  uint8_t *force, *dirty, *next_dirty;
  int restart;
  int attempt, rekeep; /* run()'s attempt; a height field asked for dropped contour points back (keep) */
  double done;         /* the progress reported */
  /* scratch */
  ringpt *rp;
  size_t cap_rp;
  uint32_t *stamp, *local; /* per mesh vertex: the call that numbered it last, and its number */
  uint32_t calls;
} tri_state;

static uint64_t seg_key(uint32_t a, uint32_t b) {
  return a < b ? (uint64_t)a << 32 | b : (uint64_t)b << 32 | a;
}

static size_t seg_find(const tri_state *s, uint64_t key) {
  size_t lo = 0, hi = s->nseg;
  while (lo < hi) {
    size_t mid = (lo + hi) / 2;
    if (s->seg[mid].key < key) lo = mid + 1;
    else hi = mid;
  }
  return lo < s->nseg && s->seg[lo].key == key ? lo : SIZE_MAX;
}

/* The kept vertices of contour c (n of them) into out (room for the contour). */
static size_t kept_of(const tri_state *s, size_t c, uint32_t *out) {
  size_t n = 0;
  for (size_t q = s->ps->pt_off[c]; q < s->ps->pt_off[c + 1]; q++)
    if (s->keep[s->ps->pts[q]]) out[n++] = s->ps->pts[q];
  return n;
}

static void splits_clear(tri_state *s) {
  for (size_t k = 0; k < s->nseg; k++) free(s->sp[k].t), free(s->sp[k].v);
  free(s->sp), free(s->seg), free(s->seg_poly);
  s->sp = NULL, s->seg = NULL, s->seg_poly = NULL, s->nseg = 0;
}

/* The segments of the polygons' contours, with their polygons (those that keep their faces too: a segment they
 * share is never split, as that would be a T-junction in their faces); no split points yet. */
static int segments_build(tri_state *s) {
  const tbld_polyset *ps = s->ps;
  splits_clear(s);
  size_t n = 0, cap = 0;
  tbld__hekey *k = NULL;
  uint32_t *kv = tbld__malloc(ps->pt_off[ps->ncontours] + 1, sizeof(uint32_t));
  if (!kv) return TBLD_ENOMEM;
  for (size_t i = 0; i < ps->n; i++) {
    for (size_t c = ps->contour_off[i]; c < ps->contour_off[i + 1]; c++) {
      size_t m = kept_of(s, c, kv);
      if (!tbld__grow((void **)&k, &cap, n + m, sizeof *k)) {
        free(kv), free(k);
        return TBLD_ENOMEM;
      }
      for (size_t j = 0; j < m; j++) k[n].key = seg_key(kv[j], kv[(j + 1) % m]), k[n++].he = (uint32_t)i;
    }
  }
  free(kv);
  tbld__hekey *tmp = tbld__malloc(n + 1, sizeof *tmp);
  int rc = tmp && tbld__radix_sort(k ? k : tmp, tmp, n) == TBLD_OK ? TBLD_OK : TBLD_ENOMEM;
  free(tmp);
  size_t ns = 0;
  uint32_t *poly = rc == TBLD_OK ? tbld__malloc(2 * n + 2, sizeof(uint32_t)) : NULL;
  if (!poly) rc = TBLD_ENOMEM;
  for (size_t q = 0; rc == TBLD_OK && q < n; q++) {
    if (ns && k[ns - 1].key == k[q].key) {
      poly[2 * (ns - 1) + 1] = k[q].he;
      continue;
    }
    k[ns] = k[q], poly[2 * ns] = k[q].he, poly[2 * ns + 1] = UINT32_MAX, ns++;
  }
  s->sp = rc == TBLD_OK ? tbld__calloc(ns + 1, sizeof(splits)) : NULL;
  if (!s->sp) {
    free(k), free(poly);
    return TBLD_ENOMEM;
  }
  s->seg = k, s->nseg = ns, s->seg_poly = poly;
  return TBLD_OK;
}

static uint32_t add_vertex(tri_state *s, const double *p) {
  if (s->nX >= UINT32_MAX || !tbld__grow((void **)&s->X, &s->capX, 3 * (s->nX + 1), sizeof(double))) return UINT32_MAX;
  memcpy(s->X + 3 * s->nX, p, 3 * sizeof(double));
  return (uint32_t)s->nX++;
}

/* Whether segment g borders a polygon that keeps its own faces: splitting it would leave a T-junction there. */
static int frozen(const tri_state *s, size_t g) {
  if (s->o.keep_border && s->seg_poly[2 * g + 1] == UINT32_MAX) return 1; /* the mesh's border, kept as it is */
  for (int k = 0; k < 2; k++) {
    uint32_t q = s->seg_poly[2 * g + k];
    if (q != UINT32_MAX && s->force[q]) return 1;
  }
  return 0;
}

/* A new point at place t of segment g (from its smaller vertex), shared with the polygons on both sides:
 * those other than i are meshed again with it. */
static uint32_t add_split(tri_state *s, size_t g, double t, size_t i) {
  uint32_t a = (uint32_t)(s->seg[g].key >> 32), b = (uint32_t)s->seg[g].key;
  double p[3];
  for (int d = 0; d < 3; d++) p[d] = s->X[3 * (size_t)a + d] + t * (s->X[3 * (size_t)b + d] - s->X[3 * (size_t)a + d]);
  uint32_t v = add_vertex(s, p);
  splits *l = &s->sp[g];
  size_t c1 = l->cap, c2 = l->cap;
  if (v == UINT32_MAX || !tbld__grow((void **)&l->t, &c1, l->n + 1, sizeof(double)) ||
      !tbld__grow((void **)&l->v, &c2, l->n + 1, sizeof(uint32_t)))
    return UINT32_MAX;
  l->cap = c1;
  size_t at = l->n;
  while (at > 0 && l->t[at - 1] > t) l->t[at] = l->t[at - 1], l->v[at] = l->v[at - 1], at--;
  l->t[at] = t, l->v[at] = v, l->n++;
  for (int k = 0; k < 2; k++) {
    uint32_t q = s->seg_poly[2 * g + k];
    if (q != UINT32_MAX && q != i) s->next_dirty[q] = 1;
  }
  return v;
}

/* Polygon i keeps its own faces from now on (and its whole contours, for its neighbours): start again. */
static void give_up(tri_state *s, size_t i) {
  s->force[i] = 1, s->restart = 1;
}

static int keep_own(tri_state *s, size_t i) {
  size_t f0 = s->ps->face_off[i], nf = s->ps->face_off[i + 1] - f0;
  free(s->res[i]);
  s->res[i] = tbld__malloc(3 * nf + 1, sizeof(uint32_t));
  if (!s->res[i]) return TBLD_ENOMEM;
  for (size_t k = 0; k < nf; k++)
    for (int j = 0; j < 3; j++) s->res[i][3 * k + j] = s->mesh->tri[3 * (size_t)s->ps->faces[f0 + k] + j];
  s->res_n[i] = nf;
  return TBLD_OK;
}

/* Faces of polygon i (its own) with an angle below TBLD_SLIVER_DEG. */
static size_t own_slivers(const tri_state *s, size_t i) {
  size_t n = 0;
  for (size_t k = s->ps->face_off[i]; k < s->ps->face_off[i + 1]; k++) {
    double ang[3];
    tbld__tri_angles(s->mesh, s->ps->faces[k], ang);
    n += fmin(ang[0], fmin(ang[1], ang[2])) * (180.0 / 3.14159265358979323846) < TBLD_SLIVER_DEG;
  }
  return n;
}

/* Point q of the segment walked from a (fwd: a is its smaller vertex): 0 is a, 1.. the splits, n + 1 the
 * other end; and its place along the segment. */
static uint32_t point_at(const splits *l, int fwd, size_t q, uint32_t a) {
  return q == 0 ? a : l->v[fwd ? q - 1 : l->n - q];
}
static double place(const splits *l, int fwd, size_t q) {
  if (q == 0) return fwd ? 0 : 1;
  if (q == l->n + 1) return fwd ? 1 : 0;
  return l->t[fwd ? q - 1 : l->n - q];
}

/* Numbers mesh vertex v for the call tagged tag (first come, first numbered); returns its number. */
static uint32_t number(tri_state *s, uint32_t tag, uint32_t v, size_t *n) {
  if (s->stamp[v] != tag) s->stamp[v] = tag, s->local[v] = (uint32_t)(*n)++;
  return s->local[v];
}

/* The ring (of nr, of the given sizes) that point e is on, nr if none; *base: that ring's first point. */
static size_t ring_of(const size_t *sizes, size_t nr, size_t e, size_t *base) {
  size_t r = 0;
  *base = 0;
  while (r < nr && *base + sizes[r] <= e) *base += sizes[r++];
  return r;
}

/* The point after e on its ring (so e and it are always on the same ring). */
static size_t ring_next(const size_t *sizes, size_t nr, size_t e) {
  size_t base, r = ring_of(sizes, nr, e, &base);
  return r < nr ? base + (e - base + 1) % sizes[r] : SIZE_MAX;
}

/* The dropped points of the chain under ring edge e of a polygon whose rings (contours c0.. of the given
 * sizes) are in s->rp: kept again. Returns how many. */
static size_t keep_between(tri_state *s, size_t c0, const size_t *sizes, size_t nr, size_t e) {
  size_t base, r = ring_of(sizes, nr, e, &base);
  if (r == nr) return 0;
  const tbld_polyset *ps = s->ps;
  uint64_t key = s->seg[s->rp[e].seg].key;
  uint32_t ends[2] = {(uint32_t)(key >> 32), (uint32_t)key};
  size_t q0 = ps->pt_off[c0 + r], n = ps->pt_off[c0 + r + 1] - q0, back = 0;
  for (size_t q = 0; q < n; q++) { /* from one end forwards over dropped points to the other */
    uint32_t v = ps->pts[q0 + q];
    if (v != ends[0] && v != ends[1]) continue;
    size_t k = 1;
    while (k < n && !s->keep[ps->pts[q0 + (q + k) % n]]) k++;
    uint32_t w = ps->pts[q0 + (q + k) % n];
    if (k == 1 || w != (v == ends[0] ? ends[1] : ends[0])) continue;
    for (size_t j = 1; j < k; j++) s->keep[ps->pts[q0 + (q + j) % n]] = 1;
    back += k - 1;
  }
  return back;
}

/* One call of mesh_polygon: polygon i's rings (s->rp[0..nring), sizes per contour), the points handed to the
 * shim (npts: the rings, then for a height field its ncand inner vertices and its dropped contour vertices) in
 * the plane's frame (xy, z), and a height field's faces over them (in_tris). */
typedef struct {
  size_t i, c0, nr, nring, npts, ncand, f0, nf;
  int hf;
  uint32_t tag; /* marks the mesh vertices this call numbered */
  size_t *sizes;
  uint32_t *in_tris;
  double *xy, *z, u[3], v[3];
  const double *nrm, *org;
} pjob;

/* Mesh vertex w of face k of the polygon. */
static uint32_t corner(const tri_state *s, const pjob *J, size_t k, int j) {
  return s->mesh->tri[3 * (size_t)s->ps->faces[J->f0 + k] + j];
}

/* The rings: each contour's kept vertices and the split points between them, into s->rp; a contour of fewer
 * than three, or a ring edge on no segment, gives the polygon up. */
static int rings_of(tri_state *s, pjob *J) {
  const tbld_polyset *ps = s->ps;
  size_t c1 = J->c0 + J->nr, n = 0;
  uint32_t *kv = tbld__malloc(ps->pt_off[c1] - ps->pt_off[J->c0] + 1, sizeof(uint32_t));
  if (!kv) return TBLD_ENOMEM;
  int thin = 0;
  for (size_t c = J->c0; c < c1; c++) {
    size_t m = kept_of(s, c, kv), before = n;
    thin |= m < 3;
    for (size_t j = 0; j < m; j++) {
      uint32_t a = kv[j], b = kv[(j + 1) % m];
      size_t g = seg_find(s, seg_key(a, b));
      if (g == SIZE_MAX) {
        thin = 1;
        continue;
      }
      const splits *l = &s->sp[g];
      if (!tbld__grow((void **)&s->rp, &s->cap_rp, n + l->n + 1, sizeof(ringpt))) {
        free(kv);
        return TBLD_ENOMEM;
      }
      for (size_t q = 0; q <= l->n; q++) { /* a, then the splits from a towards b */
        ringpt *r = &s->rp[n++];
        r->seg = g, r->v = point_at(l, a < b, q, a), r->t0 = place(l, a < b, q), r->t1 = place(l, a < b, q + 1);
      }
    }
    J->sizes[c - J->c0] = n - before;
  }
  free(kv);
  J->nring = J->npts = n;
  if (thin) give_up(s, J->i);
  return TBLD_OK;
}

/* Numbers the points: the rings (a plane met twice by its rings is given up: its inside is ambiguous), then for
 * a height field the inner vertices and the contour vertices dropped, and its faces over those numbers. */
static int number_points(tri_state *s, pjob *J) {
  const tbld_polyset *ps = s->ps;
  int pinched = 0;
  for (size_t q = 0; q < J->nring; q++) {
    uint32_t v = s->rp[q].v;
    if (v < s->mesh->nv) {
      if (s->stamp[v] == J->tag) pinched = 1;
      s->stamp[v] = J->tag, s->local[v] = (uint32_t)q;
    }
  }
  if (pinched && !J->hf) give_up(s, J->i);
  if (s->force[J->i] || !J->hf) return TBLD_OK;
  if (!(J->in_tris = tbld__malloc(3 * J->nf + 1, sizeof(uint32_t)))) return TBLD_ENOMEM;
  size_t q0 = ps->pt_off[J->c0], q1 = ps->pt_off[J->c0 + J->nr];
  /* candidates: face corners not on a contour (numbered first), then dropped contour vertices */
  for (size_t q = q0; q < q1; q++)
    if (s->stamp[ps->pts[q]] != J->tag) s->stamp[ps->pts[q]] = J->tag, s->local[ps->pts[q]] = UINT32_MAX;
  for (size_t k = 0; k < J->nf; k++)
    for (int j = 0; j < 3; j++)
      if (s->stamp[corner(s, J, k, j)] != J->tag) number(s, J->tag, corner(s, J, k, j), &J->npts), J->ncand++;
  for (size_t q = q0; q < q1; q++)
    if (s->local[ps->pts[q]] == UINT32_MAX) s->local[ps->pts[q]] = (uint32_t)J->npts++;
  for (size_t k = 0; k < J->nf; k++)
    for (int j = 0; j < 3; j++) J->in_tris[3 * k + j] = s->local[corner(s, J, k, j)];
  return TBLD_OK;
}

static void to_frame(const pjob *J, const double *p, double *xy, double *z) {
  double r[3];
  tbld__sub(p, J->org, r);
  xy[0] = tbld__dot(r, J->u), xy[1] = tbld__dot(r, J->v), *z = tbld__dot(r, J->nrm);
}

/* The points in the polygon's frame: the rings, and a height field's other face corners. */
static int frame_points(const tri_state *s, pjob *J) {
  J->xy = tbld__malloc(2 * J->npts + 1, sizeof(double));
  J->z = tbld__malloc(J->npts + 1, sizeof(double));
  if (!J->xy || !J->z) return TBLD_ENOMEM;
  for (size_t q = 0; q < J->nring; q++) to_frame(J, s->X + 3 * (size_t)s->rp[q].v, J->xy + 2 * q, J->z + q);
  for (size_t k = 0; J->hf && k < J->nf; k++)
    for (int j = 0; j < 3; j++) {
      uint32_t w = corner(s, J, k, j), q = s->local[w];
      if (q >= J->nring) to_frame(J, s->mesh->xyz + 3 * (size_t)w, J->xy + 2 * (size_t)q, J->z + q);
    }
  return TBLD_OK;
}

/* Ring edges a face below min_angle asks to split: in the middle, for both sides, once per call. */
static int split_requests(tri_state *s, const pjob *J, const tbld_shim_pmesh_out *out) {
  if (!out->nsplit) return TBLD_OK;
  uint8_t *asked = tbld__calloc(J->nring + 1, 1);
  if (!asked) return TBLD_ENOMEM;
  int rc = TBLD_OK;
  for (size_t k = 0; k < out->nsplit && rc == TBLD_OK; k++) {
    uint32_t e1 = out->split[2 * k], e2 = out->split[2 * k + 1];
    size_t j = SIZE_MAX;
    if (ring_next(J->sizes, J->nr, e1) == e2) j = e1;
    else if (ring_next(J->sizes, J->nr, e2) == e1) j = e2;
    if (j == SIZE_MAX || asked[j]) continue;
    asked[j] = 1;
    const ringpt *rj = &s->rp[j];
    if (frozen(s, rj->seg)) continue;
    if (add_split(s, rj->seg, 0.5 * (rj->t0 + rj->t1), J->i) == UINT32_MAX) rc = TBLD_ENOMEM;
    s->next_dirty[J->i] = 1;
  }
  free(asked);
  return rc;
}

/* The shim's mesh of the polygon taken: its new inner points added, the contour points it wants back kept
 * (all meshed again), its split requests made, its faces and figures stored. */
static int take_mesh(tri_state *s, const pjob *J, const tbld_shim_pmesh_out *out) {
  uint32_t *gid = tbld__malloc(J->npts + out->nnew + 1, sizeof(uint32_t));
  if (!gid) return TBLD_ENOMEM;
  for (size_t k = 0; k < J->nring; k++) gid[k] = s->rp[k].v;
  for (size_t k = J->nring; k < J->npts; k++) gid[k] = UINT32_MAX;
  for (size_t k = 0; k < J->nf && J->hf; k++)
    for (int j = 0; j < 3; j++) {
      uint32_t w = corner(s, J, k, j);
      if (s->local[w] >= J->nring) gid[s->local[w]] = w;
    }
  int rc = TBLD_OK;
  for (size_t k = 0; k < out->nnew && rc == TBLD_OK; k++) { /* inside: on the plane (on the TIN) */
    double p[3];
    const double *q = out->new_xyz + 3 * k;
    for (int d = 0; d < 3; d++) p[d] = J->org[d] + q[0] * J->u[d] + q[1] * J->v[d] + q[2] * J->nrm[d];
    if ((gid[J->npts + k] = add_vertex(s, p)) == UINT32_MAX) rc = TBLD_ENOMEM;
  }
  for (size_t k = 0; k < out->nkeep; k++) /* back on their chains, for both sides: all meshed again */
    s->keep[gid[out->keep[k]]] = 1, s->rekeep = 1;
  if (rc == TBLD_OK) rc = split_requests(s, J, out);
  size_t i = J->i;
  if (rc == TBLD_OK) {
    free(s->res[i]);
    s->res[i] = tbld__malloc(3 * out->ntri + 1, sizeof(uint32_t));
    if (!s->res[i]) rc = TBLD_ENOMEM;
    for (size_t k = 0; rc == TBLD_OK && k < 3 * out->ntri; k++) s->res[i][k] = gid[out->tri[k]];
    s->res_n[i] = rc == TBLD_OK ? out->ntri : 0;
    polystat st = {out->min_angle, out->max_err, out->below, out->slivers, out->slivers_forced, out->capped};
    s->stat[i] = st;
  }
  free(gid);
  return rc;
}

/* Meshes polygon i once with the chains' current points; refine: with the quality options; requests: and
 * split the ring edges of faces left below min_angle (it is meshed again then, and so are its neighbours). */
static int mesh_polygon(tri_state *s, size_t i, int refine, int requests) {
  const tbld_polyset *ps = s->ps;
  if (s->force[i]) return keep_own(s, i);
  pjob J = {i, ps->contour_off[i], ps->contour_off[i + 1] - ps->contour_off[i], 0, 0, 0, ps->face_off[i],
            ps->face_off[i + 1] - ps->face_off[i], ps->hf[i], ++s->calls, NULL, NULL, NULL, NULL, {0, 0, 0}, {0, 0, 0},
            ps->plane[i].normal, ps->plane[i].point};
  frame(J.nrm, J.u, J.v);
  J.sizes = tbld__malloc(J.nr + 1, sizeof(size_t));
  int rc = J.sizes ? rings_of(s, &J) : TBLD_ENOMEM;
  if (rc == TBLD_OK && !s->force[i]) rc = number_points(s, &J);
  if (rc == TBLD_OK && !s->force[i]) rc = frame_points(s, &J);
  if (rc == TBLD_OK && !s->force[i]) {
    int q = refine;
    /* a TIN gets the whole tolerance vertically: it is exact along its (simplified) chains */
    tbld_shim_pmesh_in in = {J.npts, J.nr, J.ncand, J.hf ? J.nf : 0, J.xy, J.hf ? J.z : NULL, J.sizes, J.in_tris,
                             2 * ps->tol[i], q ? s->o.min_angle : 0, q ? s->o.max_edge : 0, q ? s->o.max_area : 0,
                             10 * J.npts + 100, q && requests, 2 * ps->tol[i], J.hf && s->attempt < 8};
    tbld_shim_pmesh_out out;
    int crc = tbld_shim_polygon_mesh(s->ctx, &in, &out);
    if (crc == TBLD_ENOMEM) rc = crc;
    else if (crc != TBLD_OK || out.ntri == 0) { /* contours that cross in the plane: the points between them back */
      size_t back = 0;
      for (size_t k = 0; k < out.ncross && s->attempt < 8; k++)
        back += keep_between(s, J.c0, J.sizes, J.nr, out.cross[k]);
      if (back) {
        s->rekeep = 1;
        tbld__log(s->ctx, TBLD_LOG_DEBUG, "triangulation: %zu contour point(s) back where simplified chains cross in "
                  "a polygon's plane (attempt %d)", back, s->attempt);
      } else give_up(s, i);
    }
    if (rc == TBLD_OK && !s->force[i]) rc = take_mesh(s, &J, &out);
    tbld_shim_pmesh_free(&out);
  }
  if (rc == TBLD_OK && s->force[i]) rc = keep_own(s, i);
  free(J.sizes), free(J.in_tris), free(J.xy), free(J.z);
  return rc;
}

/* All polygons' faces in one mesh view over X (tri, poly: malloc'd); *nt faces. */
static int assemble(const tri_state *s, uint32_t **tri, uint32_t **poly, size_t *nt) {
  size_t n = 0;
  for (size_t i = 0; i < s->ps->n; i++) n += s->res_n[i];
  *tri = tbld__malloc(3 * n + 1, sizeof(uint32_t)), *poly = tbld__malloc(n + 1, sizeof(uint32_t));
  if (!*tri || !*poly) return TBLD_ENOMEM;
  size_t at = 0;
  for (size_t i = 0; i < s->ps->n; i++) {
    memcpy(*tri + 3 * at, s->res[i], 3 * s->res_n[i] * sizeof(uint32_t));
    for (size_t k = 0; k < s->res_n[i]; k++) (*poly)[at + k] = (uint32_t)i;
    at += s->res_n[i];
  }
  *nt = n;
  return TBLD_OK;
}

/* Where two polygons' triangulations overlap (a chain that bulges out of both in their own planes), an edge
 * gets more than two faces or two faces the same way round: those polygons keep their faces. Returns how
 * many were given up, or SIZE_MAX on OOM. */
static size_t overlaps(tri_state *s, const uint32_t *tri, const uint32_t *poly, size_t nt) {
  tbld_mesh view = {s->nX, nt, s->X, (uint32_t *)tri, NULL, NULL, NULL, NULL};
  tbld__edges e;
  if (tbld__edges_build(&view, &e) != TBLD_OK) return SIZE_MAX;
  size_t bad = 0;
  for (size_t k = 0; k < e.nedges; k++) {
    size_t h0 = e.start[k], h1 = e.start[k + 1];
    int ok = h1 - h0 == 1 || (h1 - h0 == 2 && tbld__he_from(&view, e.he[h0].he) != tbld__he_from(&view, e.he[h0 + 1].he));
    for (size_t h = h0; !ok && h < h1; h++) {
      uint32_t q = poly[e.he[h].he / 3];
      if (!s->force[q]) give_up(s, q), bad++;
    }
  }
  tbld__edges_free(&e);
  return bad;
}

/* Where new faces cross others (two buildings a few millimetres apart, each polygon moved within its
 * tolerance), the polygons with a new face in such a pair keep their faces; *bad counts them. The faces of a
 * height field inside its rings (no corner on a contour) are not tested against each other: a TIN is one
 * sheet over its plan, and the terrain's TINs do not overlap in plan. */
static int crossings(tri_state *s, const uint32_t *tri, const uint32_t *poly, size_t nt, size_t *bad) {
  const tbld_polyset *ps = s->ps;
  uint8_t *hit = tbld__calloc(nt + 1, 1), *deg = tbld__malloc(nt + 1, 1), *focus = tbld__malloc(nt + 1, 1);
  uint8_t *ring = tbld__calloc(s->nX + 1, 1);
  int rc = hit && deg && focus && ring ? tbld_shim_degenerate_faces(s->ctx, s->X, tri, nt, deg) : TBLD_ENOMEM;
  for (size_t q = 0; ring && q < ps->pt_off[ps->contour_off[ps->n]]; q++) ring[ps->pts[q]] = 1;
  for (size_t f = 0; rc == TBLD_OK && f < nt; f++)
    focus[f] = !ps->hf[poly[f]] || ring[tri[3 * f]] || ring[tri[3 * f + 1]] || ring[tri[3 * f + 2]];
  if (rc == TBLD_OK) rc = tbld__intersecting_faces(s->ctx, s->X, s->nX, tri, nt, deg, focus, hit);
  for (size_t f = 0; rc == TBLD_OK && f < nt; f++)
    if (hit[f] && !s->force[poly[f]]) give_up(s, poly[f]), ++*bad;
  free(hit), free(deg), free(focus), free(ring);
  return rc;
}

static int run(tri_state *s) {
  const tbld_polyset *ps = s->ps;
  int rc = tbld__polyset_chains(ps, s->mesh, s->keep), done = 0;
  for (int attempt = 0; rc == TBLD_OK && !done && attempt < 16; attempt++) {
    s->attempt = attempt, s->rekeep = 0;
    for (size_t i = 0; i < ps->n; i++) /* a polygon keeping its faces keeps its whole contours: so do its neighbours */
      if (s->force[i])
        for (size_t q = ps->pt_off[ps->contour_off[i]]; q < ps->pt_off[ps->contour_off[i + 1]]; q++) s->keep[ps->pts[q]] = 1;
    s->nX = s->mesh->nv, s->restart = 0;
    if ((rc = segments_build(s)) != TBLD_OK) break;
    memset(s->dirty, 1, ps->n);
    /* mesh, and mesh again the polygons that got new points on their chains, until none does (the last round
     * asks for no more, so that ends); the planes may ask for three rounds after the TINs' one (round 5): the
     * TINs' requests cut walls that then need cuts of their own */
    for (int round = 0; round < 10 && rc == TBLD_OK && !s->restart; round++) {
      s->done = fmax(s->done, round / 10.0); /* the rounds of the attempts: never back */
      if ((rc = tbld__progress(s->ctx, s->done)) != TBLD_OK) break;
      memset(s->next_dirty, 0, ps->n);
      size_t any = 0;
      for (int big = 0; big < 2; big++) /* the height fields last: a polygon given up starts all again */
        for (size_t i = 0; i < ps->n && rc == TBLD_OK; i++) { /* on past a polygon given up: all of the round's are
                                                                  found before the attempt starts again */
          if (!s->dirty[i] || ps->hf[i] != big) continue;
          if (big && any && round < 5) { /* a TIN waits for the planes' chain points to settle: meshed once */
            s->next_dirty[i] = 1;
            continue;
          }
          rc = mesh_polygon(s, i, 1, round < (big ? 6 : 9)), any++;
        }
      memcpy(s->dirty, s->next_dirty, ps->n);
      if (s->rekeep) { /* the chains changed: segments and all polygons again */
        s->restart = 1;
        tbld__log(s->ctx, TBLD_LOG_DEBUG, "triangulation: contour points back on their chains for the TINs (attempt %d)",
                  s->attempt);
      }
      if (!any) break;
    }
    if (rc != TBLD_OK || s->restart) continue;
    uint32_t *tri = NULL, *poly = NULL;
    size_t nt = 0, bad = 0;
    rc = assemble(s, &tri, &poly, &nt);
    if (rc == TBLD_OK && (bad = overlaps(s, tri, poly, nt)) == SIZE_MAX) rc = TBLD_ENOMEM;
    if (rc == TBLD_OK && !bad) rc = crossings(s, tri, poly, nt, &bad);
    free(tri), free(poly);
    done = rc == TBLD_OK && !bad;
  }
  if (rc == TBLD_OK && !done) { /* no consistent set after all these attempts: the input, unchanged */
    tbld__log(s->ctx, TBLD_LOG_WARNING, "triangulation: no consistent retriangulation found; the mesh is left as it is");
    for (size_t i = 0; i < ps->n && rc == TBLD_OK; i++) s->force[i] = 1, rc = keep_own(s, i);
  }
  return rc;
}

/* The new mesh: only the vertices its faces use, each face its polygon's label and object. */
static tbld_mesh *compact(const tri_state *s, size_t *steiner) {
  uint32_t *tri = NULL, *poly = NULL;
  size_t nt = 0, nv = 0;
  tbld_mesh *m = NULL;
  uint32_t *map = tbld__malloc(s->nX + 1, sizeof(uint32_t));
  if (map && assemble(s, &tri, &poly, &nt) == TBLD_OK) {
    memset(map, 0xff, (s->nX + 1) * sizeof(uint32_t));
    *steiner = 0;
    for (size_t k = 0; k < 3 * nt; k++)
      if (map[tri[k]] == UINT32_MAX) map[tri[k]] = (uint32_t)nv++, *steiner += tri[k] >= s->mesh->nv;
    m = tbld__mesh_alloc(nv, nt);
  }
  if (m) {
    for (size_t w = 0; w < s->nX; w++)
      if (map[w] != UINT32_MAX) memcpy(m->xyz + 3 * (size_t)map[w], s->X + 3 * w, 3 * sizeof(double));
    for (size_t k = 0; k < 3 * nt; k++) m->tri[k] = map[tri[k]];
    for (size_t k = 0; k < nt; k++) {
      m->label[k] = s->ps->label[poly[k]], m->object[k] = s->ps->object[poly[k]];
      m->material[k] = s->ps->material[poly[k]];
    }
  }
  free(map), free(tri), free(poly);
  return m;
}

int tbld__triangulate_options_take(tbld_context *ctx, const tbld_triangulate_options *in, tbld_triangulate_options *o) {
  if (tbld__take_triangulate_options(ctx, in, o) != TBLD_OK) return TBLD_EINVAL;
  if (!(o->min_angle >= 0 && o->min_angle <= 35) || !(o->max_area >= 0) || !isfinite(o->max_area) ||
      !(o->max_edge >= 0) || !isfinite(o->max_edge))
    return tbld__error(ctx, TBLD_EINVAL, "triangulate options: min_angle %g (want 0 to 35 degrees), max_area %g and "
                       "max_edge %g (want >= 0)", o->min_angle, o->max_area, o->max_edge);
  return TBLD_OK;
}

static int triangulate_body(tbld_context *ctx, const tbld_polyset *ps, const tbld_mesh *mesh,
                            const tbld_triangulate_options *opts, tbld_mesh **out, tbld_simplify_report *report) {
  tbld_triangulate_options o;
  if (tbld__triangulate_options_take(ctx, opts, &o) != TBLD_OK || tbld__check_simplify_report(ctx, report) != TBLD_OK)
    return TBLD_EINVAL;
  if (ps->mesh_nv != mesh->nv || ps->mesh_nt != mesh->nt)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_triangulate: the polyset comes from a mesh of %zu vertices and "
                       "%zu faces, not this one (%zu, %zu)", ps->mesh_nv, ps->mesh_nt, mesh->nv, mesh->nt);
  if (ps->n > UINT32_MAX - 1 || mesh->nv > UINT32_MAX - 1)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_triangulate: too many polygons or vertices");
  double t0 = tbld__now();
  tri_state s;
  memset(&s, 0, sizeof s);
  s.ctx = ctx, s.ps = ps, s.mesh = mesh, s.o = o;
  size_t n = ps->n + 1;
  s.keep = tbld__malloc(mesh->nv + 1, 1);
  s.res = tbld__calloc(n, sizeof *s.res), s.res_n = tbld__calloc(n, sizeof *s.res_n);
  s.stat = tbld__calloc(n, sizeof *s.stat);
  s.force = tbld__calloc(n, 1), s.dirty = tbld__calloc(n, 1);
  s.next_dirty = tbld__calloc(n, 1);
  s.stamp = tbld__calloc(mesh->nv + 1, sizeof(uint32_t)), s.local = tbld__malloc(mesh->nv + 1, sizeof(uint32_t));
  int rc = s.keep && s.res && s.res_n && s.stat && s.force && s.dirty && s.next_dirty && s.stamp &&
           s.local && tbld__grow((void **)&s.X, &s.capX, 3 * mesh->nv + 3, sizeof(double)) ? TBLD_OK : TBLD_ENOMEM;
  if (rc == TBLD_OK) {
    memcpy(s.X, mesh->xyz, 3 * mesh->nv * sizeof(double));
    rc = run(&s);
  }
  tbld_mesh *m = NULL;
  size_t steiner = 0;
  if (rc == TBLD_OK && !(m = compact(&s, &steiner))) rc = TBLD_ENOMEM;
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  if (m) {
    r.faces_in = mesh->nt, r.faces_out = m->nt, r.polygons = ps->n, r.contours = ps->ncontours, r.steiner = steiner;
    r.min_angle = 180;
    for (size_t i = 0; i < ps->n; i++) {
      r.heightfields += ps->hf[i];
      if (s.force[i]) { /* its own faces: the input's slivers stay */
        r.kept++;
        r.slivers_forced += own_slivers(&s, i);
        continue;
      }
      if (s.stat[i].amin < r.min_angle) r.min_angle = s.stat[i].amin;
      if (s.stat[i].err > r.tin_max_err) r.tin_max_err = s.stat[i].err;
      r.below_min_angle += s.stat[i].below, r.capped += s.stat[i].capped != 0;
      r.slivers += s.stat[i].slivers, r.slivers_forced += s.stat[i].forced;
    }
    r.seconds_triangulate = tbld__now() - t0;
  }
  for (size_t i = 0; i < ps->n && s.res; i++) free(s.res[i]);
  splits_clear(&s);
  free(s.keep), free(s.res), free(s.res_n), free(s.stat), free(s.force), free(s.dirty);
  free(s.next_dirty), free(s.stamp), free(s.local), free(s.X), free(s.rp);
  if (rc != TBLD_OK) return tbld__error(ctx, rc, "tbld_polyset_triangulate: out of memory");
  *out = m;
  tbld__give_simplify_report(report, &r);
  if (r.kept)
    tbld__log(ctx, TBLD_LOG_INFO, "triangulation: %zu polygon(s) pinched at a vertex, whose contours cross in "
              "their plane or whose new faces would cross others keep their own faces", r.kept);
  if (r.slivers)
    tbld__log(ctx, TBLD_LOG_INFO, "triangulation: %zu new face(s) below %g degree(s) that the input does not force "
              "(a refinement that stopped at its budget or its rounds)", r.slivers, TBLD_SLIVER_DEG);
  if (r.below_min_angle)
    tbld__log(ctx, TBLD_LOG_INFO, "triangulation: %zu new face(s) below the minimum angle of %g degrees (smallest "
              "%.2f): the input's own angles there are smaller%s", r.below_min_angle, o.min_angle, r.min_angle,
              r.capped ? ", or a refinement stopped at its point budget" : "");
  return tbld__ok(ctx);
}

int tbld_polyset_triangulate(tbld_context *ctx, const tbld_polyset *ps, const tbld_mesh *mesh,
                             const tbld_triangulate_options *opts, tbld_mesh **out, tbld_simplify_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, ps && mesh, "polyset or mesh is NULL");
  return TBLD__STAGE(ctx, "triangulation", triangulate_body(ctx, ps, mesh, opts, out, report));
}
