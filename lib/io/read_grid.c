/* tbld_grid_read: picks the reader, finds the CRS (file, .prj, assumption) and makes degree grids metric. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/grid_internal.h"
#include "io_internal.h"
#include "../core/versioned.h"

static int has_ext(const char *path, const char *ext) {
  size_t n = strlen(path), m = strlen(ext);
  return n > m && !strcasecmp(path + n - m, ext);
}

static int looks_geographic(const tbld_grid_geometry *G) {
  double x1 = G->x0 + (double)(G->nx - 1) * G->dx, y1 = G->y0 + (double)(G->ny - 1) * G->dy;
  return G->dx < 0.5 && G->dy < 0.5 && G->x0 >= -180.5 && x1 <= 360.5 && G->y0 >= -90.5 && y1 <= 90.5;
}

static int grid_body(tbld_context *ctx, const char *path, const tbld_grid_read_options *opts, tbld_grid **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, path, "path is NULL");
  tbld_grid_read_options o;
  if (tbld__take_grid_read_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  FILE *f = fopen(path, "rb");
  if (!f) return tbld__error(ctx, TBLD_EIO, "%s: cannot open: %s", path, strerror(errno));
  fclose(f);
  tbld_grid *g = NULL;
  int rc;
  if (has_ext(path, ".asc") && !o.terrain_rgb && o.band == 1) {
    if ((rc = tbld_grid_read_asc(ctx, path, &g)) != TBLD_OK) return rc;
    g->crs = tbld__read_prj(ctx, path);
  } else if ((rc = tbld__read_gdal_grid(ctx, path, o.band, o.terrain_rgb, &g)) != TBLD_OK) {
    return rc;
  }
  if (!g->crs && o.assume_crs && *o.assume_crs) {
    if ((rc = tbld_grid_set_crs(ctx, g, o.assume_crs)) != TBLD_OK) {
      tbld_grid_free(g);
      return rc;
    }
  } else if (!g->crs && looks_geographic(&g->geom)) {
    tbld__log(ctx, TBLD_LOG_WARNING, "%s: no CRS in the file, and the extent and cell size look like degrees: "
                                     "taking it as EPSG:4326 (WGS 84)", path);
    if ((rc = tbld_grid_set_crs(ctx, g, "EPSG:4326")) != TBLD_OK) {
      tbld_grid_free(g);
      return rc;
    }
  }
  if ((o.target_crs && *o.target_crs) || (!o.keep_geographic && tbld__grid_is_geographic(g))) {
    tbld_grid *r = NULL;
    rc = tbld_grid_reproject(ctx, g, o.target_crs, &r);
    tbld_grid_free(g);
    if (rc != TBLD_OK) return rc;
    g = r;
  }
  *out = g;
  return tbld__ok(ctx);
}

int tbld_grid_read(tbld_context *ctx, const char *path, const tbld_grid_read_options *opts, tbld_grid **out) {
  return TBLD__STAGE(ctx, "grid", grid_body(ctx, path, opts, out));
}
