/* Unit tests of simplification: the PCA plane fit against known planes, spreads and degenerate sets. */
#include <math.h>

#include "tbld_test.h"

static double tilted(double x, double y) { return 0.3 * x - 0.2 * y + 5; }

static void expect_normal(const tbld_plane *p, double nx, double ny, double nz, double tol) {
  double n = sqrt(nx * nx + ny * ny + nz * nz);
  if (fabs(p->normal[0] - nx / n) > tol || fabs(p->normal[1] - ny / n) > tol || fabs(p->normal[2] - nz / n) > tol)
    fail_msg("normal %.17g %.17g %.17g, want %.17g %.17g %.17g", p->normal[0], p->normal[1], p->normal[2], nx / n,
             ny / n, nz / n);
}

/* A tilted grid: its own plane, exactly, and the same 5e6 m away (centred before squaring). */
static void known_plane(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 50, 40, tilted), *far = NULL;
  tbld_plane p;
  assert_int_equal(tbld_mesh_fit_plane(ctx, g, NULL, 0, &p), TBLD_OK);
  expect_normal(&p, -0.3, 0.2, 1, 1e-12);
  assert_true(p.rms < 1e-9 && p.max_dist < 1e-9);
  double area = sqrt(1 + 0.09 + 0.04) * 49 * 39;
  assert_true(fabs(p.area - area) < 1e-9 * area);
  assert_true(fabs(p.point[0] - 24.5) < 1e-9 && fabs(p.point[1] - 19.5) < 1e-9 && fabs(p.point[2] - tilted(24.5, 19.5)) < 1e-9);
  assert_int_equal(tbld_mesh_translate(ctx, g, 512345.0, 5412345.0, 1000.0, &far), TBLD_OK);
  assert_int_equal(tbld_mesh_fit_plane(ctx, far, NULL, 0, &p), TBLD_OK);
  expect_normal(&p, -0.3, 0.2, 1, 1e-9);
  assert_true(p.rms < 1e-6 && p.max_dist < 1e-6);
  assert_true(fabs(p.area - area) < 1e-9 * area);
  tbld_mesh_free(far), tbld_mesh_free(g);
}

/* A 4 x 1 rectangle: the spreads of a uniform rectangle, w^2/12 and h^2/12; one triangle; orientation. */
static void spreads_single_face_and_side(void **state) {
  tbld_context *ctx = *state;
  const double xyz[12] = {0, 0, 0, 4, 0, 0, 4, 1, 0, 0, 1, 0};
  const uint32_t up[6] = {0, 1, 2, 0, 2, 3}, down[6] = {0, 2, 1, 0, 3, 2};
  tbld_mesh *m = NULL, *d = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 4, up, 2, NULL, NULL, &m), TBLD_OK);
  assert_int_equal(tbld_mesh_new(ctx, xyz, 4, down, 2, NULL, NULL, &d), TBLD_OK);
  tbld_plane p;
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, NULL, 0, &p), TBLD_OK);
  expect_normal(&p, 0, 0, 1, 1e-15);
  assert_true(fabs(p.spread[0]) < 1e-15);
  assert_true(fabs(p.spread[1] - 1.0 / 12) < 1e-14 && fabs(p.spread[2] - 16.0 / 12) < 1e-14);
  assert_true(fabs(p.area - 4) < 1e-14);
  assert_int_equal(tbld_mesh_fit_plane(ctx, d, NULL, 0, &p), TBLD_OK);
  expect_normal(&p, 0, 0, -1, 1e-15); /* the side the faces face */
  const uint32_t one = 1;
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, &one, 1, &p), TBLD_OK); /* triangle 0 2 3 */
  expect_normal(&p, 0, 0, 1, 1e-15);
  assert_true(fabs(p.point[0] - 4.0 / 3) < 1e-15 && fabs(p.point[1] - 2.0 / 3) < 1e-15);
  assert_true(fabs(p.area - 2) < 1e-15);
  tbld_mesh_free(m), tbld_mesh_free(d);
}

/* A unit cube is no plane: its surface spreads alike along every axis (5/36 m^2). */
static void not_flat(void **state) {
  tbld_context *ctx = *state;
  const double xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  const uint32_t tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tri, 12, NULL, NULL, &m), TBLD_OK);
  tbld_plane p;
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, NULL, 0, &p), TBLD_OK);
  /* per axis: 2 faces at +-1/2 (variance 1/4) and 4 faces spanning it (1/12): (2/4 + 4/12) / 6 = 5/36 */
  for (int k = 0; k < 3; k++) assert_true(fabs(p.spread[k] - 5.0 / 36) < 1e-12);
  assert_true(fabs(p.rms - sqrt(5.0 / 36)) < 1e-12);
  assert_true(p.max_dist >= 0.5 - 1e-12 && p.max_dist <= sqrt(3) / 2 + 1e-12); /* the plane runs through the centre */
  tbld_mesh_free(m);
}

/* No plane for faces without area or along one line; bad arguments. */
static void degenerate_sets(void **state) {
  tbld_context *ctx = *state;
  const double xyz[12] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3};
  const uint32_t tri[6] = {0, 1, 2, 1, 2, 3};
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 4, tri, 2, NULL, NULL, &m), TBLD_OK);
  tbld_plane p;
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, NULL, 0, &p), TBLD_EDEGENERATE);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "no plane"));
  const uint32_t bad = 7;
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, &bad, 1, &p), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "face 7"));
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, &bad, 0, &p), TBLD_EDEGENERATE); /* an empty set */
  assert_int_equal(tbld_mesh_fit_plane(ctx, NULL, NULL, 0, &p), TBLD_EINVAL);
  assert_int_equal(tbld_mesh_fit_plane(ctx, m, NULL, 0, NULL), TBLD_EINVAL);
  tbld_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(known_plane), TT(spreads_single_face_and_side), TT(not_flat), TT(degenerate_sets)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
