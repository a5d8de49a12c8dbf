/* Footprints from vector files through GDAL/OGR: polygons, ids, height attributes and rules, CRS. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "../model/footprints_internal.h"
#include "io_internal.h"
#include "material_map.h"
#include "../core/versioned.h"

#ifdef TBLD_HAVE_GDAL
#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

/* A length as OSM writes it: "12", "12.5 m", "40'", "40 ft", "12'6\"", "3;4" (the largest); 0 if none. */
static int parse_height(const char *s, double *out) {
  int found = 0;
  double best = 0;
  while (s && *s) {
    while (*s == ' ' || *s == ';' || *s == ',') s++;
    if (!*s) break;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end == s || errno || !isfinite(v)) return 0;
    s = end;
    while (*s == ' ') s++;
    if (*s == '\'' || !strncasecmp(s, "ft", 2)) { /* feet, maybe with inches */
      s += *s == '\'' ? 1 : 2;
      v *= 0.3048;
      while (*s == ' ') s++;
      char *e2;
      double in = strtod(s, &e2);
      if (e2 != s && (*e2 == '"' || !strncasecmp(e2, "in", 2))) v += in * 0.0254, s = e2 + (*e2 == '"' ? 1 : 2);
    } else if (*s == 'm' || *s == 'M') {
      while (isalpha((unsigned char)*s)) s++; /* m, metres, meters */
    }
    while (*s == ' ') s++;
    if (*s && *s != ';' && *s != ',') return 0;
    if (!found || v > best) best = v;
    found = 1;
  }
  if (found) *out = best;
  return found;
}


/* The value of key in an OSM other_tags hstore string ("k"=>"v","k2"=>"v2"), copied into buf. */
static const char *hstore_get(const char *h, const char *key, char *buf, size_t n) {
  size_t kl = strlen(key);
  for (const char *p = h; p && (p = strchr(p, '"'));) {
    const char *k = p + 1, *ke = strchr(k, '"');
    if (!ke) return NULL;
    const char *v = strstr(ke, "=>\"");
    if (!v) return NULL;
    v += 3;
    const char *ve = strchr(v, '"');
    if (!ve) return NULL;
    if ((size_t)(ke - k) == kl && !strncmp(k, key, kl)) {
      size_t m = (size_t)(ve - v) < n - 1 ? (size_t)(ve - v) : n - 1;
      memcpy(buf, v, m);
      buf[m] = 0;
      return buf;
    }
    p = ve + 1;
  }
  return NULL;
}

/* A field by name (or, for OSM, a key of other_tags) copied into buf; NULL if absent or empty. */
static const char *field(OGRFeatureH ft, OGRFeatureDefnH defn, const char *name, char *buf, size_t n) {
  if (!name) return NULL;
  int i = OGR_FD_GetFieldIndex(defn, name);
  if (i >= 0 && OGR_F_IsFieldSetAndNotNull(ft, i)) { /* copied: OGR reuses its string on the next call */
    const char *v = OGR_F_GetFieldAsString(ft, i);
    if (!v || !*v) return NULL;
    snprintf(buf, n, "%s", v);
    return buf;
  }
  int o = OGR_FD_GetFieldIndex(defn, "other_tags");
  if (o >= 0 && OGR_F_IsFieldSetAndNotNull(ft, o)) return hstore_get(OGR_F_GetFieldAsString(ft, o), name, buf, n);
  return NULL;
}

typedef struct {
  tbld_context *ctx;
  const char *path;
  const tbld_footprints_read_options *o;
  tbld_footprints *fp;
  OGRCoordinateTransformationH ct;
  size_t rules[6], skipped, nonpoly, dropped_holes, untangled;
  int degrees; /* the layer's CRS is geographic: every point must look like degrees */
  double *xy;
  size_t *sizes, capxy, capr;
  tbld__material_map map; /* the material table file's, if any */
} reader;

/* A footprint whose outer ring crosses itself (the context holds why it was refused), cut into the simple
 * loops of that ring, each a footprint with the holes inside it ("id", "id#2", ...); TBLD_EINVAL when the
 * ring does not cross itself or a loop is refused too (then nothing was added). */
static int untangle(reader *R, const char *id, size_t nrings, double height, double minh, int rule) {
  char why[1024];
  snprintf(why, sizeof why, "%s", tbld_context_errmsg(R->ctx));
  size_t n = R->sizes[0], nloops = 0, *ls = NULL, before = R->fp->n;
  if (n > 1 && R->xy[0] == R->xy[2 * n - 2] && R->xy[1] == R->xy[2 * n - 1]) n--;
  double *loops = NULL, *xy = NULL;
  size_t *sz = malloc((nrings + 1) * sizeof *sz), total = 0;
  for (size_t r = 0; r < nrings; r++) total += R->sizes[r];
  int rc = sz && (xy = malloc(2 * (total + 1) * sizeof *xy)) ? tbld__ring_loops(R->xy, n, &loops, &ls, &nloops) : TBLD_ENOMEM;
  if (rc == TBLD_OK && nloops < 2) rc = TBLD_EINVAL;
  for (size_t k = 0, at = 0; rc == TBLD_OK && k < nloops; at += ls[k], k++) {
    size_t m = ls[k], rings = 1, hole = R->sizes[0];
    memcpy(xy, loops + 2 * at, 2 * m * sizeof *xy), sz[0] = m;
    for (size_t r = 1; r < nrings; hole += R->sizes[r], r++) /* the holes whose first point the loop holds */
      if (tbld__point_in_ring(loops + 2 * at, ls[k], R->xy[2 * hole], R->xy[2 * hole + 1])) {
        memcpy(xy + 2 * m, R->xy + 2 * hole, 2 * R->sizes[r] * sizeof *xy);
        m += R->sizes[r], sz[rings++] = R->sizes[r];
      }
    char name[600];
    snprintf(name, sizeof name, k ? "%s#%zu" : "%s", id, k + 1);
    rc = tbld_footprints_add(R->ctx, R->fp, name, xy, sz, rings, height, minh);
    if (rc == TBLD_OK) R->fp->items[R->fp->n - 1].rule = rule;
  }
  if (rc == TBLD_OK) {
    R->rules[rule] += nloops, R->untangled++;
    tbld__log(R->ctx, TBLD_LOG_WARNING, "%s: %s: cut into %zu simple footprints ('%s' to '%s#%zu')", R->path, why,
              nloops, id, id, nloops);
  } else {
    for (tbld__footprint *f; R->fp->n > before;) f = &R->fp->items[--R->fp->n], free(f->id), free(f->xy), free(f->sizes);
    tbld__error(R->ctx, TBLD_EINVAL, "%s", why);
  }
  free(loops), free(ls), free(xy), free(sz);
  return rc == TBLD_ENOMEM ? tbld__error(R->ctx, rc, "out of memory") : rc;
}

static int add_polygon(reader *R, OGRGeometryH poly, const char *id, double height, int rule, double minh) {
  int nr = OGR_G_GetGeometryCount(poly);
  if (nr < 1) return TBLD_OK;
  size_t total = 0;
  for (int r = 0; r < nr; r++) total += (size_t)OGR_G_GetPointCount(OGR_G_GetGeometryRef(poly, r));
  if (!tbld__grow((void **)&R->xy, &R->capxy, total, 2 * sizeof(double)) ||
      !tbld__grow((void **)&R->sizes, &R->capr, (size_t)nr, sizeof(size_t)))
    return tbld__error(R->ctx, TBLD_ENOMEM, "out of memory");
  size_t k = 0, kept = 0; /* points and rings kept */
  int rc = TBLD_OK;
  for (int r = 0; r < nr && rc == TBLD_OK; r++) {
    OGRGeometryH ring = OGR_G_GetGeometryRef(poly, r);
    int np = OGR_G_GetPointCount(ring), bad = -1;
    for (int i = 0; i < np && bad < 0; i++)
      if (R->degrees && !(fabs(OGR_G_GetX(ring, i)) <= 360 && fabs(OGR_G_GetY(ring, i)) <= 90)) bad = i;
    if (bad >= 0 && r > 0 && R->o->skip_invalid) { /* a hole that cannot be right: dropped alone */
      tbld__log(R->ctx, TBLD_LOG_WARNING, "%s: footprint '%s': hole %d dropped: its point %d (%g, %g) is not in "
                "degrees like the rest of the file", R->path, id, r, bad, OGR_G_GetX(ring, bad), OGR_G_GetY(ring, bad));
      R->dropped_holes++;
      continue;
    }
    if (bad >= 0) {
      rc = tbld__error(R->ctx, TBLD_EINVAL, "footprint '%s': ring %d point %d (%g, %g) is not in degrees like "
                       "the rest of the file", id, r, bad, OGR_G_GetX(ring, bad), OGR_G_GetY(ring, bad));
      break;
    }
    R->sizes[kept++] = (size_t)np;
    for (int i = 0; i < np; i++, k++) {
      double x = OGR_G_GetX(ring, i), y = OGR_G_GetY(ring, i), z = 0;
      if (R->ct && !OCTTransform(R->ct, 1, &x, &y, &z)) x = y = NAN;
      R->xy[2 * k] = x, R->xy[2 * k + 1] = y;
    }
  }
  if (rc == TBLD_OK) rc = tbld_footprints_add(R->ctx, R->fp, id, R->xy, R->sizes, kept, height, minh);
  if (rc == TBLD_OK) {
    R->fp->items[R->fp->n - 1].rule = rule;
    R->rules[rule]++;
    return TBLD_OK;
  }
  if (rc == TBLD_EINVAL && R->o->skip_invalid && untangle(R, id, kept, height, minh, rule) == TBLD_OK) return TBLD_OK;
  if (rc == TBLD_EINVAL && R->o->skip_invalid) {
    tbld__log(R->ctx, TBLD_LOG_WARNING, "%s: skipped: %s", R->path, tbld_context_errmsg(R->ctx));
    R->skipped++;
    return TBLD_OK;
  }
  char why[1024];
  snprintf(why, sizeof why, "%s", tbld_context_errmsg(R->ctx));
  return tbld__error(R->ctx, rc, "%s: %s", R->path, why);
}

static int read_shape(reader *R, OGRFeatureH ft, OGRFeatureDefnH defn, int osm) {
  char b1[256], b2[256], b3[256], b4[256], idb[64];
  const tbld_footprints_read_options *o = R->o;
  if (osm && !field(ft, defn, "building", b1, sizeof b1) && !field(ft, defn, "building:part", b1, sizeof b1))
    return TBLD_OK;
  const char *id = NULL;
  static const char *const id_fields[] = {"id", "osm_id", "osm_way_id", "@id", "gml_id"};
  for (size_t k = 0; k < sizeof id_fields / sizeof *id_fields && !id; k++) id = field(ft, defn, id_fields[k], b4, sizeof b4);
  if (!id) snprintf(idb, sizeof idb, "%lld", (long long)OGR_F_GetFID(ft)), id = idb;
  double h = NAN, v, minh = 0;
  int rule = TBLD_HEIGHT_UNKNOWN;
  const char *hs = o->height_attr ? field(ft, defn, o->height_attr, b1, sizeof b1)
                                  : field(ft, defn, "height", b1, sizeof b1);
  if (!o->height_attr && !hs) hs = field(ft, defn, "building_height", b1, sizeof b1);
  const char *ls = o->levels_attr ? field(ft, defn, o->levels_attr, b2, sizeof b2)
                                  : field(ft, defn, "building:levels", b2, sizeof b2);
  if (!o->levels_attr && !ls) ls = field(ft, defn, "levels", b2, sizeof b2);
  if (hs && parse_height(hs, &v) && v < 0) { /* 0 means unknown in much OSM-derived data; below 0 is an error */
    int rc = tbld__error(R->ctx, TBLD_EINVAL, "%s: footprint '%s': height '%s' is not positive", R->path, id, hs);
    if (!o->skip_invalid) return rc;
    tbld__log(R->ctx, TBLD_LOG_WARNING, "skipped: %s", tbld_context_errmsg(R->ctx));
    R->skipped++;
    return TBLD_OK;
  }
  if (hs && parse_height(hs, &v) && v > 0) h = v, rule = TBLD_HEIGHT_ATTRIBUTE;
  else if (ls && parse_height(ls, &v) && v > 0) h = v * o->floor_height, rule = TBLD_HEIGHT_LEVELS;
  else if (o->default_height > 0) h = o->default_height, rule = TBLD_HEIGHT_DEFAULT;
  const char *ms = field(ft, defn, o->min_height_attr ? o->min_height_attr : "min_height", b3, sizeof b3);
  if (ms && parse_height(ms, &v) && v >= 0 && (isnan(h) || v < h)) minh = v;
  OGRGeometryH g = OGR_F_GetGeometryRef(ft);
  if (!g) return TBLD_OK;
  OGRwkbGeometryType t = wkbFlatten(OGR_G_GetGeometryType(g));
  if (t == wkbPolygon) return add_polygon(R, g, id, h, rule, minh);
  if (osm && t == wkbLineString && OGR_G_GetPointCount(g) >= 4) { /* a closed way GDAL left as a line */
    int n = OGR_G_GetPointCount(g);
    if (OGR_G_GetX(g, 0) == OGR_G_GetX(g, n - 1) && OGR_G_GetY(g, 0) == OGR_G_GetY(g, n - 1)) {
      OGRGeometryH poly = OGR_G_CreateGeometry(wkbPolygon), ring = OGR_G_CreateGeometry(wkbLinearRing);
      for (int i = 0; i < n; i++) OGR_G_AddPoint_2D(ring, OGR_G_GetX(g, i), OGR_G_GetY(g, i));
      OGR_G_AddGeometryDirectly(poly, ring);
      int rc = add_polygon(R, poly, id, h, rule, minh);
      OGR_G_DestroyGeometry(poly);
      return rc;
    }
  }
  if (t == wkbMultiPolygon || t == wkbGeometryCollection) {
    for (int k = 0, rc; k < OGR_G_GetGeometryCount(g); k++) {
      OGRGeometryH part = OGR_G_GetGeometryRef(g, k);
      if (wkbFlatten(OGR_G_GetGeometryType(part)) != wkbPolygon) continue;
      if ((rc = add_polygon(R, part, id, h, rule, minh)) != TBLD_OK) return rc;
    }
    return TBLD_OK;
  }
  R->nonpoly++;
  return TBLD_OK;
}

/* The material the feature's attribute attr names (NONE without one); -1 (said) for a value neither the table
 * nor the built-in names map, unless skip_invalid (a warning, NONE). */
static int attr_material(reader *R, OGRFeatureH ft, OGRFeatureDefnH defn, const char *attr, const char *id) {
  char buf[256], names[256];
  const char *v = field(ft, defn, attr, buf, sizeof buf);
  int m = v ? tbld__material_map_lookup(&R->map, v) : TBLD_MATERIAL_NONE;
  if (m >= 0) return m;
  int rc = tbld__error(R->ctx, TBLD_EINVAL, "%s: footprint '%s': %s '%s' is no radio material (map it in a material "
                       "table, to one of %s)", R->path, id, attr, v, tbld__material_names(names, sizeof names));
  if (!R->o->skip_invalid) return rc;
  tbld__log(R->ctx, TBLD_LOG_WARNING, "%s; its faces take their labels' defaults", tbld_context_errmsg(R->ctx));
  return TBLD_MATERIAL_NONE;
}

/* A feature's footprints (a polygon may give several), with the materials its attributes name. */
static int read_feature(reader *R, OGRFeatureH ft, OGRFeatureDefnH defn, int osm) {
  size_t n0 = R->fp->n;
  int rc = read_shape(R, ft, defn, osm);
  if (rc != TBLD_OK || R->fp->n == n0 || !(R->o->material_attr || R->o->roof_material_attr)) return rc;
  const char *id = tbld_footprints_id(R->ctx, R->fp, n0);
  int wall = R->o->material_attr ? attr_material(R, ft, defn, R->o->material_attr, id) : TBLD_MATERIAL_NONE;
  int roof = R->o->roof_material_attr ? attr_material(R, ft, defn, R->o->roof_material_attr, id) : TBLD_MATERIAL_NONE;
  if (wall < 0 || roof < 0) return TBLD_EINVAL;
  for (size_t i = n0; rc == TBLD_OK && i < R->fp->n; i++) rc = tbld_footprints_set_materials(R->ctx, R->fp, i, wall, roof);
  return rc;
}

/* Degrees claimed by the file (GeoJSON always claims WGS 84) but metres in the data: the CRS is wrong
 * (stray points in a file otherwise in degrees are caught per footprint). */
static int claims_degrees_wrongly(OGRLayerH layer, OGRSpatialReferenceH srs) {
  if (!srs || !OSRIsGeographic(srs)) return 0;
  OGREnvelope e;
  if (OGR_L_GetExtent(layer, &e, TRUE) != OGRERR_NONE) return 0;
  return !(fabs(e.MinX) <= 360 && fabs(e.MinY) <= 90.5) && !(fabs(e.MaxX) <= 360 && fabs(e.MaxY) <= 90.5);
}

/* The layer's extent, or, when it is unknown or stray points make it absurd for degrees, the first
 * feature's that is not. */
static int centre_extent(OGRLayerH layer, OGREnvelope *e) {
  if (OGR_L_GetExtent(layer, e, TRUE) == OGRERR_NONE && fabs(e->MinX) <= 360 && fabs(e->MaxX) <= 360 &&
      fabs(e->MinY) <= 90 && fabs(e->MaxY) <= 90)
    return 1;
  OGR_L_ResetReading(layer);
  OGRFeatureH ft;
  int ok = 0;
  while (!ok && (ft = OGR_L_GetNextFeature(layer))) {
    OGRGeometryH g = OGR_F_GetGeometryRef(ft);
    if (g) {
      OGR_G_GetEnvelope(g, e);
      ok = fabs(e->MinX) <= 360 && fabs(e->MaxX) <= 360 && fabs(e->MinY) <= 90 && fabs(e->MaxY) <= 90;
    }
    OGR_F_Destroy(ft);
  }
  return ok;
}

static int read_dataset(reader *R, const char *file) {
  tbld_context *ctx = R->ctx;
  GDALDatasetH ds = GDALOpenEx(file, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL, NULL, NULL);
  const char *why = CPLGetLastErrorMsg();
  if (!ds)
    return tbld__error(ctx, TBLD_EFORMAT, "%s: not a vector file GDAL can read: %s", file,
                       why && *why ? why : "no GDAL driver recognises it (GeoJSON, Shapefile, GeoPackage, OSM, ...)");
  int osm = !strcmp(GDALGetDriverShortName(GDALGetDatasetDriver(ds)), "OSM"), rc = TBLD_OK;
  for (int l = 0; l < GDALDatasetGetLayerCount(ds) && rc == TBLD_OK; l++) {
    OGRLayerH layer = GDALDatasetGetLayer(ds, l);
    /* OSM: buildings are multipolygons; building:part ways often stay closed lines */
    if (osm && strcmp(OGR_L_GetName(layer), "multipolygons") && strcmp(OGR_L_GetName(layer), "lines")) continue;
    OGRSpatialReferenceH srs = NULL, owned = NULL;
    if (R->o->crs && *R->o->crs) {
      srs = owned = OSRNewSpatialReference(NULL);
      if (OSRSetFromUserInput(owned, R->o->crs) != OGRERR_NONE) rc = tbld__error(ctx, TBLD_EINVAL, "unknown CRS '%s'", R->o->crs);
    } else {
      srs = OGR_L_GetSpatialRef(layer);
      if (claims_degrees_wrongly(layer, srs))
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: the file says degrees (WGS 84) but its coordinates are not; give its "
                                            "CRS (--footprints-crs EPSG:N)", file);
    }
    if (rc == TBLD_OK && !R->fp->crs && srs && !R->ct) {
      char *w = NULL;
      if (OSRExportToWkt(srs, &w) == OGRERR_NONE && w) R->fp->crs = tbld__strdup(w);
      CPLFree(w);
    }
    const char *target = R->o->target_crs && *R->o->target_crs ? R->o->target_crs : NULL;
    char utm[32];
    OGREnvelope env;
    if (rc == TBLD_OK && !target && !R->ct && !R->o->keep_geographic && srs && OSRIsGeographic(srs) &&
        centre_extent(layer, &env)) { /* degrees: to the UTM zone of the centre */
      double lon = 0.5 * (env.MinX + env.MaxX), lat = 0.5 * (env.MinY + env.MaxY);
      snprintf(utm, sizeof utm, "EPSG:%d", tbld__utm_epsg(lon, lat));
      target = utm;
      tbld__log(ctx, TBLD_LOG_INFO, "%s: footprints in degrees, reprojected to %s (UTM zone of their centre)", file, utm);
    }
    if (rc == TBLD_OK && target && !R->ct) {
      OGRSpatialReferenceH dst = OSRNewSpatialReference(NULL);
      if (!srs) rc = tbld__error(ctx, TBLD_EINVAL, "%s: the file has no CRS to reproject from (give --footprints-crs)", file);
      else if (OSRSetFromUserInput(dst, target) != OGRERR_NONE)
        rc = tbld__error(ctx, TBLD_EINVAL, "unknown target CRS '%s'", target);
      else {
        OGRSpatialReferenceH src = OSRClone(srs);
        OSRSetAxisMappingStrategy(src, OAMS_TRADITIONAL_GIS_ORDER);
        OSRSetAxisMappingStrategy(dst, OAMS_TRADITIONAL_GIS_ORDER);
        R->ct = OCTNewCoordinateTransformation(src, dst);
        OSRDestroySpatialReference(src);
        if (!R->ct) rc = tbld__error(ctx, TBLD_EINVAL, "%s: no transformation to %s", file, target);
        char *w = NULL;
        if (OSRExportToWkt(dst, &w) == OGRERR_NONE && w) free(R->fp->crs), R->fp->crs = tbld__strdup(w);
        CPLFree(w);
      }
      OSRDestroySpatialReference(dst);
    }
    if (owned) OSRDestroySpatialReference(owned);
    R->degrees = !owned && srs && OSRIsGeographic(srs);
    OGRFeatureDefnH defn = OGR_L_GetLayerDefn(layer);
    OGR_L_ResetReading(layer);
    OGRFeatureH ft;
    while (rc == TBLD_OK && (ft = OGR_L_GetNextFeature(layer))) {
      rc = read_feature(R, ft, defn, osm);
      OGR_F_Destroy(ft);
    }
  }
  GDALClose(ds);
  return rc;
}

static int footprints_body(tbld_context *ctx, const char *path, const tbld_footprints_read_options *opts,
                           tbld_footprints **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, path, "path is NULL");
  tbld_footprints_read_options o;
  if (tbld__take_footprints_read_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  if (!(o.floor_height > 0 && o.floor_height < 100))
    return tbld__error(ctx, TBLD_EINVAL, "floor height %g m is not usable", o.floor_height);
  FILE *f = fopen(path, "rb");
  if (!f) return tbld__error(ctx, TBLD_EIO, "%s: cannot open: %s", path, strerror(errno));
  fclose(f);
  GDALAllRegister();
  reader R;
  memset(&R, 0, sizeof R);
  R.ctx = ctx, R.path = path, R.o = &o;
  int rc = o.material_map ? tbld__material_map_read(ctx, o.material_map, &R.map) : TBLD_OK;
  if (rc == TBLD_OK && (rc = tbld_footprints_new(ctx, NULL, &R.fp)) != TBLD_OK) tbld__material_map_free(&R.map);
  if (rc != TBLD_OK) return rc;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  size_t n = strlen(path);
  if (n > 4 && !strcasecmp(path + n - 4, ".zip")) { /* every vector file inside the archive */
    char *root = malloc(n + 16);
    snprintf(root, n + 16, "/vsizip/%s", path);
    char **list = VSIReadDirRecursive(root);
    int count = 0;
    for (char **e = list; e && *e && rc == TBLD_OK; e++) {
      size_t m = strlen(*e);
      if (!(m > 5 && (!strcasecmp(*e + m - 5, ".json") || (m > 8 && !strcasecmp(*e + m - 8, ".geojson")) ||
                      !strcasecmp(*e + m - 4, ".shp") || !strcasecmp(*e + m - 5, ".gpkg"))))
        continue;
      char *full = malloc(strlen(root) + m + 2);
      sprintf(full, "%s/%s", root, *e);
      rc = read_dataset(&R, full);
      free(full);
      count++;
    }
    CSLDestroy(list);
    free(root);
    if (rc == TBLD_OK && !count) rc = tbld__error(ctx, TBLD_EFORMAT, "%s: no vector file in the archive", path);
  } else {
    rc = read_dataset(&R, path);
  }
  CPLPopErrorHandler();
  if (R.ct) OCTDestroyCoordinateTransformation(R.ct);
  free(R.xy), free(R.sizes), tbld__material_map_free(&R.map);
  if (rc == TBLD_OK && !R.fp->n) rc = tbld__error(ctx, TBLD_EFORMAT, "%s: no polygon footprint found", path);
  if (rc != TBLD_OK) {
    tbld_footprints_free(R.fp);
    return rc;
  }
  tbld__log(ctx, TBLD_LOG_INFO, "%s: %zu footprints; heights from the attribute %zu, from levels %zu, default %zu, "
                                "unknown %zu; %zu invalid skipped, %zu crossing themselves cut into simple ones, %zu bad holes dropped, "
                                "%zu non-polygon features ignored", path, R.fp->n,
            R.rules[TBLD_HEIGHT_ATTRIBUTE], R.rules[TBLD_HEIGHT_LEVELS], R.rules[TBLD_HEIGHT_DEFAULT],
            R.rules[TBLD_HEIGHT_UNKNOWN], R.skipped, R.untangled, R.dropped_holes, R.nonpoly);
  *out = R.fp;
  return tbld__ok(ctx);
}

int tbld_footprints_read(tbld_context *ctx, const char *path, const tbld_footprints_read_options *opts,
                         tbld_footprints **out) {
  return TBLD__STAGE(ctx, "footprints", footprints_body(ctx, path, opts, out));
}

#else

int tbld_footprints_read(tbld_context *ctx, const char *path, const tbld_footprints_read_options *opts,
                         tbld_footprints **out) {
  (void)opts;
  if (out) *out = NULL;
  return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: reading footprints needs GDAL, and this build has none", path);
}
#endif
