/* The mesh container and its queries: copies, views, append/weld, translate, measures, topology, locator. */
#include <math.h>

#include "tbld_test.h"

static void arrays_are_copied_and_viewed(void **state) {
  tbld_context *ctx = *state;
  double xyz[24];
  memcpy(xyz, tt_cube_xyz, sizeof xyz);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tt_cube_tri, 12, tt_cube_lab, NULL, &m), TBLD_OK);
  xyz[0] = 99; /* the mesh must not see this */
  assert_int_equal(tbld_mesh_num_vertices(ctx, m), 8);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m), 12);
  assert_true(tbld_mesh_vertices(ctx, m)[0] == 0.0);
  assert_memory_equal(tbld_mesh_triangles(ctx, m), tt_cube_tri, sizeof tt_cube_tri);
  assert_memory_equal(tbld_mesh_labels(ctx, m), tt_cube_lab, sizeof tt_cube_lab);
  for (int f = 0; f < 12; f++) assert_int_equal(tbld_mesh_objects(ctx, m)[f], -1);
  tbld_mesh_free(m);
}

static void bad_arrays_are_refused(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = (tbld_mesh *)1;
  assert_int_equal(tbld_mesh_new(ctx, NULL, 3, NULL, 0, NULL, NULL, &m), TBLD_EINVAL);
  assert_null(m);
  assert_int_equal(tbld_mesh_new(ctx, tt_cube_xyz, 8, NULL, 2, NULL, NULL, &m), TBLD_EINVAL);
  assert_int_equal(tbld_mesh_new(ctx, tt_cube_xyz, 8, tt_cube_tri, 12, NULL, NULL, NULL), TBLD_EINVAL);
  /* a coordinate no place on Earth has (found by fuzzing: its bounding boxes overflowed the check) */
  double far[24];
  memcpy(far, tt_cube_xyz, sizeof far);
  far[7] = 1e300;
  assert_int_equal(tbld_mesh_new(ctx, far, 8, tt_cube_tri, 12, NULL, NULL, &m), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "vertex 2 has an absurd"));
  /* an empty mesh is fine */
  assert_int_equal(tbld_mesh_new(ctx, NULL, 0, NULL, 0, NULL, NULL, &m), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, m), 0);
  assert_null(tbld_mesh_vertices(ctx, m));
  double b[6];
  assert_int_equal(tbld_mesh_bbox(ctx, m, b), TBLD_EINVAL);
  tbld_mesh_free(m);
}

static void append_shifts_and_welds(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *a = tt_cube(ctx, 12), *b = tt_cube(ctx, 12), *ab = NULL, *w = NULL;
  assert_int_equal(tbld_mesh_append(ctx, a, b, 0, &ab), TBLD_OK);
  assert_int_equal(tbld_mesh_num_vertices(ctx, ab), 16);
  assert_int_equal(tbld_mesh_num_triangles(ctx, ab), 24);
  assert_int_equal(tbld_mesh_triangles(ctx, ab)[36], tt_cube_tri[0] + 8);
  assert_int_equal(tbld_mesh_labels(ctx, ab)[12 + 2], TBLD_LABEL_ROOF);
  assert_int_equal(tbld_mesh_objects(ctx, ab)[23], 7);
  /* welding the two coincident cubes gives back 8 vertices, faces kept (as duplicates) */
  assert_int_equal(tbld_mesh_append(ctx, ab, NULL, TBLD_APPEND_WELD, &w), TBLD_OK);
  assert_int_equal(tbld_mesh_num_vertices(ctx, w), 8);
  assert_int_equal(tbld_mesh_num_triangles(ctx, w), 24);
  assert_memory_equal(tbld_mesh_triangles(ctx, w) + 36, tt_cube_tri, 36 * sizeof(uint32_t));
  tbld_mesh_free(w);
  tbld_mesh_free(ab);
  assert_int_equal(tbld_mesh_append(ctx, a, b, 0x80, &ab), TBLD_EINVAL);
  assert_null(ab);
  tbld_mesh_free(a);
  tbld_mesh_free(b);
}

static void translate_moves_every_vertex(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *a = tt_cube(ctx, 12), *t = NULL;
  assert_int_equal(tbld_mesh_translate(ctx, a, 500000, 6000000, -10, &t), TBLD_OK);
  double b[6];
  assert_int_equal(tbld_mesh_bbox(ctx, t, b), TBLD_OK);
  assert_true(b[0] == 500000 && b[1] == 6000000 && b[2] == -10 && b[3] == 500001 && b[4] == 6000001 && b[5] == -9);
  tbld_mesh_free(t);
  assert_int_equal(tbld_mesh_translate(ctx, a, NAN, 0, 0, &t), TBLD_EINVAL);
  assert_null(t);
  tbld_mesh_free(a);
}

static void measures_of_the_cube(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  double area, fa[12], fn[36], vn[24];
  assert_int_equal(tbld_mesh_area(ctx, m, &area), TBLD_OK);
  assert_float_equal(area, 6.0, 1e-12);
  assert_int_equal(tbld_mesh_face_areas(ctx, m, fa, 11), TBLD_EBUFS);
  assert_int_equal(tbld_mesh_face_areas(ctx, m, fa, 12), TBLD_OK);
  for (int f = 0; f < 12; f++) assert_float_equal(fa[f], 0.5, 1e-12);
  assert_int_equal(tbld_mesh_face_normals(ctx, m, fn, 36), TBLD_OK);
  assert_float_equal(fn[2], -1.0, 1e-12);  /* bottom points down */
  assert_float_equal(fn[3 * 2 + 2], 1.0, 1e-12); /* top points up */
  assert_float_equal(fn[3 * 4 + 1], -1.0, 1e-12); /* y = 0 wall points to -y */
  assert_int_equal(tbld_mesh_vertex_normals(ctx, m, vn, 23), TBLD_EBUFS);
  assert_int_equal(tbld_mesh_vertex_normals(ctx, m, vn, 24), TBLD_OK);
  double s = 1 / sqrt(3.0);
  assert_float_equal(vn[0], -s, 1e-12);
  assert_float_equal(vn[1], -s, 1e-12);
  assert_float_equal(vn[2], -s, 1e-12);
  assert_float_equal(vn[3 * 6], s, 1e-12);
  tbld_mesh_free(m);
}

static void adjacency_of_closed_and_open_cube(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12), *o = NULL;
  int64_t adj[36];
  assert_int_equal(tbld_mesh_face_adjacency(ctx, m, adj, 36), TBLD_OK);
  for (int i = 0; i < 36; i++) {
    assert_true(adj[i] >= 0);
    /* the neighbour across edge (a, b) contains the edge reversed */
    const uint32_t *t = tt_cube_tri, a = t[i], b = t[i - i % 3 + (i % 3 + 1) % 3];
    const uint32_t *g = t + 3 * adj[i];
    int found = 0;
    for (int k = 0; k < 3; k++) found |= g[k] == b && g[(k + 1) % 3] == a;
    assert_true(found);
  }
  /* without the top (faces 2, 3): the open cube's top edges are borders */
  uint32_t tri[30];
  memcpy(tri, tt_cube_tri, 6 * sizeof *tri);
  memcpy(tri + 6, tt_cube_tri + 12, 24 * sizeof *tri);
  assert_int_equal(tbld_mesh_new(ctx, tt_cube_xyz, 8, tri, 10, NULL, NULL, &o), TBLD_OK);
  int64_t oadj[30];
  assert_int_equal(tbld_mesh_face_adjacency(ctx, o, oadj, 30), TBLD_OK);
  int borders = 0;
  for (int i = 0; i < 30; i++) borders += oadj[i] == TBLD_ADJ_BORDER;
  assert_int_equal(borders, 4);
  tbld_lists *loops = NULL;
  assert_int_equal(tbld_mesh_boundary_loops(ctx, o, &loops), TBLD_OK);
  assert_int_equal(tbld_lists_count(ctx, loops), 1);
  assert_int_equal(tbld_lists_size(ctx, loops, 0), 4);
  const uint32_t *l = tbld_lists_items(ctx, loops, 0);
  /* the walk follows the faces: 5 -> 4 -> 7 -> 6 -> 5, from any start */
  static const uint32_t next[8] = {0, 0, 0, 0, 7, 4, 5, 6};
  for (int i = 0; i < 4; i++) assert_int_equal(l[(i + 1) % 4], next[l[i]]);
  assert_null(tbld_lists_items(ctx, loops, 1));
  assert_int_equal(tbld_lists_size(ctx, loops, 1), 0);
  tbld_lists_free(loops);
  tbld_mesh_free(o);
  tbld_mesh_free(m);
}

static double bump(double x, double y) { return sin(x) * cos(y); }

static void terrain_loop_is_ccw_and_components_split(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 6, 4, bump);
  tbld_lists *loops = NULL, *comps = NULL;
  assert_int_equal(tbld_mesh_boundary_loops(ctx, g, &loops), TBLD_OK);
  assert_int_equal(tbld_lists_count(ctx, loops), 1);
  size_t n = tbld_lists_size(ctx, loops, 0);
  assert_int_equal(n, 2 * (5 + 3));
  const uint32_t *l = tbld_lists_items(ctx, loops, 0);
  const double *xyz = tbld_mesh_vertices(ctx, g);
  double area2 = 0;
  for (size_t i = 0; i < n; i++) {
    const double *p = xyz + 3 * l[i], *q = xyz + 3 * l[(i + 1) % n];
    area2 += p[0] * q[1] - q[0] * p[1];
  }
  assert_float_equal(area2 / 2, 5.0 * 3.0, 1e-9); /* counter-clockwise seen from above */
  tbld_lists_free(loops);
  /* two separate pieces: the grid and a cube far away */
  tbld_mesh *c = tt_cube(ctx, 12), *both = NULL;
  assert_int_equal(tbld_mesh_append(ctx, g, c, 0, &both), TBLD_OK);
  assert_int_equal(tbld_mesh_components(ctx, both, &comps), TBLD_OK);
  assert_int_equal(tbld_lists_count(ctx, comps), 2);
  assert_int_equal(tbld_lists_size(ctx, comps, 0), 30);
  assert_int_equal(tbld_lists_size(ctx, comps, 1), 12);
  assert_int_equal(tbld_lists_items(ctx, comps, 1)[0], 30);
  tbld_lists_free(comps);
  tbld_mesh_free(both);
  tbld_mesh_free(c);
  tbld_mesh_free(g);
}

static void locator_matches_brute_force(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 40, 30, bump);
  tbld_locator *loc = NULL;
  assert_int_equal(tbld_locator_new(ctx, g, &loc), TBLD_OK);
  srand(12345);
  for (int it = 0; it < 300; it++) {
    double p[3] = {-5 + 50.0 * rand() / RAND_MAX, -5 + 40.0 * rand() / RAND_MAX, -3 + 6.0 * rand() / RAND_MAX};
    uint32_t f;
    double q[3], d;
    assert_int_equal(tbld_locator_nearest(ctx, loc, p, &f, q, &d), TBLD_OK);
    assert_true(f < tbld_mesh_num_triangles(ctx, g));
    /* q is at distance d, and no vertex (a point of some face) is nearer than d */
    double dq = sqrt((q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]));
    assert_float_equal(dq, d, 1e-9);
    const double *xyz = tbld_mesh_vertices(ctx, g);
    for (size_t v = 0; v < tbld_mesh_num_vertices(ctx, g); v++) {
      double dv = sqrt((xyz[3 * v] - p[0]) * (xyz[3 * v] - p[0]) + (xyz[3 * v + 1] - p[1]) * (xyz[3 * v + 1] - p[1]) +
                       (xyz[3 * v + 2] - p[2]) * (xyz[3 * v + 2] - p[2]));
      assert_true(dv >= d - 1e-9);
    }
  }
  /* a point on the surface is at distance 0 from its own face */
  double on[3] = {10.75, 7.5, 0};
  uint32_t f;
  double d;
  /* on face (10,7)-(11,7)-(11,8): barycentric 0.25, 0.25, 0.5 */
  on[2] = bump(10, 7) + 0.25 * (bump(11, 7) - bump(10, 7)) + 0.5 * (bump(11, 8) - bump(10, 7));
  assert_int_equal(tbld_locator_nearest(ctx, loc, on, &f, NULL, &d), TBLD_OK);
  assert_true(d < 1e-12);
  assert_int_equal(f, 2 * (7 * 39 + 10));
  tbld_locator_free(loc);
  tbld_mesh *empty = NULL;
  assert_int_equal(tbld_mesh_new(ctx, NULL, 0, NULL, 0, NULL, NULL, &empty), TBLD_OK);
  assert_int_equal(tbld_locator_new(ctx, empty, &loc), TBLD_EINVAL);
  tbld_mesh_free(empty);
  tbld_mesh_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      TT(arrays_are_copied_and_viewed), TT(bad_arrays_are_refused), TT(append_shifts_and_welds),
      TT(translate_moves_every_vertex), TT(measures_of_the_cube), TT(adjacency_of_closed_and_open_cube),
      TT(terrain_loop_is_ccw_and_components_split), TT(locator_matches_brute_force),
  };
  return cmocka_run_group_tests_name("mesh", tests, NULL, NULL);
}
