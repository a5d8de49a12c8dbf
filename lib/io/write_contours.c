/* Contour writers: DXF LWPOLYLINE, the plain text format, and GeoJSON through GDAL/OGR. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>

#include "../model/contours_internal.h"
#include "io_internal.h"
#include "locale_c.h"

#ifdef TBLD_HAVE_GDAL
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>
#endif

static int contours_format(const char *path) {
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return TBLD_CONTOURS_AUTO;
  if (!strcasecmp(dot, ".dxf")) return TBLD_CONTOURS_DXF;
  if (!strcasecmp(dot, ".txt")) return TBLD_CONTOURS_TEXT;
  if (!strcasecmp(dot, ".geojson") || !strcasecmp(dot, ".json")) return TBLD_CONTOURS_GEOJSON;
  return TBLD_CONTOURS_AUTO;
}

static void put(FILE *f, double x) {
  char b[40];
  fputs(tbld__fmt_double(b, sizeof b, x), f);
}

/* Entities-only DXF: one LWPOLYLINE per contour, elevation in group 38, closed flag in group 70. */
static void write_dxf(FILE *f, const tbld_contours *c) {
  fputs("0\nSECTION\n2\nENTITIES\n", f);
  for (size_t i = 0; i < c->n; i++) {
    size_t n = c->off[i + 1] - c->off[i];
    fprintf(f, "0\nLWPOLYLINE\n8\nCONTOURS\n90\n%zu\n70\n%d\n38\n", n, c->closed[i] ? 1 : 0);
    put(f, c->elev[i]);
    fputc('\n', f);
    for (size_t k = c->off[i]; k < c->off[i + 1]; k++) {
      fputs("10\n", f);
      put(f, c->xyz[3 * k]);
      fputs("\n20\n", f);
      put(f, c->xyz[3 * k + 1]);
      fputc('\n', f);
    }
  }
  for (size_t s = 0; s < c->nspots; s++) { /* spot heights as POINT entities */
    fputs("0\nPOINT\n8\nSPOTS\n10\n", f);
    put(f, c->spots[3 * s]);
    fputs("\n20\n", f);
    put(f, c->spots[3 * s + 1]);
    fputs("\n30\n", f);
    put(f, c->spots[3 * s + 2]);
    fputc('\n', f);
  }
  fputs("0\nENDSEC\n0\nEOF\n", f);
}

static void write_text(FILE *f, const tbld_contours *c) {
  fprintf(f, "# libterrabld contours 1\n# polylines %zu\n", c->n);
  for (size_t i = 0; i < c->n; i++) {
    fprintf(f, "polyline %zu ", c->off[i + 1] - c->off[i]);
    put(f, c->elev[i]);
    fputs(c->closed[i] ? " closed\n" : " open\n", f);
    for (size_t k = c->off[i]; k < c->off[i + 1]; k++) {
      put(f, c->xyz[3 * k]);
      fputc(' ', f);
      put(f, c->xyz[3 * k + 1]);
      fputc(' ', f);
      put(f, c->xyz[3 * k + 2]);
      fputc('\n', f);
    }
  }
}

static void write_spots_text(FILE *f, const tbld_contours *c) {
  for (size_t s = 0; s < c->nspots; s++) {
    fputs("spot ", f);
    for (int k = 0; k < 3; k++) {
      put(f, c->spots[3 * s + k]);
      fputc(k < 2 ? ' ' : '\n', f);
    }
  }
}

static int write_stream(tbld_context *ctx, const tbld_contours *c, const char *path, int fmt) {
  tbld__afile af;
  int rc = tbld__afile_open(ctx, &af, path);
  if (rc != TBLD_OK) return rc;
  locale_t old = tbld__use_c_locale();
  if (fmt == TBLD_CONTOURS_DXF) write_dxf(af.f, c);
  else write_text(af.f, c), write_spots_text(af.f, c);
  tbld__restore_locale(old);
  if (ferror(af.f)) {
    tbld__afile_abort(&af);
    return tbld__error(ctx, TBLD_EIO, "%s: write failed", path);
  }
  return tbld__afile_commit(ctx, &af);
}

#ifdef TBLD_HAVE_GDAL
static int write_geojson(tbld_context *ctx, const tbld_contours *c, const char *path, const char *crs) {
  GDALAllRegister();
  char *wkt = NULL;
  int rc = TBLD_OK;
  if (crs && *crs && (rc = tbld__crs_to_wkt(ctx, crs, &wkt)) != TBLD_OK) return rc;
  size_t n = strlen(path);
  char *tmp = malloc(n + 48);
  if (!tmp) {
    free(wkt);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  snprintf(tmp, n + 48, "%s.tmp%ld.geojson", path, (long)getpid());
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  GDALDriverH drv = GDALGetDriverByName("GeoJSON");
  const char *lco[] = {"COORDINATE_PRECISION=15", NULL};
  GDALDatasetH ds = drv ? GDALCreate(drv, tmp, 0, 0, 0, GDT_Unknown, NULL) : NULL;
  OGRSpatialReferenceH srs = NULL;
  if (wkt) {
    srs = OSRNewSpatialReference(wkt);
    if (srs) OSRSetAxisMappingStrategy(srs, OAMS_TRADITIONAL_GIS_ORDER);
  }
  OGRLayerH layer = ds ? GDALDatasetCreateLayer(ds, "contours", srs, wkbLineString25D, (char **)lco) : NULL;
  if (layer) {
    OGRFieldDefnH fe = OGR_Fld_Create("elev", OFTReal), fc = OGR_Fld_Create("closed", OFTInteger);
    OGR_L_CreateField(layer, fe, TRUE);
    OGR_L_CreateField(layer, fc, TRUE);
    OGR_Fld_Destroy(fe), OGR_Fld_Destroy(fc);
    for (size_t i = 0; i < c->n && rc == TBLD_OK; i++) {
      OGRFeatureH ft = OGR_F_Create(OGR_L_GetLayerDefn(layer));
      OGRGeometryH g = OGR_G_CreateGeometry(wkbLineString25D);
      for (size_t k = c->off[i]; k < c->off[i + 1]; k++)
        OGR_G_AddPoint(g, c->xyz[3 * k], c->xyz[3 * k + 1], c->xyz[3 * k + 2]);
      if (c->closed[i]) OGR_G_AddPoint(g, c->xyz[3 * c->off[i]], c->xyz[3 * c->off[i] + 1], c->xyz[3 * c->off[i] + 2]);
      OGR_F_SetGeometryDirectly(ft, g);
      OGR_F_SetFieldDouble(ft, 0, c->elev[i]);
      OGR_F_SetFieldInteger(ft, 1, c->closed[i]);
      if (OGR_L_CreateFeature(layer, ft) != OGRERR_NONE)
        rc = tbld__error(ctx, TBLD_EIO, "%s: writing contour %zu failed: %s", path, i, CPLGetLastErrorMsg());
      OGR_F_Destroy(ft);
    }
  } else {
    rc = tbld__error(ctx, TBLD_EIO, "%s: cannot create the GeoJSON file: %s", path, CPLGetLastErrorMsg());
  }
  if (ds) GDALClose(ds);
  if (srs) OSRDestroySpatialReference(srs);
  CPLPopErrorHandler();
  if (rc == TBLD_OK && rename(tmp, path) != 0) rc = tbld__error(ctx, TBLD_EIO, "%s: cannot rename the temporary", path);
  if (rc != TBLD_OK) unlink(tmp);
  free(tmp);
  free(wkt);
  return rc;
}
#endif

static int write_body(tbld_context *ctx, const tbld_contours *c, const char *path, int format, const char *crs) {
  int fmt = format == TBLD_CONTOURS_AUTO ? contours_format(path) : format;
  int rc;
  switch (fmt) {
    case TBLD_CONTOURS_DXF:
    case TBLD_CONTOURS_TEXT: rc = write_stream(ctx, c, path, fmt); break;
    case TBLD_CONTOURS_GEOJSON:
#ifdef TBLD_HAVE_GDAL
      rc = write_geojson(ctx, c, path, crs);
#else
      (void)crs;
      rc = tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: GeoJSON needs GDAL, and this build has none", path);
#endif
      break;
    default:
      return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: unknown contour format (use .dxf, .txt or .geojson)", path);
  }
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_contours_write(tbld_context *ctx, const tbld_contours *c, const char *path, int format, const char *crs) {
  TBLD_CHECK_ARG(ctx, c && path, "contours or path is NULL");
  return TBLD__STAGE(ctx, "writing contours", write_body(ctx, c, path, format, crs));
}
