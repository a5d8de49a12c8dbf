/* Third-party building meshes to solids: weld the parts, cap each planar hole, make the normals outward. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../shim/shim.h"
#include "solids.h"
#include "../core/versioned.h"

/* Newell normal (unnormalised) of the points ids[0..n) of xyz, in that order. */
static void newell(const double *xyz, const uint32_t *ids, size_t n, double N[3]) {
  N[0] = N[1] = N[2] = 0;
  for (size_t i = 0; i < n; i++) {
    const double *a = xyz + 3 * (size_t)ids[i], *b = xyz + 3 * (size_t)ids[(i + 1) % n];
    N[0] += (a[1] - b[1]) * (a[2] + b[2]);
    N[1] += (a[2] - b[2]) * (a[0] + b[0]);
    N[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
}

/* Unit normal of the face of w that runs a -> b (0 0 0 if none). */
static void edge_face_normal(const tbld_mesh *w, uint32_t a, uint32_t b, double n[3]) {
  n[0] = n[1] = n[2] = 0;
  for (size_t f = 0; f < w->nt; f++)
    for (int k = 0; k < 3; k++)
      if (w->tri[3 * f + k] == a && w->tri[3 * f + (k + 1) % 3] == b) {
        tbld__tri_normal(w, f, n);
        return;
      }
}

/* The open bottom ring L[0..n) of w (in b, same vertex ids) moved down to z, each vertex along the line where
 * the walls of its two ring edges meet (down the wall's own slope where they are one plane): the walls go on
 * in their own planes, so that two buildings whose walls cross above the ring still cross below it (a skirt
 * would only touch there). 0, and nothing moved, where a wall is too flat for that (over 45 degrees). */
static int lower_ring(tbld__lmesh *b, const tbld_mesh *w, const uint32_t *L, size_t n, double z) {
  double *to = tbld__malloc(3 * n, sizeof(double));
  int ok = to != NULL;
  for (size_t k = 0; ok && k < n; k++) {
    double n1[3], n2[3], d[3];
    edge_face_normal(w, L[(k + n - 1) % n], L[k], n1);
    edge_face_normal(w, L[k], L[(k + 1) % n], n2);
    tbld__cross(n1, n2, d);
    if (tbld__norm(d) < 1e-6) { /* one plane: its steepest way down */
      const double up[3] = {0, 0, 1};
      double t[3];
      tbld__cross(n1, up, t), tbld__cross(t, n1, d);
    }
    tbld__normalize(d);
    const double *p = b->xyz + 3 * (size_t)L[k];
    ok = fabs(d[2]) > 0.7071; /* the line is steeper than 45 degrees */
    double t = ok ? (z - p[2]) / d[2] : 0;
    for (int j = 0; j < 3; j++) to[3 * k + j] = p[j] + t * d[j];
    to[3 * k + 2] = z;
  }
  for (size_t k = 0; ok && k < n; k++) memcpy(b->xyz + 3 * (size_t)L[k], to + 3 * k, 3 * sizeof(double));
  free(to);
  return ok;
}

/* Caps ring (point ids in the order the cap must traverse them) with a CDT in its plane; normal n. */
static int cap(tbld_context *ctx, tbld__lmesh *b, const uint32_t *ring, size_t n, const double nrm[3], uint8_t label) {
  double u[3], v[3], len = sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  double w[3] = {nrm[0] / len, nrm[1] / len, nrm[2] / len};
  double t[3] = {fabs(w[0]) < 0.9 ? 1.0 : 0.0, fabs(w[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  u[0] = t[1] * w[2] - t[2] * w[1], u[1] = t[2] * w[0] - t[0] * w[2], u[2] = t[0] * w[1] - t[1] * w[0];
  double ul = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  u[0] /= ul, u[1] /= ul, u[2] /= ul;
  v[0] = w[1] * u[2] - w[2] * u[1], v[1] = w[2] * u[0] - w[0] * u[2], v[2] = w[0] * u[1] - w[1] * u[0];
  double *xy = tbld__malloc(2 * n, sizeof(double));
  if (!xy) return TBLD_ENOMEM;
  for (size_t i = 0; i < n; i++) { /* (u, v, w) right-handed: the ring's own turn is counter-clockwise */
    const double *p = b->xyz + 3 * (size_t)ring[i];
    xy[2 * i] = p[0] * u[0] + p[1] * u[1] + p[2] * u[2];
    xy[2 * i + 1] = p[0] * v[0] + p[1] * v[1] + p[2] * v[2];
  }
  uint32_t *ct = NULL;
  size_t nct = 0;
  int rc = tbld_shim_polygon_cdt(ctx, xy, &n, 1, &ct, &nct);
  free(xy);
  if (rc != TBLD_OK) return rc;
  if (!nct || !tbld__lmesh_reserve(b, 0, nct)) {
    free(ct);
    return nct ? TBLD_ENOMEM : TBLD_EDEGENERATE;
  }
  for (size_t k = 0; k < nct; k++) tbld__lmesh_face(b, ring[ct[3 * k]], ring[ct[3 * k + 1]], ring[ct[3 * k + 2]], label, -1);
  free(ct);
  return TBLD_OK;
}

int tbld_solid_from_mesh(tbld_context *ctx, const tbld_mesh *parts, const tbld_solid_options *opts, tbld_mesh **out,
                         tbld_solid_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, parts, "mesh is NULL");
  tbld_solid_options o;
  if (tbld__take_solid_options(ctx, opts, &o) != TBLD_OK || tbld__check_solid_report(ctx, report) != TBLD_OK)
    return TBLD_EINVAL;
  if (!(o.plane_tol >= 0) || !isfinite(o.bottom_z))
    return tbld__error(ctx, TBLD_EINVAL, "solid options: plane_tol %g (want >= 0), bottom_z %g (want finite)",
                       o.plane_tol, o.bottom_z);
  tbld_solid_report rep = TBLD_SOLID_REPORT_INIT;
  tbld_mesh *w = NULL;
  if (tbld__mesh_weld(parts, &w) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "out of memory welding the parts");
  tbld_lists *loops = NULL;
  int rc = tbld_mesh_boundary_loops(ctx, w, &loops);
  tbld__lmesh b;
  memset(&b, 0, sizeof b);
  if (rc == TBLD_OK && !tbld__lmesh_reserve(&b, w->nv, w->nt)) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  if (rc == TBLD_OK) {
    memcpy(b.xyz, w->xyz, 3 * w->nv * sizeof(double));
    b.nv = w->nv;
    for (size_t f = 0; f < w->nt; f++) {
      const uint32_t *t = w->tri + 3 * f;
      b.material = w->material[f];
      tbld__lmesh_face(&b, t[0], t[1], t[2], w->label[f], w->object[f]);
    }
    rep.holes = loops->count;
  }
  double zmin = INFINITY;
  for (size_t v = 0; v < w->nv; v++) zmin = fmin(zmin, w->xyz[3 * v + 2]);
  for (size_t i = 0; rc == TBLD_OK && i < rep.holes; i++) {
    size_t n = loops->off[i + 1] - loops->off[i];
    const uint32_t *L = loops->items + loops->off[i];
    int closed_walk = 0; /* the walk came back: some face runs L[n-1] -> L[0] */
    for (size_t f = 0; n >= 3 && f < w->nt && !closed_walk; f++)
      for (int k = 0; k < 3; k++)
        if (w->tri[3 * f + k] == L[n - 1] && w->tri[3 * f + (k + 1) % 3] == L[0]) closed_walk = 1;
    uint32_t *ring = tbld__malloc(2 * n + 1, sizeof(uint32_t));
    if (!ring) {
      rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
      break;
    }
    for (size_t k = 0; k < n; k++) ring[k] = L[n - 1 - k]; /* the cap runs against the faces' direction */
    double N[3], c[3] = {0, 0, 0}, dev = 0;
    newell(b.xyz, ring, n, N);
    double len = sqrt(N[0] * N[0] + N[1] * N[1] + N[2] * N[2]);
    for (size_t k = 0; k < n; k++)
      for (int j = 0; j < 3; j++) c[j] += b.xyz[3 * (size_t)ring[k] + j] / (double)n;
    for (size_t k = 0; k < n && len > 0; k++) {
      const double *p = b.xyz + 3 * (size_t)ring[k];
      dev = fmax(dev, fabs((p[0] - c[0]) * N[0] + (p[1] - c[1]) * N[1] + (p[2] - c[2]) * N[2]) / len);
    }
    double zl = INFINITY;
    for (size_t k = 0; k < n; k++) zl = fmin(zl, b.xyz[3 * (size_t)ring[k] + 2]);
    int down = len > 0 && fabs(N[2]) > 0.9 * len && zl <= zmin + o.plane_tol; /* the bottom, either way up */
    if (!closed_walk || !(len > 0) || dev > o.plane_tol) {
      rep.open_holes++;
      free(ring);
      continue;
    }
    int st = TBLD_OK;
    if (down && o.extend_bottom && o.bottom_z < zl && !lower_ring(&b, w, L, n, o.bottom_z)) { /* else a skirt */
      if (tbld__lmesh_reserve(&b, n, 2 * n)) {
        uint32_t d0 = (uint32_t)b.nv;
        for (size_t k = 0; k < n; k++) {
          double *q = b.xyz + 3 * (b.nv + k);
          memcpy(q, b.xyz + 3 * (size_t)L[k], 2 * sizeof(double));
          q[2] = o.bottom_z;
        }
        b.nv += n;
        for (size_t k = 0; k < n; k++) {
          size_t k1 = (k + 1) % n;
          tbld__lmesh_face(&b, L[k1], L[k], d0 + (uint32_t)k, TBLD_LABEL_UNKNOWN, -1);
          tbld__lmesh_face(&b, L[k1], d0 + (uint32_t)k, d0 + (uint32_t)k1, TBLD_LABEL_UNKNOWN, -1);
        }
        for (size_t k = 0; k < n; k++) ring[k] = d0 + (uint32_t)(n - 1 - k);
      }
    }
    st = cap(ctx, &b, ring, n, N, TBLD_LABEL_UNKNOWN);
    free(ring);
    if (st == TBLD_ENOMEM) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
    else if (st != TBLD_OK) rep.open_holes++, tbld__ok(ctx);
    else rep.closed_holes++;
  }
  tbld_lists_free(loops);
  tbld_mesh *m = NULL;
  if (rc == TBLD_OK && !(m = tbld__lmesh_mesh(&b))) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  if (rc == TBLD_OK) {
    rep.flipped = tbld__mesh_outward_labelled(m); /* unlabelled faces (and the caps) by their outward normal */
    *out = m;
  }
  tbld__lmesh_free(&b);
  tbld_mesh_free(w);
  if (rc == TBLD_OK) tbld__give_solid_report(report, &rep);
  if (rc == TBLD_OK && rep.open_holes)
    tbld__log(ctx, TBLD_LOG_WARNING, "solid from mesh%s%s%s: %zu of %zu holes left open (not planar within %g m, or "
                                     "not simple)", o.name ? " '" : "", o.name ? o.name : "", o.name ? "'" : "",
              rep.open_holes, rep.holes, o.plane_tol);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}
