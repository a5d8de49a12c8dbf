/* Retriangulation of a polyset: each polygon's contours, projected to its plane, triangulated by CDT. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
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

int tbld_polyset_triangulate(tbld_context *ctx, const tbld_polyset *ps, const tbld_mesh *mesh, tbld_mesh **out,
                             size_t *kept) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  if (kept) *kept = 0;
  TBLD_CHECK_ARG(ctx, ps && mesh, "polyset or mesh is NULL");
  if (ps->mesh_nv != mesh->nv || ps->mesh_nt != mesh->nt)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_triangulate: the polyset comes from a mesh of %zu vertices and "
                       "%zu faces, not this one (%zu, %zu)", ps->mesh_nv, ps->mesh_nt, mesh->nv, mesh->nt);
  /* new faces per polygon, appended as they come: vertex ids of mesh, compacted at the end */
  size_t cap = 3 * mesh->nt + 16, nt = 0, nkept = 0;
  if (ps->n > UINT32_MAX) return tbld__error(ctx, TBLD_EINVAL, "tbld_polyset_triangulate: too many polygons");
  uint32_t *tri = tbld__malloc(cap, sizeof(uint32_t));
  uint8_t *lab = tbld__malloc(cap / 3 + 1, 1);
  int32_t *obj = tbld__malloc(cap / 3 + 1, sizeof(int32_t));
  size_t *seen = tbld__calloc(mesh->nv + 1, sizeof(size_t)); /* the last polygon (+1) met at each vertex */
  uint32_t *poly = tbld__malloc(cap / 3 + 1, sizeof(uint32_t));  /* the polygon of each new face */
  uint8_t *force = tbld__calloc(ps->n + 1, 1);                    /* polygons that must keep their faces */
  int rc = tri && lab && obj && seen && poly && force ? TBLD_OK : TBLD_ENOMEM;
  double *xy = NULL;
  size_t *sizes = NULL, xycap = 0, szcap = 0;
  uint32_t *ids = NULL;
  /* Where two polygons' triangulations overlap (a chain that bulges out of both in their own planes), an
   * edge gets more than two faces or two faces the same way round: those polygons keep their faces, and
   * the pass is made again. */
  uint8_t *keep = tbld__malloc(mesh->nv + 1, 1); /* contour vertices kept by the chain simplification */
  if (rc == TBLD_OK && (!keep || tbld__polyset_chains(ps, mesh, keep) != TBLD_OK)) rc = TBLD_ENOMEM;
  for (int pass = 0; pass < 16 && rc == TBLD_OK; pass++) {
  nt = 0, nkept = 0;
  size_t bad = 0;
  memset(seen, 0, (mesh->nv + 1) * sizeof(size_t));
  for (size_t i = 0; i < ps->n; i++) /* a polygon keeping its faces keeps its whole contours: so do its neighbours */
    if (force[i])
      for (size_t q = ps->pt_off[ps->contour_off[i]]; q < ps->pt_off[ps->contour_off[i + 1]]; q++) keep[ps->pts[q]] = 1;
  for (size_t i = 0; i < ps->n && rc == TBLD_OK; i++) {
    size_t c0 = ps->contour_off[i], c1 = ps->contour_off[i + 1], p0 = ps->pt_off[c0], np = ps->pt_off[c1] - p0;
    if (np * 2 > xycap) {
      free(xy), free(ids);
      xycap = 4 * np + 16;
      xy = tbld__malloc(xycap, sizeof(double)), ids = tbld__malloc(xycap / 2, sizeof(uint32_t));
    }
    if (c1 - c0 > szcap) {
      free(sizes);
      szcap = 2 * (c1 - c0) + 4;
      sizes = tbld__malloc(szcap, sizeof(size_t));
    }
    if (!xy || !ids || !sizes) {
      rc = TBLD_ENOMEM;
      break;
    }
    double u[3], v[3];
    frame(ps->plane[i].normal, u, v);
    size_t nk = 0;
    int thin = 0; /* a contour the chains left with fewer than three points */
    for (size_t c = c0; c < c1; c++) {
      size_t before = nk;
      for (size_t q = ps->pt_off[c]; q < ps->pt_off[c + 1]; q++) {
        uint32_t id = ps->pts[q];
        if (!keep[id]) continue;
        double r[3];
        tbld__sub(mesh->xyz + 3 * (size_t)id, ps->plane[i].point, r);
        xy[2 * nk] = tbld__dot(r, u), xy[2 * nk + 1] = tbld__dot(r, v), ids[nk++] = id;
      }
      sizes[c - c0] = nk - before;
      thin |= nk - before < 3;
    }
    if (thin && !force[i]) force[i] = 1, bad++;
    uint32_t *t = NULL;
    size_t n = 0;
    /* a vertex met twice on the contours (the polygon pinched there) leaves the inside ambiguous for the
     * triangulation: such a polygon keeps its faces */
    int pinched = force[i];
    for (size_t q = 0; q < nk; q++) {
      if (seen[ids[q]] == i + 1) pinched = 1;
      seen[ids[q]] = i + 1;
    }
    int crc = pinched ? TBLD_EDEGENERATE : tbld_shim_polygon_cdt(ctx, xy, sizes, c1 - c0, &t, &n);
    size_t f0 = ps->face_off[i], nf = ps->face_off[i + 1] - f0;
    int own = crc != TBLD_OK || n == 0; /* contours that cross in the plane: the polygon keeps its faces */
    if (own && !force[i]) force[i] = 1, bad++; /* and its whole contours, for its neighbours: another pass */
    if (crc == TBLD_ENOMEM) rc = crc;
    size_t add = own ? nf : n;
    if (rc == TBLD_OK && 3 * (nt + add) > cap) {
      size_t nc = 2 * cap + 3 * add;
      uint32_t *t2 = realloc(tri, nc * sizeof *tri);
      uint8_t *l2 = t2 ? realloc(lab, nc / 3 + 1) : NULL;
      int32_t *o2 = l2 ? realloc(obj, (nc / 3 + 1) * sizeof *obj) : NULL;
      uint32_t *p2 = o2 ? realloc(poly, (nc / 3 + 1) * sizeof *poly) : NULL;
      if (t2) tri = t2;
      if (l2) lab = l2;
      if (o2) obj = o2;
      if (p2) poly = p2, cap = nc;
      else rc = TBLD_ENOMEM;
    }
    if (rc == TBLD_OK) {
      for (size_t k = 0; k < add; k++, nt++) {
        for (int j = 0; j < 3; j++)
          tri[3 * nt + j] = own ? mesh->tri[3 * (size_t)ps->faces[f0 + k] + j] : ids[t[3 * k + j]];
        lab[nt] = ps->label[i], obj[nt] = ps->object[i], poly[nt] = (uint32_t)i;
      }
      nkept += own;
    }
    free(t);
  }
  if (rc != TBLD_OK) break;
  tbld_mesh view = {mesh->nv, nt, mesh->xyz, tri, lab, obj};
  tbld__edges e;
  if (tbld__edges_build(&view, &e) != TBLD_OK) {
    rc = TBLD_ENOMEM;
    break;
  }
  for (size_t k = 0; k < e.nedges; k++) {
    size_t h0 = e.start[k], h1 = e.start[k + 1];
    int ok = h1 - h0 == 1 || (h1 - h0 == 2 && tbld__he_from(&view, e.he[h0].he) != tbld__he_from(&view, e.he[h0 + 1].he));
    for (size_t h = h0; !ok && h < h1; h++) {
      uint32_t q = poly[e.he[h].he / 3];
      if (!force[q]) force[q] = 1, bad++;
    }
  }
  tbld__edges_free(&e);
  if (!bad) break;
  }
  tbld_mesh *m = NULL;
  if (rc == TBLD_OK) { /* only the vertices still used */
    uint32_t *map = tbld__malloc(mesh->nv + 1, sizeof(uint32_t));
    size_t nv = 0;
    if (map) {
      memset(map, 0xff, (mesh->nv + 1) * sizeof(uint32_t));
      for (size_t k = 0; k < 3 * nt; k++)
        if (map[tri[k]] == UINT32_MAX) map[tri[k]] = (uint32_t)nv++;
      m = tbld__mesh_alloc(nv, nt);
    }
    if (!m) rc = TBLD_ENOMEM;
    else {
      for (size_t w = 0; w < mesh->nv; w++)
        if (map[w] != UINT32_MAX) memcpy(m->xyz + 3 * (size_t)map[w], mesh->xyz + 3 * w, 3 * sizeof(double));
      for (size_t k = 0; k < 3 * nt; k++) m->tri[k] = map[tri[k]];
      memcpy(m->label, lab, nt), memcpy(m->object, obj, nt * sizeof(int32_t));
    }
    free(map);
  }
  free(tri), free(lab), free(obj), free(xy), free(ids), free(sizes), free(seen), free(poly), free(force), free(keep);
  if (rc != TBLD_OK) return tbld__error(ctx, rc, "tbld_polyset_triangulate: out of memory");
  *out = m;
  if (kept) *kept = nkept;
  if (nkept)
    tbld__log(ctx, TBLD_LOG_INFO, "triangulation: %zu polygon(s) pinched at a vertex or whose contours cross in "
              "their plane keep their own faces", nkept);
  return tbld__ok(ctx);
}
