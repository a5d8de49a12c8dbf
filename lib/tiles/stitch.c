/* Tiles welded into one shell: their vertices at the same position (bit for bit) merged, then checked. */
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/versioned.h"

static int stitch_body(tbld_context *ctx, const tbld_mesh *const *tiles, size_t n, tbld_mesh **out,
                       tbld_check_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, tiles || !n, "tiles is NULL");
  if (tbld__check_check_report(ctx, report) != TBLD_OK) return TBLD_EINVAL;
  size_t nv = 0, nt = 0;
  for (size_t i = 0; i < n; i++) {
    TBLD_CHECK_ARG(ctx, tiles[i], "a tile is NULL");
    nv += tiles[i]->nv, nt += tiles[i]->nt;
  }
  if (nv > UINT32_MAX) return tbld__error(ctx, TBLD_EINVAL, "the tiles have %zu vertices: more than 2^32", nv);
  tbld_mesh *all = tbld__mesh_alloc(nv, nt), *w = NULL;
  if (!all) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for %zu faces", nt);
  for (size_t i = 0, v = 0, t = 0; i < n; i++) {
    const tbld_mesh *m = tiles[i];
    memcpy(all->xyz + 3 * v, m->xyz, 3 * m->nv * sizeof(double));
    for (size_t k = 0; k < 3 * m->nt; k++) all->tri[3 * t + k] = m->tri[k] + (uint32_t)v;
    tbld__faces_copy(all, t, m, 0, m->nt);
    v += m->nv, t += m->nt;
  }
  int rc = tbld__mesh_weld(all, &w);
  tbld_mesh_free(all);
  if (rc != TBLD_OK) return tbld__error(ctx, rc, "out of memory welding %zu tiles", n);
  if (report) {
    rc = tbld_mesh_check(ctx, w, NULL, report);
    if (rc != TBLD_OK) {
      tbld_mesh_free(w);
      return rc;
    }
  }
  *out = w;
  return tbld__ok(ctx);
}

int tbld_tiles_stitch(tbld_context *ctx, const tbld_mesh *const *tiles, size_t n, tbld_mesh **out,
                      tbld_check_report *report) {
  return TBLD__STAGE(ctx, "stitching", stitch_body(ctx, tiles, n, out, report));
}
