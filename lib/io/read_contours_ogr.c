/* Contours from vector files through GDAL/OGR (Shapefile, GeoJSON, GPKG, GML, ...): lines and polygon rings
 * as contours, points as spot heights, the elevation from an attribute or from Z; degrees made metric. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/contours_internal.h"
#include "io_internal.h"

#ifdef TBLD_HAVE_GDAL
#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

/* Attribute names tried, in order, when no --elev-attr is given and the geometry has no Z. */
static const char *const elev_names[] = {"elev", "elevation", "elev_m", "propertyValue", "contour", "height",
                                         "level", "altitude", "alt", "z", "value", NULL};

typedef struct {
  tbld_context *ctx;
  const char *path;
  tbld__cbuild *b;
  const char *layer_name;
  int field;  /* elevation field of the current layer, -1: from Z */
  long long fid;
} job;

static int elevation_of(job *j, OGRFeatureH ft, OGRGeometryH g, double *z) {
  if (j->field >= 0) {
    if (!OGR_F_IsFieldSetAndNotNull(ft, j->field))
      return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld: the elevation attribute is empty", j->path,
                         j->layer_name, j->fid);
    *z = OGR_F_GetFieldAsDouble(ft, j->field);
  } else {
    if (!OGR_G_Is3D(g))
      return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld: no elevation (the geometry has no Z and "
                         "no attribute named elev, elevation, height, ... was found); give --elev-attr", j->path,
                         j->layer_name, j->fid);
    *z = OGR_G_GetPointCount(g) > 0 ? OGR_G_GetZ(g, 0) : NAN;
  }
  if (!isfinite(*z))
    return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld: elevation is not a finite number", j->path,
                       j->layer_name, j->fid);
  return TBLD_OK;
}

/* A line string or ring as one contour at elevation z (Z along it, when that is the source, must not vary). */
static int add_curve(job *j, OGRGeometryH g, double z, int closed) {
  int n = OGR_G_GetPointCount(g), rc = TBLD_OK;
  for (int i = 0; i < n && rc == TBLD_OK; i++) {
    double x = OGR_G_GetX(g, i), y = OGR_G_GetY(g, i);
    if (!isfinite(x) || !isfinite(y))
      return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld, point %d: coordinate is not finite", j->path,
                         j->layer_name, j->fid, i);
    if (j->field < 0 && OGR_G_GetZ(g, i) != z)
      return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld: Z varies along the line (%g, then %g at "
                         "point %d), so it is not a contour; give --elev-attr", j->path, j->layer_name, j->fid, z,
                         OGR_G_GetZ(g, i), i);
    rc = tbld__cb_point(j->ctx, j->b, x, y, z);
  }
  if (rc == TBLD_OK && n < 2) tbld__cb_cancel(j->b);
  else if (rc == TBLD_OK) rc = tbld__cb_end(j->ctx, j->b, z, closed);
  return rc;
}

static int add_geometry(job *j, OGRFeatureH ft, OGRGeometryH g) {
  OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
  int rc = TBLD_OK;
  double z;
  switch (t) {
    case wkbLineString:
      if ((rc = elevation_of(j, ft, g, &z)) == TBLD_OK) rc = add_curve(j, g, z, 0);
      return rc;
    case wkbPolygon:
      for (int r = 0; r < OGR_G_GetGeometryCount(g) && rc == TBLD_OK; r++) {
        OGRGeometryH ring = OGR_G_GetGeometryRef(g, r);
        if ((rc = elevation_of(j, ft, ring, &z)) == TBLD_OK) rc = add_curve(j, ring, z, 1);
      }
      return rc;
    case wkbPoint:
      if ((rc = elevation_of(j, ft, g, &z)) != TBLD_OK) return rc;
      if (!isfinite(OGR_G_GetX(g, 0)) || !isfinite(OGR_G_GetY(g, 0)))
        return tbld__error(j->ctx, TBLD_EFORMAT, "%s: layer %s, feature %lld: spot height coordinate is not finite",
                           j->path, j->layer_name, j->fid);
      return tbld__cb_spot(j->ctx, j->b, OGR_G_GetX(g, 0), OGR_G_GetY(g, 0), z);
    case wkbMultiLineString: case wkbMultiPolygon: case wkbMultiPoint: case wkbGeometryCollection:
      for (int k = 0; k < OGR_G_GetGeometryCount(g) && rc == TBLD_OK; k++) rc = add_geometry(j, ft, OGR_G_GetGeometryRef(g, k));
      return rc;
    default: {
      if (OGR_GT_IsCurve(t) || OGR_GT_IsSurface(t)) { /* arcs: their linear approximation */
        OGRGeometryH lin = OGR_G_GetLinearGeometry(g, 0, NULL);
        if (lin) rc = add_geometry(j, ft, lin), OGR_G_DestroyGeometry(lin);
        return rc;
      }
      tbld__log(j->ctx, TBLD_LOG_WARNING, "%s: layer %s, feature %lld: %s geometry ignored", j->path, j->layer_name,
                j->fid, OGRGeometryTypeToName(t));
      return TBLD_OK;
    }
  }
}

/* The elevation field of a layer: the given one, else Z when the layer has it, else the first known name. */
static int pick_field(job *j, OGRLayerH L, const char *elev_attr) {
  OGRFeatureDefnH defn = OGR_L_GetLayerDefn(L);
  if (elev_attr && *elev_attr) {
    j->field = OGR_FD_GetFieldIndex(defn, elev_attr);
    if (j->field >= 0) return TBLD_OK;
    char names[512] = "";
    for (int i = 0; i < OGR_FD_GetFieldCount(defn); i++) {
      size_t u = strlen(names);
      snprintf(names + u, sizeof names - u, "%s%s", u ? ", " : "", OGR_Fld_GetNameRef(OGR_FD_GetFieldDefn(defn, i)));
    }
    return tbld__error(j->ctx, TBLD_EINVAL, "%s: layer %s has no attribute '%s' (it has: %s)", j->path, j->layer_name,
                       elev_attr, *names ? names : "none");
  }
  j->field = -1;
  if (OGR_GT_HasZ(OGR_L_GetGeomType(L))) return TBLD_OK;
  for (const char *const *n = elev_names; *n; n++)
    if ((j->field = OGR_FD_GetFieldIndex(defn, *n)) >= 0) {
      OGRFieldType ft = OGR_Fld_GetType(OGR_FD_GetFieldDefn(defn, j->field));
      if (ft == OFTInteger || ft == OFTInteger64 || ft == OFTReal) return TBLD_OK;
    }
  j->field = -1; /* Z, if the features have it (GML layers declare no geometry type) */
  return TBLD_OK;
}

/* Reprojects every point of a contour set in degrees to target (or the UTM zone of its centre). */
static int make_metric(tbld_context *ctx, const char *path, tbld_contours *c) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t k = 0; k < c->off[c->n]; k++)
    for (int a = 0; a < 2; a++) lo[a] = fmin(lo[a], c->xyz[3 * k + a]), hi[a] = fmax(hi[a], c->xyz[3 * k + a]);
  char epsg[32];
  snprintf(epsg, sizeof epsg, "EPSG:%d", tbld__utm_epsg(0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])));
  char *wkt = NULL;
  int rc = tbld__crs_to_wkt(ctx, epsg, &wkt);
  if (rc != TBLD_OK) return rc;
  OGRSpatialReferenceH s = OSRNewSpatialReference(c->crs), t = OSRNewSpatialReference(wkt);
  OGRCoordinateTransformationH tr = NULL;
  if (s && t) {
    OSRSetAxisMappingStrategy(s, OAMS_TRADITIONAL_GIS_ORDER), OSRSetAxisMappingStrategy(t, OAMS_TRADITIONAL_GIS_ORDER);
    tr = OCTNewCoordinateTransformation(s, t);
  }
  int ok = tr != NULL;
  for (size_t k = 0; ok && k < c->off[c->n]; k++) ok = OCTTransform(tr, 1, c->xyz + 3 * k, c->xyz + 3 * k + 1, NULL);
  for (size_t k = 0; ok && k < c->nspots; k++) ok = OCTTransform(tr, 1, c->spots + 3 * k, c->spots + 3 * k + 1, NULL);
  if (tr) OCTDestroyCoordinateTransformation(tr);
  if (s) OSRDestroySpatialReference(s);
  if (t) OSRDestroySpatialReference(t);
  if (!ok) {
    free(wkt);
    return tbld__error(ctx, TBLD_EINVAL, "%s: cannot reproject the contours from degrees to %s", path, epsg);
  }
  tbld__log(ctx, TBLD_LOG_WARNING, "%s: contours in degrees reprojected to %s", path, epsg);
  free(c->crs);
  c->crs = wkt;
  return TBLD_OK;
}

int tbld__read_contours_ogr(tbld_context *ctx, const char *path, const char *layer, const char *elev_attr,
                            tbld__cbuild *b) {
  GDALAllRegister();
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  const char *oo[] = {"WRITE_GFS=NO", NULL}; /* the GML driver must not write a schema beside the data */
  GDALDatasetH ds = GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL, oo, NULL);
  if (!ds) ds = GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL, NULL, NULL);
  if (!ds) {
    const char *m = CPLGetLastErrorMsg();
    CPLPopErrorHandler();
    return tbld__error(ctx, TBLD_EIO, "%s: cannot open as a vector file: %s", path, m && *m ? m : "not recognised");
  }
  job j = {ctx, path, b, NULL, -1, 0};
  int rc = TBLD_OK, found = 0;
  char *crs = NULL;
  for (int li = 0; li < GDALDatasetGetLayerCount(ds) && rc == TBLD_OK; li++) {
    OGRLayerH L = GDALDatasetGetLayer(ds, li);
    j.layer_name = OGR_L_GetName(L);
    if (layer && *layer && strcasecmp(layer, j.layer_name)) continue;
    found = 1;
    if ((rc = pick_field(&j, L, elev_attr)) != TBLD_OK) break;
    OGRSpatialReferenceH srs = OGR_L_GetSpatialRef(L);
    if (srs && !crs) {
      char *w = NULL;
      if (OSRExportToWkt(srs, &w) == OGRERR_NONE && w) crs = tbld__strdup(w);
      CPLFree(w);
    }
    OGR_L_ResetReading(L);
    OGRFeatureH ft;
    while (rc == TBLD_OK && (ft = OGR_L_GetNextFeature(L))) {
      j.fid = (long long)OGR_F_GetFID(ft);
      OGRGeometryH g = OGR_F_GetGeometryRef(ft);
      if (g) rc = add_geometry(&j, ft, g);
      OGR_F_Destroy(ft);
    }
  }
  GDALClose(ds);
  CPLPopErrorHandler();
  if (rc == TBLD_OK && !found) rc = tbld__error(ctx, TBLD_EINVAL, "%s: no layer named '%s'", path, layer);
  if (rc == TBLD_OK) b->c->crs = crs, crs = NULL;
  free(crs);
  if (rc == TBLD_OK && b->c->crs && b->c->n && tbld__crs_is_geographic(b->c->crs)) rc = make_metric(ctx, path, b->c);
  return rc;
}

#else
int tbld__read_contours_ogr(tbld_context *ctx, const char *path, const char *layer, const char *elev_attr,
                            tbld__cbuild *b) {
  (void)layer, (void)elev_attr, (void)b;
  return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: reading this format needs GDAL, and this build has none (use .dxf "
                     "or .txt)", path);
}
#endif
