/* The polyset: flat polygons (plane, label, object, faces, contours as mesh vertex ids), built and read. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/builder.h"
#include "../core/geom.h"
#include "../core/topo.h"
#include "pca.h"
#include "polyset.h"

void tbld__polyset_builder_init(tbld__polyset_builder *b, const tbld_mesh *m) {
  memset(b, 0, sizeof *b);
  b->m = m;
}

/* Twice the signed area of loop v[0..n) about normal nrm. */
static double loop_area(const tbld_mesh *m, const uint32_t *v, size_t n, const double *nrm) {
  double s[3] = {0, 0, 0}, c[3];
  for (size_t i = 0; i < n; i++) {
    tbld__cross(m->xyz + 3 * (size_t)v[i], m->xyz + 3 * (size_t)v[(i + 1) % n], c);
    for (int k = 0; k < 3; k++) s[k] += c[k];
  }
  return tbld__dot(s, nrm);
}

int tbld__polyset_builder_add(tbld__polyset_builder *b, const tbld_plane *p, const uint32_t *faces, size_t n,
                              double tol, int heightfield) {
  tbld_polyset *ps = &b->ps;
  size_t i = ps->n;
  size_t *idx = tbld__malloc(n + 1, sizeof(size_t));
  if (!idx) return TBLD_ENOMEM;
  for (size_t k = 0; k < n; k++) idx[k] = faces[k];
  uint32_t *vmap = NULL;
  tbld_mesh *sub = tbld__mesh_subset(b->m, idx, n, &vmap);
  free(idx);
  tbld__edges e;
  tbld_lists *loops = NULL;
  int rc = sub && tbld__edges_build(sub, &e) == TBLD_OK ? TBLD_OK : TBLD_ENOMEM;
  if (rc == TBLD_OK) {
    rc = tbld__boundary_loops(sub, &e, &loops);
    tbld__edges_free(&e);
  }
  size_t nl = loops ? loops->count : 0, npts = loops ? loops->off[nl] : 0;
  if (rc == TBLD_OK && i + 2 > b->cap_poly) { /* the per-polygon arrays grow together */
    size_t c = b->cap_poly, c1 = c, c2 = c, c3 = c, c4 = c, c5 = c, c6 = c, c7 = c;
    if (!tbld__grow((void **)&ps->plane, &c, i + 2, sizeof *ps->plane) || !tbld__grow((void **)&ps->label, &c1, i + 2, 1) ||
        !tbld__grow((void **)&ps->material, &c7, i + 2, 1) ||
        !tbld__grow((void **)&ps->hf, &c6, i + 2, 1) ||
        !tbld__grow((void **)&ps->tol, &c5, i + 2, sizeof *ps->tol) ||
        !tbld__grow((void **)&ps->object, &c2, i + 2, sizeof *ps->object) ||
        !tbld__grow((void **)&ps->face_off, &c3, i + 2, sizeof *ps->face_off) ||
        !tbld__grow((void **)&ps->contour_off, &c4, i + 2, sizeof *ps->contour_off))
      rc = TBLD_ENOMEM;
    else b->cap_poly = c;
  }
  size_t nf0 = i ? ps->face_off[i] : 0, nc0 = i ? ps->contour_off[i] : 0, np0 = nc0 ? ps->pt_off[nc0] : 0;
  size_t cf = b->cap_faces, cc = b->cap_contours, cp = b->cap_pts;
  if (rc == TBLD_OK && !(tbld__grow((void **)&ps->faces, &cf, nf0 + n, sizeof *ps->faces) &&
                         tbld__grow((void **)&ps->pt_off, &cc, nc0 + nl + 1, sizeof *ps->pt_off) &&
                         tbld__grow((void **)&ps->pts, &cp, np0 + npts, sizeof *ps->pts)))
    rc = TBLD_ENOMEM;
  if (rc == TBLD_OK) {
    b->cap_faces = cf, b->cap_contours = cc, b->cap_pts = cp;
    ps->plane[i] = *p;
    tbld__plane_measure(b->m, faces, n, &ps->plane[i]);
    ps->label[i] = b->m->label[faces[0]], ps->object[i] = b->m->object[faces[0]], ps->tol[i] = tol;
    ps->material[i] = b->m->material[faces[0]];
    ps->hf[i] = (uint8_t)(heightfield != 0);
    if (!i) ps->face_off[0] = 0, ps->contour_off[0] = 0, ps->pt_off[0] = 0;
    memcpy(ps->faces + nf0, faces, n * sizeof *faces);
    ps->face_off[i + 1] = nf0 + n;
    /* the outer contour first: the largest counter-clockwise one about the normal */
    size_t outer = 0;
    double best = -INFINITY;
    for (size_t l = 0; l < nl; l++) {
      double a = loop_area(sub, loops->items + loops->off[l], loops->off[l + 1] - loops->off[l], p->normal);
      if (a > best) best = a, outer = l;
    }
    size_t at = np0, c = nc0;
    for (size_t r = 0; r < nl; r++) {
      size_t l = r == 0 ? outer : r <= outer ? r - 1 : r;
      for (size_t q = loops->off[l]; q < loops->off[l + 1]; q++) ps->pts[at++] = vmap[loops->items[q]];
      ps->pt_off[++c] = at;
    }
    ps->contour_off[i + 1] = c;
    ps->ncontours = c;
    ps->n = i + 1;
  }
  if (loops) tbld_lists_free(loops);
  tbld_mesh_free(sub);
  free(vmap);
  return rc;
}

int tbld__polyset_builder_finish(tbld_context *ctx, tbld__polyset_builder *b, tbld_polyset **out) {
  tbld_polyset *ps = tbld__malloc(1, sizeof *ps);
  if (!ps) return tbld__error(ctx, TBLD_ENOMEM, "clustering: out of memory");
  *ps = b->ps;
  ps->mesh_nv = b->m->nv, ps->mesh_nt = b->m->nt;
  memset(&b->ps, 0, sizeof b->ps);
  *out = ps;
  return TBLD_OK;
}

void tbld__polyset_builder_free(tbld__polyset_builder *b) {
  tbld_polyset *ps = &b->ps;
  free(ps->plane), free(ps->label), free(ps->material), free(ps->hf), free(ps->object), free(ps->tol), free(ps->face_off), free(ps->faces);
  free(ps->contour_off), free(ps->pt_off), free(ps->pts);
  memset(b, 0, sizeof *b);
}

void tbld_polyset_free(tbld_polyset *ps) {
  if (!ps) return;
  tbld__polyset_builder b;
  memset(&b, 0, sizeof b);
  b.ps = *ps;
  tbld__polyset_builder_free(&b);
  free(ps);
}

size_t tbld_polyset_count(tbld_context *ctx, const tbld_polyset *ps) {
  (void)ctx;
  return ps ? ps->n : 0;
}

size_t tbld_polyset_num_contours(tbld_context *ctx, const tbld_polyset *ps) {
  (void)ctx;
  return ps ? ps->ncontours : 0;
}

int tbld_polyset_polygon(tbld_context *ctx, const tbld_polyset *ps, size_t i, tbld_polygon_info *out) {
  TBLD_CHECK_ARG(ctx, ps && out, "polyset or out is NULL");
  if (i >= ps->n) return tbld__error(ctx, TBLD_EINVAL, "polygon %zu of %zu", i, ps->n);
  out->plane = ps->plane[i];
  out->label = ps->label[i], out->object = ps->object[i], out->material = ps->material[i];
  out->faces = ps->face_off[i + 1] - ps->face_off[i];
  out->contours = ps->contour_off[i + 1] - ps->contour_off[i];
  out->heightfield = ps->hf[i];
  return tbld__ok(ctx);
}

const uint32_t *tbld_polyset_faces(tbld_context *ctx, const tbld_polyset *ps, size_t i, size_t *n) {
  if (n) *n = 0;
  if (!ps || !n || i >= ps->n) {
    tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_faces: polygon %zu of %zu (or n is NULL)", i, ps ? ps->n : 0);
    return NULL;
  }
  *n = ps->face_off[i + 1] - ps->face_off[i];
  return ps->faces + ps->face_off[i];
}

const uint32_t *tbld_polyset_contour(tbld_context *ctx, const tbld_polyset *ps, size_t i, size_t k, size_t *n) {
  if (n) *n = 0;
  if (!ps || !n || i >= ps->n || k >= ps->contour_off[i + 1] - ps->contour_off[i]) {
    tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_contour: contour %zu of polygon %zu out of range (or n is NULL)", k, i);
    return NULL;
  }
  size_t c = ps->contour_off[i] + k;
  *n = ps->pt_off[c + 1] - ps->pt_off[c];
  return ps->pts + ps->pt_off[c];
}
