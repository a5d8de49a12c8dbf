/* Coordinate reference systems (the data model's): user input to WKT, the geographic test, UTM zones; through
 * GDAL's OSR if built. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"

int tbld__utm_epsg(double lon, double lat) {
  int zone = (int)floor((lon + 180.0) / 6.0) + 1;
  if (zone < 1) zone = 1;
  if (zone > 60) zone = 60;
  return (lat >= 0 ? 32600 : 32700) + zone;
}

int tbld__crs_replace(tbld_context *ctx, char **slot, const char *crs) {
  char *wkt = NULL;
  if (crs && *crs) {
    int rc = tbld__crs_to_wkt(ctx, crs, &wkt);
    if (rc != TBLD_OK) return rc;
  }
  free(*slot);
  *slot = wkt;
  return TBLD_OK;
}

#ifdef TBLD_HAVE_GDAL
#include <cpl_conv.h>
#include <cpl_error.h>
#include <ogr_srs_api.h>

int tbld__crs_to_wkt(tbld_context *ctx, const char *input, char **wkt) {
  *wkt = NULL;
  OGRSpatialReferenceH srs = OSRNewSpatialReference(NULL);
  if (!srs) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a CRS");
  CPLPushErrorHandler(CPLQuietErrorHandler);
  OGRErr e = OSRSetFromUserInput(srs, input);
  char *w = NULL;
  if (e == OGRERR_NONE) e = OSRExportToWkt(srs, &w);
  CPLPopErrorHandler();
  OSRDestroySpatialReference(srs);
  if (e != OGRERR_NONE || !w) {
    CPLFree(w);
    return tbld__error(ctx, TBLD_EINVAL, "unknown CRS '%.200s' (give EPSG:N, WKT or a PROJ string)", input);
  }
  *wkt = tbld__strdup(w);
  CPLFree(w);
  return *wkt ? TBLD_OK : tbld__error(ctx, TBLD_ENOMEM, "out of memory for a CRS");
}

int tbld__crs_is_geographic(const char *wkt) {
  OGRSpatialReferenceH srs = OSRNewSpatialReference(NULL);
  if (!srs) return 0;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  int geo = OSRImportFromWkt(srs, (char **)&wkt) == OGRERR_NONE && OSRIsGeographic(srs);
  CPLPopErrorHandler();
  OSRDestroySpatialReference(srs);
  return geo;
}

#else /* without GDAL: EPSG codes and WKT are stored as given */

int tbld__crs_to_wkt(tbld_context *ctx, const char *input, char **wkt) {
  *wkt = NULL;
  const char *p = input;
  while (isupper((unsigned char)*p) || isdigit((unsigned char)*p)) p++;
  int epsg = !strncmp(input, "EPSG:", 5) && input[5] && strspn(input + 5, "0123456789") == strlen(input + 5);
  if (!epsg && !(p > input && *p == '['))
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "CRS '%.200s': this build has no GDAL, so only EPSG:N and WKT are "
                                               "accepted", input);
  *wkt = tbld__strdup(input);
  return *wkt ? TBLD_OK : tbld__error(ctx, TBLD_ENOMEM, "out of memory for a CRS");
}

int tbld__crs_is_geographic(const char *wkt) {
  while (isspace((unsigned char)*wkt)) wkt++;
  return !strncmp(wkt, "GEOGCS[", 7) || !strncmp(wkt, "GEOGCRS[", 8) || !strncmp(wkt, "GEODCRS[", 8) ||
         !strcmp(wkt, "EPSG:4326") || !strcmp(wkt, "EPSG:4258") || !strcmp(wkt, "EPSG:4269");
}
#endif
