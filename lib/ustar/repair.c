/* Repair of a solid unfit for the union (self-intersecting parts, holes left open): its 3D alpha wrap, its
 * faces labelled by their normal and given the solid's object id. */
#include <stdlib.h>
#include <string.h>

#include "ustar_internal.h"

int tbld__solid_wrap(tbld_context *ctx, const tbld_mesh *m, double alpha, double offset, int32_t object, tbld_mesh **out) {
  double *xyz = NULL;
  uint32_t *tri = NULL;
  size_t nv = 0, nt = 0;
  *out = NULL;
  int rc = tbld_shim_alpha_wrap(ctx, m, alpha, offset, 2.5 * offset, &xyz, &nv, &tri, &nt);
  tbld_mesh *w = rc == TBLD_OK ? tbld__mesh_alloc(nv, nt) : NULL;
  if (rc == TBLD_OK && !w) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory wrapping a solid");
  if (rc == TBLD_OK) {
    memcpy(w->xyz, xyz, 3 * nv * sizeof(double));
    memcpy(w->tri, tri, 3 * nt * sizeof(uint32_t));
    tbld__mesh_outward_labelled(w);
    for (size_t f = 0; f < nt; f++) w->object[f] = object;
    *out = w;
  }
  free(xyz), free(tri);
  return rc;
}
