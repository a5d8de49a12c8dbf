/* Grid writers: the ESRI ASCII grid (built in) and GeoTIFF through GDAL, each to a temporary then renamed. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "../model/grid_internal.h"
#include "io_internal.h"
#include "locale_c.h"

#ifdef TBLD_HAVE_GDAL
#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_srs_api.h>
#endif

static const double NODATA = -9999.0;
enum { ROWS = 64 }; /* rows written between two progress reports */

static int write_asc(tbld_context *ctx, const tbld_grid *g, const char *path) {
  const tbld_grid_geometry *G = &g->geom;
  if (fabs(G->dx - G->dy) > 1e-12 * G->dx)
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: an ASCII grid has square cells; this grid's are %g x %g (write a "
                       ".tif)", path, G->dx, G->dy);
  for (size_t i = 0; i < G->nx * G->ny; i++)
    if (g->z[i] == NODATA)
      return tbld__error(ctx, TBLD_EINVAL, "%s: sample %zu is %g, the NODATA_value of the file", path, i, NODATA);
  tbld__afile af;
  int rc = tbld__afile_open(ctx, &af, path);
  if (rc != TBLD_OK) return rc;
  locale_t old = tbld__use_c_locale();
  char b[40];
  fprintf(af.f, "ncols %zu\nnrows %zu\nxllcorner %s\n", G->nx, G->ny, tbld__fmt_double(b, sizeof b, G->x0 - 0.5 * G->dx));
  fprintf(af.f, "yllcorner %s\n", tbld__fmt_double(b, sizeof b, G->y0 - 0.5 * G->dy));
  fprintf(af.f, "cellsize %s\nNODATA_value -9999\n", tbld__fmt_double(b, sizeof b, G->dx));
  for (size_t r = G->ny; r-- > 0;) { /* the northern row first */
    size_t done = G->ny - 1 - r;
    if (done % ROWS == 0 && (rc = tbld__progress(ctx, (double)done / (double)G->ny)) != TBLD_OK) break;
    for (size_t i = 0; i < G->nx; i++) {
      double v = g->z[r * G->nx + i];
      fputs(isnan(v) ? "-9999" : tbld__fmt_double(b, sizeof b, v), af.f);
      fputc(i + 1 < G->nx ? ' ' : '\n', af.f);
    }
  }
  tbld__restore_locale(old);
  if (rc != TBLD_OK || ferror(af.f)) {
    tbld__afile_abort(&af);
    return rc != TBLD_OK ? rc : tbld__error(ctx, TBLD_EIO, "%s: write failed", path);
  }
  rc = tbld__afile_commit(ctx, &af);
  if (rc == TBLD_OK && g->crs) { /* the CRS beside it, as GIS tools expect */
    size_t n = strlen(path);
    char *prj = malloc(n + 5);
    if (prj) {
      memcpy(prj, path, n + 1);
      char *dot = strrchr(prj, '.');
      strcpy(dot && !strchr(dot, '/') ? dot : prj + n, ".prj");
      FILE *f = fopen(prj, "wb");
      if (f) fputs(g->crs, f), fclose(f);
      free(prj);
    }
  }
  return rc;
}

#ifdef TBLD_HAVE_GDAL
static int write_tif(tbld_context *ctx, const tbld_grid *g, const char *path) {
  GDALAllRegister();
  const tbld_grid_geometry *G = &g->geom;
  size_t n = strlen(path);
  char *tmp = malloc(n + 48);
  double *rows = tbld__malloc(G->nx * G->ny, sizeof(double));
  if (!tmp || !rows) {
    free(tmp), free(rows);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  snprintf(tmp, n + 48, "%s.tmp%ld.tif", path, (long)getpid());
  for (size_t r = 0; r < G->ny; r++) /* GDAL's row 0 is the northern one */
    for (size_t i = 0; i < G->nx; i++) {
      double v = g->z[(G->ny - 1 - r) * G->nx + i];
      rows[r * G->nx + i] = isnan(v) ? NODATA : v;
    }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  int rc = TBLD_OK;
  GDALDriverH drv = GDALGetDriverByName("GTiff");
  const char *co[] = {"COMPRESS=DEFLATE", "PREDICTOR=3", "TILED=YES", NULL};
  GDALDatasetH ds = drv ? GDALCreate(drv, tmp, (int)G->nx, (int)G->ny, 1, GDT_Float64, (char **)co) : NULL;
  if (!ds) {
    rc = tbld__error(ctx, TBLD_EIO, "%s: cannot create the GeoTIFF: %s", path, CPLGetLastErrorMsg());
  } else {
    double gt[6] = {G->x0 - 0.5 * G->dx, G->dx, 0, G->y0 + ((double)G->ny - 0.5) * G->dy, 0, -G->dy};
    GDALSetGeoTransform(ds, gt);
    if (g->crs) GDALSetProjection(ds, g->crs);
    GDALRasterBandH b = GDALGetRasterBand(ds, 1);
    GDALSetRasterNoDataValue(b, NODATA);
    for (size_t r = 0; r < G->ny && rc == TBLD_OK; r += ROWS) { /* in bands of rows, with progress between */
      int h = (int)(G->ny - r < ROWS ? G->ny - r : ROWS);
      if ((rc = tbld__progress(ctx, 0.9 * (double)r / (double)G->ny)) != TBLD_OK) break;
      if (GDALRasterIO(b, GF_Write, 0, (int)r, (int)G->nx, h, rows + r * G->nx, (int)G->nx, h, GDT_Float64, 0, 0) != CE_None)
        rc = tbld__error(ctx, TBLD_EIO, "%s: writing the raster failed: %s", path, CPLGetLastErrorMsg());
    }
    GDALClose(ds);
  }
  CPLPopErrorHandler();
  if (rc == TBLD_OK && rename(tmp, path) != 0) rc = tbld__error(ctx, TBLD_EIO, "%s: cannot rename the temporary", path);
  if (rc != TBLD_OK) unlink(tmp);
  free(tmp), free(rows);
  return rc;
}
#endif

static int write_body(tbld_context *ctx, const tbld_grid *grid, const char *path) {
  const char *dot = strrchr(path, '.');
  int rc;
  if (dot && !strcasecmp(dot, ".asc")) rc = write_asc(ctx, grid, path);
  else if (dot && (!strcasecmp(dot, ".tif") || !strcasecmp(dot, ".tiff")))
#ifdef TBLD_HAVE_GDAL
    rc = write_tif(ctx, grid, path);
#else
    rc = tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: GeoTIFF needs GDAL, and this build has none (write .asc)", path);
#endif
  else
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: unknown grid format (use .asc or .tif)", path);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_grid_write(tbld_context *ctx, const tbld_grid *grid, const char *path) {
  TBLD_CHECK_ARG(ctx, grid && path, "grid or path is NULL");
  return TBLD__STAGE(ctx, "writing grid", write_body(ctx, grid, path));
}
