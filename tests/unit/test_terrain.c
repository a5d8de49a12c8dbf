/* Unit tests of grid -> terrain: full resolution, diagonals, voids (holes, pinches, fill), window,
 * adaptive bound and budget, adaptive in strips, the deviation measure, and refused options. */
#include <math.h>

#include "tbld_test.h"

static tbld_grid *grid_of(tbld_context *ctx, size_t nx, size_t ny, const double *v) {
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = nx, G.ny = ny, G.x0 = 1000.0, G.y0 = 2000.0, G.dx = 2.0, G.dy = 3.0;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, &G, v, nx, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  return g;
}

static double wave(double x, double y) { return 30.0 * sin(0.21 * x) * cos(0.17 * y) + 0.05 * x * y; }

static tbld_grid *wave_grid(tbld_context *ctx, size_t n) {
  double *v = malloc(n * n * sizeof *v);
  for (size_t j = 0; j < n; j++)
    for (size_t i = 0; i < n; i++) v[j * n + i] = wave((double)i, (double)j);
  tbld_grid *g = grid_of(ctx, n, n, v);
  free(v);
  return g;
}

static tbld_check_report check(tbld_context *ctx, const tbld_mesh *m) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_OK);
  return r;
}

static void assert_terrain_faces(tbld_context *ctx, const tbld_mesh *m) {
  size_t nt = tbld_mesh_num_triangles(ctx, m);
  double *n = malloc(3 * nt * sizeof *n);
  assert_int_equal(tbld_mesh_face_normals(ctx, m, n, 3 * nt), TBLD_OK);
  for (size_t f = 0; f < nt; f++) {
    assert_true(n[3 * f + 2] > 0.0); /* normals up */
    assert_int_equal(tbld_mesh_labels(ctx, m)[f], TBLD_LABEL_TERRAIN);
    assert_int_equal(tbld_mesh_objects(ctx, m)[f], -1);
  }
  free(n);
}

static void full_resolution(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = wave_grid(ctx, 17);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &m), TBLD_OK);
  assert_int_equal(tbld_mesh_num_vertices(ctx, m), 17 * 17);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m), 2 * 16 * 16);
  assert_terrain_faces(ctx, m);
  tbld_check_report r = check(ctx, m);
  assert_true(r.valid && r.single_border);
  const double *p = tbld_mesh_vertices(ctx, m);
  assert_true(p[0] == 1000.0 && p[1] == 2000.0 && p[2] == wave(0, 0));
  assert_true(p[3 * 17 + 1] == 2003.0); /* the second row is one dy north */
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  assert_int_equal(tbld_grid_deviation_measure(ctx, g, m, &d), TBLD_OK);
  assert_true(d.max_error < 1e-9);
  assert_int_equal(d.uncovered, 0);
  assert_int_equal(d.covered, 17 * 17);
  tbld_mesh_free(m);
  tbld_grid_free(g);
}

static int has_edge(tbld_context *ctx, const tbld_mesh *m, uint32_t a, uint32_t b) {
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++)
    for (int k = 0; k < 3; k++)
      if ((t[3 * f + k] == a && t[3 * f + (k + 1) % 3] == b) || (t[3 * f + k] == b && t[3 * f + (k + 1) % 3] == a))
        return 1;
  return 0;
}

static void diagonal_rule(void **state) {
  tbld_context *ctx = *state;
  /* SW=0, SE=1, NW=2, NE=3: the diagonal joins the pair whose heights differ least. */
  const double ridge[4] = {0, 5, 4, 0.5}, valley[4] = {5, 0, 0.2, 4};
  tbld_grid *g = grid_of(ctx, 2, 2, ridge);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &m), TBLD_OK);
  assert_true(has_edge(ctx, m, 0, 3) && !has_edge(ctx, m, 1, 2));
  tbld_mesh_free(m);
  tbld_grid_free(g);
  g = grid_of(ctx, 2, 2, valley);
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &m), TBLD_OK);
  assert_true(has_edge(ctx, m, 1, 2) && !has_edge(ctx, m, 0, 3));
  assert_terrain_faces(ctx, m);
  tbld_mesh_free(m);
  tbld_grid_free(g);
}

/* 9 x 9 samples; a void in the middle and a void touching the west border. */
static tbld_grid *holey_grid(tbld_context *ctx, int pinch) {
  double v[81];
  for (int j = 0; j < 9; j++)
    for (int i = 0; i < 9; i++) v[j * 9 + i] = wave(i, j);
  v[4 * 9 + 4] = NAN;  /* kills the 4 cells around (4,4) */
  v[6 * 9 + 0] = NAN;  /* a notch on the west border */
  if (pinch) v[6 * 9 + 6] = NAN; /* its 4 dead cells touch those of (4,4) at the corner (5,5) only */
  return grid_of(ctx, 9, 9, v);
}

static void voids_are_holes(void **state) {
  tbld_context *ctx = *state;
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  for (int adaptive = 0; adaptive < 2; adaptive++)
    for (int pinch = 0; pinch < 2; pinch++) {
      tbld_grid *g = holey_grid(ctx, pinch);
      o.max_error = adaptive ? 0.5 : 0.0;
      tbld_mesh *m = NULL;
      assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
      tbld_check_report r = check(ctx, m);
      assert_true(r.valid);
      assert_int_equal(r.nonmanifold_vertices, 0);
      /* the outer border (with the notch) and the middle hole; the second void touches it at a corner,
       * where one more cell is left out, so they make one hole */
      assert_int_equal(r.boundary_loops, 2);
      if (!adaptive) {
        size_t cells = 64 - 4 - 2 - (pinch ? 4 + 1 : 0);
        assert_int_equal(tbld_mesh_num_triangles(ctx, m), 2 * cells);
      }
      tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
      assert_int_equal(tbld_grid_deviation_measure(ctx, g, m, &d), TBLD_OK);
      assert_true(d.max_error <= (adaptive ? 0.5 : 1e-9));
      assert_terrain_faces(ctx, m);
      tbld_mesh_free(m);
      tbld_grid_free(g);
    }
}

static void voids_filled(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = holey_grid(ctx, 1);
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  o.voids = TBLD_VOIDS_FILL;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m), 2 * 64);
  tbld_check_report r = check(ctx, m);
  assert_true(r.valid && r.single_border);
  /* the filled sample lies within the range of its four neighbours */
  const double *p = tbld_mesh_vertices(ctx, m);
  double z = p[3 * (4 * 9 + 4) + 2], lo = INFINITY, hi = -INFINITY;
  const int nb[4] = {3 * 9 + 4, 5 * 9 + 4, 4 * 9 + 3, 4 * 9 + 5};
  for (int k = 0; k < 4; k++) lo = fmin(lo, p[3 * nb[k] + 2]), hi = fmax(hi, p[3 * nb[k] + 2]);
  assert_true(z >= lo && z <= hi);
  tbld_mesh_free(m);
  tbld_grid_free(g);
  /* fill with nothing to fill from */
  double none[4] = {NAN, NAN, NAN, NAN};
  g = grid_of(ctx, 2, 2, none);
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  assert_null(m);
  o.voids = TBLD_VOIDS_HOLES;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "nodata"));
  tbld_grid_free(g);
}

static void window_crop(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = wave_grid(ctx, 17); /* x 1000..1032 step 2, y 2000..2048 step 3 */
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  o.use_window = 1;
  o.window[0] = 1003.0, o.window[1] = 2006.0, o.window[2] = 1011.0, o.window[3] = 2015.0;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
  /* columns 2..5 (x 1004..1010), rows 2..5 (y 2006..2015): 4 x 4 samples */
  assert_int_equal(tbld_mesh_num_vertices(ctx, m), 16);
  double bb[6];
  assert_int_equal(tbld_mesh_bbox(ctx, m, bb), TBLD_OK);
  assert_true(bb[0] == 1004.0 && bb[3] == 1010.0 && bb[1] == 2006.0 && bb[4] == 2015.0);
  tbld_mesh_free(m);
  o.window[2] = 1004.5; /* one column only */
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  assert_null(m);
  tbld_grid_free(g);
}

static void adaptive_bound_and_budget(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = wave_grid(ctx, 65);
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  size_t last = 0;
  const double errs[3] = {2.0, 0.5, 0.1};
  for (int k = 0; k < 3; k++) {
    o.max_error = errs[k];
    tbld_mesh *m = NULL;
    assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
    size_t nt = tbld_mesh_num_triangles(ctx, m);
    assert_true(nt > last && nt < 2 * 64 * 64);
    last = nt;
    tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
    assert_int_equal(tbld_grid_deviation_measure(ctx, g, m, &d), TBLD_OK);
    assert_int_equal(d.uncovered, 0);
    assert_true(d.max_error <= errs[k]);
    assert_true(d.max_error > 0.5 * errs[k]); /* not refined far past the bound */
    tbld_check_report r = check(ctx, m);
    assert_true(r.valid && r.single_border);
    assert_terrain_faces(ctx, m);
    tbld_mesh_free(m);
  }
  o.max_error = 0.0;
  o.max_triangles = 200;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
  assert_true(tbld_mesh_num_triangles(ctx, m) >= 200 && tbld_mesh_num_triangles(ctx, m) <= 203);
  tbld_mesh_free(m);
  tbld_grid_free(g);
}

static int cancel_adaptive(void *user, double f, const char *stage) {
  int *calls = user;
  assert_true(f >= 0 && f <= 1);
  return strcmp(stage, "terrain") == 0 && ++*calls == 2; /* started, reported once: cancelled */
}

/* A grid wide enough to be triangulated in strips (shared out between the threads) sharing their border
 * columns, with a void band across every strip and a notch on the south border: the same mesh with one
 * thread or two, valid, one loop per void, every sample within the bound; progress reaches the callback and a
 * cancellation stops every strip. */
static void adaptive_strips(void **state) {
  tbld_context *ctx = *state;
  size_t nx = 641, ny = 120;
  double *v = malloc(nx * ny * sizeof *v);
  for (size_t j = 0; j < ny; j++)
    for (size_t i = 0; i < nx; i++) {
      double x = (double)i, y = (double)j;
      v[j * nx + i] = wave(x, y) + 12.0 * exp(-((x - 150) * (x - 150) + (y - 90) * (y - 90)) / 200.0);
      if (x > 60 && x < 580 && fabs(y - 60) < 3) v[j * nx + i] = NAN; /* across all the strips */
      if (x > 200 && x < 210 && j == 0) v[j * nx + i] = NAN;          /* a notch on the south border */
    }
  tbld_grid *g = grid_of(ctx, nx, ny, v);
  free(v);
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  o.max_error = 1.0;
  tbld_mesh *m[2] = {NULL, NULL};
  for (int k = 0; k < 2; k++) {
    assert_int_equal(tbld_context_set_threads(ctx, k ? 2 : 1), TBLD_OK);
    assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m[k]), TBLD_OK);
  }
  assert_int_equal(tbld_context_set_threads(ctx, 0), TBLD_OK);
  size_t nt = tbld_mesh_num_triangles(ctx, m[0]), nv = tbld_mesh_num_vertices(ctx, m[0]);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m[1]), nt);
  assert_int_equal(tbld_mesh_num_vertices(ctx, m[1]), nv);
  assert_memory_equal(tbld_mesh_triangles(ctx, m[0]), tbld_mesh_triangles(ctx, m[1]), 3 * nt * sizeof(uint32_t));
  assert_memory_equal(tbld_mesh_vertices(ctx, m[0]), tbld_mesh_vertices(ctx, m[1]), 3 * nv * sizeof(double));
  assert_true(nt > 1000 && nt < 2 * 640 * 119 / 4);
  tbld_check_report r = check(ctx, m[0]);
  assert_true(r.valid);
  assert_int_equal(r.boundary_loops, 2); /* the border with its notch, and the void band */
  assert_int_equal(r.components, 1);
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  assert_int_equal(tbld_grid_deviation_measure(ctx, g, m[0], &d), TBLD_OK);
  assert_true(d.max_error <= 1.0 && d.max_error > 0.9);
  assert_terrain_faces(ctx, m[0]);
  tbld_mesh_free(m[0]), tbld_mesh_free(m[1]);
  int calls = 0; /* cancelled part way: an error, no mesh */
  o.max_error = 0.001;
  tbld_context_set_progress(ctx, cancel_adaptive, &calls);
  tbld_mesh *c = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &c), TBLD_ECANCELED);
  assert_null(c);
  assert_int_equal(calls, 2);
  tbld_context_set_progress(ctx, NULL, NULL);
  tbld_grid_free(g);
}

/* The rasteriser's vector versions (AVX2 where the CPU has it, SSE2 else or with the test knob TBLD_TEST_GREEDY_NO_AVX2 set) give the
 * same mesh, on rows of every length modulo 4 and samples equal in error (integer heights on a plane). */
static void adaptive_vector_paths(void **state) {
  tbld_context *ctx = *state;
  size_t nx = 203, ny = 77;
  double *v = malloc(nx * ny * sizeof *v);
  for (size_t j = 0; j < ny; j++)
    for (size_t i = 0; i < nx; i++) {
      double x = (double)i, y = (double)j;
      v[j * nx + i] = i < 60 ? floor(0.5 * x + 0.25 * y) : wave(x, y) + 0.01 * (double)((i * 7 + j * 13) % 17);
      if (x > 120 && x < 130 && y > 20 && y < 33) v[j * nx + i] = NAN;
    }
  tbld_grid *g = grid_of(ctx, nx, ny, v);
  free(v);
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  tbld_mesh *m[2] = {NULL, NULL};
  for (int e = 0; e < 3; e++) {
    o.max_error = e == 0 ? 0.05 : e == 1 ? 0.5 : 3.0;
    for (int k = 0; k < 2; k++) {
      assert_int_equal(tbld_test_set(ctx, TBLD_TEST_GREEDY_NO_AVX2, k), TBLD_OK);
      assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m[k]), TBLD_OK);
    }
    size_t nt = tbld_mesh_num_triangles(ctx, m[0]);
    assert_int_equal(tbld_mesh_num_triangles(ctx, m[1]), nt);
    assert_true(nt > 20);
    assert_memory_equal(tbld_mesh_triangles(ctx, m[0]), tbld_mesh_triangles(ctx, m[1]), 3 * nt * sizeof(uint32_t));
    tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
    assert_int_equal(tbld_grid_deviation_measure(ctx, g, m[0], &d), TBLD_OK);
    assert_true(d.max_error <= o.max_error * (1 + 1e-12)); /* errors equal to the bound: rounding apart */
    tbld_mesh_free(m[0]), tbld_mesh_free(m[1]);
  }
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_GREEDY_NO_AVX2, 0), TBLD_OK);
  tbld_grid_free(g);
}

static void bad_options(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = wave_grid(ctx, 5);
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  tbld_mesh *m = NULL;
  o.max_error = -1;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  o.max_error = NAN;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  o.max_error = 0;
  o.voids = 7;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  o.voids = TBLD_VOIDS_HOLES;
  o.version = 99;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  assert_int_equal(tbld_terrain_options_init(&o, 99), TBLD_EINVAL);
  assert_int_equal(tbld_terrain_options_init(&o, TBLD_TERRAIN_OPTIONS_VERSION), TBLD_OK);
  assert_int_equal(tbld_grid_set_crs(ctx, g, "EPSG:4326"), TBLD_OK);
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "geographic"));
  assert_null(m);
  assert_int_equal(tbld_grid_set_crs(ctx, g, "EPSG:32633"), TBLD_OK);
  assert_int_equal(tbld_terrain_from_grid(ctx, g, &o, &m), TBLD_OK);
  tbld_mesh_free(m);
  tbld_grid_free(g);
}

static double cone(double x, double y) { return 10.0 - 0.8 * sqrt((x - 10) * (x - 10) + (y - 9) * (y - 9)); }

static void slicing(void **state) {
  tbld_context *ctx = *state;
  double v[21 * 19];
  for (int j = 0; j < 19; j++)
    for (int i = 0; i < 21; i++) v[j * 21 + i] = cone(i, j);
  tbld_grid *g = grid_of(ctx, 21, 19, v);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &m), TBLD_OK);
  tbld_contours *c = NULL;
  assert_int_equal(tbld_mesh_slice(ctx, m, 0.5, 2.0, &c), TBLD_OK);
  tbld_locator *loc = NULL;
  assert_int_equal(tbld_locator_new(ctx, m, &loc), TBLD_OK);
  size_t closed = 0, open = 0;
  for (size_t i = 0; i < tbld_contours_count(ctx, c); i++) {
    size_t n;
    const double *p = tbld_contours_points(ctx, c, i, &n);
    double z = tbld_contours_elevation(ctx, c, i), area = 0.0;
    assert_true(fmod(z - 0.5, 2.0) == 0.0 && n >= 3);
    for (size_t k = 0; k < n; k++) {
      assert_true(p[3 * k + 2] == z);
      uint32_t f;
      double q[3], d;
      assert_int_equal(tbld_locator_nearest(ctx, loc, p + 3 * k, &f, q, &d), TBLD_OK);
      assert_true(d < 1e-9); /* on the mesh */
      const double *a = p + 3 * k, *b = p + 3 * ((k + 1) % n);
      area += a[0] * b[1] - b[0] * a[1];
    }
    if (tbld_contours_is_closed(ctx, c, i)) {
      closed++;
      assert_true(area > 0); /* higher ground (the peak) on the left: counter-clockwise */
    } else {
      open++; /* the lowest rings leave the grid: both ends on its border */
      const double *e[2] = {p, p + 3 * (n - 1)};
      for (int k = 0; k < 2; k++)
        assert_true(e[k][0] == 1000.0 || e[k][0] == 1040.0 || e[k][1] == 2000.0 || e[k][1] == 2054.0);
    }
  }
  assert_true(closed >= 3 && open >= 1);
  assert_true(tbld_contours_points(ctx, c, 999, NULL) == NULL && isnan(tbld_contours_elevation(ctx, c, 999)));
  char *txt = tt_tmp(".txt"), *dxf = tt_tmp(".dxf"), *bad = tt_tmp(".shp");
  assert_int_equal(tbld_contours_write(ctx, c, txt, TBLD_CONTOURS_AUTO, NULL), TBLD_OK);
  assert_int_equal(tbld_contours_write(ctx, c, dxf, TBLD_CONTOURS_AUTO, NULL), TBLD_OK);
  assert_int_equal(tbld_contours_write(ctx, c, bad, TBLD_CONTOURS_AUTO, NULL), TBLD_EUNSUPPORTED);
  assert_false(tt_exists(bad));
  FILE *f = fopen(txt, "r");
  char line[128];
  assert_non_null(fgets(line, sizeof line, f));
  assert_string_equal(line, "# libterrabld contours 1\n");
  fclose(f);
  unlink(txt), unlink(dxf);
  free(txt), free(dxf), free(bad);
  tbld_contours_free(c);
  assert_int_equal(tbld_mesh_slice(ctx, m, 0.0, 0.0, &c), TBLD_EINVAL);
  assert_int_equal(tbld_mesh_slice(ctx, m, 0.0, 1e-12, &c), TBLD_EINVAL); /* absurd level count */
  assert_null(c);
  tbld_locator_free(loc);
  tbld_mesh_free(m);
  tbld_grid_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(full_resolution), TT(diagonal_rule), TT(voids_are_holes), TT(voids_filled),
                                     TT(window_crop), TT(adaptive_bound_and_budget), TT(adaptive_strips), TT(adaptive_vector_paths),
                                     TT(bad_options),
                                     TT(slicing)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
