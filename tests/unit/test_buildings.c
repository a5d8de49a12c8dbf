/* Unit tests of footprints (validation and repair), their files and heights, and extrusion to solids. */
#include <math.h>

#include "tbld_test.h"

static const double square_cw[] = {0, 0, 0, 10, 10, 10, 10, 0, 0, 0};  /* closed, clockwise */
static const double hole_ccw[] = {3, 3, 7, 3, 7, 7, 3, 7};             /* counter-clockwise */

static tbld_footprints *empty(tbld_context *ctx) {
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, "EPSG:32633", &fp), TBLD_OK);
  return fp;
}

static void repairs(void **state) {
  tbld_context *ctx = *state;
  tbld_footprints *fp = empty(ctx);
  double xy[10 + 8 + 6];
  memcpy(xy, square_cw, sizeof square_cw);
  memcpy(xy + 10, hole_ccw, sizeof hole_ccw);
  size_t sizes[2] = {5, 4};
  assert_int_equal(tbld_footprints_add(ctx, fp, "a", xy, sizes, 2, 12.0, 0.0), TBLD_OK);
  size_t n;
  const double *r = tbld_footprints_ring(ctx, fp, 0, 0, &n);
  assert_int_equal(n, 4); /* the closing point dropped */
  double a = 0;
  for (size_t i = 0; i < n; i++) a += r[2 * i] * r[2 * ((i + 1) % n) + 1] - r[2 * ((i + 1) % n)] * r[2 * i + 1];
  assert_true(a > 0); /* outer made counter-clockwise */
  r = tbld_footprints_ring(ctx, fp, 0, 1, &n);
  a = 0;
  for (size_t i = 0; i < n; i++) a += r[2 * i] * r[2 * ((i + 1) % n) + 1] - r[2 * ((i + 1) % n)] * r[2 * i + 1];
  assert_true(n == 4 && a < 0); /* hole made clockwise */
  /* repeated and collinear points go */
  const double messy[] = {0, 0, 5, 0, 5, 0, 10, 0, 10, 10, 0, 10, 0, 5};
  size_t s7 = 7;
  assert_int_equal(tbld_footprints_add(ctx, fp, "b", messy, &s7, 1, NAN, 0.0), TBLD_OK);
  tbld_footprints_ring(ctx, fp, 1, 0, &n);
  assert_int_equal(n, 4);
  assert_int_equal(tbld_footprints_height_rule(ctx, fp, 1), TBLD_HEIGHT_UNKNOWN);
  assert_int_equal(tbld_footprints_height_rule(ctx, fp, 0), TBLD_HEIGHT_GIVEN);
  assert_string_equal(tbld_footprints_id(ctx, fp, 0), "a");
  assert_int_equal(tbld_footprints_count(ctx, fp), 2);
  assert_non_null(strstr(tbld_footprints_crs(ctx, fp), "UTM zone 33N"));
  /* a hole encoded by a zero-width cut from the outer ring (0,0)-(3,3) there and back: split */
  const double keyhole[] = {0, 0, 10, 0, 10, 10, 0, 10, 0, 0, 3, 3, 3, 7, 7, 7, 7, 3, 3, 3};
  size_t s10 = 10;
  assert_int_equal(tbld_footprints_add(ctx, fp, "key", keyhole, &s10, 1, 5, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_num_rings(ctx, fp, 2), 2);
  size_t nh;
  tbld_footprints_ring(ctx, fp, 2, 1, &nh);
  assert_int_equal(nh, 4);
  tbld_footprints_free(fp);
}

/* Random keyholes: an outer polygon of many points (a 1,000-point circle now and then) with a hole reached by a
 * zero-width cut from a random outer point, the ring started anywhere: always split into the outer ring and the
 * 4-point hole, the area kept. The failing seed is printed. */
static void random_keyholes(void **state) {
  tbld_context *ctx = *state;
  for (unsigned seed = 1; seed <= 200; seed++) {
    srand(seed);
    size_t n = seed % 10 == 0 ? 1000 : 4 + (size_t)(rand() % 40), at = (size_t)rand() % n;
    double r = 20 + 30 * (rand() / (double)RAND_MAX), h = 2 + 3 * (rand() / (double)RAND_MAX);
    double *ring = malloc(2 * (n + 6) * sizeof(double)), *xy = malloc(2 * (n + 6) * sizeof(double));
    size_t k = 0;
    for (size_t i = 0; i < n; i++) { /* counter-clockwise; at the point `at`, in to the hole and back */
      double t = 6.283185307179586 * (double)i / (double)n;
      ring[2 * k] = r * cos(t), ring[2 * k + 1] = r * sin(t), k++;
      if (i == at) {
        double ax = ring[2 * k - 2], ay = ring[2 * k - 1], c[4][2] = {{-h, -h}, {-h, h}, {h, h}, {h, -h}};
        for (int q = 0; q < 4; q++) ring[2 * k] = c[q][0], ring[2 * k + 1] = c[q][1], k++; /* the hole, clockwise */
        ring[2 * k] = -h, ring[2 * k + 1] = -h, k++;
        ring[2 * k] = ax, ring[2 * k + 1] = ay, k++;
      }
    }
    size_t start = (size_t)rand() % k; /* the ring started anywhere */
    for (size_t i = 0; i < k; i++) xy[2 * i] = ring[2 * ((start + i) % k)], xy[2 * i + 1] = ring[2 * ((start + i) % k) + 1];
    tbld_footprints *fp = empty(ctx);
    int rc = tbld_footprints_add(ctx, fp, "key", xy, &k, 1, 5, 0);
    size_t nh = 0;
    if (rc == TBLD_OK && tbld_footprints_num_rings(ctx, fp, 0) == 2) tbld_footprints_ring(ctx, fp, 0, 1, &nh);
    if (rc != TBLD_OK || nh != 4) fprintf(stderr, "random_keyholes: seed %u fails (%s)\n", seed, tbld_context_errmsg(ctx));
    assert_int_equal(rc, TBLD_OK);
    assert_int_equal(nh, 4);
    tbld_footprints_free(fp);
    free(ring), free(xy);
  }
}

static void refusals(void **state) {
  tbld_context *ctx = *state;
  tbld_footprints *fp = empty(ctx);
  const double bowtie[] = {0, 0, 10, 10, 10, 0, 0, 10};
  const double two[] = {0, 0, 1, 1, 0, 0};
  const double line[] = {0, 0, 1, 1, 2, 2};
  const double nan_pt[] = {0, 0, NAN, 0, 1, 1};
  size_t s4 = 4, s3 = 3;
  assert_int_equal(tbld_footprints_add(ctx, fp, "bow", bowtie, &s4, 1, 5, 0), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "'bow'"));
  assert_non_null(strstr(tbld_context_errmsg(ctx), "crosses"));
  assert_non_null(strstr(tbld_context_errmsg(ctx), "(5.000, 5.000)"));
  assert_int_equal(tbld_footprints_add(ctx, fp, "two", two, &s3, 1, 5, 0), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "fewer than 3"));
  assert_int_equal(tbld_footprints_add(ctx, fp, "flat", line, &s3, 1, 5, 0), TBLD_EINVAL);
  assert_int_equal(tbld_footprints_add(ctx, fp, "nan", nan_pt, &s3, 1, 5, 0), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "non-finite"));
  double xy[8 + 8];
  memcpy(xy, square_cw, 8 * sizeof(double));
  const double far_hole[] = {20, 20, 22, 20, 22, 22, 20, 22};
  memcpy(xy + 8, far_hole, sizeof far_hole);
  size_t sizes[2] = {4, 4};
  assert_int_equal(tbld_footprints_add(ctx, fp, "h", xy, sizes, 2, 5, 0), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "outside the outer ring"));
  const double cross_hole[] = {5, 5, 15, 5, 15, 7, 5, 7};
  memcpy(xy + 8, cross_hole, sizeof cross_hole);
  assert_int_equal(tbld_footprints_add(ctx, fp, "x", xy, sizes, 2, 5, 0), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "rings 0 and 1"));
  assert_int_equal(tbld_footprints_add(ctx, fp, "neg", square_cw, &s4, 1, -3, 0), TBLD_EINVAL);
  assert_int_equal(tbld_footprints_add(ctx, fp, "big", square_cw, &s4, 1, 5000, 0), TBLD_EINVAL);
  assert_int_equal(tbld_footprints_add(ctx, fp, "min", square_cw, &s4, 1, 5, 6), TBLD_EINVAL);
  assert_int_equal(tbld_footprints_count(ctx, fp), 0);
  tbld_footprints_free(fp);
}

static double slope(double x, double y) { return 100 + 0.1 * x + 0.05 * y; }

static tbld_grid *sloped_grid(tbld_context *ctx) {
  double v[41 * 41];
  for (int j = 0; j < 41; j++)
    for (int i = 0; i < 41; i++) v[j * 41 + i] = slope(i - 10.0, j - 10.0);
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = G.ny = 41, G.x0 = G.y0 = -10.0;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, &G, v, 41, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  return g;
}

static void extrusion(void **state) {
  tbld_context *ctx = *state;
  tbld_footprints *fp = empty(ctx);
  double xy[18];
  memcpy(xy, square_cw, sizeof square_cw);
  memcpy(xy + 10, hole_ccw, sizeof hole_ccw);
  size_t sizes[2] = {5, 4};
  assert_int_equal(tbld_footprints_add(ctx, fp, "courtyard", xy, sizes, 2, 12.0, 0.0), TBLD_OK);
  const double other[] = {15, 15, 20, 15, 20, 18, 15, 18};
  size_t s4 = 4;
  assert_int_equal(tbld_footprints_add(ctx, fp, "other", other, &s4, 1, 6.0, 0.0), TBLD_OK);
  tbld_grid *g = sloped_grid(ctx);
  tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
  o.ground = TBLD_GROUND_MIN;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.closed);
  assert_int_equal(r.components, 2);
  /* volume: (area) x (roof - base); roof = lowest ground (100) + 12, base = 100 - 1 */
  double vol = (100 - 16) * (112 - 99) + 15 * (100 + 0.1 * 15 + 0.05 * 15 + 6 - (100 + 1.5 + 0.75 - 1));
  assert_true(fabs(r.signed_volume - vol) < 1e-6);
  size_t nt = tbld_mesh_num_triangles(ctx, m);
  double *n = malloc(3 * nt * sizeof *n);
  assert_int_equal(tbld_mesh_face_normals(ctx, m, n, 3 * nt), TBLD_OK);
  const uint8_t *lab = tbld_mesh_labels(ctx, m);
  const int32_t *obj = tbld_mesh_objects(ctx, m);
  for (size_t f = 0; f < nt; f++) {
    if (lab[f] == TBLD_LABEL_ROOF) assert_true(n[3 * f + 2] > 0.999);
    else if (lab[f] == TBLD_LABEL_BASE) assert_true(n[3 * f + 2] < -0.999);
    else assert_true(lab[f] == TBLD_LABEL_WALL && fabs(n[3 * f + 2]) < 1e-9);
    assert_true(obj[f] == 0 || obj[f] == 1);
  }
  free(n);
  tbld_mesh_free(m);
  /* mean ground on the slope, and a terrain mesh giving the same answer as the grid */
  o.ground = TBLD_GROUND_MEAN;
  tbld_mesh *t = NULL, *m2 = NULL;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_OK);
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &t), TBLD_OK);
  assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, t, &o, &m2), TBLD_OK);
  double b1[6], b2[6];
  tbld_mesh_bbox(ctx, m, b1), tbld_mesh_bbox(ctx, m2, b2);
  for (int k = 0; k < 6; k++) assert_true(fabs(b1[k] - b2[k]) < 1e-9);
  tbld_mesh_free(m), tbld_mesh_free(m2), tbld_mesh_free(t);
  tbld_footprints_free(fp);
  tbld_grid_free(g);
}

static void extrusion_refusals(void **state) {
  tbld_context *ctx = *state;
  tbld_footprints *fp = empty(ctx);
  const double far[] = {100, 100, 110, 100, 110, 110};
  const double near[] = {0, 0, 5, 0, 5, 5};
  size_t s3 = 3;
  assert_int_equal(tbld_footprints_add(ctx, fp, "far", far, &s3, 1, 5, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_add(ctx, fp, "near", near, &s3, 1, 5, 0), TBLD_OK);
  tbld_grid *g = sloped_grid(ctx);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, NULL, &m), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "'far'"));
  tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
  o.skip_outside = 1;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m), 1 + 1 + 6); /* roof, base, 3 walls */
  tbld_mesh_free(m);
  o.base_margin = 0;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_EINVAL);
  o.base_margin = 1;
  assert_int_equal(tbld_footprints_add(ctx, fp, "unknown", near, &s3, 1, NAN, 0), TBLD_OK);
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "'unknown' has no height"));
  assert_null(m);
  tbld_footprints_free(fp);
  tbld_grid_free(g);
}

static const char geojson[] =
    "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"EPSG:32633\"}},"
    "\"features\":["
    "{\"type\":\"Feature\",\"properties\":{\"id\":\"m\",\"height\":\"12 m\"},\"geometry\":{\"type\":\"Polygon\","
    "\"coordinates\":[[[0,0],[4,0],[4,4],[0,4],[0,0]]]}},"
    "{\"type\":\"Feature\",\"properties\":{\"id\":\"ft\",\"height\":\"40'\"},\"geometry\":{\"type\":\"Polygon\","
    "\"coordinates\":[[[10,0],[14,0],[14,4],[10,0]]]}},"
    "{\"type\":\"Feature\",\"properties\":{\"id\":\"lv\",\"building:levels\":\"3;4\"},\"geometry\":{\"type\":"
    "\"MultiPolygon\",\"coordinates\":[[[[20,0],[24,0],[24,4],[20,0]]],[[[30,0],[34,0],[34,4],[30,0]]]]}},"
    "{\"type\":\"Feature\",\"properties\":{\"id\":\"none\",\"height\":\"tall\"},\"geometry\":{\"type\":\"Polygon\","
    "\"coordinates\":[[[40,0],[44,0],[44,4],[40,0]]]}}]}";

static void files_and_heights(void **state) {
  tbld_context *ctx = *state;
  char *path = TT_WRITE_STR(".geojson", geojson);
  tbld_footprints_read_options o = TBLD_FOOTPRINTS_READ_OPTIONS_INIT;
  o.default_height = 7;
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_read(ctx, path, &o, &fp), TBLD_OK);
  assert_int_equal(tbld_footprints_count(ctx, fp), 5); /* the MultiPolygon gives two parts */
  const double want[5] = {12.0, 40 * 0.3048, 4 * 3.0, 4 * 3.0, 7.0};
  const int rule[5] = {TBLD_HEIGHT_ATTRIBUTE, TBLD_HEIGHT_ATTRIBUTE, TBLD_HEIGHT_LEVELS, TBLD_HEIGHT_LEVELS,
                       TBLD_HEIGHT_DEFAULT};
  for (size_t i = 0; i < 5; i++) {
    assert_true(fabs(tbld_footprints_height(ctx, fp, i) - want[i]) < 1e-9);
    assert_int_equal(tbld_footprints_height_rule(ctx, fp, i), rule[i]);
  }
  assert_string_equal(tbld_footprints_id(ctx, fp, 3), "lv");
  assert_non_null(strstr(tbld_footprints_crs(ctx, fp), "UTM zone 33N"));
  tbld_footprints_free(fp);
  /* reprojected on reading */
  o.target_crs = "EPSG:4326";
  assert_int_equal(tbld_footprints_read(ctx, path, &o, &fp), TBLD_OK);
  size_t n;
  const double *r = tbld_footprints_ring(ctx, fp, 0, 0, &n);
  assert_true(r[0] > 10 && r[0] < 20 && r[1] > -1 && r[1] < 1); /* near 15 E on the equator */
  tbld_footprints_free(fp);
  /* a wrong "degrees" claim is caught; no default height: refused at extrusion, not at reading */
  const char *bad = "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"properties\":{},"
                    "\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[[264000,6241000],[264010,6241000],"
                    "[264010,6241010],[264000,6241000]]]}}]}";
  char *p2 = TT_WRITE_STR(".geojson", bad);
  tbld_footprints_read_options d = TBLD_FOOTPRINTS_READ_OPTIONS_INIT;
  assert_int_equal(tbld_footprints_read(ctx, p2, &d, &fp), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "--footprints-crs"));
  d.crs = "EPSG:32734";
  assert_int_equal(tbld_footprints_read(ctx, p2, &d, &fp), TBLD_OK);
  assert_int_equal(tbld_footprints_height_rule(ctx, fp, 0), TBLD_HEIGHT_UNKNOWN);
  tbld_footprints_free(fp);
  assert_int_equal(tbld_footprints_read(ctx, "/nonexistent/b.geojson", &d, &fp), TBLD_EIO);
  unlink(path), unlink(p2);
  free(path), free(p2);
}

static const char osm[] =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<osm version=\"0.6\">\n"
    "<node id=\"1\" lat=\"48.0000\" lon=\"11.0000\"/><node id=\"2\" lat=\"48.0000\" lon=\"11.0002\"/>\n"
    "<node id=\"3\" lat=\"48.0002\" lon=\"11.0002\"/><node id=\"4\" lat=\"48.0002\" lon=\"11.0000\"/>\n"
    "<node id=\"5\" lat=\"48.0003\" lon=\"11.0003\"/><node id=\"6\" lat=\"48.0003\" lon=\"11.0005\"/>\n"
    "<node id=\"7\" lat=\"48.0005\" lon=\"11.0005\"/><node id=\"8\" lat=\"48.0005\" lon=\"11.0003\"/>\n"
    "<node id=\"9\" lat=\"48.0010\" lon=\"11.0010\"/><node id=\"10\" lat=\"48.0010\" lon=\"11.0012\"/>\n"
    "<node id=\"11\" lat=\"48.0012\" lon=\"11.0012\"/>\n"
    "<way id=\"100\"><nd ref=\"1\"/><nd ref=\"2\"/><nd ref=\"3\"/><nd ref=\"4\"/><nd ref=\"1\"/>"
    "<tag k=\"building\" v=\"yes\"/><tag k=\"height\" v=\"12 m\"/></way>\n"
    "<way id=\"101\"><nd ref=\"5\"/><nd ref=\"6\"/><nd ref=\"7\"/><nd ref=\"8\"/><nd ref=\"5\"/>"
    "<tag k=\"building:part\" v=\"yes\"/><tag k=\"building:levels\" v=\"3\"/></way>\n"
    "<way id=\"102\"><nd ref=\"9\"/><nd ref=\"10\"/><nd ref=\"11\"/><nd ref=\"9\"/>"
    "<tag k=\"landuse\" v=\"grass\"/></way>\n</osm>\n";

/* OpenStreetMap: building=* and building:part=* ways, tags from other_tags, degrees to UTM 32N. */
static void osm_file(void **state) {
  tbld_context *ctx = *state;
  char *path = TT_WRITE_STR(".osm", osm);
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_read(ctx, path, NULL, &fp), TBLD_OK);
  assert_int_equal(tbld_footprints_count(ctx, fp), 2); /* the landuse way is not a building */
  double h[2] = {tbld_footprints_height(ctx, fp, 0), tbld_footprints_height(ctx, fp, 1)};
  assert_true((h[0] == 12.0 && h[1] == 9.0) || (h[0] == 9.0 && h[1] == 12.0));
  assert_non_null(strstr(tbld_footprints_crs(ctx, fp), "UTM zone 32N"));
  size_t n;
  const double *r = tbld_footprints_ring(ctx, fp, 0, 0, &n);
  assert_true(n == 4 && r[0] > 500000 && r[0] < 700000 && r[1] > 5e6); /* metres now */
  tbld_footprints_free(fp);
  unlink(path);
  free(path);
}

static void heights_from_surface(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *dem = sloped_grid(ctx);
  double v[41 * 41];
  const double *z = tbld_grid_values(ctx, dem);
  for (int j = 0; j < 41; j++)
    for (int i = 0; i < 41; i++) {
      double x = i - 10.0, y = j - 10.0;
      v[j * 41 + i] = z[j * 41 + i] + (x > 0 && x < 10 && y > 0 && y < 10 ? 9.0 : 0.0);
    }
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, dem, &G);
  tbld_grid *dsm = NULL;
  assert_int_equal(tbld_grid_new(ctx, &G, v, 41, TBLD_ROWS_SOUTH_FIRST, NULL, &dsm), TBLD_OK);
  tbld_footprints *fp = empty(ctx);
  const double sq[] = {1, 1, 9, 1, 9, 9, 1, 9};
  size_t s4 = 4;
  assert_int_equal(tbld_footprints_add(ctx, fp, "s", sq, &s4, 1, NAN, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_heights_from_surface(ctx, fp, dsm, dem, 90, 0), TBLD_OK);
  assert_true(fabs(tbld_footprints_height(ctx, fp, 0) - 9.0) < 1e-9);
  assert_int_equal(tbld_footprints_height_rule(ctx, fp, 0), TBLD_HEIGHT_SURFACE);
  tbld_footprints_free(fp);
  tbld_grid_free(dem), tbld_grid_free(dsm);
}

/* Extrudes fp on flat ground at 50 (roof_tol as given) into *m, which must be valid closed shells; returns the
 * check's report. */
static tbld_check_report extrude_flat(tbld_context *ctx, const tbld_footprints *fp, double roof_tol, tbld_mesh **m) {
  tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
  o.flat_ground = 50, o.roof_tol = roof_tol;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, NULL, &o, m), TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, *m, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.closed);
  return r;
}

/* Two footprints side by side (sharing the edge x = 10), and a third overlapping the second. */
static void blocks(void **state) {
  tbld_context *ctx = *state;
  const double a[] = {0, 0, 10, 0, 10, 10, 0, 10}, b[] = {10, 0, 20, 0, 20, 10, 10, 10};
  const double c[] = {15, 5, 25, 5, 25, 15, 15, 15};
  size_t s4 = 4;
  for (int k = 0; k < 3; k++) {
    tbld_footprints *fp = empty(ctx);
    assert_int_equal(tbld_footprints_add(ctx, fp, "a", a, &s4, 1, 10, 0), TBLD_OK);
    assert_int_equal(tbld_footprints_add(ctx, fp, "b", b, &s4, 1, k == 0 ? 10 : 6, 0), TBLD_OK);
    if (k == 2) assert_int_equal(tbld_footprints_add(ctx, fp, "c", c, &s4, 1, 8, 0), TBLD_OK);
    tbld_mesh *m = NULL;
    tbld_check_report r = extrude_flat(ctx, fp, 0.1, &m);
    assert_int_equal(r.components, 1); /* one block */
    /* walls on x = 10 only where the heights differ: between 56 and 60 */
    const double *v = tbld_mesh_vertices(ctx, m);
    const uint32_t *t = tbld_mesh_triangles(ctx, m);
    const uint8_t *lab = tbld_mesh_labels(ctx, m);
    double inner = 0;
    for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++) {
      const double *p = v + 3 * t[3 * f], *q = v + 3 * t[3 * f + 1], *w = v + 3 * t[3 * f + 2];
      if (lab[f] == TBLD_LABEL_WALL && p[0] == 10 && q[0] == 10 && w[0] == 10)
        inner += 0.5 * fabs((q[1] - p[1]) * (w[2] - p[2]) - (w[1] - p[1]) * (q[2] - p[2]));
    }
    assert_true(fabs(inner - (k == 0 ? 0.0 : 10 * 4.0)) < 1e-9);
    /* volume: base at 49; roofs 60 / 56 / 58 over the cells */
    double want = k == 0 ? 200 * 11 : k == 1 ? 100 * 11 + 100 * 7 : 100 * 11 + 75 * 7 + 25 * 9 + 75 * 9;
    assert_true(fabs(r.signed_volume - want) < 1e-6);
    tbld_mesh_free(m);
    tbld_footprints_free(fp);
  }
}

/* Neighbours 5 mm apart share a wall after snapping (1 cm), and stand apart without it. */
static void snapping(void **state) {
  tbld_context *ctx = *state;
  const double a[] = {0, 0, 10, 0, 10, 10, 0, 10}, b[] = {10.005, 2, 20, 2, 20, 8, 10.005, 8};
  const double c[] = {10.004, 10, 15, 10, 15, 15, 10.004, 15}; /* corner near a's corner (10, 10) */
  size_t s4 = 4;
  for (int snap = 0; snap < 2; snap++) {
    tbld_footprints *fp = empty(ctx);
    assert_int_equal(tbld_footprints_add(ctx, fp, "a", a, &s4, 1, 10, 0), TBLD_OK);
    assert_int_equal(tbld_footprints_add(ctx, fp, "b", b, &s4, 1, 6, 0), TBLD_OK);
    assert_int_equal(tbld_footprints_add(ctx, fp, "c", c, &s4, 1, 6, 0), TBLD_OK);
    tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
    o.snap = snap ? 0.01 : 0.0;
    tbld_mesh *m = NULL;
    assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, NULL, &o, &m), TBLD_OK);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_OK);
    assert_true(r.valid && r.closed);
    /* snapped: b's points move onto a's edge (a T-junction made exact), c's corner onto a's corner, which
     * touches a only there: b joins a's block, c stands apart with its own copy of the corner */
    assert_int_equal(r.components, snap ? 2 : 3);
    tbld_mesh_free(m);
    tbld_footprints_free(fp);
  }
  tbld_footprints *fp = empty(ctx);
  tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
  o.snap = 2;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, NULL, &o, &m), TBLD_EINVAL);
  tbld_footprints_free(fp);
}

/* A courtyard footprint whose outer wall a neighbour touches between corners: snapping inserts the
 * neighbour's corners into the outer ring, and the hole after it keeps its own points. */
static void snap_into_ring_before_hole(void **state) {
  tbld_context *ctx = *state;
  const double court[] = {40, 40, 120, 40, 120, 120, 40, 120, 60, 60, 60, 100, 100, 100, 100, 60};
  const double east[] = {120, 70, 150, 70, 150, 90, 120, 90};
  size_t sc[2] = {4, 4}, s4 = 4;
  tbld_footprints *fp = empty(ctx);
  assert_int_equal(tbld_footprints_add(ctx, fp, "court", court, sc, 2, 10, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_add(ctx, fp, "east", east, &s4, 1, 15, 0), TBLD_OK);
  tbld_mesh *m = NULL;
  tbld_check_report r = extrude_flat(ctx, fp, 0.1, &m);
  /* every vertex on the footprints' coordinates; base at 49: (6400 - 1600) x 11 + 600 x 16 */
  const double *v = tbld_mesh_vertices(ctx, m);
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) {
    double x = v[3 * i], y = v[3 * i + 1];
    assert_true(x == 40 || x == 60 || x == 100 || x == 120 || x == 150);
    assert_true(y == 40 || y == 60 || y == 70 || y == 90 || y == 100 || y == 120);
  }
  assert_true(fabs(r.signed_volume - (4800 * 11 + 600 * 16)) < 1e-6);
  tbld_mesh_free(m);
  tbld_footprints_free(fp);
}

/* Roofs alternating around one vertex, which would meet four walls at its vertical edge: four squares in
 * a checkerboard, two footprints touching at a corner with a third over that corner, and the same turned
 * by 30 degrees (cell corners off the axes). A small cell at the highest roof there keeps the block
 * 2-manifold. */
static void pinch_cells(void **state) {
  tbld_context *ctx = *state;
  const double sq[4][8] = {{0, 0, 10, 0, 10, 10, 0, 10}, {10, 0, 20, 0, 20, 10, 10, 10},
                           {10, 10, 20, 10, 20, 20, 10, 20}, {0, 10, 10, 10, 10, 20, 0, 20}};
  const double abc[3][8] = {{20, 20, 84, 20, 84, 96, 20, 96}, {84, 96, 121, 96, 121, 134, 84, 134},
                            {76, 84, 149, 84, 149, 180, 76, 180}};
  const double hs[3] = {37.73, 9, 5.63};
  size_t s4 = 4;
  for (int k = 0; k < 3; k++) {
    tbld_footprints *fp = empty(ctx);
    double want;
    if (k == 0) {
      for (int i = 0; i < 4; i++) {
        char id[2] = {(char)('a' + i), 0};
        assert_int_equal(tbld_footprints_add(ctx, fp, id, sq[i], &s4, 1, i % 2 ? 5 : 10, 0), TBLD_OK);
      }
      want = 200 * 11 + 200 * 6;
    } else {
      double c = k == 2 ? cos(0.5235987755982988) : 1, s = k == 2 ? sin(0.5235987755982988) : 0;
      for (int i = 0; i < 3; i++) {
        double p[8];
        for (int j = 0; j < 4; j++)
          p[2 * j] = c * abc[i][2 * j] - s * abc[i][2 * j + 1], p[2 * j + 1] = s * abc[i][2 * j] + c * abc[i][2 * j + 1];
        char id[2] = {(char)('a' + i), 0};
        assert_int_equal(tbld_footprints_add(ctx, fp, id, p, &s4, 1, hs[i], 0), TBLD_OK);
      }
      double ac = 8 * 12, bc = 37 * 38; /* a over c, b inside c */
      want = 64 * 76 * 38.73 + bc * 10 + (73 * 96 - bc - ac) * 6.63;
    }
    tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
    o.flat_ground = 50;
    tbld_mesh *m = NULL;
    int xrc = tbld_buildings_extrude(ctx, fp, NULL, NULL, &o, &m);
    if (getenv("TBLD_UNDER_VALGRIND")) { /* the exact cell points lean on the filters' rounding modes */
      tbld_mesh_free(m);
      tbld_footprints_free(fp);
      continue;
    }
    assert_int_equal(xrc, TBLD_OK);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_OK);
    assert_true(r.valid && r.closed);
    assert_int_equal(r.nonmanifold_edges, 0);
    assert_int_equal(r.components, 1);
    /* the cell (5 cm at most) adds less than a 10 cm square at the largest step */
    assert_true(r.signed_volume >= want - 1e-6 && r.signed_volume < want + 0.01 * 33);
    tbld_mesh_free(m);
    tbld_footprints_free(fp);
  }
}

/* Touching roofs 5 cm apart share the higher one (no centimetre wall between them), 20 cm apart they do not. */
static void roof_tolerance(void **state) {
  tbld_context *ctx = *state;
  const double a[] = {0, 0, 10, 0, 10, 10, 0, 10}, b[] = {10, 0, 20, 0, 20, 10, 10, 10};
  size_t s4 = 4;
  for (int k = 0; k < 3; k++) {
    tbld_footprints *fp = empty(ctx);
    double hb = k == 1 ? 9.8 : 9.95;
    assert_int_equal(tbld_footprints_add(ctx, fp, "a", a, &s4, 1, 10, 0), TBLD_OK);
    assert_int_equal(tbld_footprints_add(ctx, fp, "b", b, &s4, 1, hb, 0), TBLD_OK);
    tbld_mesh *m = NULL;
    tbld_check_report r = extrude_flat(ctx, fp, k == 2 ? 0 : 0.1, &m);
    size_t inner = 0; /* wall faces on x = 10 */
    const double *v = tbld_mesh_vertices(ctx, m);
    const uint32_t *t = tbld_mesh_triangles(ctx, m);
    const uint8_t *lab = tbld_mesh_labels(ctx, m);
    for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++)
      inner += lab[f] == TBLD_LABEL_WALL && v[3 * t[3 * f]] == 10 && v[3 * t[3 * f + 1]] == 10 && v[3 * t[3 * f + 2]] == 10;
    assert_int_equal(inner, k == 0 ? 0 : 2);
    double want = k == 0 ? 200 * 11.0 : 100 * 11.0 + 100 * (hb + 1);
    assert_true(fabs(r.signed_volume - want) < 1e-6);
    tbld_mesh_free(m);
    tbld_footprints_free(fp);
  }
}

/* A box open at the bottom, made of two parts (walls, roof) with duplicated vertices, upside-in. */
static void solid_from_parts(void **state) {
  tbld_context *ctx = *state;
  const double walls_xyz[] = {0, 0, 0, 4, 0, 0, 4, 3, 0, 0, 3, 0, 0, 0, 5, 4, 0, 5, 4, 3, 5, 0, 3, 5};
  const uint32_t walls_tri[] = {0, 5, 1, 0, 4, 5, 1, 6, 2, 1, 5, 6, 2, 7, 3, 2, 6, 7, 3, 4, 0, 3, 7, 4}; /* inward */
  const double roof_xyz[] = {0, 0, 5, 4, 0, 5, 4, 3, 5, 0, 3, 5};
  const uint32_t roof_tri[] = {0, 2, 1, 0, 3, 2}; /* inward too */
  tbld_mesh *a = NULL, *r = NULL, *parts = NULL, *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, walls_xyz, 8, walls_tri, 8, NULL, NULL, &a), TBLD_OK);
  assert_int_equal(tbld_mesh_new(ctx, roof_xyz, 4, roof_tri, 2, NULL, NULL, &r), TBLD_OK);
  assert_int_equal(tbld_mesh_append(ctx, a, r, 0, &parts), TBLD_OK);
  tbld_solid_report rep = TBLD_SOLID_REPORT_INIT;
  tbld_solid_options o = TBLD_SOLID_OPTIONS_INIT;
  o.extend_bottom = 1, o.bottom_z = -2;
  assert_int_equal(tbld_solid_from_mesh(ctx, parts, &o, &m, &rep), TBLD_OK);
  assert_int_equal(rep.holes, 1);
  assert_int_equal(rep.closed_holes, 1);
  assert_int_equal(rep.open_holes, 0);
  assert_int_equal(rep.flipped, 1);
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &c), TBLD_OK);
  assert_true(c.valid && c.closed);
  assert_true(fabs(c.signed_volume - 4 * 3 * 7) < 1e-9); /* extended from z = 0 down to -2 */
  assert_true(fabs(c.bbox[2] + 2) < 1e-12);
  size_t nroof = 0, nbase = 0;
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++)
    nroof += tbld_mesh_labels(ctx, m)[f] == TBLD_LABEL_ROOF, nbase += tbld_mesh_labels(ctx, m)[f] == TBLD_LABEL_BASE;
  assert_int_equal(nroof, 2);
  assert_int_equal(nbase, 2);
  tbld_mesh_free(m);
  /* walls only, one bottom corner lifted: the top is closed, the bent bottom stays open and is reported */
  double bent[24];
  memcpy(bent, walls_xyz, sizeof bent);
  bent[2 * 3 + 2] = 1.0; /* lift one bottom corner by 1 m */
  tbld_mesh *bw = NULL;
  assert_int_equal(tbld_mesh_new(ctx, bent, 8, walls_tri, 8, NULL, NULL, &bw), TBLD_OK);
  assert_int_equal(tbld_solid_from_mesh(ctx, bw, NULL, &m, &rep), TBLD_OK);
  assert_int_equal(rep.holes, 2);
  assert_int_equal(rep.open_holes, 1);
  assert_int_equal(rep.closed_holes, 1);
  tbld_mesh_free(m), tbld_mesh_free(bw), tbld_mesh_free(a), tbld_mesh_free(r), tbld_mesh_free(parts);
}

/* An open-bottom frustum (roof 0.5 m in from the walls' feet at height h) extended down to z = -2: with
 * steep walls the walls go on in their own planes (the feet move out, no vertex stays at z = 0); walls
 * flatter than 45 degrees get a vertical skirt instead. */
static void extend_along_walls(void **state) {
  tbld_context *ctx = *state;
  for (int steep = 1; steep >= 0; steep--) {
    double h = steep ? 5 : 0.4, xyz[] = {0, 0, 0, 4, 0, 0, 4, 3, 0, 0, 3, 0, 0.5, 0.5, h, 3.5, 0.5, h, 3.5, 2.5, h, 0.5, 2.5, h};
    const uint32_t tri[] = {0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7, 4, 5, 6, 4, 6, 7};
    tbld_mesh *in = NULL, *m = NULL;
    assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tri, 10, NULL, NULL, &in), TBLD_OK);
    tbld_solid_options o = TBLD_SOLID_OPTIONS_INIT;
    o.extend_bottom = 1, o.bottom_z = -2;
    tbld_solid_report rep = TBLD_SOLID_REPORT_INIT;
    assert_int_equal(tbld_solid_from_mesh(ctx, in, &o, &m, &rep), TBLD_OK);
    tbld_check_report c = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, m, NULL, &c), TBLD_OK);
    assert_true(c.valid && c.closed && rep.closed_holes == 1);
    double out = steep ? 2 * 0.5 / h : 0; /* how far the feet move out at z = -2 */
    assert_true(fabs(c.bbox[0] + out) < 1e-9 && fabs(c.bbox[3] - 4 - out) < 1e-9 && fabs(c.bbox[2] + 2) < 1e-12);
    size_t at0 = 0;
    for (size_t v = 0; v < tbld_mesh_num_vertices(ctx, m); v++) at0 += tbld_mesh_vertices(ctx, m)[3 * v + 2] == 0;
    assert_int_equal(at0, steep ? 0 : 4);
    tbld_mesh_free(m), tbld_mesh_free(in);
  }
}

static void munich_parts(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *a = NULL, *b = NULL, *parts = NULL, *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, TBLD_TEST_DATA "/../../examples/data/munich/Frauenkirche-itu_marble.ply", NULL, &a),
                   TBLD_OK);
  assert_int_equal(tbld_mesh_read(ctx, TBLD_TEST_DATA "/../../examples/data/munich/Frauenkirche-itu_metal.ply", NULL, &b),
                   TBLD_OK);
  assert_int_equal(tbld_mesh_append(ctx, a, b, TBLD_APPEND_WELD, &parts), TBLD_OK);
  tbld_solid_report rep = TBLD_SOLID_REPORT_INIT;
  assert_int_equal(tbld_solid_from_mesh(ctx, parts, NULL, &m, &rep), TBLD_OK);
  assert_true(rep.holes > 0 && rep.closed_holes + rep.open_holes == rep.holes);
  assert_true(rep.closed_holes > 0);
  tbld_mesh_free(m), tbld_mesh_free(a), tbld_mesh_free(b), tbld_mesh_free(parts);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(repairs), TT(random_keyholes), TT(refusals), TT(extrusion), TT(extrusion_refusals),
                                     TT(files_and_heights), TT(heights_from_surface),
                                     TT(blocks), TT(snapping), TT(snap_into_ring_before_hole), TT(pinch_cells), TT(roof_tolerance),
                                     TT(solid_from_parts), TT(extend_along_walls), TT(munich_parts), TT(osm_file)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
