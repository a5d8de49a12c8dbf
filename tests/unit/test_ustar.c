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

/* An axis-aligned box [x0,x1] x [y0,y1] x [z0,z1] as a closed solid, normals outward. */
static tbld_mesh *box(tbld_context *ctx, double x0, double y0, double z0, double x1, double y1, double z1) {
  const double xyz[24] = {x0, y0, z0, x1, y0, z0, x1, y1, z0, x0, y1, z0, x0, y0, z1, x1, y0, z1, x1, y1, z1, x0, y1, z1};
  const uint32_t tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  uint8_t lab[12];
  for (int f = 0; f < 12; f++) lab[f] = f < 2 ? TBLD_LABEL_BASE : f < 4 ? TBLD_LABEL_ROOF : TBLD_LABEL_WALL;
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tri, 12, lab, NULL, &m), TBLD_OK);
  return m;
}

/* The four combinations of one case: areas as expected, valid, boundary loops and components as given. */
static void expect4(tbld_context *ctx, const tbld_mesh *t, const tbld_mesh *b, const double want[4], const int loops[4],
                    const int comps[4]) {
  const int ka[4] = {TBLD_SIDE_POS, TBLD_SIDE_NEG, TBLD_SIDE_POS, TBLD_SIDE_NEG};
  const int kb[4] = {TBLD_SIDE_POS, TBLD_SIDE_NEG, TBLD_SIDE_NEG, TBLD_SIDE_POS};
  for (int k = 0; k < 4; k++) {
    tbld_mesh *u = NULL;
    assert_int_equal(tbld_ustar(ctx, t, b, ka[k], kb[k], &u, NULL), TBLD_OK);
    double area;
    assert_int_equal(tbld_mesh_area(ctx, u, &area), TBLD_OK);
    if (fabs(area - want[k]) > 1e-9 * (1 + want[k])) fail_msg("combination %d: area %.12g, want %.12g", k, area, want[k]);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
    if (want[k] > 0) assert_true(r.valid);
    assert_int_equal(r.boundary_loops, loops[k]);
    assert_int_equal(r.components, comps[k]);
    assert_int_equal(r.unreferenced_vertices, 0);
    tbld_mesh_free(u);
  }
}

static void four_combinations(void **state) {
  tbld_context *ctx = *state;
  for (int aligned = 0; aligned < 2; aligned++) {
    double x0 = aligned ? 3 : 3.3, x1 = aligned ? 6 : 6.6, y0 = aligned ? 3 : 3.4, y1 = aligned ? 6 : 5.9;
    const double sq[8] = {x0, y0, x1, y0, x1, y1, x0, y1}, h = 4;
    tbld_mesh *t = flat_terrain(ctx), *b = boxes(ctx, sq, 1, &h);
    double fa = (x1 - x0) * (y1 - y0), per = 2 * ((x1 - x0) + (y1 - y0));
    /* terrain outside / inside the box; box above (walls 4 high + roof) / below (walls 1 deep + base) */
    const double want[4] = {100 - fa + per * 4 + fa, fa + per * 1 + fa, 100 - fa + per * 1 + fa, fa + per * 4 + fa};
    const int loops[4] = {1, 0, 1, 0}, comps[4] = {1, 1, 1, 1}; /* inside: a closed solid */
    expect4(ctx, t, b, want, loops, comps);
    tbld_mesh_free(t), tbld_mesh_free(b);
  }
}

/* A box standing exactly on flat ground (its base coplanar with the terrain, opposite normals): the union
 * keeps no copy of the base, the difference keeps the terrain's, nothing overlaps. Then a box whose roof is
 * coplanar with a terrain at z = 4 (same normals): one copy kept. */
static void coplanar(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  tbld_mesh *t = flat_terrain(ctx);
  for (int aligned = 0; aligned < 2; aligned++) {
    double x0 = aligned ? 3 : 3.3, x1 = aligned ? 6 : 6.6, y0 = aligned ? 3 : 3.4, y1 = aligned ? 6 : 5.9;
    double fa = (x1 - x0) * (y1 - y0), per = 2 * ((x1 - x0) + (y1 - y0));
    tbld_mesh *b = box(ctx, x0, y0, 0, x1, y1, 4);
    /* union: terrain around + walls + roof; intersection: nothing; A - B: the whole terrain; B - A: the box,
     * closed by the terrain under it turned over */
    const double want[4] = {100 - fa + 4 * per + fa, 0, 100, fa + 4 * per + fa};
    const int loops[4] = {1, 0, 1, 0}, comps[4] = {1, 0, 1, 1};
    expect4(ctx, t, b, want, loops, comps);
    tbld_mesh_free(b);
    b = box(ctx, x0, y0, -4, x1, y1, 0); /* roof coplanar with the ground, normals alike */
    /* union: the terrain (the roof's place taken by its copy); intersection: the box under its terrain copy,
     * closed; A - B: the terrain with a pit; B - A: nothing */
    const double want2[4] = {100, fa + 4 * per + fa, 100 - fa + 4 * per + fa, 0};
    const int loops2[4] = {1, 0, 1, 0}, comps2[4] = {1, 1, 1, 0};
    expect4(ctx, t, b, want2, loops2, comps2);
    tbld_mesh_free(b);
  }
  tbld_mesh_free(t);
}

/* Boxes reaching past the terrain's border are cut by the vertical through it: the joined shell keeps the
 * terrain's one border (now running over the cut buildings); a box wholly beyond the border is dropped. */
static void over_the_border(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *t = flat_terrain(ctx);
  tbld_mesh *b = box(ctx, -2, 4, -1, 2, 6, 4), *far = box(ctx, 12, 4, -1, 14, 6, 4), *both = NULL;
  assert_int_equal(tbld_mesh_append(ctx, b, far, 0, &both), TBLD_OK);
  /* inside the domain: 2 x 2 of footprint, 6 m of wall line (the side at x = 0 is cut open) */
  const double fa = 4, wl = 6;
  const double want[4] = {100 - fa + 4 * wl + fa, fa + 1 * wl + fa, 100 - fa + 1 * wl + fa, fa + 4 * wl + fa};
  const int loops[4] = {1, 1, 1, 1}, comps[4] = {1, 1, 1, 1};
  expect4(ctx, t, both, want, loops, comps);
  tbld_ustar_report rep = TBLD_USTAR_REPORT_INIT;
  tbld_mesh *u = NULL;
  assert_int_equal(tbld_ustar(ctx, t, both, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, &rep), TBLD_OK);
  assert_int_equal(rep.b_untouched_dropped, 1);
  tbld_mesh_free(u), tbld_mesh_free(both), tbld_mesh_free(far), tbld_mesh_free(b), tbld_mesh_free(t);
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

static double total_area(tbld_context *ctx, const tbld_mesh *m) {
  double a = 0;
  assert_int_equal(tbld_mesh_area(ctx, m, &a), TBLD_OK);
  return a;
}

/* The corefinement cut into small batches gives the same shell (area, faces, validity) as in one batch,
 * and the very same mesh on one thread as on two. */
static void same_in_batches(tbld_context *ctx, const tbld_mesh *t, const tbld_mesh *b, const tbld_mesh *whole) {
  tbld_mesh *u[2] = {NULL, NULL};
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_USTAR_BATCH_FACES, 40), TBLD_OK);
  for (int k = 0; k < 2; k++) {
    assert_int_equal(tbld_context_set_threads(ctx, k ? 2 : 1), TBLD_OK);
    assert_int_equal(tbld_ustar(ctx, t, b, TBLD_SIDE_POS, TBLD_SIDE_POS, &u[k], NULL), TBLD_OK);
  }
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_USTAR_BATCH_FACES, 0), TBLD_OK);
  assert_int_equal(tbld_context_set_threads(ctx, 0), TBLD_OK);
  size_t nt = tbld_mesh_num_triangles(ctx, u[0]), nv = tbld_mesh_num_vertices(ctx, u[0]);
  assert_int_equal(nt, tbld_mesh_num_triangles(ctx, whole));
  assert_int_equal(nv, tbld_mesh_num_vertices(ctx, whole));
  assert_true(fabs(total_area(ctx, u[0]) - total_area(ctx, whole)) <= 1e-9 * total_area(ctx, whole));
  assert_int_equal(nt, tbld_mesh_num_triangles(ctx, u[1]));
  assert_int_equal(nv, tbld_mesh_num_vertices(ctx, u[1]));
  assert_memory_equal(tbld_mesh_vertices(ctx, u[0]), tbld_mesh_vertices(ctx, u[1]), 3 * nv * sizeof(double));
  assert_memory_equal(tbld_mesh_triangles(ctx, u[0]), tbld_mesh_triangles(ctx, u[1]), 3 * nt * sizeof(uint32_t));
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, u[0], NULL, &r), TBLD_OK);
  assert_true(r.valid && r.boundary_loops == 1 && r.components == 2);
  tbld_mesh_free(u[0]), tbld_mesh_free(u[1]);
}

/* Seeded random scenes: a bumpy terrain, boxes touching and overlapping (merged into blocks), straddling
 * ridges, plus one floating and one buried box: the joined shell is always valid with one border. */
static void random_scenes(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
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
    same_in_batches(ctx, t, all, u);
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

/* Solids appended into one mesh, object k for the k-th. */
static tbld_mesh *solids(tbld_context *ctx, tbld_mesh **m, size_t n) {
  tbld_mesh *all = NULL;
  for (size_t k = 0; k < n; k++) {
    int32_t *obj = (int32_t *)tbld_mesh_objects(ctx, m[k]);
    for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m[k]); f++) obj[f] = (int32_t)k;
    tbld_mesh *t = NULL;
    if (!all) assert_int_equal(tbld_mesh_append(ctx, m[k], NULL, 0, &t), TBLD_OK);
    else assert_int_equal(tbld_mesh_append(ctx, all, m[k], 0, &t), TBLD_OK);
    tbld_mesh_free(all), tbld_mesh_free(m[k]);
    all = t;
  }
  return all;
}

/* The union of the solids: valid and closed, with the area, volume and pieces given (tol: relative). */
static void expect_union(tbld_context *ctx, tbld_mesh *all, double area, double volume, size_t pieces, double tol,
                         tbld_union_report *rep) {
  tbld_mesh *u = NULL;
  assert_int_equal(tbld_solids_union(ctx, all, NULL, &u, rep), TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.closed);
  assert_int_equal(r.components, pieces);
  assert_int_equal(rep->pieces, pieces);
  if (fabs(r.area - area) > tol * area) fail_msg("area %.12g, want %.12g", r.area, area);
  if (fabs(r.signed_volume - volume) > tol * volume) fail_msg("volume %.12g, want %.12g", r.signed_volume, volume);
  tbld_mesh_free(u), tbld_mesh_free(all);
}

/* A unit box at the origin and one at x = 5 whose last face is missing (*all: both closed). */
static tbld_mesh *open_box(tbld_context *ctx, tbld_mesh **all) {
  tbld_mesh *two[2] = {box(ctx, 0, 0, 0, 1, 1, 1), box(ctx, 5, 0, 0, 6, 1, 1)}, *cut = NULL;
  *all = solids(ctx, two, 2);
  assert_int_equal(tbld_mesh_new(ctx, tbld_mesh_vertices(ctx, *all), tbld_mesh_num_vertices(ctx, *all),
                                 tbld_mesh_triangles(ctx, *all), tbld_mesh_num_triangles(ctx, *all) - 1,
                                 tbld_mesh_labels(ctx, *all), tbld_mesh_objects(ctx, *all), &cut), TBLD_OK);
  return cut;
}

/* The union with one unfit solid, repaired by its alpha wrap: valid and closed, two pieces, the wrap's volume
 * between the solid's and that of the solid grown by the offset, its faces labelled and of the solid's object. */
static void expect_repaired(tbld_context *ctx, const tbld_mesh *all, double vol_in, double vol_out) {
  tbld_union_report rep = TBLD_UNION_REPORT_INIT;
  tbld_mesh *u = NULL;
  assert_int_equal(tbld_solids_union(ctx, all, NULL, &u, &rep), TBLD_OK);
  assert_true(rep.solids == 2 && rep.repaired == 1 && rep.left_out == 0 && rep.pieces == 2);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, u, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.closed);
  double v = r.signed_volume - 1.0; /* the other, intact unit box */
  if (!(v > vol_in && v < vol_out)) fail_msg("wrap volume %.6g, want (%.6g, %.6g)", v, vol_in, vol_out);
  const int32_t *obj = tbld_mesh_objects(ctx, u);
  const uint8_t *lab = tbld_mesh_labels(ctx, u);
  size_t roof = 0, base = 0, wall = 0;
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, u); f++) {
    assert_true(obj[f] == 0 || obj[f] == 1);
    roof += lab[f] == TBLD_LABEL_ROOF, base += lab[f] == TBLD_LABEL_BASE, wall += lab[f] == TBLD_LABEL_WALL;
  }
  assert_true(roof > 2 && base > 2 && wall > 8);
  tbld_mesh_free(u);
}

/* Unfit solids are replaced by their alpha wrap (the default): a box with a face missing, and a box with one
 * corner pushed through its bottom (self-intersecting). */
static void unfit_repaired(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  tbld_mesh *all = NULL, *cut = open_box(ctx, &all);
  const double d = 0.05; /* the default offset; a 1 m hole is sealed (alpha 3 m) */
  expect_repaired(ctx, cut, 1.0, (1 + 2 * d) * (1 + 2 * d) * (1 + 2 * d));
  tbld_mesh_free(cut), tbld_mesh_free(all);
  tbld_mesh *two[2] = {box(ctx, 0, 0, 0, 1, 1, 1), box(ctx, 5, 0, 0, 6, 1, 1)};
  double *xyz = (double *)tbld_mesh_vertices(ctx, two[0]);
  xyz[3 * 6 + 2] = -0.5; /* corner (1, 1, 1) below the bottom: the top and side faces cross the bottom */
  all = solids(ctx, two, 2);
  expect_repaired(ctx, all, 0.3, 1.4);
  tbld_mesh_free(all);
}

/* Unions of boxes against exact areas and volumes: overlapping, sharing a wall, nested, a row of three; two
 * touching along an edge only are set apart by 1 mm; unfit solids, repair off: refused, or left out on request. */
static void solids_union(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  tbld_union_report rep = TBLD_UNION_REPORT_INIT;
  tbld_mesh *two[2] = {box(ctx, 0, 0, 0, 2, 2, 2), box(ctx, 1, 1, 1, 3, 3, 3)};
  expect_union(ctx, solids(ctx, two, 2), 42, 15, 1, 1e-9, &rep); /* 2 x 24 - 2 x 3 inside the other */
  assert_true(rep.solids == 2 && rep.groups == 1 && rep.joined == 2 && rep.not_joined == 0);
  tbld_mesh *wall[2] = {box(ctx, 0, 0, 0, 1, 1, 1), box(ctx, 1, 0, 0, 2, 1, 1)};
  expect_union(ctx, solids(ctx, wall, 2), 10, 2, 1, 1e-9, &rep); /* the shared wall vanishes */
  tbld_mesh *nest[2] = {box(ctx, 0, 0, 0, 4, 4, 4), box(ctx, 1, 1, 1, 2, 2, 2)};
  expect_union(ctx, solids(ctx, nest, 2), 96, 64, 1, 1e-9, &rep);
  tbld_mesh *row[4] = {box(ctx, 0, 0, 0, 2, 1, 1), box(ctx, 1, 0, 0, 3, 1, 1), box(ctx, 2, 0, 0, 4, 1, 1),
                       box(ctx, 10, 0, 0, 11, 1, 1)};
  expect_union(ctx, solids(ctx, row, 4), 18 + 6, 4 + 1, 2, 1e-9, &rep); /* a 4 x 1 x 1 bar and a lone cube */
  assert_true(rep.solids == 4 && rep.groups == 1 && rep.joined == 3);
  tbld_mesh *edge[2] = {box(ctx, 0, 0, 0, 1, 1, 1), box(ctx, 1, 1, 0, 2, 2, 1)};
  expect_union(ctx, solids(ctx, edge, 2), 12, 2, 2, 1e-2, &rep); /* apart by 1 mm at the shared edge */
  assert_int_equal(rep.separated, 4); /* both ends of the edge, once per box */
  /* an open box, repair off: refused, naming it, or left out */
  tbld_mesh *all = NULL, *u = NULL, *cut = open_box(ctx, &all);
  tbld_union_options o = TBLD_UNION_OPTIONS_INIT;
  o.repair_alpha = 0;
  assert_int_equal(tbld_solids_union(ctx, cut, &o, &u, NULL), TBLD_ENONMANIFOLD);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "solid 1 (object 1)"));
  assert_null(u);
  const char *names[] = {"closed box", "open box"}; /* named by the caller: the messages use the names */
  o.object_names = names, o.num_object_names = 2;
  assert_int_equal(tbld_solids_union(ctx, cut, &o, &u, NULL), TBLD_ENONMANIFOLD);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "building 'open box' (solid 1) is not closed"));
  o.object_names = NULL, o.num_object_names = 0;
  o.skip_invalid = 1;
  assert_int_equal(tbld_solids_union(ctx, cut, &o, &u, &rep), TBLD_OK);
  assert_true(rep.solids == 2 && rep.left_out == 1 && rep.pieces == 1);
  assert_int_equal(tbld_mesh_num_triangles(ctx, u), 12);
  tbld_mesh_free(u), u = NULL;
  o.touch_gap = 0;
  assert_int_equal(tbld_solids_union(ctx, cut, &o, &u, NULL), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "touch_gap"));
  assert_null(u);
  tbld_mesh_free(cut), tbld_mesh_free(all);
}

/* A row of n boxes [i, i + 1 + over_i] x [0, 1] x [0, 1] (seeded: overlaps of 0.5 m, and some of 1e-9 m, walls
 * that nearly coincide) in a shuffled order: one group of n solids, made as a tree of halves on the threads. */
static tbld_mesh *box_row(tbld_context *ctx, size_t n, unsigned seed, double *length) {
  tbld_mesh *m[64];
  size_t order[64];
  assert_true(n <= 64);
  for (size_t i = 0; i < n; i++) order[i] = i;
  srand(seed);
  for (size_t i = n; i-- > 1;) {
    size_t j = (size_t)rand() % (i + 1), t = order[i];
    order[i] = order[j], order[j] = t;
  }
  *length = 0;
  for (size_t k = 0; k < n; k++) {
    double i = (double)order[k], over = rand() % 4 ? 0.5 : 1e-9;
    m[k] = box(ctx, i, 0, 0, i + 1 + over, 1, 1);
    if (order[k] == n - 1) *length = i + 1 + over;
  }
  return solids(ctx, m, n);
}

/* A group of 24 solids made as a tree of halves (a test knob: such groups are 64 solids or more), its levels
 * on the worker threads: one bar of the exact size, and the same bytes with one thread as with two; also when
 * every join of more than one box fails (another knob), so that each range is added half by half down to
 * single boxes, from the halves' unions already made. */
static void big_group(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  const size_t n = 24;
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_BIG_GROUP, 8), TBLD_OK);
  for (unsigned seed = 1; seed <= 4; seed++) {
    assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_JOIN_FACES, seed == 4 ? 12 : 0), TBLD_OK);
    double len = 0;
    tbld_mesh *all = box_row(ctx, n, seed, &len), *u[2] = {NULL, NULL};
    for (int t = 0; t < 2; t++) {
      tbld_union_report rep = TBLD_UNION_REPORT_INIT;
      tbld_context_set_threads(ctx, t + 1);
      assert_int_equal(tbld_solids_union(ctx, all, NULL, &u[t], &rep), TBLD_OK);
      if (rep.groups != 1 || rep.joined != n || rep.not_joined || rep.pieces != 1)
        fail_msg("seed %u: %zu groups, %zu joined, %zu not joined, %zu pieces", seed, rep.groups, rep.joined,
                 rep.not_joined, rep.pieces);
    }
    tbld_context_set_threads(ctx, 0);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, u[0], NULL, &r), TBLD_OK);
    if (!r.valid || !r.closed || fabs(r.signed_volume - len) > 1e-6 || fabs(r.area - (4 * len + 2)) > 1e-6)
      fail_msg("seed %u: valid %d closed %d volume %.9g (want %.9g) area %.9g", seed, r.valid, r.closed,
               r.signed_volume, len, r.area);
    size_t nv = tbld_mesh_num_vertices(ctx, u[0]), nt = tbld_mesh_num_triangles(ctx, u[0]);
    assert_int_equal(nv, tbld_mesh_num_vertices(ctx, u[1]));
    assert_int_equal(nt, tbld_mesh_num_triangles(ctx, u[1]));
    if (memcmp(tbld_mesh_vertices(ctx, u[0]), tbld_mesh_vertices(ctx, u[1]), 3 * nv * sizeof(double)) ||
        memcmp(tbld_mesh_triangles(ctx, u[0]), tbld_mesh_triangles(ctx, u[1]), 3 * nt * sizeof(uint32_t)))
      fail_msg("seed %u: one thread and two give different unions", seed);
    tbld_mesh_free(u[0]), tbld_mesh_free(u[1]), tbld_mesh_free(all);
  }
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_JOIN_FACES, 0), TBLD_OK);
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_BIG_GROUP, 0), TBLD_OK);
}

/* m turned by angle a about the origin, then moved by (dx, dy): walls that nearly coincided now do so only
 * within rounding. */
static tbld_mesh *turned(tbld_context *ctx, tbld_mesh *m, double a, double dx, double dy) {
  size_t nv = tbld_mesh_num_vertices(ctx, m), nt = tbld_mesh_num_triangles(ctx, m);
  double *xyz = malloc(3 * nv * sizeof *xyz);
  const double *v = tbld_mesh_vertices(ctx, m);
  for (size_t i = 0; i < nv; i++) {
    xyz[3 * i] = cos(a) * v[3 * i] - sin(a) * v[3 * i + 1] + dx;
    xyz[3 * i + 1] = sin(a) * v[3 * i] + cos(a) * v[3 * i + 1] + dy;
    xyz[3 * i + 2] = v[3 * i + 2];
  }
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, nv, tbld_mesh_triangles(ctx, m), nt, tbld_mesh_labels(ctx, m),
                                 tbld_mesh_objects(ctx, m), &t), TBLD_OK);
  free(xyz), tbld_mesh_free(m);
  return t;
}

/* Counts the log lines that say a group was made again with every join checked in full. */
static void count_redone(void *user, int level, const char *msg) {
  (void)level;
  if (strstr(msg, "made again with every join checked in full")) ++*(int *)user;
}

/* The union's joins are checked near their cuts, each group once in full: on seeded rows of boxes (walls that
 * nearly coincide among them) no group fails its full check and the union is the same bytes as with every join
 * checked in full (a test knob), as a tree of halves and as one small group; and when the check near the cuts lets every self-intersection through
 * (another knob), the group's full check catches it and makes the group again: valid, the same bytes. */
static void joins_checked_near_the_cut(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  int redone = 0;
  size_t grown = 0;
  tbld_context_set_threads(ctx, 1);
  tbld_context_set_log(ctx, count_redone, &redone, TBLD_LOG_DEBUG);
  for (unsigned seed = 1; seed <= 6; seed++) {
    assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_BIG_GROUP, seed % 2 ? 8 : 0), TBLD_OK);
    double len = 0;
    tbld_mesh *all = turned(ctx, box_row(ctx, 16, seed + 10, &len), 0.1 * seed, 691234.5, 5334567.25);
    tbld_mesh *u[3] = {NULL, NULL, NULL};
    for (int mode = 0; mode < 3; mode++) { /* in full, near the cuts, near the cuts trusting every join */
      assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_STRICT, mode == 0), TBLD_OK);
      assert_int_equal(tbld_test_set(ctx, TBLD_TEST_UNION_TRUST_JOINS, mode == 2), TBLD_OK);
      tbld_union_report rep = TBLD_UNION_REPORT_INIT;
      int before = redone;
      assert_int_equal(tbld_solids_union(ctx, all, NULL, &u[mode], &rep), TBLD_OK);
      if (mode == 0) grown += rep.grown;
      if (mode == 1 && redone != before) /* the check near the cuts (its focused search too) missed a defect */
        fail_msg("seed %u: a group checked near its cuts failed its full check", seed);
      tbld_check_report r = TBLD_CHECK_REPORT_INIT;
      assert_int_equal(tbld_mesh_check(ctx, u[mode], NULL, &r), TBLD_OK);
      if (!r.closed || r.signed_volume > len + 0.1) /* boxes grown 1 mm, or left out: no more */
        fail_msg("seed %u, mode %d: closed %d, volume %.9g (at most %.9g)", seed, mode, r.closed, r.signed_volume, len);
    }
    size_t nv = tbld_mesh_num_vertices(ctx, u[0]), nt = tbld_mesh_num_triangles(ctx, u[0]);
    for (int mode = 1; mode < 3; mode++)
      if (tbld_mesh_num_vertices(ctx, u[mode]) != nv || tbld_mesh_num_triangles(ctx, u[mode]) != nt ||
          memcmp(tbld_mesh_vertices(ctx, u[0]), tbld_mesh_vertices(ctx, u[mode]), 3 * nv * sizeof(double)) ||
          memcmp(tbld_mesh_triangles(ctx, u[0]), tbld_mesh_triangles(ctx, u[mode]), 3 * nt * sizeof(uint32_t)))
        fail_msg("seed %u: the union checked %s differs from the one checked in full", seed,
                 mode == 1 ? "near the cuts" : "near the cuts, trusting every join,");
    for (int mode = 0; mode < 3; mode++) tbld_mesh_free(u[mode]);
    tbld_mesh_free(all);
  }
  if (!grown || !redone) fail_msg("%zu joins failed in full, %d groups made again: the rows test nothing", grown, redone);
  tbld_test_set(ctx, TBLD_TEST_UNION_STRICT, 0), tbld_test_set(ctx, TBLD_TEST_UNION_TRUST_JOINS, 0);
  tbld_test_set(ctx, TBLD_TEST_UNION_BIG_GROUP, 0);
  tbld_context_set_log(ctx, NULL, NULL, TBLD_LOG_INFO);
  tbld_context_set_threads(ctx, 0);
}

/* What the progress callback was told: the stages, in order, and whether each one's fractions rose from 0 to 1. */
typedef struct {
  char stage[8][32];
  int n, ok;
  double last;
} progress_log;

static int on_progress(void *user, double f, const char *stage) {
  progress_log *p = user;
  if (!p->n || strcmp(p->stage[p->n - 1], stage)) { /* a new stage: the last one ended at 1, this one starts at 0 */
    if ((p->n && p->last != 1) || f != 0 || p->n == 8) p->ok = 0;
    if (p->n < 8) snprintf(p->stage[p->n++], sizeof p->stage[0], "%s", stage);
  } else if (f < p->last) p->ok = 0;
  p->last = f;
  return 0;
}

/* One bar per stage: U* and the union report as one stage each, 0 to 1, and the checks (and the U* joins
 * of the union) inside them say nothing of their own. */
static void progress_once_per_stage(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  const double sq[8] = {1.5, 1.5, 3.5, 1.5, 3.5, 3.5, 1.5, 3.5}, h[1] = {5};
  tbld_mesh *t = flat_terrain(ctx), *b = boxes(ctx, sq, 1, h), *u = NULL;
  progress_log p = {.ok = 1};
  tbld_context_set_progress(ctx, on_progress, &p);
  assert_int_equal(tbld_ustar(ctx, t, b, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, NULL), TBLD_OK);
  assert_int_equal(p.n, 1);
  assert_string_equal(p.stage[0], "U*");
  assert_true(p.ok && p.last == 1);
  tbld_mesh *two[2] = {box(ctx, 0, 0, 0, 2, 2, 2), box(ctx, 1, 1, 1, 3, 3, 3)}, *v = NULL;
  tbld_mesh *all = solids(ctx, two, 2);
  memset(&p, 0, sizeof p), p.ok = 1;
  assert_int_equal(tbld_solids_union(ctx, all, NULL, &v, NULL), TBLD_OK);
  assert_int_equal(p.n, 1);
  assert_string_equal(p.stage[0], "union");
  assert_true(p.ok && p.last == 1);
  tbld_context_set_progress(ctx, NULL, NULL);
  tbld_mesh_free(u), tbld_mesh_free(v), tbld_mesh_free(all), tbld_mesh_free(t), tbld_mesh_free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(four_combinations), TT(coplanar), TT(over_the_border), TT(scene), TT(random_scenes), TT(refusals),
                                     TT(solids_union), TT(big_group), TT(joins_checked_near_the_cut), TT(unfit_repaired), TT(progress_once_per_stage)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
