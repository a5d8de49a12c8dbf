/* Unit tests of tiles: the tiling's seams, the footprints a tile needs, blocks cut by a tile (random footprints:
 * the parts' volumes add up, their sections match bit for bit), tiles joined and stitched into one shell. */
#include <math.h>

#include "tbld_test.h"

/* A 61 x 41 grid of 1 m cells at (500, 700), a gentle wave. */
static tbld_grid *wavy(tbld_context *ctx) {
  tbld_grid_geometry g = TBLD_GRID_GEOMETRY_INIT;
  g.nx = 61, g.ny = 41, g.x0 = 500, g.y0 = 700;
  double *z = malloc(g.nx * g.ny * sizeof *z);
  for (size_t j = 0; j < g.ny; j++)
    for (size_t i = 0; i < g.nx; i++) z[j * g.nx + i] = 50 + 2 * sin(0.3 * (double)i) * cos(0.2 * (double)j) + 0.03 * (double)j;
  tbld_grid *out = NULL;
  assert_int_equal(tbld_grid_new(ctx, &g, z, g.nx, TBLD_ROWS_SOUTH_FIRST, NULL, &out), TBLD_OK);
  assert_int_equal(tbld_grid_set_crs(ctx, out, "EPSG:32633"), TBLD_OK);
  free(z);
  return out;
}

static double urand(double a, double b) { return a + (b - a) * (double)rand() / RAND_MAX; }

/* n random footprints over the grid: rectangles and L shapes turned any way, some with a hole, overlapping. */
static tbld_footprints *random_footprints(tbld_context *ctx, unsigned seed, size_t n) {
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, "EPSG:32633", &fp), TBLD_OK);
  srand(seed);
  for (size_t k = 0; k < n; k++) {
    double x = urand(508, 540), y = urand(708, 722), w = urand(3, 10), d = urand(3, 10), xy[16];
    size_t sizes[2] = {4, 4}, nr = 1;
    int kind = rand() % 3;
    if (kind == 1) { /* an L */
      double a = urand(0.3, 0.7) * w, b = urand(0.3, 0.7) * d;
      double L[12] = {x, y, x + w, y, x + w, y + b, x + a, y + b, x + a, y + d, x, y + d};
      memcpy(xy, L, sizeof L), sizes[0] = 6;
    } else {
      double R[8] = {x, y, x + w, y, x + w, y + d, x, y + d};
      memcpy(xy, R, sizeof R);
      if (kind == 2) { /* a courtyard */
        double H[8] = {x + 0.3 * w, y + 0.3 * d, x + 0.3 * w, y + 0.7 * d, x + 0.7 * w, y + 0.7 * d, x + 0.7 * w, y + 0.3 * d};
        memcpy(xy + 8, H, sizeof H), nr = 2;
      }
    }
    double th = urand(0, 3.14159), cx = x + w / 2, cy = y + d / 2; /* turned about its centre */
    for (size_t q = 0; q < sizes[0] + (nr > 1 ? sizes[1] : 0); q++) {
      double u = xy[2 * q] - cx, v = xy[2 * q + 1] - cy;
      xy[2 * q] = cx + cos(th) * u - sin(th) * v, xy[2 * q + 1] = cy + sin(th) * u + cos(th) * v;
    }
    char id[32];
    snprintf(id, sizeof id, "f%zu", k);
    assert_int_equal(tbld_footprints_add(ctx, fp, id, xy, sizes, nr, urand(3, 20), 0.0), TBLD_OK);
  }
  return fp;
}

static tbld_tiling *plan(tbld_context *ctx, const tbld_grid *g, const tbld_footprints *fp, double size) {
  tbld_tiling_options o = TBLD_TILING_OPTIONS_INIT;
  o.tile_size = size, o.origin[0] = 500, o.origin[1] = 700;
  tbld_tiling *t = NULL;
  assert_int_equal(tbld_tiling_new(ctx, &o, g, fp, &t), TBLD_OK);
  return t;
}

static void tiling(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = wavy(ctx);
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, NULL, &fp), TBLD_OK);
  const double sq[] = {519.995, 710, 525, 710, 525, 715, 519.995, 715}; /* a corner 5 mm from x = 520 */
  size_t s4 = 4;
  assert_int_equal(tbld_footprints_add(ctx, fp, "near", sq, &s4, 1, 5.0, 0.0), TBLD_OK);
  tbld_tiling *t = plan(ctx, g, fp, 20);
  size_t ni, nj;
  assert_int_equal(tbld_tiling_count(ctx, t, &ni, &nj), TBLD_OK);
  assert_int_equal(ni, 3);
  assert_int_equal(nj, 2);
  double r[4], s[4];
  assert_int_equal(tbld_tiling_rect(ctx, t, 0, 0, r), TBLD_OK);
  assert_true(r[0] == 500 && r[1] == 700 && r[3] == 720);
  assert_true(r[2] == 519 || r[2] == 521); /* moved off the corner to the next sample line */
  assert_int_equal(tbld_tiling_rect(ctx, t, 1, 0, s), TBLD_OK);
  assert_true(s[0] == r[2]);
  assert_int_equal(tbld_tiling_rect(ctx, t, 2, 1, r), TBLD_OK);
  assert_true(r[2] == 560 && r[3] == 740);
  assert_int_equal(tbld_tiling_rect(ctx, t, 3, 0, r), TBLD_EINVAL);
  tbld_tiling_free(t);
  tbld_tiling_options o = TBLD_TILING_OPTIONS_INIT;
  o.tile_size = -1;
  assert_int_equal(tbld_tiling_new(ctx, &o, g, NULL, &t), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "tile size"));
  tbld_footprints_free(fp), tbld_grid_free(g);
}

static void selection(void **state) {
  tbld_context *ctx = *state;
  tbld_footprints *fp = NULL, *s = NULL;
  assert_int_equal(tbld_footprints_new(ctx, NULL, &fp), TBLD_OK);
  size_t s4 = 4;
  const double a[] = {0, 0, 4, 0, 4, 4, 0, 4}, b[] = {4, 0, 8, 0, 8, 4, 4, 4}, c[] = {8.005, 0, 12, 0, 12, 4, 8.005, 4};
  const double d[] = {20, 0, 24, 0, 24, 4, 20, 4};
  assert_int_equal(tbld_footprints_add(ctx, fp, "a", a, &s4, 1, 5, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_add(ctx, fp, "d", d, &s4, 1, 5, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_add(ctx, fp, "c", c, &s4, 1, 5, 0), TBLD_OK);
  assert_int_equal(tbld_footprints_add(ctx, fp, "b", b, &s4, 1, 5, 0), TBLD_OK);
  const double rect[4] = {-1, -1, 1, 1}; /* meets a only; b touches a, c is 5 mm from b: one block */
  size_t index[4];
  assert_int_equal(tbld_footprints_select(ctx, fp, rect, 0.005 + 1e-6, &s, index), TBLD_OK);
  assert_int_equal(tbld_footprints_count(ctx, s), 3);
  assert_string_equal(tbld_footprints_id(ctx, s, 0), "a");
  assert_string_equal(tbld_footprints_id(ctx, s, 1), "c");
  assert_true(index[0] == 0 && index[1] == 2 && index[2] == 3);
  tbld_footprints_free(s);
  assert_int_equal(tbld_footprints_select(ctx, fp, rect, 0, &s, NULL), TBLD_OK);
  assert_int_equal(tbld_footprints_count(ctx, s), 2); /* without the margin, c is a block of its own */
  tbld_footprints_free(s), tbld_footprints_free(fp);
}

/* The vertices of m lying on the plane axis = c, sorted, as (along, z) pairs; returns how many. */
static int cmp2(const void *a, const void *b) {
  const double *p = a, *q = b;
  return p[0] < q[0] ? -1 : p[0] > q[0] ? 1 : p[1] < q[1] ? -1 : p[1] > q[1];
}
static size_t on_plane(tbld_context *ctx, const tbld_mesh *m, int axis, double c, double lo, double hi, double *out) {
  const double *v = tbld_mesh_vertices(ctx, m);
  size_t n = 0;
  for (size_t i = 0; i < tbld_mesh_num_vertices(ctx, m); i++)
    if (v[3 * i + axis] == c && v[3 * i + 1 - axis] >= lo && v[3 * i + 1 - axis] <= hi)
      out[2 * n] = v[3 * i + 1 - axis], out[2 * n + 1] = v[3 * i + 2], n++;
  qsort(out, n, 2 * sizeof(double), cmp2);
  return n;
}

/* Random blocks cut by 2 x 2 tiles: every part a valid closed solid, the parts' volumes add up to the whole
 * blocks' volume, and the sections on each seam are the same points in both tiles. The failing seed is printed. */
static void random_cuts(void **state) {
  TT_SKIP_UNDER_VALGRIND(); /* as cut_block */
  tbld_context *ctx = *state;
  tbld_grid *g = wavy(ctx);
  for (unsigned seed = 1; seed <= 25; seed++) {
    tbld_footprints *fp = random_footprints(ctx, seed, 12);
    tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
    tbld_mesh *whole = NULL, *part[4] = {NULL};
    assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &whole), TBLD_OK);
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, whole, NULL, &r), TBLD_OK);
    double vol = r.signed_volume, sum = 0;
    tbld_tiling *t = plan(ctx, g, fp, 25);
    size_t ni, nj;
    tbld_tiling_count(ctx, t, &ni, &nj);
    assert_true(ni == 2 || ni == 3);
    int ok = 1;
    double rects[4][4];
    for (size_t k = 0; k < 4; k++) {
      tbld_tiling_rect(ctx, t, k % 2, k / 2, rects[k]);
      if (k % 2 == 1 && ni == 3) rects[k][2] = 560; /* 2 x 2: the east tiles to the grid's side */
      if (k / 2 == 1) rects[k][3] = 740;
      o.use_clip = 1;
      memcpy(o.clip, rects[k], sizeof o.clip);
      int rc = tbld_buildings_extrude(ctx, fp, g, NULL, &o, &part[k]);
      if (rc != TBLD_OK) {
        fprintf(stderr, "random_cuts: seed %u: %s\n", seed, tbld_context_errmsg(ctx));
        ok = 0;
        continue;
      }
      tbld_check_report q = TBLD_CHECK_REPORT_INIT;
      assert_int_equal(tbld_mesh_check(ctx, part[k], NULL, &q), TBLD_OK);
      if (tbld_mesh_num_triangles(ctx, part[k]) && !(q.valid && q.closed)) ok = 0;
      sum += q.signed_volume;
    }
    if (fabs(sum - vol) > 1e-6 * fabs(vol)) ok = 0;
    /* the seams: x = rects[0][2] between tiles 0|1 and 2|3, y = rects[0][3] between 0|2 and 1|3 */
    static const int pairs[4][3] = {{0, 1, 0}, {2, 3, 0}, {0, 2, 1}, {1, 3, 1}};
    double *a = malloc(2 * 4096 * sizeof *a), *b = malloc(2 * 4096 * sizeof *b);
    for (int p = 0; p < 4 && ok && part[0] && part[1] && part[2] && part[3]; p++) {
      int ax = pairs[p][2];
      const double *R = rects[pairs[p][0]];
      double c = R[ax ? 3 : 2], lo = R[ax ? 0 : 1], hi = R[ax ? 2 : 3];
      size_t na = on_plane(ctx, part[pairs[p][0]], ax, c, lo, hi, a), nb = on_plane(ctx, part[pairs[p][1]], ax, c, lo, hi, b);
      if (na != nb || memcmp(a, b, 2 * na * sizeof *a)) ok = 0;
    }
    if (!ok) fprintf(stderr, "random_cuts: seed %u fails (volume %.9g, parts %.9g)\n", seed, vol, sum);
    assert_true(ok);
    free(a), free(b);
    for (int k = 0; k < 4; k++) tbld_mesh_free(part[k]);
    tbld_mesh_free(whole), tbld_tiling_free(t), tbld_footprints_free(fp);
  }
  tbld_grid_free(g);
}

/* One courtyard block and a raised part across the corner of four tiles: four closed parts, the volume kept. */
static void cut_block(void **state) {
  TT_SKIP_UNDER_VALGRIND(); /* CGAL's constrained triangulation misjudges these corners there (the ASan run has it) */
  tbld_context *ctx = *state;
  tbld_grid *g = wavy(ctx);
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, "EPSG:32633", &fp), TBLD_OK);
  const double xy[] = {512.3, 711.1, 531.7, 713.9, 528.2, 731.4, 510.6, 727.2, /* hole: */ 517.1, 717.2, 518.3, 724.1,
                       524.9, 723.3, 523.8, 716.4};
  size_t sizes[2] = {4, 4}, s4 = 4;
  assert_int_equal(tbld_footprints_add(ctx, fp, "court", xy, sizes, 2, 10.0, 0.0), TBLD_OK);
  const double bridge[] = {530.2, 705.3, 538.1, 706.2, 537.4, 712.8, 529.6, 711.5};
  assert_int_equal(tbld_footprints_add(ctx, fp, "raised", bridge, &s4, 1, 9.0, 4.0), TBLD_OK);
  tbld_extrude_options o = TBLD_EXTRUDE_OPTIONS_INIT;
  tbld_mesh *whole = NULL;
  int rc = tbld_buildings_extrude(ctx, fp, g, NULL, &o, &whole);
  if (rc) fprintf(stderr, "cut_block: %s\n", tbld_context_errmsg(ctx));
  assert_int_equal(rc, TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, whole, NULL, &r), TBLD_OK);
  double vol = r.signed_volume, sum = 0;
  tbld_mesh_free(whole);
  const double rects[4][4] = {{500, 700, 520, 720}, {520, 700, 560, 720}, {500, 720, 520, 740}, {520, 720, 560, 740}};
  for (int k = 0; k < 4; k++) {
    o.use_clip = 1;
    memcpy(o.clip, rects[k], sizeof o.clip);
    tbld_mesh *m = NULL;
    assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &m), TBLD_OK);
    tbld_check_report q = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, m, NULL, &q), TBLD_OK);
    assert_true(q.valid && q.closed);
    sum += q.signed_volume;
    tbld_mesh_free(m);
  }
  assert_true(fabs(sum - vol) < 1e-6 * vol);
  const double on_corner[4] = {512.3, 700, 560, 740}; /* a side through the corner (512.3, 711.1) */
  memcpy(o.clip, on_corner, sizeof o.clip);
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &whole), TBLD_EDEGENERATE);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "corner lies on a side of the tile"));
  o.clip[2] = o.clip[0]; /* an empty rectangle */
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, &o, &whole), TBLD_EINVAL);
  assert_null(whole);
  tbld_footprints_free(fp), tbld_grid_free(g);
}

/* Random scenes in 2 x 3 tiles: each tile's shell valid with one border, the stitched shell valid with one border.
 * The failing seed is printed. */
static void random_tiles_stitch(void **state) {
  TT_SKIP_UNDER_VALGRIND();
  tbld_context *ctx = *state;
  tbld_grid *g = wavy(ctx);
  for (unsigned seed = 1; seed <= 6; seed++) {
    tbld_footprints *fp = random_footprints(ctx, 100 + seed, 10);
    tbld_tiling *t = plan(ctx, g, fp, 22);
    size_t ni, nj;
    tbld_tiling_count(ctx, t, &ni, &nj);
    tbld_mesh *tile[16] = {NULL};
    size_t n = 0;
    int ok = 1;
    for (size_t j = 0; j < nj; j++)
      for (size_t i = 0; i < ni; i++, n++) {
        double r[4];
        tbld_tiling_rect(ctx, t, i, j, r);
        tbld_terrain_options to = TBLD_TERRAIN_OPTIONS_INIT;
        to.use_window = 1, to.keep_border = 1, to.max_error = seed % 2 ? 0.2 : 0;
        memcpy(to.window, r, sizeof to.window);
        tbld_extrude_options eo = TBLD_EXTRUDE_OPTIONS_INIT;
        eo.use_clip = 1;
        memcpy(eo.clip, r, sizeof eo.clip);
        tbld_mesh *terrain = NULL, *solids = NULL;
        int rc = tbld_terrain_from_grid(ctx, g, &to, &terrain);
        if (rc == TBLD_OK) rc = tbld_buildings_extrude(ctx, fp, g, NULL, &eo, &solids);
        if (rc == TBLD_OK) rc = tbld_tile_join(ctx, terrain, solids, r, &tile[n], NULL);
        tbld_check_report q = TBLD_CHECK_REPORT_INIT;
        if (rc == TBLD_OK) rc = tbld_mesh_check(ctx, tile[n], NULL, &q);
        if (rc != TBLD_OK || !q.valid || q.boundary_loops != 1) {
          fprintf(stderr, "random_tiles_stitch: seed %u tile %zu,%zu: %s (loops %llu)\n", 100 + seed, i, j,
                  rc ? tbld_context_errmsg(ctx) : "not valid", (unsigned long long)q.boundary_loops);
          ok = 0;
        }
        tbld_mesh_free(terrain), tbld_mesh_free(solids);
      }
    tbld_mesh *all = NULL;
    tbld_check_report r = TBLD_CHECK_REPORT_INIT;
    if (ok) assert_int_equal(tbld_tiles_stitch(ctx, (const tbld_mesh *const *)tile, n, &all, &r), TBLD_OK);
    if (ok && !(r.valid && r.boundary_loops == 1)) {
      fprintf(stderr, "random_tiles_stitch: seed %u: stitched shell not valid (%llu loops, %llu non-manifold edges)\n",
              100 + seed, (unsigned long long)r.boundary_loops, (unsigned long long)r.nonmanifold_edges);
      ok = 0;
    }
    assert_true(ok);
    for (size_t k = 0; k < n; k++) tbld_mesh_free(tile[k]);
    tbld_mesh_free(all), tbld_tiling_free(t), tbld_footprints_free(fp);
  }
  tbld_grid_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(tiling), TT(selection), TT(cut_block), TT(random_cuts), TT(random_tiles_stitch)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
