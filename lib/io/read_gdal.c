/* Rasters through GDAL (GeoTIFF, DTED, HGT, PNG Terrain-RGB, ...) and reprojection of grids with GDAL's warper. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/grid_internal.h"
#include "io_internal.h"

#ifdef TBLD_HAVE_GDAL
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <gdalwarper.h>
#include <ogr_srs_api.h>
#include <pthread.h>

static pthread_once_t register_once = PTHREAD_ONCE_INIT;
static void register_drivers(void) { GDALAllRegister(); }

/* GDAL's last message, for the error text. */
static const char *gdal_msg(void) {
  const char *m = CPLGetLastErrorMsg();
  return m && *m ? m : "no detail from GDAL";
}

/* GDAL's progress of reading band k of nbands, passed on to the stage running (FALSE: canceled). */
typedef struct {
  tbld_context *ctx;
  int k, nbands, canceled;
} band_progress;

static int CPL_STDCALL on_gdal_progress(double f, const char *msg, void *arg) {
  (void)msg;
  band_progress *b = arg;
  b->canceled = tbld__progress(b->ctx, ((double)b->k + f) / (double)b->nbands) != TBLD_OK;
  return !b->canceled;
}

/* Reads band k (of nbands read) whole into buf as type t, reporting its progress: TBLD_OK, TBLD_ECANCELED
 * (recorded), or TBLD_EFORMAT (GDAL's failure, not recorded yet). */
static int read_band(tbld_context *ctx, GDALRasterBandH bh, int nx, int ny, void *buf, GDALDataType t, int k,
                     int nbands) {
  band_progress bp = {ctx, k, nbands, 0};
  GDALRasterIOExtraArg extra;
  INIT_RASTERIO_EXTRA_ARG(extra);
  extra.pfnProgress = on_gdal_progress, extra.pProgressData = &bp;
  CPLErr e = GDALRasterIOEx(bh, GF_Read, 0, 0, nx, ny, buf, nx, ny, t, 0, 0, &extra);
  return bp.canceled ? TBLD_ECANCELED : e == CE_None ? TBLD_OK : TBLD_EFORMAT;
}

/* A grid from a GDAL band (or Terrain-RGB bands 1-3), rows as GDAL stores them (north first if gt[5] < 0). */
static int grid_from_dataset(tbld_context *ctx, const char *path, GDALDatasetH ds, int band, int terrain_rgb,
                             tbld_grid **out) {
  int nx = GDALGetRasterXSize(ds), ny = GDALGetRasterYSize(ds), nb = GDALGetRasterCount(ds);
  if (nx < 2 || ny < 2)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: a %d x %d raster has no cell to triangulate", path, nx, ny);
  if (terrain_rgb && nb < 3)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: Terrain-RGB needs 3 bands (R, G, B), the raster has %d", path, nb);
  if (!terrain_rgb && (band < 1 || band > nb))
    return tbld__error(ctx, TBLD_EINVAL, "%s: band %d does not exist (the raster has %d)", path, band, nb);
  double gt[6] = {0.0, 1.0, 0.0, (double)ny, 0.0, -1.0}; /* no georeferencing: pixel units, north up */
  if (GDALGetGeoTransform(ds, gt) != CE_None) {
    gt[0] = 0.0, gt[1] = 1.0, gt[2] = 0.0, gt[3] = (double)ny, gt[4] = 0.0, gt[5] = -1.0;
    tbld__log(ctx, TBLD_LOG_WARNING, "%s: no georeferencing; using pixel units", path);
  }
  if (gt[2] != 0.0 || gt[4] != 0.0)
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: rotated or sheared rasters are not supported (warp it first)",
                       path);
  if (!(gt[1] > 0.0) || gt[5] == 0.0)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: pixel size (%g, %g) is not usable", path, gt[1], gt[5]);
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = (size_t)nx, G.ny = (size_t)ny, G.dx = gt[1], G.dy = fabs(gt[5]);
  G.x0 = gt[0] + 0.5 * gt[1];
  G.y0 = gt[5] < 0 ? gt[3] + gt[5] * (ny - 0.5) : gt[3] + 0.5 * gt[5];
  size_t n = (size_t)nx * (size_t)ny;
  double *v = tbld__malloc(n, sizeof(double));
  uint8_t *rgb = terrain_rgb ? tbld__malloc(3 * n, 1) : NULL;
  if (!v || (terrain_rgb && !rgb)) {
    free(v), free(rgb);
    return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory for a %d x %d raster", path, nx, ny);
  }
  int e = TBLD_OK;
  double nodata = 0.0;
  int has_nodata = 0;
  if (terrain_rgb) {
    for (int b = 0; b < 3 && e == TBLD_OK; b++)
      e = read_band(ctx, GDALGetRasterBand(ds, b + 1), nx, ny, rgb + (size_t)b * n, GDT_Byte, b, 3);
    for (size_t i = 0; i < n && e == TBLD_OK; i++) /* Mapbox Terrain-RGB: 0.1 m steps from -10000 m */
      v[i] = (rgb[i] * 65536.0 + rgb[n + i] * 256.0 + rgb[2 * n + i]) / 10.0 - 10000.0;
  } else {
    GDALRasterBandH bh = GDALGetRasterBand(ds, band);
    e = read_band(ctx, bh, nx, ny, v, GDT_Float64, 0, 1);
    nodata = GDALGetRasterNoDataValue(bh, &has_nodata);
    int has_scale = 0, has_offset = 0;
    double scale = GDALGetRasterScale(bh, &has_scale), offset = GDALGetRasterOffset(bh, &has_offset);
    if (e == TBLD_OK && ((has_scale && scale != 1.0) || (has_offset && offset != 0.0)))
      for (size_t i = 0; i < n; i++)
        if (!(has_nodata && v[i] == nodata)) v[i] = v[i] * scale + offset;
  }
  free(rgb);
  if (e != TBLD_OK) {
    free(v);
    if (e == TBLD_ECANCELED) return e;
    return tbld__error(ctx, TBLD_EFORMAT, "%s: reading the raster failed: %s", path, gdal_msg());
  }
  for (size_t i = 0; i < n; i++)
    if (isinf(v[i])) {
      free(v);
      return tbld__error(ctx, TBLD_EFORMAT, "%s: row %zu, column %zu holds an infinite value", path, i / (size_t)nx,
                         i % (size_t)nx);
    }
  int rc = tbld_grid_new(ctx, &G, v, (size_t)nx, gt[5] < 0 ? TBLD_ROWS_NORTH_FIRST : TBLD_ROWS_SOUTH_FIRST,
                         has_nodata ? &nodata : NULL, out);
  free(v);
  if (rc != TBLD_OK) return rc;
  const char *wkt = GDALGetProjectionRef(ds);
  if (wkt && *wkt && !((*out)->crs = tbld__strdup(wkt))) {
    tbld_grid_free(*out);
    *out = NULL;
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a CRS");
  }
  return TBLD_OK;
}

/* Copies a grid into a GDAL in-memory dataset (NaN as nodata, north row first). */
static GDALDatasetH to_mem(const tbld_grid *g) {
  const tbld_grid_geometry *G = &g->geom;
  GDALDatasetH ds = GDALCreate(GDALGetDriverByName("MEM"), "", (int)G->nx, (int)G->ny, 1, GDT_Float64, NULL);
  if (!ds) return NULL;
  double gt[6] = {G->x0 - 0.5 * G->dx, G->dx, 0.0, G->y0 + ((double)G->ny - 0.5) * G->dy, 0.0, -G->dy};
  GDALSetGeoTransform(ds, gt);
  GDALSetProjection(ds, g->crs);
  GDALRasterBandH b = GDALGetRasterBand(ds, 1);
  GDALSetRasterNoDataValue(b, NAN);
  for (size_t j = 0; j < G->ny; j++)
    if (GDALRasterIO(b, GF_Write, 0, (int)j, (int)G->nx, 1, (void *)(g->z + (G->ny - 1 - j) * G->nx), (int)G->nx, 1,
                     GDT_Float64, 0, 0) != CE_None) {
      GDALClose(ds);
      return NULL;
    }
  return ds;
}

/* Shrinks the suggested output (gt, npx x nln) to the largest axis-parallel rectangle inside the image of
 * the source's outer samples, so the borders of a rotated footprint do not become ragged voids. */
static int inscribed(void *tr, const tbld_grid *g, double gt[6], int *npx, int *nln) {
  enum { N = 65 };
  double nx = (double)g->geom.nx, ny = (double)g->geom.ny, r = gt[1];
  double lim[4] = {-HUGE_VAL, HUGE_VAL, -HUGE_VAL, HUGE_VAL}; /* xmin, xmax, ymin, ymax */
  for (int side = 0; side < 4; side++) {
    double x[N], y[N], z[N];
    int ok[N];
    for (int k = 0; k < N; k++) {
      double t = 0.5 + (side < 2 ? ny - 1.0 : nx - 1.0) * k / (N - 1);
      x[k] = side == 0 ? 0.5 : side == 1 ? nx - 0.5 : t;
      y[k] = side < 2 ? t : side == 2 ? ny - 0.5 : 0.5;
      z[k] = 0.0;
    }
    if (!GDALGenImgProjTransform(tr, FALSE, N, x, y, z, ok)) return 0;
    for (int k = 0; k < N; k++) {
      if (!ok[k]) return 0;
      double v = side < 2 ? x[k] : y[k];
      if (side % 2 == 0 ? v > lim[side] : v < lim[side]) lim[side] = v;
    }
  }
  double w = lim[1] - lim[0], h = lim[3] - lim[2];
  if (!(w > 2 * r && h > 2 * r)) return 1; /* keep the suggestion */
  *npx = (int)floor(w / r), *nln = (int)floor(h / r);
  gt[0] = lim[0] + 0.5 * (w - *npx * r), gt[1] = r, gt[2] = 0.0;
  gt[3] = lim[3] - 0.5 * (h - *nln * r), gt[4] = 0.0, gt[5] = -r;
  return 1;
}

static int reproject_body(tbld_context *ctx, const tbld_grid *g, const char *target_crs, tbld_grid **out) {
  if (!g->crs) return tbld__error(ctx, TBLD_EINVAL, "the grid has no CRS to reproject from (tbld_grid_set_crs)");
  pthread_once(&register_once, register_drivers);
  char *dst = NULL;
  int rc;
  if (target_crs && *target_crs) {
    if ((rc = tbld__crs_to_wkt(ctx, target_crs, &dst)) != TBLD_OK) return rc;
  } else {
    if (!tbld__grid_is_geographic(g))
      return tbld__error(ctx, TBLD_EINVAL, "no target CRS given and the grid is not geographic (no UTM zone to pick)");
    const tbld_grid_geometry *G = &g->geom;
    double lon = G->x0 + 0.5 * (double)(G->nx - 1) * G->dx, lat = G->y0 + 0.5 * (double)(G->ny - 1) * G->dy;
    char code[32];
    snprintf(code, sizeof code, "EPSG:%d", tbld__utm_epsg(lon, lat));
    if ((rc = tbld__crs_to_wkt(ctx, code, &dst)) != TBLD_OK) return rc;
    tbld__log(ctx, TBLD_LOG_INFO, "reprojecting the geographic grid to %s (UTM zone of its centre)", code);
  }
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  GDALDatasetH src = to_mem(g), vrt = NULL;
  void *tr = src ? GDALCreateGenImgProjTransformer(src, g->crs, NULL, dst, FALSE, 0.0, 0) : NULL;
  double gt[6];
  int npx = 0, nln = 0;
  if (tr && GDALSuggestedWarpOutput(src, GDALGenImgProjTransform, tr, gt, &npx, &nln) == CE_None &&
      inscribed(tr, g, gt, &npx, &nln)) {
    GDALSetGenImgProjTransformerDstGeoTransform(tr, gt);
    GDALWarpOptions *wo = GDALCreateWarpOptions();
    wo->hSrcDS = src;
    wo->eResampleAlg = GRA_Bilinear;
    wo->nBandCount = 1;
    wo->panSrcBands = CPLMalloc(sizeof(int));
    wo->panDstBands = CPLMalloc(sizeof(int));
    wo->panSrcBands[0] = wo->panDstBands[0] = 1;
    wo->padfSrcNoDataReal = CPLMalloc(sizeof(double));
    wo->padfDstNoDataReal = CPLMalloc(sizeof(double));
    wo->padfSrcNoDataReal[0] = wo->padfDstNoDataReal[0] = NAN;
    wo->papszWarpOptions = CSLSetNameValue(wo->papszWarpOptions, "INIT_DEST", "NO_DATA");
    wo->pfnTransformer = GDALGenImgProjTransform;
    wo->pTransformerArg = tr;
    vrt = GDALCreateWarpedVRT(src, npx, nln, gt, wo); /* owns the transformer from here on */
    if (vrt) tr = NULL;
    GDALDestroyWarpOptions(wo);
  }
  if (tr) GDALDestroyGenImgProjTransformer(tr);
  if (!vrt) rc = tbld__error(ctx, TBLD_EINVAL, "reprojecting the grid failed: %s", gdal_msg());
  else if ((rc = grid_from_dataset(ctx, "(reprojected grid)", vrt, 1, 0, out)) == TBLD_OK) {
    free((*out)->crs);
    (*out)->crs = dst;
    dst = NULL;
  }
  if (vrt) GDALClose(vrt);
  if (src) GDALClose(src);
  CPLPopErrorHandler();
  free(dst);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_grid_reproject(tbld_context *ctx, const tbld_grid *g, const char *target_crs, tbld_grid **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, g, "grid is NULL");
  return TBLD__STAGE(ctx, "reprojection", reproject_body(ctx, g, target_crs, out));
}

int tbld__read_gdal_grid(tbld_context *ctx, const char *path, int band, int terrain_rgb, tbld_grid **out) {
  pthread_once(&register_once, register_drivers);
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  GDALDatasetH ds = GDALOpenEx(path, GDAL_OF_RASTER | GDAL_OF_READONLY, NULL, NULL, NULL);
  int rc;
  if (!ds) rc = tbld__error(ctx, TBLD_EFORMAT, "%s: not a raster GDAL can read: %s", path, gdal_msg());
  else rc = grid_from_dataset(ctx, path, ds, band, terrain_rgb, out);
  if (ds) GDALClose(ds);
  CPLPopErrorHandler();
  return rc;
}

#else

int tbld_grid_reproject(tbld_context *ctx, const tbld_grid *g, const char *target_crs, tbld_grid **out) {
  (void)g, (void)target_crs;
  if (out) *out = NULL;
  return tbld__error(ctx, TBLD_EUNSUPPORTED, "reprojection needs GDAL, and this build has none");
}

int tbld__read_gdal_grid(tbld_context *ctx, const char *path, int band, int terrain_rgb, tbld_grid **out) {
  (void)band, (void)terrain_rgb;
  *out = NULL;
  return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: only ESRI ASCII grids are read by this build (no GDAL)", path);
}
#endif
