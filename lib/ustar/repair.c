/* Repair of a solid unfit for the union (self-intersecting parts, holes left open): its 3D alpha wrap, its
 * faces labelled by their normal and given the solid's object id. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "ustar_internal.h"

/* The object id most faces of m carry (-1 if none). */
static int32_t main_object(const tbld_mesh *m) {
  for (size_t f = 0; f < m->nt; f++)
    if (m->object[f] >= 0) return m->object[f];
  return -1;
}

int tbld__solid_wrap(tbld_context *ctx, const tbld_mesh *m, double alpha, double offset, int simplified, tbld_mesh **out) {
  double *xyz = NULL;
  uint32_t *tri = NULL;
  size_t nv = 0, nt = 0;
  *out = NULL;
  int rc = tbld_shim_alpha_wrap(ctx, m, alpha, offset, simplified ? 2.5 * offset : 0, &xyz, &nv, &tri, &nt);
  tbld_mesh *w = rc == TBLD_OK ? tbld__mesh_alloc(nv, nt) : NULL;
  if (rc == TBLD_OK && !w) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory wrapping a solid");
  if (rc == TBLD_OK) {
    memcpy(w->xyz, xyz, 3 * nv * sizeof(double));
    memcpy(w->tri, tri, 3 * nt * sizeof(uint32_t));
    double vol = 0;
    for (size_t f = 0; f < nt; f++) {
      double n[3];
      tbld__tri_cross(w, f, n);
      vol += tbld__dot(tbld__vtx(w, f, 0), n);
    }
    int32_t obj = main_object(m);
    for (size_t f = 0; f < nt; f++) {
      uint32_t *t = w->tri + 3 * f;
      if (vol < 0) { /* inward: reverse every face */
        uint32_t x = t[1];
        t[1] = t[2], t[2] = x;
      }
      double n[3];
      tbld__tri_cross(w, f, n);
      double l = sqrt(tbld__dot(n, n));
      w->label[f] = l > 0 && n[2] > 0.5 * l ? TBLD_LABEL_ROOF : l > 0 && n[2] < -0.5 * l ? TBLD_LABEL_BASE : TBLD_LABEL_WALL;
      w->object[f] = obj;
    }
    *out = w;
  }
  free(xyz), free(tri);
  return rc;
}
