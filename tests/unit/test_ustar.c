/* Unit tests of U*: a flat terrain and boxes, the four side combinations against exact area formulas,
 * validity of the joined shell, labels kept, refused inputs. */
#include <math.h>

#include "tbld_test.h"

/* Flat terrain z = 0 over [0, 10]^2 (11 x 11 samples). */
static tbld_mesh *flat_terrain(tbld_context *ctx) {
  double v[121] = {0};
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = G.ny = 11;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, &G, v, 11, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &t), TBLD_OK);
  tbld_grid_free(g);
  return t;
}

/* Boxes from footprints: base -1 (margin 1 below the flat ground), roof = height. */
static tbld_mesh *boxes(tbld_context *ctx, const double *xy, size_t n, const double *h) {
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, NULL, &fp), TBLD_OK);
  for (size_t i = 0; i < n; i++) {
    size_t s4 = 4;
    assert_int_equal(tbld_footprints_add(ctx, fp, NULL, xy + 8 * i, &s4, 1, h[i], 0), TBLD_OK);
  }
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, NULL, NULL, &m), TBLD_OK);
  tbld_footprints_free(fp);
  return m;
}

static void four_combinations(void **state) {
  tbld_context *ctx = *state;
  for (int aligned = 0; aligned < 2; aligned++) {
    double x0 = aligned ? 3 : 3.3, x1 = aligned ? 6 : 6.6, y0 = aligned ? 3 : 3.4, y1 = aligned ? 6 : 5.9;
    const double sq[8] = {x0, y0, x1, y0, x1, y1, x0, y1}, h = 4;
    tbld_mesh *t = flat_terrain(ctx), *b = boxes(ctx, sq, 1, &h);
    double fa = (x1 - x0) * (y1 - y0), per = 2 * ((x1 - x0) + (y1 - y0));
    const int ka[4] = {TBLD_SIDE_POS, TBLD_SIDE_NEG, TBLD_SIDE_POS, TBLD_SIDE_NEG};
    const int kb[4] = {TBLD_SIDE_POS, TBLD_SIDE_NEG, TBLD_SIDE_NEG, TBLD_SIDE_POS};
    /* terrain outside / inside the box; box above (walls 4 high + roof) / below (walls 1 deep + base) */
    const double want[4] = {100 - fa + per * 4 + fa, fa + per * 1 + fa, 100 - fa + per * 1 + fa, fa + per * 4 + fa};
    for (int k = 0; k < 4; k++) {
      tbld_mesh *u = NULL;
      tbld_ustar_report rep = TBLD_USTAR_REPORT_INIT;
      assert_int_equal(tbld_ustar(ctx, t, b, ka[k], kb[k], &u, &rep), TBLD_OK);
      double area;
      assert_int_equal(tbld_mesh_area(ctx, u, &area), TBLD_OK);
      assert_true(fabs(area - want[k]) <= 1e-9 * want[k]);
      tbld_check_report r = TBLD_CHECK_REPORT_INIT;
      assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
      assert_true(r.valid);
      assert_int_equal(r.components, 1);
      assert_int_equal(r.boundary_loops, ka[k] == TBLD_SIDE_POS ? 1 : 0); /* inside: a closed solid */
      assert_int_equal(r.unreferenced_vertices, 0);
      tbld_mesh_free(u);
    }
    tbld_mesh_free(t), tbld_mesh_free(b);
  }
}

/* Terrain + three buildings: one shell, one border; labels and objects survive, no base is left. */
static void scene(void **state) {
  tbld_context *ctx = *state;
  const double sq[24] = {1.5, 1.5, 3.5, 1.5, 3.5, 3.5, 1.5, 3.5, 6.2, 6.2, 8.7, 6.2, 8.7, 8.1, 6.2, 8.1,
                         4.1, 6.3, 5.2, 6.3, 5.2, 7.7, 4.1, 7.7};
  const double h[3] = {5, 9, 2};
  tbld_mesh *t = flat_terrain(ctx), *b = boxes(ctx, sq, 3, h);
  tbld_mesh *u = NULL;
  assert_int_equal(tbld_ustar(ctx, t, b, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, NULL), TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.boundary_loops == 1 && r.components == 1);
  size_t n[5] = {0};
  int seen[3] = {0};
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, u); f++) {
    uint8_t l = tbld_mesh_labels(ctx, u)[f];
    int32_t o = tbld_mesh_objects(ctx, u)[f];
    assert_true(l >= TBLD_LABEL_TERRAIN && l <= TBLD_LABEL_ROOF); /* no base left */
    n[l]++;
    if (l == TBLD_LABEL_TERRAIN) assert_int_equal(o, -1);
    else assert_true(o >= 0 && o < 3), seen[o] = 1;
  }
  assert_true(n[TBLD_LABEL_TERRAIN] && n[TBLD_LABEL_WALL] && n[TBLD_LABEL_ROOF]);
  assert_true(seen[0] && seen[1] && seen[2]);
  tbld_mesh_free(u), tbld_mesh_free(t), tbld_mesh_free(b);
}

static double bump(double x, double y) { return 3 * sin(0.3 * x) * cos(0.25 * y) + 0.1 * x; }

/* Seeded random scenes: a bumpy terrain, boxes touching and overlapping (merged into blocks), straddling
 * ridges, plus one floating and one buried box: the joined shell is always valid with one border. */
static void random_scenes(void **state) {
  tbld_context *ctx = *state;
  if (getenv("TBLD_UNDER_VALGRIND")) { /* CGAL's interval filters need rounding modes valgrind ignores */
    skip();
    return;
  }
  double v[31 * 31];
  for (int j = 0; j < 31; j++)
    for (int i = 0; i < 31; i++) v[j * 31 + i] = bump(i, j);
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  G.nx = G.ny = 31;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, &G, v, 31, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  for (unsigned seed = 1; seed <= 6; seed++) {
    srand(seed);
    tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
    to.max_error = seed % 2 ? 0.0 : 0.3; /* full and adaptive terrains */
    tbld_mesh *t = NULL;
    assert_int_equal(tbld_terrain_from_grid(ctx, g, &to, &t), TBLD_OK);
    tbld_footprints *fp = NULL;
    assert_int_equal(tbld_footprints_new(ctx, NULL, &fp), TBLD_OK);
    for (int k = 0; k < 25; k++) {
      double x = 3 + 22 * (rand() / (double)RAND_MAX), y = 3 + 22 * (rand() / (double)RAND_MAX);
      double w = 1 + 3 * (rand() / (double)RAND_MAX), h = 1 + 3 * (rand() / (double)RAND_MAX);
      const double sq[8] = {x, y, x + w, y, x + w, y + h, x, y + h};
      size_t s4 = 4;
      assert_int_equal(tbld_footprints_add(ctx, fp, NULL, sq, &s4, 1, 3 + 12 * (rand() / (double)RAND_MAX), 0), TBLD_OK);
    }
    tbld_mesh *b = NULL, *extra = NULL, *all = NULL, *tmp = NULL;
    assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, t, NULL, &b), TBLD_OK);
    tbld_footprints *fx = NULL;
    assert_int_equal(tbld_footprints_new(ctx, NULL, &fx), TBLD_OK);
    const double up[8] = {10.2, 27.1, 12.3, 27.1, 12.3, 28.4, 10.2, 28.4};
    size_t s4 = 4;
    assert_int_equal(tbld_footprints_add(ctx, fx, "floating", up, &s4, 1, 2, 0), TBLD_OK);
    tbld_extrude_options eo = TBLD_EXTRUDE_OPTIONS_INIT;
    eo.flat_ground = 30; /* well above the terrain */
    assert_int_equal(tbld_buildings_extrude(ctx, fx, NULL, NULL, &eo, &extra), TBLD_OK);
    assert_int_equal(tbld_mesh_append(ctx, b, extra, 0, &tmp), TBLD_OK);
    tbld_mesh_free(extra);
    eo.flat_ground = -40; /* buried */
    assert_int_equal(tbld_buildings_extrude(ctx, fx, NULL, NULL, &eo, &extra), TBLD_OK);
    assert_int_equal(tbld_mesh_append(ctx, tmp, extra, 0, &all), TBLD_OK);
    tbld_mesh *u = NULL;
    tbld_ustar_report rep = TBLD_USTAR_REPORT_INIT;
    assert_int_equal(tbld_ustar(ctx, t, all, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, &rep), TBLD_OK);
    assert_int_equal(rep.b_untouched_kept, 1);
    assert_int_equal(rep.b_untouched_dropped, 1);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
    assert_true(r.valid);
    assert_int_equal(r.boundary_loops, 1);
    assert_int_equal(r.components, 2); /* the joined shell and the floating box */
    tbld_mesh_free(u), tbld_mesh_free(all), tbld_mesh_free(tmp), tbld_mesh_free(extra), tbld_mesh_free(b);
    tbld_mesh_free(t);
    tbld_footprints_free(fp), tbld_footprints_free(fx);
  }
  tbld_grid_free(g);
}

static void refusals(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *t = flat_terrain(ctx), *u = NULL;
  assert_int_equal(tbld_ustar(ctx, t, t, 0, TBLD_SIDE_POS, &u, NULL), TBLD_EINVAL);
  tbld_mesh *fold = NULL; /* two faces crossing each other */
  const double xyz[] = {0, 0, 0, 2, 0, 0, 0, 2, 0, 1, 1, -1, 1, 1, 1, 0.2, 0.3, 0};
  const uint32_t tri[] = {0, 1, 2, 3, 4, 5};
  assert_int_equal(tbld_mesh_new(ctx, xyz, 6, tri, 2, NULL, NULL, &fold), TBLD_OK);
  int rc = tbld_ustar(ctx, t, fold, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, NULL);
  assert_int_equal(rc, TBLD_ESELFINTERSECT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "shell B intersects itself: faces"));
  assert_null(u);
  tbld_mesh_free(fold), tbld_mesh_free(t);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(four_combinations), TT(scene), TT(random_scenes), TT(refusals)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
