/* Repair of a solid unfit for the union (self-intersecting parts, holes left open): its 3D alpha wrap, its
 * faces labelled by their normal and given the solid's object id and the material of the nearest input face. */
#include <stdlib.h>
#include <string.h>

#include "ustar_internal.h"

/* Each face of w takes the material of m's face nearest to its centroid (when m has any material). */
static int nearest_materials(tbld_context *ctx, const tbld_mesh *m, tbld_mesh *w) {
  size_t f = 0;
  while (f < m->nt && !m->material[f]) f++;
  if (f == m->nt) return TBLD_OK;
  tbld_locator *loc = NULL;
  int rc = tbld_locator_new(ctx, m, &loc);
  for (size_t g = 0; rc == TBLD_OK && g < w->nt; g++) {
    double c[3] = {0, 0, 0};
    for (int k = 0; k < 3; k++)
      for (int j = 0; j < 3; j++) c[j] += w->xyz[3 * (size_t)w->tri[3 * g + k] + j] / 3;
    uint32_t near = 0;
    rc = tbld_locator_nearest(ctx, loc, c, &near, NULL, NULL);
    if (rc == TBLD_OK) w->material[g] = m->material[near];
  }
  tbld_locator_free(loc);
  return rc;
}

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
    rc = nearest_materials(ctx, m, w);
    if (rc == TBLD_OK) *out = w;
    else tbld_mesh_free(w);
  }
  free(xyz), free(tri);
  return rc;
}
