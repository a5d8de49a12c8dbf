/* Unit tests of simplification: the PCA plane fit against known planes, spreads and degenerate sets. */
#include <math.h>

#include "tbld_test.h"

static double tilted(double x, double y) { return 0.3 * x - 0.2 * y + 5; }
static double flat(double x, double y) { (void)x, (void)y; return 0; }
static double bumps(double x, double y) { return 3 * sin(0.3 * x) + 2 * cos(0.2 * y); }

/* The unit cube [0, 1]^3, normals outward. */
static tbld_mesh *unit_cube(tbld_context *ctx) {
  const double xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
  const uint32_t tri[36] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                            1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tri, 12, NULL, NULL, &m), TBLD_OK);
  return m;
}

/* A flat 20 x 20 grid with a 3 x 3 hole in its middle; labelled: the strip x < 4 is ROOF, the rest TERRAIN. */
static tbld_mesh *holed_grid(tbld_context *ctx, int labelled) {
  tbld_mesh *g = tt_grid(ctx, 20, 20, flat), *m = NULL;
  size_t nt = tbld_mesh_num_triangles(ctx, g), keep = 0;
  uint32_t *tri = malloc(3 * nt * sizeof *tri);
  uint8_t *lab = malloc(nt);
  assert_true(tri && lab);
  const double *v = tbld_mesh_vertices(ctx, g);
  for (size_t f = 0; f < nt; f++) {
    const uint32_t *q = tbld_mesh_triangles(ctx, g) + 3 * f;
    double cx = (v[3 * q[0]] + v[3 * q[1]] + v[3 * q[2]]) / 3, cy = (v[3 * q[0] + 1] + v[3 * q[1] + 1] + v[3 * q[2] + 1]) / 3;
    if (cx > 8 && cx < 11 && cy > 8 && cy < 11) continue;
    memcpy(tri + 3 * keep, q, 3 * sizeof *q);
    lab[keep++] = cx < 4 ? TBLD_LABEL_ROOF : TBLD_LABEL_TERRAIN;
  }
  assert_int_equal(tbld_mesh_new(ctx, v, tbld_mesh_num_vertices(ctx, g), tri, keep, labelled ? lab : NULL, NULL, &m),
                   TBLD_OK);
  free(tri), free(lab);
  tbld_mesh_free(g);
  return m;
}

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
  tbld_mesh *m = unit_cube(ctx);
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

/* Twice the signed area of a contour about the polygon's normal. */
static double contour_area(tbld_context *ctx, const tbld_mesh *m, const uint32_t *v, size_t n, const double *nrm) {
  const double *xyz = tbld_mesh_vertices(ctx, m);
  double s[3] = {0, 0, 0};
  for (size_t i = 0; i < n; i++) {
    const double *a = xyz + 3 * (size_t)v[i], *b = xyz + 3 * (size_t)v[(i + 1) % n];
    s[0] += a[1] * b[2] - a[2] * b[1], s[1] += a[2] * b[0] - a[0] * b[2], s[2] += a[0] * b[1] - a[1] * b[0];
  }
  return s[0] * nrm[0] + s[1] * nrm[1] + s[2] * nrm[2];
}

/* Every face in exactly one polygon; each polygon one label (and object), within dist_tol of its plane, its
 * outer contour counter-clockwise and its holes clockwise. Returns the polygon count. */
static size_t expect_partition(tbld_context *ctx, const tbld_mesh *m, const tbld_polyset *ps, double dist_tol) {
  size_t nt = tbld_mesh_num_triangles(ctx, m), np = tbld_polyset_count(ctx, ps), seen = 0, contours = 0;
  int *owner = calloc(nt, sizeof *owner);
  assert_non_null(owner);
  for (size_t i = 0; i < np; i++) {
    tbld_polygon_info info;
    assert_int_equal(tbld_polyset_polygon(ctx, ps, i, &info), TBLD_OK);
    assert_true(info.plane.max_dist <= dist_tol / 2 + 1e-12); /* half for the plane, half for the chains */
    size_t n = 0;
    const uint32_t *f = tbld_polyset_faces(ctx, ps, i, &n);
    assert_int_equal(n, info.faces);
    for (size_t k = 0; k < n; k++) {
      assert_int_equal(owner[f[k]]++, 0);
      assert_int_equal(tbld_mesh_labels(ctx, m)[f[k]], info.label);
      assert_int_equal(tbld_mesh_objects(ctx, m)[f[k]], info.object);
    }
    seen += n;
    assert_true(info.contours >= 1);
    for (size_t k = 0; k < info.contours; k++) {
      size_t nv = 0;
      const uint32_t *v = tbld_polyset_contour(ctx, ps, i, k, &nv);
      assert_true(nv >= 3);
      double a = contour_area(ctx, m, v, nv, info.plane.normal);
      if (k == 0) assert_true(a > 0);
      else assert_true(a < 0);
    }
    contours += info.contours;
  }
  assert_int_equal(seen, nt);
  assert_int_equal(contours, tbld_polyset_num_contours(ctx, ps));
  free(owner);
  return np;
}

/* A cube: six squares of two faces, each edge of the cube in two contours, sharing its vertices. */
static void cluster_cube(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = unit_cube(ctx);
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, m, NULL, &ps), TBLD_OK);
  assert_int_equal(expect_partition(ctx, m, ps, 0.1), 6);
  assert_int_equal(tbld_polyset_num_contours(ctx, ps), 6);
  int edge[8][8] = {{0}};
  for (size_t i = 0; i < 6; i++) {
    size_t n = 0;
    const uint32_t *v = tbld_polyset_contour(ctx, ps, i, 0, &n);
    assert_int_equal(n, 4);
    for (size_t k = 0; k < 4; k++) edge[v[k]][v[(k + 1) % 4]]++;
  }
  for (int a = 0; a < 8; a++) /* each of the 12 edges once each way */
    for (int b = 0; b < 8; b++) assert_int_equal(edge[a][b], edge[b][a]);
  size_t dummy;
  assert_null(tbld_polyset_contour(ctx, ps, 0, 1, &dummy));
  assert_null(tbld_polyset_faces(ctx, ps, 6, &dummy));
  tbld_polygon_info info;
  assert_int_equal(tbld_polyset_polygon(ctx, ps, 6, &info), TBLD_EINVAL);
  tbld_polyset_free(ps), tbld_mesh_free(m);
}

/* A flat grid with a square hole: one polygon, its border counter-clockwise, the hole clockwise; labels
 * keep apart what is coplanar; a bumpy grid stays within dist_tol of each plane. */
static void cluster_grid_hole_labels_bumps(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *holed = holed_grid(ctx, 0), *labelled = holed_grid(ctx, 1);
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, holed, NULL, &ps), TBLD_OK);
  assert_int_equal(expect_partition(ctx, holed, ps, 0.1), 1);
  tbld_polygon_info info;
  assert_int_equal(tbld_polyset_polygon(ctx, ps, 0, &info), TBLD_OK);
  assert_int_equal(info.contours, 2);
  size_t n = 0;
  tbld_polyset_contour(ctx, ps, 0, 0, &n);
  assert_int_equal(n, 4 * 19);
  tbld_polyset_contour(ctx, ps, 0, 1, &n);
  assert_int_equal(n, 4 * 3);
  tbld_polyset_free(ps);
  assert_int_equal(tbld_mesh_cluster(ctx, labelled, NULL, &ps), TBLD_OK);
  assert_int_equal(expect_partition(ctx, labelled, ps, 0.1), 2);
  tbld_polyset_free(ps);
  tbld_mesh *b = tt_grid(ctx, 60, 50, bumps);
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  o.dist_tol = 0.5, o.angle_tol = 20;
  assert_int_equal(tbld_mesh_cluster(ctx, b, &o, &ps), TBLD_OK);
  size_t np = expect_partition(ctx, b, ps, 0.5);
  assert_true(np > 1 && np < tbld_mesh_num_triangles(ctx, b) / 4);
  tbld_polyset_free(ps);
  o.dist_tol = -1;
  assert_int_equal(tbld_mesh_cluster(ctx, b, &o, &ps), TBLD_EINVAL);
  assert_null(ps);
  tbld_mesh_free(b), tbld_mesh_free(labelled), tbld_mesh_free(holed);
}

/* The clusters triangulated again: valid, the same borders and area (flat parts), fewer faces, labels kept. */
static void expect_retriangulated(tbld_context *ctx, const tbld_mesh *m, const tbld_cluster_options *o, int flat,
                                  size_t max_faces) {
  tbld_polyset *ps = NULL;
  tbld_mesh *t = NULL;
  tbld_simplify_report rep = TBLD_SIMPLIFY_REPORT_INIT;
  rep.kept = 99;
  assert_int_equal(tbld_mesh_cluster(ctx, m, o, &ps), TBLD_OK);
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, NULL, &t, &rep), TBLD_OK);
  assert_int_equal(rep.kept, 0);
  tbld_check_report a = TBLD_CHECK_REPORT_INIT, b = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &a), TBLD_OK);
  assert_int_equal(tbld_mesh_check(ctx, t, NULL, &b), TBLD_OK);
  assert_true(b.valid);
  assert_int_equal(b.boundary_loops, a.boundary_loops);
  assert_int_equal(b.components, a.components);
  assert_int_equal(b.closed, a.closed);
  if (flat) assert_true(fabs(b.area - a.area) <= 1e-9 * a.area);
  assert_true(tbld_mesh_num_triangles(ctx, t) <= max_faces);
  size_t n = tbld_mesh_num_triangles(ctx, t);
  for (size_t f = 0; f < n; f++) /* each new face carries a label its polygon's faces had */
    assert_true(tbld_mesh_labels(ctx, t)[f] == TBLD_LABEL_UNKNOWN || tbld_mesh_labels(ctx, t)[f] == TBLD_LABEL_ROOF ||
                tbld_mesh_labels(ctx, t)[f] == TBLD_LABEL_TERRAIN);
  tbld_mesh_free(t), t = NULL;
  tbld_mesh *other = tt_grid(ctx, 3, 3, flat ? NULL : bumps);
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, other, NULL, &t, NULL), TBLD_EINVAL); /* not its mesh */
  assert_null(t);
  tbld_mesh_free(other);
  tbld_polyset_free(ps), tbld_mesh_free(t);
}

static void triangulate_cube_grid_bumps(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *cube = unit_cube(ctx), *holed = holed_grid(ctx, 1);
  expect_retriangulated(ctx, cube, NULL, 1, 12);
  expect_retriangulated(ctx, holed, NULL, 1, 200); /* from 700: the 88 contour points only */
  /* the straight chain between the ROOF strip and the TERRAIN keeps only its ends (on the border, which
   * stays whole): no vertex left on x = 4 inside */
  tbld_polyset *ps = NULL;
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, holed, NULL, &ps), TBLD_OK);
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, holed, NULL, &t, NULL), TBLD_OK);
  const double *w = tbld_mesh_vertices(ctx, t);
  size_t inner = 0, border = 0;
  for (size_t k = 0; k < tbld_mesh_num_vertices(ctx, t); k++) {
    inner += w[3 * k] == 4 && w[3 * k + 1] > 0 && w[3 * k + 1] < 19;
    border += w[3 * k] == 0 || w[3 * k] == 19 || w[3 * k + 1] == 0 || w[3 * k + 1] == 19;
  }
  assert_int_equal(inner, 0);
  assert_int_equal(border, 4 * 19);
  tbld_polyset_free(ps), tbld_mesh_free(t);
  tbld_mesh *b = tt_grid(ctx, 60, 50, bumps);
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  o.dist_tol = 0.5, o.angle_tol = 20;
  expect_retriangulated(ctx, b, &o, 0, tbld_mesh_num_triangles(ctx, b));
  tbld_mesh_free(b), tbld_mesh_free(holed), tbld_mesh_free(cube);
}

/* A tolerance per label: on a bumpy grid half ROOF (0.05 m) and half TERRAIN (1 m), each polygon within half
 * its own label's tolerance, the roofs cut into far more polygons; a negative one refused. */
static void label_tolerances(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 40, 40, bumps), *m = NULL;
  size_t nt = tbld_mesh_num_triangles(ctx, g);
  uint8_t *lab = malloc(nt);
  assert_non_null(lab);
  const double *v = tbld_mesh_vertices(ctx, g);
  for (size_t f = 0; f < nt; f++) lab[f] = v[3 * tbld_mesh_triangles(ctx, g)[3 * f]] < 19.5 ? TBLD_LABEL_ROOF : TBLD_LABEL_TERRAIN;
  assert_int_equal(tbld_mesh_new(ctx, v, tbld_mesh_num_vertices(ctx, g), tbld_mesh_triangles(ctx, g), nt, lab, NULL, &m),
                   TBLD_OK);
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  o.dist_tol = 1, o.angle_tol = 30, o.label_tol[TBLD_LABEL_ROOF] = 0.05, o.terrain_tin = 0; /* planes only */
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, m, &o, &ps), TBLD_OK);
  size_t n[2] = {0, 0};
  for (size_t i = 0; i < tbld_polyset_count(ctx, ps); i++) {
    tbld_polygon_info info;
    assert_int_equal(tbld_polyset_polygon(ctx, ps, i, &info), TBLD_OK);
    int roof = info.label == TBLD_LABEL_ROOF;
    assert_true(info.plane.max_dist <= (roof ? 0.025 : 0.5) + 1e-12);
    n[roof]++;
  }
  assert_true(n[1] > 3 * n[0]);
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, NULL, &t, NULL), TBLD_OK);
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, t, NULL, &r), TBLD_OK);
  assert_true(r.valid && r.boundary_loops == 1);
  tbld_polyset_free(ps), ps = NULL;
  o.label_tol[TBLD_LABEL_TERRAIN] = -1;
  assert_int_equal(tbld_mesh_cluster(ctx, m, &o, &ps), TBLD_EINVAL);
  assert_null(ps);
  free(lab);
  tbld_mesh_free(t), tbld_mesh_free(m), tbld_mesh_free(g);
}

/* Three faces on one edge: refused, naming the edge. */
static void cluster_refuses_nonmanifold(void **state) {
  tbld_context *ctx = *state;
  const double xyz[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
  const uint32_t tri[9] = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 5, tri, 3, NULL, NULL, &m), TBLD_OK);
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, m, NULL, &ps), TBLD_ENONMANIFOLD);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "edge (0, 1) has 3 faces"));
  assert_null(ps);
  tbld_mesh_free(m);
}

/* A mesh like g with every face labelled lab. */
static tbld_mesh *relabelled(tbld_context *ctx, const tbld_mesh *g, uint8_t lab) {
  size_t nt = tbld_mesh_num_triangles(ctx, g);
  uint8_t *l = malloc(nt);
  assert_non_null(l);
  memset(l, lab, nt);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, tbld_mesh_vertices(ctx, g), tbld_mesh_num_vertices(ctx, g),
                                 tbld_mesh_triangles(ctx, g), nt, l, NULL, &m), TBLD_OK);
  free(l);
  return m;
}

/* Height of surface m (a height field) at (x, y), by brute force over its faces; NAN outside. */
static double height_at(tbld_context *ctx, const tbld_mesh *m, double x, double y) {
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++) {
    const double *a = v + 3 * t[3 * f], *b = v + 3 * t[3 * f + 1], *c = v + 3 * t[3 * f + 2];
    double d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
    double l1 = ((x - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (y - a[1])) / d;
    double l2 = ((b[0] - a[0]) * (y - a[1]) - (x - a[0]) * (b[1] - a[1])) / d;
    if (l1 >= -1e-12 && l2 >= -1e-12 && l1 + l2 <= 1 + 1e-12) return a[2] + l1 * (b[2] - a[2]) + l2 * (c[2] - a[2]);
  }
  return NAN;
}

/* Largest vertical distance from the vertices of a to surface b. */
static double vertical_gap(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b) {
  double worst = 0;
  const double *v = tbld_mesh_vertices(ctx, a);
  for (size_t k = 0; k < tbld_mesh_num_vertices(ctx, a); k++) {
    double z = height_at(ctx, b, v[3 * k], v[3 * k + 1]);
    assert_false(isnan(z));
    worst = fmax(worst, fabs(z - v[3 * k + 2]));
  }
  return worst;
}

/* Terrain as one height field polygon, a greedy TIN: the same border, far fewer faces, each surface within the
 * tolerance of the other vertically (checked here at both meshes' vertices by brute force), as reported. */
static void terrain_tin(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *g = tt_grid(ctx, 40, 40, bumps), *m = relabelled(ctx, g, TBLD_LABEL_TERRAIN), *t = NULL;
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  o.dist_tol = 0.4;
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, m, &o, &ps), TBLD_OK);
  assert_int_equal(tbld_polyset_count(ctx, ps), 1);
  tbld_polygon_info info;
  assert_int_equal(tbld_polyset_polygon(ctx, ps, 0, &info), TBLD_OK);
  assert_true(info.heightfield && info.plane.normal[2] == 1 && info.contours == 1);
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, NULL, &t, &r), TBLD_OK);
  assert_true(r.heightfields == 1 && r.kept == 0 && r.faces_in == tbld_mesh_num_triangles(ctx, m));
  assert_true(r.faces_out == tbld_mesh_num_triangles(ctx, t) && r.faces_out < r.faces_in / 4);
  assert_true(r.tin_max_err <= 0.4);
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, t, NULL, &c), TBLD_OK);
  assert_true(c.valid && c.boundary_loops == 1 && c.components == 1);
  assert_true(vertical_gap(ctx, m, t) <= 0.4 + 1e-9);
  assert_true(vertical_gap(ctx, t, m) <= 1e-9); /* the TIN's vertices are the grid's own */
  for (size_t f = 0; f < r.faces_out; f++) assert_int_equal(tbld_mesh_labels(ctx, t)[f], TBLD_LABEL_TERRAIN);
  tbld_mesh_free(t), t = NULL;
  /* refined to 20 degrees (in plan): the new points lie on the TIN, so still within the tolerance */
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  q.min_angle = 20;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, &q, &t, &r), TBLD_OK);
  assert_true(r.steiner > 0 && r.tin_max_err <= 0.4);
  assert_true(vertical_gap(ctx, m, t) <= 0.4 + 1e-9);
  assert_true(vertical_gap(ctx, t, m) <= 0.4 + 1e-9);
  tbld_mesh_free(t), t = NULL;
  tbld_polyset_free(ps), ps = NULL;
  /* planes instead: more faces for the same tolerance */
  o.terrain_tin = 0;
  assert_int_equal(tbld_mesh_cluster(ctx, m, &o, &ps), TBLD_OK);
  tbld_simplify_report p = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, NULL, &t, &p), TBLD_OK);
  assert_true(p.heightfields == 0 && p.faces_out > r.faces_out);
  tbld_polyset_free(ps), tbld_mesh_free(t), tbld_mesh_free(m), tbld_mesh_free(g);
}

/* Seeded random heights (a rough terrain, 0 to 2 m) on a 30 x 30 grid, labelled terrain: valid, the same border, each surface within the tolerance of the other vertically at
 * both meshes' vertices, with and without refinement to 20 degrees. */
static unsigned lcg = 12345;
static double rough(double x, double y) {
  (void)x, (void)y;
  lcg = lcg * 1103515245u + 12345u;
  return 2.0 * (double)((lcg >> 8) & 0xffff) / 65535.0;
}
static void seeded_random_terrain(void **state) {
  tbld_context *ctx = *state;
  lcg = 12345;
  tbld_mesh *g = tt_grid(ctx, 30, 30, rough), *m = relabelled(ctx, g, TBLD_LABEL_TERRAIN), *t = NULL;
  tbld_cluster_options o = TBLD_CLUSTER_OPTIONS_INIT;
  o.dist_tol = 1.0;
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, m, &o, &ps), TBLD_OK);
  for (int quality = 0; quality < 2; quality++) {
    tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
    q.min_angle = quality ? 20 : 0;
    tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
    assert_int_equal(tbld_polyset_triangulate(ctx, ps, m, &q, &t, &r), TBLD_OK);
    tbld_check_report c = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, t, NULL, &c), TBLD_OK);
    assert_true(c.valid && c.boundary_loops == 1 && c.components == 1);
    assert_true(r.faces_out < r.faces_in);
    assert_true(vertical_gap(ctx, m, t) <= 1.0 + 1e-9);
    assert_true(vertical_gap(ctx, t, m) <= 1.0 + 1e-9);
    tbld_mesh_free(t), t = NULL;
  }
  tbld_polyset_free(ps), tbld_mesh_free(m), tbld_mesh_free(g);
}

/* Smallest angle (degrees, in 3D) of the faces of m. */
static double smallest_angle(tbld_context *ctx, const tbld_mesh *m) {
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  double best = 180;
  for (size_t f = 0; f < tbld_mesh_num_triangles(ctx, m); f++)
    for (int k = 0; k < 3; k++) {
      const double *a = v + 3 * t[3 * f + k], *b = v + 3 * t[3 * f + (k + 1) % 3], *c = v + 3 * t[3 * f + (k + 2) % 3];
      double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
      double d = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
      double x[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      best = fmin(best, atan2(sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), d) * 180 / 3.14159265358979323846);
    }
  return best;
}

/* Longest edge of m. */
static double longest_edge(tbld_context *ctx, const tbld_mesh *m) {
  const double *v = tbld_mesh_vertices(ctx, m);
  const uint32_t *t = tbld_mesh_triangles(ctx, m);
  double best = 0;
  for (size_t k = 0; k < 3 * tbld_mesh_num_triangles(ctx, m); k++) {
    const double *a = v + 3 * t[k], *b = v + 3 * t[k - k % 3 + (k + 1) % 3];
    best = fmax(best, sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2])));
  }
  return best;
}

/* A tall thin box (1 x 1 x 12): its sides' two triangles have 4.8 degree angles; refined to 20 degrees, with
 * the points on the shared vertical edges in both sides' faces: closed, valid (no T-junction), every angle at
 * least 20 degrees as measured here, as reported. tbld_mesh_simplify does the same in one call; bad options. */
static void quality_refinement(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *cube = unit_cube(ctx), *box = NULL, *t = NULL;
  double xyz[24];
  memcpy(xyz, tbld_mesh_vertices(ctx, cube), sizeof xyz);
  for (int k = 0; k < 8; k++) xyz[3 * k + 2] *= 12;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tbld_mesh_triangles(ctx, cube), 12, NULL, NULL, &box), TBLD_OK);
  assert_true(smallest_angle(ctx, box) < 5);
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, box, NULL, &ps), TBLD_OK);
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  q.min_angle = 20;
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, box, &q, &t, &r), TBLD_OK);
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, t, NULL, &c), TBLD_OK);
  assert_true(c.valid && c.closed && c.components == 1);
  assert_true(fabs(c.signed_volume - 12) < 1e-9);
  assert_true(r.steiner > 0 && r.below_min_angle == 0 && r.min_angle >= 20);
  assert_true(smallest_angle(ctx, t) >= 20 - 1e-9);
  tbld_mesh_free(t), t = NULL;
  q.min_angle = 40; /* too much */
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, box, &q, &t, NULL), TBLD_EINVAL);
  q.min_angle = 20, q.max_edge = NAN;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, box, &q, &t, NULL), TBLD_EINVAL);
  assert_null(t);
  q.max_edge = 1; /* a longest edge too: the 12 m edges cut in 16 */
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, box, &q, &t, &r), TBLD_OK);
  assert_true(tbld_mesh_check(ctx, t, NULL, &c) == TBLD_OK && c.valid && c.closed);
  assert_true(longest_edge(ctx, t) <= 1 + 1e-9);
  tbld_mesh_free(t), t = NULL;
  q.max_edge = 0;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q}; /* one call */
  assert_int_equal(tbld_mesh_simplify(ctx, box, &so, &t, &r), TBLD_OK);
  assert_true(smallest_angle(ctx, t) >= 20 - 1e-9 && r.polygons == 6);
  tbld_mesh_free(t), t = NULL;
  so.version = 99;
  assert_int_equal(tbld_mesh_simplify(ctx, box, &so, &t, NULL), TBLD_EINVAL);
  tbld_mesh *empty = NULL;
  assert_int_equal(tbld_mesh_new(ctx, NULL, 0, NULL, 0, NULL, NULL, &empty), TBLD_OK);
  assert_int_equal(tbld_mesh_simplify(ctx, empty, NULL, &t, NULL), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "empty"));
  assert_null(t);
  tbld_mesh_free(empty), tbld_polyset_free(ps), tbld_mesh_free(box), tbld_mesh_free(cube);
}

/* Slabs 10 x 10 m, refined to 20 degrees with the default tolerance (0.1 m): 2 cm thick, the sides are strips
 * narrower than the tolerance, whose slivers are reported rather than mended (cutting their long edges again
 * and again would cut the top and bottom too); 0.5 m thick, the sides are refined and nothing is left below. */
static void narrow_strips_are_reported(void **state) {
  tbld_context *ctx = *state;
  for (int thick = 0; thick < 2; thick++) {
    tbld_mesh *cube = unit_cube(ctx), *slab = NULL, *t = NULL;
    double xyz[24];
    memcpy(xyz, tbld_mesh_vertices(ctx, cube), sizeof xyz);
    for (int k = 0; k < 8; k++) xyz[3 * k] *= 10, xyz[3 * k + 1] *= 10, xyz[3 * k + 2] *= thick ? 0.5 : 0.02;
    assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tbld_mesh_triangles(ctx, cube), 12, NULL, NULL, &slab), TBLD_OK);
    tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
    tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q};
    q.min_angle = 20;
    tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
    assert_int_equal(tbld_mesh_simplify(ctx, slab, &so, &t, &r), TBLD_OK);
    tbld_check_report c = TBLD_CHECK_REPORT_INIT;
    assert_int_equal(tbld_mesh_check(ctx, t, NULL, &c), TBLD_OK);
    assert_true(c.valid && c.closed && c.components == 1);
    assert_true(fabs(c.signed_volume - 100 * (thick ? 0.5 : 0.02)) < 1e-9);
    if (thick) {
      assert_true(r.below_min_angle == 0 && smallest_angle(ctx, t) >= 20 - 1e-9);
      assert_true(r.slivers == 0 && r.slivers_forced == 0);
    } else { /* 12 faces in: the sides stay two slivers each (forced: 2 cm strips), the squares barely change */
      assert_true(r.below_min_angle >= 8 && r.min_angle < 1);
      assert_true(r.slivers == 0 && r.slivers_forced >= 8);
      assert_true(tbld_mesh_num_triangles(ctx, t) <= 40);
    }
    tbld_mesh_free(t), tbld_mesh_free(slab), tbld_mesh_free(cube);
  }
}

/* A box of x by y by z metres from the unit cube. */
static tbld_mesh *box_of(tbld_context *ctx, double x, double y, double z) {
  tbld_mesh *cube = unit_cube(ctx), *b = NULL;
  double xyz[24];
  memcpy(xyz, tbld_mesh_vertices(ctx, cube), sizeof xyz);
  for (int k = 0; k < 8; k++) xyz[3 * k] *= x, xyz[3 * k + 1] *= y, xyz[3 * k + 2] *= z;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 8, tbld_mesh_triangles(ctx, cube), 12, NULL, NULL, &b), TBLD_OK);
  tbld_mesh_free(cube);
  return b;
}

/* Faces of m with an angle below TBLD_SLIVER_DEG in 3D. */
static size_t count_slivers(tbld_context *ctx, const tbld_mesh *m) {
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, m, NULL, &c), TBLD_OK);
  assert_true(c.valid);
  return (size_t)c.slivers;
}

/* The default quality is 1 degree: a slab 30 x 10 x 0.3 m has sides 0.3 m high (above the 0.1 m tolerance)
 * whose two faces each are 0.57 degree needles (the 10 m sides: 1.7 degrees); by default they are cut until no face is below 1 degree, and
 * the report counts none. Without refinement they stay, and the report counts them as not forced. */
static void default_quality_has_no_slivers(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *slab = box_of(ctx, 30, 10, 0.3), *t = NULL;
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q};
  assert_true(q.min_angle == 1.0);
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_mesh_simplify(ctx, slab, &so, &t, &r), TBLD_OK);
  assert_true(smallest_angle(ctx, t) >= 1 - 1e-9 && count_slivers(ctx, t) == 0);
  assert_true(r.slivers == 0 && r.slivers_forced == 0);
  tbld_mesh_free(t), t = NULL;
  q.min_angle = 0;
  assert_int_equal(tbld_mesh_simplify(ctx, slab, &so, &t, &r), TBLD_OK);
  assert_true(smallest_angle(ctx, t) < 1 && count_slivers(ctx, t) == 4); /* the two 30 m sides */
  assert_true(r.slivers == 4 && r.slivers_forced == 0);
  tbld_mesh_free(t), tbld_mesh_free(slab);
}

/* A terrain strip 10 x 0.3 m rising 20 m per metre: in plan its faces are fine (16.7 degrees), in 3D needles of
 * 0.86 degree. The TIN is refined for its angles in 3D too: by default none is left below 1 degree; without
 * refinement they are counted. */
static void steep_tin_refined_in_3d(void **state) {
  tbld_context *ctx = *state;
  double xyz[66];
  uint32_t tri[60];
  for (int j = 0; j < 2; j++)
    for (int i = 0; i < 11; i++) xyz[3 * (11 * j + i)] = i, xyz[3 * (11 * j + i) + 1] = 0.3 * j, xyz[3 * (11 * j + i) + 2] = 20.0 * i;
  uint8_t lab[20];
  for (uint32_t i = 0; i < 10; i++) {
    uint32_t q[6] = {i, i + 1, i + 12, i, i + 12, i + 11};
    memcpy(tri + 6 * i, q, sizeof q);
    lab[2 * i] = lab[2 * i + 1] = TBLD_LABEL_TERRAIN;
  }
  tbld_mesh *m = NULL, *t = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, 22, tri, 20, lab, NULL, &m), TBLD_OK);
  assert_true(smallest_angle(ctx, m) < 1);
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q};
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_mesh_simplify(ctx, m, &so, &t, &r), TBLD_OK);
  assert_true(r.heightfields == 1);
  assert_true(smallest_angle(ctx, t) >= 1 - 1e-9 && r.slivers == 0);
  assert_true(fabs(vertical_gap(ctx, t, m)) < 1e-6); /* still the same plane */
  tbld_mesh_free(t), t = NULL;
  q.min_angle = 0;
  assert_int_equal(tbld_mesh_simplify(ctx, m, &so, &t, &r), TBLD_OK);
  assert_true(smallest_angle(ctx, t) < 1 && r.slivers > 0);
  tbld_mesh_free(t), tbld_mesh_free(m);
}

/* The wall of the two tests below: 12 vertices, 20 faces. */
static const double wall_xyz[] = {0, 0, 0, 10, 0, 0, 10, 0, 10, 0, 0, 10, 0, 0.15, 0, 10, 0.15, 0, 10, 0.15, 10, 0, 0.15,
                                  10, 5, 0, 10, 4, 0, 8, 6, 0, 8, 5, -0.5, 8.7};
static const uint32_t wall_tri[] = {0, 1, 10, 1, 2, 10, 2, 8, 10, 0, 10, 9, 0, 9, 3, 9, 8, 3, 8, 9, 11, 9, 10, 11, 10, 8,
                                    11, 4, 6, 5, 4, 7, 6, 0, 7, 4, 0, 3, 7, 1, 6, 2, 1, 5, 6, 0, 5, 1, 0, 4, 5, 3, 8, 7,
                                    8, 6, 7, 8, 2, 6};

/* A wall 10 x 0.15 x 10 m whose front keeps its own faces: a bump on it touches its top edge at one point, so
 * that polygon is pinched there. Its 0.15 x 10 m ends and its bottom are two 0.86 degree needles each; they
 * share an edge with the kept front, which must not be split (a T-junction there), but their other edges are
 * cut, and no face is left below 1 degree. (Once, every polygon next to a kept one went unrefined: Boston had
 * 38,000 such needles.) */
static void refined_beside_kept_faces(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = NULL, *t = NULL;
  assert_int_equal(tbld_mesh_new(ctx, wall_xyz, 12, wall_tri, 20, NULL, NULL, &m), TBLD_OK);
  assert_true(count_slivers(ctx, m) == 6); /* the ends, and the bottom's two faces (0.86 degree) */
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q};
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_mesh_simplify(ctx, m, &so, &t, &r), TBLD_OK);
  assert_true(r.kept == 1);
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, t, NULL, &c), TBLD_OK);
  assert_true(c.valid && c.closed && c.components == 1 && fabs(c.signed_volume - (15 + 1 / 3.0)) < 1e-9);
  assert_true(c.slivers == 0 && r.slivers == 0 && r.slivers_forced == 0);
  tbld_mesh_free(t), tbld_mesh_free(m);
}

/* Twenty copies of the wall above, side by side: each front is pinched and keeps its faces. All twenty are
 * found in the first attempt (each give-up once started the whole retriangulation again, one per attempt, and
 * after 16 attempts every polygon kept its faces: Sionna's Munich was not simplified at all). */
static void many_pinched_polygons_found_at_once(void **state) {
  tbld_context *ctx = *state;
  enum { N = 20 };
  double *x = malloc(N * sizeof wall_xyz);
  uint32_t *t = malloc(N * sizeof wall_tri);
  assert_true(x && t);
  for (int k = 0; k < N; k++) {
    for (int v = 0; v < 12; v++)
      x[36 * k + 3 * v] = wall_xyz[3 * v] + 20.0 * k, x[36 * k + 3 * v + 1] = wall_xyz[3 * v + 1],
      x[36 * k + 3 * v + 2] = wall_xyz[3 * v + 2];
    for (int j = 0; j < 60; j++) t[60 * k + j] = wall_tri[j] + 12 * (uint32_t)k;
  }
  tbld_mesh *m = NULL, *out = NULL;
  assert_int_equal(tbld_mesh_new(ctx, x, 12 * N, t, 20 * N, NULL, NULL, &m), TBLD_OK);
  free(x), free(t);
  tbld_triangulate_options q = TBLD_TRIANGULATE_OPTIONS_INIT;
  tbld_simplify_options so = {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, &q};
  tbld_simplify_report r = TBLD_SIMPLIFY_REPORT_INIT;
  assert_int_equal(tbld_mesh_simplify(ctx, m, &so, &out, &r), TBLD_OK);
  assert_true(r.kept == N && r.polygons > 5 * N);
  tbld_check_report c = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, out, NULL, &c), TBLD_OK);
  assert_true(c.valid && c.closed && c.components == N && c.slivers == 0 && r.slivers == 0);
  tbld_mesh_free(out), tbld_mesh_free(m);
}

/* tbld_mesh_simplify is one stage, "simplification", from 0 to 1, its triangulation filling the part after
 * clustering; called alone, clustering and triangulation are a stage each, from 0 to 1. */
static void progress_one_stage_each(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *b = tt_grid(ctx, 60, 50, bumps), *out = NULL;
  tt_progress p = {.rising = 1};
  tbld_context_set_progress(ctx, tt_on_progress, &p);
  assert_int_equal(tbld_mesh_simplify(ctx, b, NULL, &out, NULL), TBLD_OK);
  assert_int_equal(p.stages, 1);
  assert_string_equal(p.stage, "simplification");
  assert_true(p.rising && p.last == 1 && p.below_end > 0.3); /* the triangulation after 30 % */
  tbld_mesh_free(out);
  tbld_polyset *ps = NULL;
  memset(&p, 0, sizeof p), p.rising = 1;
  assert_int_equal(tbld_mesh_cluster(ctx, b, NULL, &ps), TBLD_OK);
  assert_int_equal(p.stages, 1);
  assert_string_equal(p.stage, "clustering");
  assert_true(p.rising && p.last == 1);
  memset(&p, 0, sizeof p), p.rising = 1;
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, b, NULL, &out, NULL), TBLD_OK);
  assert_int_equal(p.stages, 1);
  assert_string_equal(p.stage, "triangulation");
  assert_true(p.rising && p.last == 1);
  tbld_context_set_progress(ctx, NULL, NULL);
  tbld_polyset_free(ps), tbld_mesh_free(out), tbld_mesh_free(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(known_plane), TT(spreads_single_face_and_side), TT(not_flat), TT(degenerate_sets),
                                     TT(cluster_cube), TT(cluster_grid_hole_labels_bumps), TT(cluster_refuses_nonmanifold),
                                     TT(triangulate_cube_grid_bumps), TT(label_tolerances),
                                     TT(terrain_tin), TT(seeded_random_terrain), TT(quality_refinement),
                                     TT(narrow_strips_are_reported), TT(default_quality_has_no_slivers), TT(steep_tin_refined_in_3d),
                                     TT(refined_beside_kept_faces), TT(many_pinched_polygons_found_at_once), TT(progress_one_stage_each)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
