/* Unit tests of the contour module: sets from arrays, the text and DXF readers, cleaning, the contour TIN
 * (heights, flat triangles, summits and pits, spot heights) and its bad input. */
#include <math.h>

#include "tbld_test.h"

/* A closed square ring of side 2h centred at (cx, cy), 4*k points. */
static size_t square(double *xy, double cx, double cy, double h, int k) {
  size_t n = 0;
  for (int s = 0; s < 4; s++)
    for (int i = 0; i < k; i++) {
      double t = -h + 2 * h * i / k, x, y;
      if (s == 0) x = t, y = -h;
      else if (s == 1) x = h, y = t;
      else if (s == 2) x = -t, y = h;
      else x = -h, y = -t;
      xy[2 * n] = cx + x, xy[2 * n + 1] = cy + y;
      n++;
    }
  return n;
}

/* Nested squares at levels base + k*dz (k = 0 outermost), nested inwards; a hill if dz > 0, a pit if < 0. */
static tbld_contours *rings(tbld_context *ctx, int nrings, double base, double dz, size_t nspots, const double *spots) {
  double xy[2 * 4 * 16 * 8];
  size_t np[8], off = 0;
  double elev[8];
  uint8_t closed[8];
  for (int r = 0; r < nrings; r++) {
    np[r] = square(xy + 2 * off, 0, 0, 100.0 - 20.0 * r, 16);
    off += np[r];
    elev[r] = base + dz * r, closed[r] = 1;
  }
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_new(ctx, (size_t)nrings, np, xy, elev, closed, nspots, spots, &c), TBLD_OK);
  return c;
}

static void mesh_valid_one_border(tbld_context *ctx, const tbld_mesh *m) {
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, &co, &r), TBLD_OK);
  assert_true(r.valid);
  assert_int_equal(r.boundary_loops, 1);
  assert_int_equal(r.self_intersections, 0);
}

static size_t count_flat(tbld_context *ctx, const tbld_mesh *m) {
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  size_t n = 0;
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++) {
    double a = v[3 * t[3 * f] + 2], b = v[3 * t[3 * f + 1] + 2], c = v[3 * t[3 * f + 2] + 2];
    n += a == b && b == c;
  }
  return n;
}

/* Edge of a face: its ends (smaller first), the face and the corner opposite the edge. */
typedef struct {
  uint32_t a, b, f, opp;
} fedge;

static int fedge_cmp(const void *p, const void *q) {
  const fedge *x = p, *y = q;
  return x->a != y->a ? (x->a < y->a ? -1 : 1) : x->b != y->b ? (x->b < y->b ? -1 : 1) : 0;
}

/* The plan triangulation is Delaunay across every inner edge that cannot be a contour (its ends at different
 * heights): the corner across it is not inside the face's circumcircle. Returns how many edges were tested. */
static size_t expect_delaunay(tbld_context *ctx, const tbld_mesh *m) {
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  size_t nt = tbld_mesh_num_triangles(ctx, m), ne = 0, tested = 0;
  fedge *E = malloc(3 * nt * sizeof *E);
  assert_non_null(E);
  for (size_t f = 0; f < nt; f++)
    for (int k = 0; k < 3; k++) {
      uint32_t a = t[3 * f + (k + 1) % 3], b = t[3 * f + (k + 2) % 3];
      E[ne++] = (fedge){a < b ? a : b, a < b ? b : a, (uint32_t)f, t[3 * f + k]};
    }
  qsort(E, ne, sizeof *E, fedge_cmp);
  for (size_t i = 0; i + 1 < ne; i++) {
    if (E[i].a != E[i + 1].a || E[i].b != E[i + 1].b || v[3 * E[i].a + 2] == v[3 * E[i].b + 2]) continue;
    const uint32_t *w = t + 3 * (size_t)E[i].f;
    const double *d = v + 3 * (size_t)E[i + 1].opp;
    double M[3][3], scale = 0;
    for (int r = 0; r < 3; r++) {
      double x = v[3 * w[r]] - d[0], y = v[3 * w[r] + 1] - d[1];
      M[r][0] = x, M[r][1] = y, M[r][2] = x * x + y * y;
      scale = fmax(scale, fabs(x) + fabs(y));
    }
    double det = M[0][0] * (M[1][1] * M[2][2] - M[2][1] * M[1][2]) - M[1][0] * (M[0][1] * M[2][2] - M[2][1] * M[0][2]) +
                 M[2][0] * (M[0][1] * M[1][2] - M[1][1] * M[0][2]);
    assert_true(det <= 1e-9 * scale * scale * scale * scale); /* faces are counter-clockwise */
    tested++;
  }
  free(E);
  return tested;
}

static void from_arrays(void **state) {
  tbld_context *ctx = *state;
  double xy[] = {0, 0, 1, 0, 1, 1, 5, 5, 6, 6};
  size_t np[] = {3, 2};
  double elev[] = {10, 20}, spot[] = {3, 3, 15};
  uint8_t closed[] = {1, 0};
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_new(ctx, 2, np, xy, elev, closed, 1, spot, &c), TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c), 2);
  size_t n;
  const double *p = tbld_contours_points(ctx, c, 1, &n);
  assert_int_equal(n, 2);
  assert_true(p[0] == 5 && p[1] == 5 && p[2] == 20);
  assert_true(tbld_contours_is_closed(ctx, c, 0) && !tbld_contours_is_closed(ctx, c, 1));
  assert_true(tbld_contours_elevation(ctx, c, 1) == 20);
  const double *s = tbld_contours_spots(ctx, c, &n);
  assert_int_equal(n, 1);
  assert_true(s[2] == 15);
  assert_null(tbld_contours_points(ctx, c, 2, &n));
  tbld_contours_free(c);
  xy[3] = NAN;
  assert_int_equal(tbld_contours_new(ctx, 2, np, xy, elev, closed, 0, NULL, &c), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "contour 0, point 1"));
  assert_null(c);
  xy[3] = 0;
  size_t one[] = {1};
  assert_int_equal(tbld_contours_new(ctx, 1, one, xy, elev, NULL, 0, NULL, &c), TBLD_EINVAL);
}

static tbld_contours *read_text(tbld_context *ctx, const char *text, const char *suffix, int expect) {
  char *p = tt_write(suffix, text, strlen(text));
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_read(ctx, p, NULL, &c), expect);
  if (expect != TBLD_OK) {
    assert_null(c);
    assert_non_null(strstr(tbld_context_errmsg(ctx), p));
  }
  unlink(p);
  free(p);
  return c;
}

static void text_reader(void **state) {
  tbld_context *ctx = *state;
  /* bare blocks: blank line or END between them; a one-point block is a spot height; CRLF */
  tbld_contours *c = read_text(ctx, "0 0 10\r\n1 0 10\r\n1 1 10\r\n0 0 10\r\n\r\n5,5,20\n6 6 20\nEND\n7 7 33\n", ".txt", TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c), 2);
  size_t n;
  assert_non_null(tbld_contours_points(ctx, c, 0, &n));
  assert_int_equal(n, 4); /* the repeated first point is cleaning's business */
  assert_non_null(tbld_contours_spots(ctx, c, &n));
  assert_int_equal(n, 1);
  /* our own format round trip, with the writer */
  char *p = tt_tmp(".txt");
  assert_int_equal(tbld_contours_write(ctx, c, p, TBLD_CONTOURS_AUTO, NULL), TBLD_OK);
  tbld_contours *d = NULL;
  assert_int_equal(tbld_contours_read(ctx, p, NULL, &d), TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, d), 2);
  assert_true(tbld_contours_elevation(ctx, d, 1) == 20);
  assert_non_null(tbld_contours_spots(ctx, d, &n));
  assert_int_equal(n, 1);
  tbld_contours_free(d);
  unlink(p);
  free(p);
  tbld_contours_free(c);
  read_text(ctx, "0 0 10\n1 0 11\n", ".txt", TBLD_EFORMAT);            /* z varies */
  read_text(ctx, "polyline 3 10 open\n0 0 10\n1 0 10\n", ".txt", TBLD_EFORMAT); /* announces 3, has 2 */
  read_text(ctx, "0 0 nan\n1 0 nan\n", ".txt", TBLD_EFORMAT);
  read_text(ctx, "0 0\n1 0\n", ".txt", TBLD_EFORMAT);
  read_text(ctx, "", ".txt", TBLD_EFORMAT);
  read_text(ctx, "7 7 33\n", ".txt", TBLD_EFORMAT); /* only a spot height */
}

/* GeoJSON through OGR: our writer's file reads back to the same contours (elevation from the "elev" field,
 * which the reader finds by name), and as the same terrain. */
static void geojson_round_trip(void **state) {
  tbld_context *ctx = *state;
  tbld_contours *c = rings(ctx, 3, 100, 10, 0, NULL), *d = NULL;
  char *p = tt_tmp(".geojson");
  assert_int_equal(tbld_contours_write(ctx, c, p, TBLD_CONTOURS_AUTO, "EPSG:32633"), TBLD_OK);
  assert_int_equal(tbld_contours_read(ctx, p, NULL, &d), TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, d), 3);
  assert_non_null(strstr(tbld_contours_crs(ctx, d), "UTM zone 33N"));
  for (size_t i = 0; i < 3; i++) {
    size_t n, m;
    const double *a = tbld_contours_points(ctx, c, i, &n), *b = tbld_contours_points(ctx, d, i, &m);
    assert_true(tbld_contours_elevation(ctx, d, i) == tbld_contours_elevation(ctx, c, i));
    assert_int_equal(m, n + 1); /* GeoJSON repeats the first point; cleaning drops it */
    for (size_t k = 0; k < 3 * n; k++) assert_true(fabs(a[k] - b[k]) < 1e-9);
  }
  tbld_mesh *ma = NULL, *mb = NULL;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &ma, NULL), TBLD_OK);
  assert_int_equal(tbld_terrain_from_contours(ctx, d, NULL, &mb, NULL), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, ma), tbld_mesh_num_triangles(ctx, mb));
  tbld_contours_read_options o = TBLD_CONTOURS_READ_OPTIONS_INIT;
  o.elev_attr = "nothing";
  tbld_contours *e = NULL;
  assert_int_equal(tbld_contours_read(ctx, p, &o, &e), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "has no attribute 'nothing' (it has: elev, closed)"));
  tbld_mesh_free(ma), tbld_mesh_free(mb);
  tbld_contours_free(c), tbld_contours_free(d);
  unlink(p);
  free(p);
}

static void dxf_reader(void **state) {
  tbld_context *ctx = *state;
  const char *dxf =
      "  0\nSECTION\n  2\nHEADER\n  9\n$ACADVER\n  1\nAC1018\n  0\nENDSEC\n"
      "  0\nSECTION\n  2\nENTITIES\n"
      "  0\nLWPOLYLINE\n  5\n1A\n  8\nCONT\n 90\n3\n 70\n1\n 38\n100.0\n 10\n0\n 20\n0\n 10\n10\n 20\n0\n 10\n10\n 20\n10\n"
      "  0\nPOLYLINE\n  8\nCONT\n 66\n1\n 10\n0\n 20\n0\n 30\n110\n 70\n0\n"
      "  0\nVERTEX\n  8\nCONT\n 10\n1\n 20\n1\n 30\n0\n  0\nVERTEX\n  8\nCONT\n 10\n2\n 20\n1\n 30\n0\n  0\nSEQEND\n"
      "  0\nPOLYLINE\n  8\nCONT\n 66\n1\n 70\n8\n"
      "  0\nVERTEX\n 10\n1\n 20\n3\n 30\n120\n  0\nVERTEX\n 10\n2\n 20\n3\n 30\n120\n  0\nSEQEND\n"
      "  0\nLINE\n  8\nCONT\n 10\n5\n 20\n5\n 30\n130\n 11\n6\n 21\n5\n 31\n130\n"
      "  0\nPOINT\n  8\nCONT\n 10\n4\n 20\n4\n 30\n140.5\n"
      "  0\nTEXT\n  8\nCONT\n 10\n4\n 20\n4\n  1\nlabel\n"
      "  0\nLWPOLYLINE\n  8\nOTHER\n 90\n2\n 38\n5\n 10\n0\n 20\n0\n 10\n1\n 20\n1\n"
      "  0\nENDSEC\n  0\nEOF\n";
  tbld_contours *c = read_text(ctx, dxf, ".dxf", TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c), 5);
  double want[] = {100, 110, 120, 130, 5};
  for (size_t i = 0; i < 5; i++) assert_true(tbld_contours_elevation(ctx, c, i) == want[i]);
  assert_true(tbld_contours_is_closed(ctx, c, 0));
  size_t n;
  const double *s = tbld_contours_spots(ctx, c, &n);
  assert_int_equal(n, 1);
  assert_true(s[2] == 140.5);
  tbld_contours_free(c);
  /* layer filter */
  char *p = tt_write(".dxf", dxf, strlen(dxf));
  tbld_contours_read_options o = TBLD_CONTOURS_READ_OPTIONS_INIT;
  o.layer = "other";
  assert_int_equal(tbld_contours_read(ctx, p, &o, &c), TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c), 1);
  tbld_contours_free(c);
  o.layer = "nothing";
  assert_int_equal(tbld_contours_read(ctx, p, &o, &c), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "no contour on layer 'nothing'"));
  /* every truncation is an error, never a crash */
  size_t len = strlen(dxf);
  for (size_t cut = 0; cut + 1 < len; cut += 7) {
    char *q = tt_write(".dxf", dxf, cut);
    assert_int_not_equal(tbld_contours_read(ctx, q, NULL, &c), TBLD_OK);
    assert_null(c);
    unlink(q);
    free(q);
  }
  unlink(p);
  free(p);
  /* R12 style: no HEADER, POLYLINE/VERTEX/SEQEND only, CRLF line ends */
  c = read_text(ctx, "0\r\nSECTION\r\n2\r\nENTITIES\r\n0\r\nPOLYLINE\r\n8\r\nC\r\n66\r\n1\r\n70\r\n1\r\n"
                     "10\r\n0\r\n20\r\n0\r\n30\r\n55\r\n0\r\nVERTEX\r\n10\r\n0\r\n20\r\n0\r\n0\r\nVERTEX\r\n10\r\n5\r\n"
                     "20\r\n0\r\n0\r\nVERTEX\r\n10\r\n5\r\n20\r\n5\r\n0\r\nSEQEND\r\n0\r\nENDSEC\r\n0\r\nEOF\r\n", ".dxf",
                TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c), 1);
  assert_true(tbld_contours_elevation(ctx, c, 0) == 55 && tbld_contours_is_closed(ctx, c, 0));
  tbld_contours_free(c);
  read_text(ctx, "AutoCAD Binary DXF\r\n\x1a", ".dxf", TBLD_EUNSUPPORTED);
  read_text(ctx, "  0\nSECTION\n  2\nENTITIES\n  0\nTEXT\n  1\nx\n  0\nCIRCLE\n 40\n1\n  0\nENDSEC\n  0\nEOF\n", ".dxf", TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "TEXT CIRCLE"));
  read_text(ctx, "  0\nSECTION\n  2\nENTITIES\n  0\nPOLYLINE\n 70\n8\n  0\nVERTEX\n 10\n0\n 20\n0\n 30\n1\n  0\nVERTEX\n 10\n1\n"
                 " 20\n0\n 30\n2\n  0\nSEQEND\n  0\nENDSEC\n  0\nEOF\n", ".dxf", TBLD_EFORMAT); /* z varies */
  assert_non_null(strstr(tbld_context_errmsg(ctx), "not a contour"));
  read_text(ctx, "  0\nSECTION\n  2\nENTITIES\n  0\nLWPOLYLINE\n 10\nnan\n 20\n0\n  0\nENDSEC\n  0\nEOF\n", ".dxf", TBLD_EFORMAT);
  read_text(ctx, "hello\nworld\n", ".dxf", TBLD_EFORMAT);
}

/* A hill of nested squares: valid, one border, no flat face, contour points keep their level, other
 * points between the levels of their region, the summit within half an interval above the top. */
static void hill_and_pit(void **state) {
  tbld_context *ctx = *state;
  for (int sign = -1; sign <= 1; sign += 2) {
    tbld_contours *c = rings(ctx, 4, 100, 10 * sign, 0, NULL);
    tbld_mesh *m = NULL;
    tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
    tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
    o.use_bounds = 1;
    o.bounds[0] = -150, o.bounds[1] = -150, o.bounds[2] = 150, o.bounds[3] = 150;
    assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_OK);
    mesh_valid_one_border(ctx, m);
    assert_int_equal(count_flat(ctx, m), 0);
    assert_int_equal(r.flat_left, 0);
    assert_true(r.flat_found > 0 && r.inserted > 0);
    assert_true(expect_delaunay(ctx, m) > tbld_mesh_num_triangles(ctx, m) / 2); /* the points went in as Delaunay */
    assert_true(r.interval == 10);
    assert_int_equal(r.closed, 4);
    const double *v = tbld_mesh_vertices(ctx, m);
    double top = 100 + 30 * sign, zmin = INFINITY, zmax = -INFINITY;
    for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) {
      double x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2], d = fmax(fabs(x), fabs(y));
      zmin = fmin(zmin, z), zmax = fmax(zmax, z);
      int ring = (int)round((100 - d) / 20);
      if (fabs(d - (100 - 20 * ring)) < 1e-9 && ring >= 0 && ring < 4) assert_true(z == 100 + 10 * sign * ring);
      else if (d < 40) assert_true(sign > 0 ? (z > top && z <= top + 5) : (z < top && z >= top - 5));
      else if (d > 100) assert_true(sign > 0 ? (z < 100 && z >= 95) : (z > 100 && z <= 105));
      else { /* between two rings */
        double lo = 100 + 10 * sign * floor((100 - d) / 20), hi = lo + 10 * sign;
        assert_true(z > fmin(lo, hi) && z < fmax(lo, hi));
      }
    }
    assert_true(sign > 0 ? zmax > top : zmin < top);
    tbld_mesh_free(m);
    tbld_contours_free(c);
  }
}

/* A spot height on the summit gives the top; open contours across the rectangle close against it. */
static void spots_and_open_contours(void **state) {
  tbld_context *ctx = *state;
  double spot[] = {1, 2, 137};
  tbld_contours *c = rings(ctx, 3, 100, 10, 1, spot);
  tbld_mesh *m = NULL;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, &r), TBLD_OK);
  mesh_valid_one_border(ctx, m);
  assert_int_equal(r.spots, 1);
  const double *v = tbld_mesh_vertices(ctx, m);
  double zmax = -INFINITY;
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) zmax = fmax(zmax, v[3 * i + 2]);
  assert_true(zmax == 137);
  tbld_mesh_free(m);
  /* densification: segments longer than 2 m split, points at the contour's level, still valid */
  tbld_contour_terrain_options dens = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  dens.densify = 2;
  size_t before = r.contours;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &dens, &m, &r), TBLD_OK);
  mesh_valid_one_border(ctx, m);
  assert_int_equal(r.contours, before);
  size_t on_levels = 0;
  const double *dv = tbld_mesh_vertices(ctx, m);
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) on_levels += fmod(dv[3 * i + 2], 10.0) == 0;
  assert_true(on_levels >= (800 + 640 + 480) / 2); /* rings of 800, 640, 480 m: a point every 2 m at least */
  tbld_mesh_free(m);
  tbld_contours_free(c);
  /* a slope: open lines x = 10 k at 10 k metres, split in fragments that meet end to end */
  double xy[2 * 48];
  size_t np[8], n = 0, k = 0;
  double elev[8];
  for (int i = 1; i <= 4; i++) {
    for (int h = 0; h < 2; h++) { /* two fragments per line: y 0..50 and 50..100, the second reversed */
      for (int j = 0; j <= 5; j++) {
        double y = h == 0 ? 10.0 * j : 100 - 10.0 * j;
        xy[2 * n] = 10.0 * i + (i == 2 ? 0.3 * sin(y) : 0), xy[2 * n + 1] = y;
        n++;
      }
      np[k] = 6, elev[k] = 10.0 * i, k++;
    }
  }
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.use_bounds = 1;
  o.bounds[0] = 0, o.bounds[1] = 0, o.bounds[2] = 50, o.bounds[3] = 100;
  assert_int_equal(tbld_contours_new(ctx, k, np, xy, elev, NULL, 0, NULL, &c), TBLD_OK);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_OK);
  mesh_valid_one_border(ctx, m);
  assert_int_equal(r.joined, 4);
  assert_int_equal(r.contours, 4);
  assert_int_equal(r.dangling, 0);
  v = tbld_mesh_vertices(ctx, m);
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) /* the corners: below 10 at x 0, above 40 at x 50 */
    if ((v[3 * i] == 0 || v[3 * i] == 50) && (v[3 * i + 1] == 0 || v[3 * i + 1] == 100))
      assert_true(v[3 * i] == 0 ? (v[3 * i + 2] < 10 && v[3 * i + 2] >= 5) : (v[3 * i + 2] > 40 && v[3 * i + 2] <= 45));
  assert_int_equal(count_flat(ctx, m), 0);
  tbld_mesh_free(m);
  tbld_contours_free(c);
}

/* A boundary polygon, not convex (an L): the open lines end on it, nothing is kept outside it, and its
 * area is the mesh's plan area; a self-crossing polygon is refused. */
static void polygon_boundary(void **state) {
  tbld_context *ctx = *state;
  const double L[] = {0, 0, 100, 0, 100, 50, 50, 50, 50, 100, 0, 100};
  double xy[2 * 64];
  size_t np[8], n = 0, k = 0;
  double elev[8];
  for (int i = 1; i <= 7; i++) { /* x = 10 i, up to the top of the L (y 100 left of x 50, else 50) */
    double x = 10.0 * i, top = x < 50 ? 100 : 50;
    for (int j = 0; j <= 4; j++) xy[2 * n] = x + (j % 2) * 0.5 * (j > 0 && j < 4), xy[2 * n + 1] = top * j / 4.0, n++;
    if (i == 5) { /* x = 50 runs along the inner corner's edge: use 55 instead */
      for (size_t q = n - 5; q < n; q++) xy[2 * q] += 5;
    }
    np[k] = 5, elev[k] = 10.0 * i, k++;
  }
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_new(ctx, k, np, xy, elev, NULL, 0, NULL, &c), TBLD_OK);
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.boundary = L, o.boundary_points = 6;
  tbld_mesh *m = NULL;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_OK);
  mesh_valid_one_border(ctx, m);
  assert_int_equal(r.dangling, 0);
  assert_int_equal(count_flat(ctx, m), 0);
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  double area = 0;
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++) {
    const double *a = v + 3 * t[3 * f], *b = v + 3 * t[3 * f + 1], *d = v + 3 * t[3 * f + 2];
    double cx = (a[0] + b[0] + d[0]) / 3, cy = (a[1] + b[1] + d[1]) / 3;
    assert_false(cx > 50 && cy > 50); /* nothing in the L's missing corner */
    area += 0.5 * ((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0]));
  }
  assert_true(fabs(area - 7500) < 1e-6);
  tbld_mesh_free(m);
  const double bow[] = {0, 0, 100, 100, 100, 0, 0, 50};
  o.boundary = bow, o.boundary_points = 4;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "boundary polygon: edges"));
  o.boundary_points = 2;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_EINVAL);
  tbld_contours_free(c);
}

static void bad_contours(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = NULL;
  tbld_contours *c = NULL;
  /* crossing: two lines across each other, at different levels */
  double xy[] = {0, 0, 10, 10, 0, 10, 10, 0};
  size_t np[] = {2, 2};
  double elev[] = {10, 20};
  assert_int_equal(tbld_contours_new(ctx, 2, np, xy, elev, NULL, 0, NULL, &c), TBLD_OK);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, NULL), TBLD_ESELFINTERSECT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "contours 0 (elevation 10) and 1 (elevation 20) cross at (5, 5)"));
  assert_null(m);
  tbld_contours_free(c);
  /* a contour crossing itself (a bow tie) inside a larger one */
  double bow[] = {-50, -50, 50, -50, 50, 50, -50, 50, 0, 0, 10, 10, 10, 0, 0, 10};
  size_t np2[] = {4, 4};
  uint8_t closed[] = {1, 1};
  assert_int_equal(tbld_contours_new(ctx, 2, np2, bow, elev, closed, 0, NULL, &c), TBLD_OK);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, NULL), TBLD_ESELFINTERSECT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "contour 1 (elevation 20) crosses itself"));
  tbld_contours_free(c);
  /* touching at a vertex */
  double touch[] = {-50, -50, 50, -50, 50, 50, -50, 50, 0, 0, 50, 0, 10, 10};
  size_t np3[] = {4, 3};
  assert_int_equal(tbld_contours_new(ctx, 2, np3, touch, elev, closed, 0, NULL, &c), TBLD_OK);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, NULL), TBLD_ESELFINTERSECT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "touch"));
  tbld_contours_free(c);
  /* one level only: a single contour, then two at one level */
  c = rings(ctx, 1, 100, 10, 0, NULL);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, NULL), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "two levels"));
  tbld_contours_free(c);
  c = rings(ctx, 2, 100, 0, 0, NULL);
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, NULL), TBLD_EINVAL);
  tbld_contours_free(c);
  /* outside the given bounds; bad options */
  c = rings(ctx, 2, 100, 10, 0, NULL);
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.use_bounds = 1;
  o.bounds[0] = -50, o.bounds[1] = -50, o.bounds[2] = 150, o.bounds[3] = 150;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, NULL), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "outside the boundary"));
  o.use_bounds = 0, o.snap = NAN;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, NULL), TBLD_EINVAL);
  o.snap = 0, o.version = 99;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, NULL), TBLD_EINVAL);
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  r.version = 99;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, NULL, &m, &r), TBLD_EINVAL);
  assert_null(m);
  tbld_contours_free(c);
}

/* Round trip: a smooth hill grid -> mesh -> contours every 5 m -> TIN; every sample within the interval,
 * RMSE under a quarter of it. */
static double hill(double x, double y) { return 80 * exp(-((x - 20) * (x - 20) + (y - 25) * (y - 25)) / 300.0) + 0.3 * x; }

/* The hill sampled on a 50 x 60 grid (*z, *g), and its contours every 5 m sliced from the full TIN (*full). */
enum { HILL_NX = 50, HILL_NY = 60 };
static tbld_contours *hill_contours(tbld_context *ctx, double **z, tbld_grid **g, tbld_mesh **full) {
  *z = malloc(HILL_NX * HILL_NY * sizeof(double));
  for (size_t j = 0; j < HILL_NY; j++)
    for (size_t i = 0; i < HILL_NX; i++) (*z)[j * HILL_NX + i] = hill((double)i, (double)j);
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = HILL_NX, G.ny = HILL_NY;
  assert_int_equal(tbld_grid_new(ctx, &G, *z, HILL_NX, TBLD_ROWS_SOUTH_FIRST, NULL, g), TBLD_OK);
  assert_int_equal(tbld_terrain_from_grid(ctx, *g, NULL, full), TBLD_OK);
  tbld_contours *c = NULL;
  assert_int_equal(tbld_mesh_slice(ctx, *full, 0.0, 5.0, &c), TBLD_OK);
  return c;
}

static void round_trip(void **state) {
  tbld_context *ctx = *state;
  size_t nx = HILL_NX, ny = HILL_NY;
  double *z;
  tbld_grid *g;
  tbld_mesh *full, *tin = NULL;
  tbld_contours *c = hill_contours(ctx, &z, &g, &full);
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.use_bounds = 1;
  o.bounds[0] = 0, o.bounds[1] = 0, o.bounds[2] = (double)nx - 1, o.bounds[3] = (double)ny - 1;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &tin, &r), TBLD_OK);
  mesh_valid_one_border(ctx, tin);
  assert_int_equal(r.flat_left, 0);
  assert_true(r.inserted > 0 && count_flat(ctx, tin) == 0);
  assert_true(expect_delaunay(ctx, tin) > tbld_mesh_num_triangles(ctx, tin) / 2);
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  assert_int_equal(tbld_grid_deviation_measure(ctx, g, tin, &d), TBLD_OK);
  assert_int_equal(d.uncovered, 0);
  assert_true(d.rms_error <= 0.25 * 5.0);
  assert_true(d.max_error <= 5.0);
  tbld_mesh_free(full), tbld_mesh_free(tin);
  tbld_contours_free(c);
  tbld_grid_free(g);
  free(z);
}

/* Contours that end inside (a ridge of wavy lines x = 30 .. 240 at 10 20 30 40 50 40 30 20, each cut by a gap at
 * y 40..60): they do not split the region, whose points take the nearest contour and the nearer level next to
 * it: away from the gap, the heights of the points between two lines are within a quarter interval (RMS) of the
 * ramp between them. */
static void dangling_contours(void **state) {
  tbld_context *ctx = *state;
  static const double level[8] = {10, 20, 30, 40, 50, 40, 30, 20};
  double xy[2 * 16 * 41];
  size_t np[16], n = 0;
  double elev[16];
  for (int i = 0; i < 8; i++)
    for (int h = 0; h < 2; h++) {
      for (int j = 0; j <= 40; j++) { /* wavy, so that faces with three corners on one line appear */
        double y = h ? 60.0 + j : (double)j;
        xy[2 * n] = 30.0 * (i + 1) + 10 * sin(y / 8), xy[2 * n + 1] = y, n++;
      }
      np[2 * i + h] = 41, elev[2 * i + h] = level[i];
    }
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_new(ctx, 16, np, xy, elev, NULL, 0, NULL, &c), TBLD_OK);
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.use_bounds = 1;
  o.bounds[0] = 0, o.bounds[1] = 0, o.bounds[2] = 270, o.bounds[3] = 100;
  tbld_mesh *m = NULL;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_OK);
  mesh_valid_one_border(ctx, m);
  assert_int_equal(r.dangling, 16);
  assert_int_equal(r.flat_left, 0);
  const double *v = tbld_mesh_vertices(ctx, m);
  size_t checked = 0;
  double se = 0;
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) {
    double x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2];
    double u = x - 10 * sin(y / 8); /* 30 (k + 1) on line k */
    int k = (int)floor(u / 30.0) - 1; /* between line k and line k + 1 */
    if (k < 0 || k > 6 || fabs(u - 30.0 * (k + 1)) < 1e-6 || fabs(u - 30.0 * (k + 2)) < 1e-6 || (y > 35 && y < 65))
      continue; /* on a line, outside them, or by the gap */
    double t = (u - 30.0 * (k + 1)) / 30.0, zt = level[k] + t * (level[k + 1] - level[k]); /* the ramp's own height */
    se += (z - zt) * (z - zt);
    checked++;
  }
  assert_true(checked > 20);
  assert_true(sqrt(se / (double)checked) <= 0.25 * 10);
  tbld_mesh_free(m);
  tbld_contours_free(c);
}

/* Grids from contours: TIN and kriging on the same hill within a quarter interval (RMSE); written as .asc
 * and .tif and read back the same; bad options refused. */
static void contours_to_grid(void **state) {
  tbld_context *ctx = *state;
  size_t nx = HILL_NX, ny = HILL_NY;
  double *z;
  tbld_grid *g;
  tbld_mesh *full;
  tbld_contours *c = hill_contours(ctx, &z, &g, &full);
  for (int method = 0; method < 2; method++) {
    tbld_contours_grid_options o = TBLD_CONTOURS_GRID_OPTIONS_INIT;
    o.method = method, o.cell = 1, o.use_bounds = 1;
    o.bounds[0] = 0, o.bounds[1] = 0, o.bounds[2] = (double)nx - 1, o.bounds[3] = (double)ny - 1;
    tbld_contours_grid_report r = TBLD_CONTOURS_GRID_REPORT_INIT;
    tbld_grid *out = NULL;
    assert_int_equal(tbld_contours_to_grid(ctx, c, &o, &out, &r), TBLD_OK);
    assert_int_equal(r.nx, nx);
    assert_int_equal(r.ny, ny);
    assert_int_equal(tbld_grid_num_voids(ctx, out), 0);
    const double *v = tbld_grid_values(ctx, out);
    double se = 0, mx = 0;
    for (size_t i = 0; i < nx * ny; i++) se += (v[i] - z[i]) * (v[i] - z[i]), mx = fmax(mx, fabs(v[i] - z[i]));
    assert_true(sqrt(se / (double)(nx * ny)) <= 0.25 * 5.0);
    assert_true(mx <= 2 * 5.0);
    if (method == TBLD_GRID_BY_KRIGING) assert_true(r.sill > 0 && r.range > 0 && r.model <= TBLD_VARIOGRAM_POWER);
    const char *ext[2] = {".asc", ".tif"};
    for (int e = 0; e < 2; e++) {
      char *p = tt_tmp(ext[e]);
      assert_int_equal(tbld_grid_write(ctx, out, p), TBLD_OK);
      tbld_grid *back = NULL;
      assert_int_equal(tbld_grid_read(ctx, p, NULL, &back), TBLD_OK);
      tbld_grid_geometry B = TBLD_GRID_GEOMETRY_INIT;
      tbld_grid_get_geometry(ctx, back, &B);
      assert_int_equal(B.nx, nx);
      assert_true(B.x0 == 0 && B.y0 == 0 && B.dx == 1);
      const double *w = tbld_grid_values(ctx, back);
      for (size_t i = 0; i < nx * ny; i++) assert_true(w[i] == v[i]);
      tbld_grid_free(back);
      unlink(p);
      free(p);
    }
    tbld_grid_free(out);
  }
  tbld_contours_grid_options o = TBLD_CONTOURS_GRID_OPTIONS_INIT;
  tbld_grid *out = NULL;
  assert_int_equal(tbld_contours_to_grid(ctx, c, &o, &out, NULL), TBLD_EINVAL); /* no cell size */
  o.cell = 1, o.method = 7;
  assert_int_equal(tbld_contours_to_grid(ctx, c, &o, &out, NULL), TBLD_EINVAL);
  o.method = TBLD_GRID_BY_KRIGING, o.neighbours = 0;
  assert_int_equal(tbld_contours_to_grid(ctx, c, &o, &out, NULL), TBLD_EINVAL);
  assert_null(out);
  assert_int_equal(tbld_grid_write(ctx, g, "/tmp/x.unknown"), TBLD_EUNSUPPORTED);
  tbld_mesh_free(full);
  tbld_contours_free(c);
  tbld_grid_free(g);
  free(z);
}

/* A closed wiggly ring r(t) = r0 + a sin(f t) of n points. */
static void wiggle(double *xy, size_t n, double r0, double a, double f) {
  for (size_t i = 0; i < n; i++) {
    double t = 6.283185307179586 * (double)i / (double)n, r = r0 + a * sin(f * t);
    xy[2 * i] = r * cos(t), xy[2 * i + 1] = r * sin(t);
  }
}

static double ring_dist(const double *xy, size_t n, double x, double y) { /* brute force over its segments */
  double best = INFINITY;
  for (size_t i = 0; i < n; i++) {
    const double *a = xy + 2 * i, *b = xy + 2 * ((i + 1) % n);
    double ux = b[0] - a[0], uy = b[1] - a[1], l2 = ux * ux + uy * uy;
    double t = l2 > 0 ? ((x - a[0]) * ux + (y - a[1]) * uy) / l2 : 0;
    t = t < 0 ? 0 : t > 1 ? 1 : t;
    best = fmin(best, hypot(a[0] + t * ux - x, a[1] + t * uy - y));
  }
  return best;
}

static int ring_inside(const double *xy, size_t n, double x, double y) {
  int in = 0;
  for (size_t i = 0, j = n - 1; i < n; j = i++)
    if ((xy[2 * i + 1] > y) != (xy[2 * j + 1] > y) &&
        x < xy[2 * j] + (xy[2 * i] - xy[2 * j]) * (y - xy[2 * j + 1]) / (xy[2 * i + 1] - xy[2 * j + 1]))
      in = !in;
  return in;
}

/* Two closed wiggly contours, at 20 inside and 10 outside, of n1 and n2 points (into xy, room for both). */
static tbld_contours *two_wiggles(tbld_context *ctx, size_t n1, size_t n2, double *xy) {
  wiggle(xy, n1, 30, 10, 13);
  wiggle(xy + 2 * n1, n2, 75, 16, 19);
  size_t np[2] = {n1, n2};
  double elev[2] = {20, 10};
  uint8_t closed[2] = {1, 1};
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_new(ctx, 2, np, xy, elev, closed, 0, NULL, &c), TBLD_OK);
  return c;
}

/* Their boundary: the square [-100, 100]^2, clear of the outer one. */
static tbld_contour_terrain_options wiggle_options(void) {
  tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  o.use_bounds = 1, o.bounds[0] = o.bounds[1] = -100, o.bounds[2] = o.bounds[3] = 100;
  return o;
}

/* Points that remove flat faces between two wiggly levels get the height interpolated by their distances to
 * the nearest segment of each level (the search for it is cut short by bounds: the result must not change). */
static void flat_point_heights(void **state) {
  tbld_context *ctx = *state;
  enum { N1 = 600, N2 = 1000 };
  double xy[2 * (N1 + N2)];
  tbld_contours *c = two_wiggles(ctx, N1, N2, xy);
  tbld_mesh *m = NULL;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  tbld_contour_terrain_options o = wiggle_options();
  assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m, &r), TBLD_OK);
  assert_int_equal(r.flat_left, 0);
  const double *v = tbld_mesh_vertices(ctx, m);
  size_t checked = 0;
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++) {
    double x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2];
    if (z == 10 || z == 20 || ring_inside(xy, N1, x, y) || !ring_inside(xy + 2 * N1, N2, x, y)) continue;
    double d20 = ring_dist(xy, N1, x, y), d10 = ring_dist(xy + 2 * N1, N2, x, y);
    assert_true(fabs(z - (10 + 10 * d10 / (d10 + d20))) <= 1e-9);
    checked++;
  }
  assert_true(checked > 100); /* points between the levels were inserted and checked */
  tbld_mesh_free(m);
  tbld_contours_free(c);
}

/* One thread or two give the same mesh (the sort of the CDT's later points and the first flat points run beside
 * other work with two: enough points here for both). */
static void threads_same_mesh(void **state) {
  tbld_context *ctx = *state;
  enum { N1 = 3000, N2 = 5000 };
  double *xy = malloc(2 * (N1 + N2) * sizeof *xy);
  assert_non_null(xy);
  tbld_contours *c = two_wiggles(ctx, N1, N2, xy);
  free(xy);
  tbld_contour_terrain_options o = wiggle_options();
  tbld_mesh *m[2] = {NULL, NULL};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(tbld_context_set_threads(ctx, k ? 2 : 1), TBLD_OK);
    assert_int_equal(tbld_terrain_from_contours(ctx, c, &o, &m[k], NULL), TBLD_OK);
  }
  assert_int_equal(tbld_context_set_threads(ctx, 0), TBLD_OK);
  size_t nt = tbld_mesh_num_triangles(ctx, m[0]), nv = tbld_mesh_num_vertices(ctx, m[0]);
  assert_true(nt > 2 * (N1 + N2));
  assert_int_equal(tbld_mesh_num_triangles(ctx, m[1]), nt);
  assert_int_equal(tbld_mesh_num_vertices(ctx, m[1]), nv);
  assert_memory_equal(tbld_mesh_triangles(ctx, m[0]), tbld_mesh_triangles(ctx, m[1]), 3 * nt * sizeof(uint32_t));
  assert_memory_equal(tbld_mesh_vertices(ctx, m[0]), tbld_mesh_vertices(ctx, m[1]), 3 * nv * sizeof(double));
  mesh_valid_one_border(ctx, m[0]);
  tbld_mesh_free(m[0]), tbld_mesh_free(m[1]);
  tbld_contours_free(c);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(from_arrays), TT(text_reader), TT(geojson_round_trip), TT(dxf_reader), TT(hill_and_pit),
                                     TT(spots_and_open_contours), TT(polygon_boundary), TT(bad_contours), TT(round_trip), TT(dangling_contours),
                                     TT(contours_to_grid), TT(flat_point_heights),
                                     TT(threads_same_mesh)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
