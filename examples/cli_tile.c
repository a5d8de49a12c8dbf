/* tbld-scene --tile: one tile of a region, its seams the same as its neighbours' (see docs/tiles.md): the
 * footprints whose blocks meet the tile, extruded whole on the grid, cut by the tile, object ids kept global. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_tile_buildings(const cli *c, const tbld_footprints *fp, const tbld_grid *g, tbld_extrude_options *eo,
                       const double rect[4], tbld_mesh **out) {
  *out = NULL;
  size_t n = tbld_footprints_count(c->ctx, fp);
  size_t *index = malloc((n + 1) * sizeof *index);
  if (!index) return TBLD_ENOMEM;
  tbld_footprints *sel = NULL;
  tbld_mesh *solids = NULL;
  /* footprints nearer than the snap tolerance are one block: their boxes, each widened by half of it, meet */
  int rc = tbld_footprints_select(c->ctx, fp, rect, 0.5 * eo->snap + 1e-6, &sel, index);
  eo->use_clip = 1;
  memcpy(eo->clip, rect, sizeof eo->clip);
  /* on the grid itself, as in every tile, so a block crossing a seam gets the same heights on both sides */
  if (rc == TBLD_OK) rc = tbld_buildings_extrude(c->ctx, sel, g, NULL, eo, &solids);
  size_t nt = rc == TBLD_OK ? tbld_mesh_num_triangles(c->ctx, solids) : 0;
  int32_t *obj = rc == TBLD_OK ? malloc((nt + 1) * sizeof *obj) : NULL;
  if (rc == TBLD_OK && !obj) rc = TBLD_ENOMEM;
  if (rc == TBLD_OK) {
    const int32_t *o = tbld_mesh_objects(c->ctx, solids);
    for (size_t f = 0; f < nt; f++) obj[f] = o[f] >= 0 ? (int32_t)index[o[f]] : -1;
    rc = tbld_mesh_with_objects(c->ctx, solids, obj, out);
  }
  free(obj), free(index);
  tbld_mesh_free(solids), tbld_footprints_free(sel);
  return rc;
}

double cli_peak_mb(void) {
  FILE *f = fopen("/proc/self/status", "r"); /* VmHWM: this program's own peak, not its parent's before exec */
  char line[256];
  double kb = -1;
  while (f && fgets(line, sizeof line, f))
    if (!strncmp(line, "VmHWM:", 6)) kb = strtod(line + 6, NULL);
  if (f) fclose(f);
  return kb / 1024.0;
}

int cli_window_void(const cli *c, const tbld_grid *g, const double r[4]) {
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  if (tbld_grid_get_geometry(c->ctx, g, &G) != TBLD_OK) return 0;
  const double *z = tbld_grid_values(c->ctx, g);
  double a = ceil((r[0] - G.x0) / G.dx - 1e-9), b = floor((r[2] - G.x0) / G.dx + 1e-9);
  double e = ceil((r[1] - G.y0) / G.dy - 1e-9), f = floor((r[3] - G.y0) / G.dy + 1e-9);
  size_t i0 = a > 0 ? (size_t)a : 0, i1 = b < (double)G.nx - 1 ? (size_t)b : G.nx - 1;
  size_t j0 = e > 0 ? (size_t)e : 0, j1 = f < (double)G.ny - 1 ? (size_t)f : G.ny - 1;
  for (size_t j = j0; j < j1 && b >= 0 && f >= 0; j++)
    for (size_t i = i0; i < i1; i++) {
      const double *p = z + j * G.nx + i;
      if (!isnan(p[0]) && !isnan(p[1]) && !isnan(p[G.nx]) && !isnan(p[G.nx + 1])) return 0;
    }
  return 1;
}
