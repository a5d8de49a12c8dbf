/* tbld_mesh_check on valid meshes and on one mesh per defect (tests/data), its options and its JSON. */
#include <math.h>

#include "tbld_test.h"

static tbld_mesh *load(tbld_context *ctx, const char *name) {
  char path[1024];
  snprintf(path, sizeof path, "%s/%s", TBLD_TEST_DATA, name);
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_read(ctx, path, NULL, &m);
  if (rc != TBLD_OK) fprintf(stderr, "%s\n", tbld_context_errmsg(ctx));
  assert_int_equal(rc, TBLD_OK);
  return m;
}

static tbld_check_report check(tbld_context *ctx, const tbld_mesh *m) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_OK);
  return r;
}

static char *json(tbld_context *ctx, const tbld_check_report *r) {
  char *s = NULL;
  assert_int_equal(tbld_check_report_json(ctx, r, &s), TBLD_OK);
  return s;
}

static void closed_cube_is_valid_and_closed(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = load(ctx, "cube_closed.off");
  tbld_check_report r = check(ctx, m);
  assert_true(r.valid);
  assert_true(r.closed);
  assert_false(r.single_border);
  assert_int_equal(r.vertices, 8);
  assert_int_equal(r.triangles, 12);
  assert_int_equal(r.edges, 18);
  assert_int_equal(r.boundary_loops, 0);
  assert_int_equal(r.components, 1);
  assert_int_equal(r.self_intersections_checked, 1);
  assert_float_equal(r.area, 6.0, 1e-12);
  assert_float_equal(r.signed_volume, 1.0, 1e-12);
  assert_float_equal(r.min_angle_deg, 45.0, 1e-9);
  assert_float_equal(r.median_angle_deg, 45.0, 1e-9);
  assert_int_equal(r.slivers, 0);
  assert_true(r.bbox[3] == 1.0 && r.bbox[0] == 0.0);
  assert_int_equal(r.ex_intersection[0], TBLD_NONE);
  char *s = json(ctx, &r);
  assert_non_null(strstr(s, "\"valid\":true,\"closed\":true"));
  assert_non_null(strstr(s, "\"defects\":[]"));
  tbld_free(s);
  tbld_mesh_free(m);
}

/* Faces with a corner below 1 degree are counted as slivers (valid all the same); 1.01 degrees is none. */
static void slivers_counted(void **state) {
  tbld_context *ctx = *state;
  for (int k = 0; k < 2; k++) {
    double t = tan((k ? 1.01 : 0.5) * 3.14159265358979323846 / 180); /* apex angle at (0,0) of a thin triangle */
    const double xyz[] = {0, 0, 0, 1, 0, 0, 1, t, 0, 1, -1, 0};
    const uint32_t tri[] = {0, 1, 2, 0, 3, 1}; /* the second, below, has no sliver */
    tbld_mesh *m = NULL;
    assert_int_equal(tbld_mesh_new(ctx, xyz, 4, tri, 2, NULL, NULL, &m), TBLD_OK);
    tbld_check_report r = check(ctx, m);
    assert_true(r.valid);
    assert_int_equal(r.slivers, k ? 0 : 1);
    char *s = json(ctx, &r);
    assert_non_null(strstr(s, k ? "\"slivers\":0," : "\"slivers\":1,"));
    tbld_free(s);
    tbld_mesh_free(m);
  }
}

static void open_cube_is_valid_not_closed(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = load(ctx, "cube_open.off");
  tbld_check_report r = check(ctx, m);
  assert_true(r.valid);
  assert_false(r.closed);
  assert_true(r.single_border);
  assert_int_equal(r.boundary_loops, 1);
  assert_int_equal(r.boundary_edges, 4);
  tbld_mesh_free(m);
}

typedef struct {
  const char *file, *kind;
  size_t offset; /* of the count in the report */
  uint64_t count;
} defect_case;

static void each_defect_is_named(void **state) {
  tbld_context *ctx = *state;
  const defect_case cases[] = {
      {"defect_flipped.off", "inconsistent_orientation", offsetof(tbld_check_report, inconsistent_edges), 3},
      {"defect_duplicate.off", "duplicate_face", offsetof(tbld_check_report, duplicate_faces), 1},
      {"defect_tjunction.off", "tjunction", offsetof(tbld_check_report, tjunctions), 1},
      {"defect_fold.off", "self_intersection", offsetof(tbld_check_report, self_intersections), 1},
      {"defect_bowtie.off", "nonmanifold_vertex", offsetof(tbld_check_report, nonmanifold_vertices), 1},
      {"defect_crossing.off", "self_intersection", offsetof(tbld_check_report, self_intersections), 1},
      {"defect_nonmanifold_edge.off", "nonmanifold_edge", offsetof(tbld_check_report, nonmanifold_edges), 1},
      {"defect_degenerate.off", "degenerate_face", offsetof(tbld_check_report, degenerate_faces), 1},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    tbld_mesh *m = load(ctx, cases[i].file);
    tbld_check_report r = check(ctx, m);
    uint64_t got;
    memcpy(&got, (const char *)&r + cases[i].offset, sizeof got);
    if (got != cases[i].count || r.valid) fprintf(stderr, "%s: count %llu valid %d\n", cases[i].file, (unsigned long long)got, r.valid);
    assert_int_equal(got, cases[i].count);
    assert_false(r.valid);
    assert_false(r.closed);
    char *s = json(ctx, &r);
    char want[128];
    snprintf(want, sizeof want, "\"kind\":\"%s\"", cases[i].kind);
    assert_non_null(strstr(s, want));
    assert_non_null(strstr(s, "\"valid\":false"));
    tbld_free(s);
    tbld_mesh_free(m);
  }
}

static void examples_point_at_the_defect(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = load(ctx, "defect_tjunction.off");
  tbld_check_report r = check(ctx, m);
  assert_int_equal(r.ex_tjunction[0], 6); /* vertex 6 inside edge 1-2 */
  assert_true((r.ex_tjunction[1] == 1 && r.ex_tjunction[2] == 2) || (r.ex_tjunction[1] == 2 && r.ex_tjunction[2] == 1));
  tbld_mesh_free(m);
  m = load(ctx, "defect_nonmanifold_edge.off");
  r = check(ctx, m);
  assert_int_equal(r.ex_nonmanifold_edge[0], 0);
  assert_int_equal(r.ex_nonmanifold_edge[1], 1);
  tbld_mesh_free(m);
  m = load(ctx, "defect_crossing.off");
  r = check(ctx, m);
  assert_int_equal(r.ex_intersection[0], 0);
  assert_int_equal(r.ex_intersection[1], 1);
  tbld_mesh_free(m);
}

static void options_skip_and_limit(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = load(ctx, "defect_crossing.off");
  tbld_check_options o;
  assert_int_equal(tbld_check_options_init(&o, TBLD_CHECK_OPTIONS_VERSION), TBLD_OK);
  assert_int_equal(tbld_check_options_init(&o, 999), TBLD_EINVAL);
  o.self_intersections = 0;
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, &o, &r), TBLD_OK);
  assert_int_equal(r.self_intersections_checked, 0);
  assert_true(r.valid); /* nothing else is wrong with it */
  char *s = json(ctx, &r);
  assert_non_null(strstr(s, "\"self_intersections_checked\":false"));
  tbld_free(s);
  tbld_mesh_free(m);
  /* 30 vertical triangles through the z axis (each its own vertices): every pair crosses, 435 pairs */
  double xyz[30 * 9];
  uint32_t tri[30 * 3];
  for (int i = 0; i < 30; i++) {
    double a = i * 3.14159 / 30, c = cos(a), sn = sin(a);
    double t[9] = {c, sn, 0, -c, -sn, 0, 0, 0, 1};
    memcpy(xyz + 9 * i, t, sizeof t);
    for (int k = 0; k < 3; k++) tri[3 * i + k] = (uint32_t)(3 * i + k);
  }
  assert_int_equal(tbld_mesh_new(ctx, xyz, 90, tri, 30, NULL, NULL, &m), TBLD_OK);
  o.self_intersections = 1;
  o.max_intersections = 5;
  assert_int_equal(tbld_mesh_check(ctx, m, &o, &r), TBLD_OK);
  assert_int_equal(r.self_intersections, 5);
  assert_int_equal(r.self_intersections_checked, 2);
  o.max_intersections = 0;
  assert_int_equal(tbld_mesh_check(ctx, m, &o, &r), TBLD_OK);
  assert_int_equal(r.self_intersections, 435);
  assert_int_equal(r.self_intersections_checked, 1);
  tbld_mesh_free(m);
}

static void report_version_is_checked(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = load(ctx, "cube_closed.off");
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  r.version = 77;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &r), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "TBLD_CHECK_REPORT_INIT"));
  tbld_mesh_free(m);
}

static double wave(double x, double y) { return 3 * sin(0.3 * x) + 2 * cos(0.2 * y); }

static void terrain_grid_and_empty_mesh(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 50, 40, wave);
  tbld_check_report r = check(ctx, g);
  assert_true(r.valid);
  assert_true(r.single_border);
  assert_int_equal(r.components, 1);
  assert_int_equal(r.triangles, 2 * 49 * 39);
  assert_int_equal(r.self_intersections, 0);
  tbld_mesh_free(g);
  tbld_mesh *e = NULL;
  assert_int_equal(tbld_mesh_new(ctx, NULL, 0, NULL, 0, NULL, NULL, &e), TBLD_OK);
  r = check(ctx, e);
  assert_true(r.valid);
  assert_false(r.closed);
  assert_int_equal(r.components, 0);
  tbld_mesh_free(e);
}

static void unwelded_copy_is_caught(void **state) {
  tbld_context *ctx = *state;
  /* two triangles meant to share an edge but with the shared corners duplicated: a crack, and the faces
   * touch without sharing vertices */
  const double xyz[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const uint32_t tri[] = {0, 1, 2, 3, 4, 5};
  tbld_mesh *m = NULL, *w = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 6, tri, 2, NULL, NULL, &m), TBLD_OK);
  tbld_check_report r = check(ctx, m);
  assert_false(r.valid);
  assert_true(r.self_intersections > 0);
  assert_int_equal(tbld_mesh_append(ctx, m, NULL, TBLD_APPEND_WELD, &w), TBLD_OK);
  r = check(ctx, w);
  assert_true(r.valid);
  assert_true(r.single_border);
  tbld_mesh_free(w);
  tbld_mesh_free(m);
}

/* A 23,562-face grid pierced by thin vertical triangles (in different parts of the box tree's pairs, which the
 * test shares out over the threads): as many intersecting pairs on two threads as on one, and none without. */
static void self_intersections_split_for_threads(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  tbld_mesh *g = tt_grid(ctx, 120, 100, wave), *all = NULL, *stick = NULL;
  const double at[3] = {58.6, 10.3, 101.7}; /* the middle, left, right */
  double xyz[27];
  uint32_t tri[9];
  for (int k = 0; k < 3; k++) {
    const double p[9] = {at[k], 20.1, -9, at[k] + 0.9, 20.2 + k, -9, at[k] + 0.5, 20.4, 9};
    memcpy(xyz + 9 * k, p, sizeof p);
    for (int j = 0; j < 3; j++) tri[3 * k + j] = (uint32_t)(3 * k + j);
  }
  assert_int_equal(tbld_mesh_new(ctx, xyz, 9, tri, 3, NULL, NULL, &stick), TBLD_OK);
  assert_int_equal(tbld_mesh_append(ctx, g, stick, 0, &all), TBLD_OK);
  uint64_t pairs[2];
  for (int t = 0; t < 2; t++) {
    assert_int_equal(tbld_context_set_threads(ctx, t ? 2 : 1), TBLD_OK);
    tbld_check_report r = check(ctx, all);
    pairs[t] = r.self_intersections;
    assert_true(r.ex_intersection[0] >= tbld_mesh_num_triangles(ctx, g) || r.ex_intersection[1] >= tbld_mesh_num_triangles(ctx, g));
    assert_int_equal(check(ctx, g).self_intersections, 0);
  }
  assert_true(pairs[0] >= 3); /* each stick crosses the surface */
  assert_int_equal(pairs[1], pairs[0]);
  assert_int_equal(tbld_context_set_threads(ctx, 0), TBLD_OK);
  tbld_mesh_free(all), tbld_mesh_free(stick), tbld_mesh_free(g);
}

/* Counts the progress reports of a stage's work (its start, 0, and end, 1, come even with nothing to do). */
static int count_progress(void *user, double fraction, const char *stage) {
  (void)stage;
  *(int *)user += fraction > 0 && fraction < 1;
  return 0;
}

/* A mesh keeps its check's verdict: checked again with the same options it is not walked again (no progress),
 * and gives the same report; other options, or a changed copy, are checked anew. */
static void verdict_is_kept(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 30, 20, wave), *moved = NULL;
  int calls = 0;
  tbld_context_set_progress(ctx, count_progress, &calls);
  tbld_check_report a = check(ctx, g);
  int first = calls;
  assert_true(first > 0);
  tbld_check_report b = check(ctx, g);
  assert_int_equal(calls, first);
  assert_memory_equal(&a, &b, sizeof a);
  tbld_check_options o = TBLD_CHECK_OPTIONS_INIT;
  o.max_intersections = 7;
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, g, &o, &c), TBLD_OK);
  assert_true(calls > first);
  assert_true(c.valid);
  int before = calls;
  assert_int_equal(tbld_mesh_translate(ctx, g, 0, 0, 1, &moved), TBLD_OK);
  tbld_check_report d = check(ctx, moved);
  assert_true(calls > before);
  assert_true(d.valid);
  assert_true(d.bbox[2] == a.bbox[2] + 1);
  tbld_context_set_progress(ctx, NULL, NULL);
  tbld_mesh_free(moved), tbld_mesh_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      TT(closed_cube_is_valid_and_closed), TT(slivers_counted), TT(open_cube_is_valid_not_closed), TT(each_defect_is_named),
      TT(examples_point_at_the_defect), TT(options_skip_and_limit), TT(report_version_is_checked),
      TT(terrain_grid_and_empty_mesh), TT(unwelded_copy_is_caught), TT(self_intersections_split_for_threads), TT(verdict_is_kept),
  };
  return cmocka_run_group_tests_name("check", tests, NULL, NULL);
}
