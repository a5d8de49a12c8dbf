/* A caller built against today's headers, linked with the library built as a later version would be (one field
 * appended to every versioned struct, TBLD_ABI_TEST_APPEND): every entry point gets version-1 structs that
 * end at an inaccessible page, so reading or writing one byte past the caller's size crashes the test. */
#include <math.h>
#include <sys/mman.h>

#include "../unit/tbld_test.h"

/* Pages mapped for the guarded structs, unmapped after each test. */
static struct {
  void *base;
  size_t len;
} maps[64];
static size_t nmaps;

/* A copy of the n bytes at s, ending where a PROT_NONE page begins. */
static void *guarded(const void *s, size_t n) {
  size_t page = (size_t)sysconf(_SC_PAGESIZE), span = (n + page - 1) / page * page;
  char *base = mmap(NULL, span + page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  assert_true(base != MAP_FAILED && nmaps < sizeof maps / sizeof maps[0]);
  assert_int_equal(mprotect(base + span, page, PROT_NONE), 0);
  maps[nmaps].base = base, maps[nmaps++].len = span + page;
  memcpy(base + span - n, s, n);
  return base + span - n;
}
/* OLD(tbld_x_options, TBLD_X_OPTIONS_INIT): the caller's version-1 struct, guarded. */
#define OLD(T, INIT) ((T *)guarded(&(T)INIT, sizeof(T)))

static int setup(void **state) {
  nmaps = 0;
  return tt_setup(state);
}
static int teardown(void **state) {
  for (size_t i = 0; i < nmaps; i++) munmap(maps[i].base, maps[i].len);
  return tt_teardown(state);
}

static double hill(double x, double y) { return 10 + 4 * sin(0.4 * x) + 3 * cos(0.3 * y); }

static tbld_grid *make_grid(tbld_context *ctx) {
  double z[21 * 21];
  for (int j = 0; j < 21; j++)
    for (int i = 0; i < 21; i++) z[j * 21 + i] = hill(i, j);
  tbld_grid_geometry *geom = OLD(tbld_grid_geometry, TBLD_GRID_GEOMETRY_INIT);
  geom->nx = geom->ny = 21;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, geom, z, 21, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  return g;
}

static tbld_mesh *make_terrain(tbld_context *ctx, const tbld_grid *g) {
  tbld_terrain_options *o = OLD(tbld_terrain_options, TBLD_TERRAIN_OPTIONS_INIT);
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, o, &t), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, t), 2 * 20 * 20);
  return t;
}

/* The library is the appended build: it takes version 2 (from a caller with room for it), not 3. */
static void library_is_the_later_version(void **state) {
  tbld_context *ctx = *state;
  char room[sizeof(tbld_terrain_options) + 64];
  memset(room, 0, sizeof room);
  assert_int_equal(tbld_terrain_options_init((tbld_terrain_options *)(void *)room, 2), TBLD_OK);
  tbld_terrain_options *o = guarded(room, sizeof room);
  assert_int_equal(o->version, 2);
  tbld_grid *g = make_grid(ctx);
  tbld_mesh *t = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, o, &t), TBLD_OK);
  tbld_mesh_free(t), t = NULL;
  o->version = 3;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, o, &t), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "versions 1 to 2"));
  tbld_grid_free(g);
}

/* Every _init() at version 1 writes the version-1 size only; versions 0 and 3 are refused. */
#define INIT_OLD(NAME, MACRO)                                                                              \
  do {                                                                                                     \
    tbld_##NAME *s = OLD(tbld_##NAME, TBLD_##MACRO##_INIT);                                                \
    assert_int_equal(tbld_##NAME##_init(s, 1), TBLD_OK);                                                   \
    assert_int_equal(s->version, 1);                                                                       \
    assert_int_equal(tbld_##NAME##_init(s, 0), TBLD_EINVAL);                                               \
    assert_int_equal(tbld_##NAME##_init(s, 3), TBLD_EINVAL);                                               \
  } while (0)
static void inits(void **state) {
  (void)state;
  INIT_OLD(check_options, CHECK_OPTIONS); INIT_OLD(check_report, CHECK_REPORT); INIT_OLD(read_options, READ_OPTIONS);
  INIT_OLD(write_options, WRITE_OPTIONS); INIT_OLD(scene_options, SCENE_OPTIONS); INIT_OLD(edges_options, EDGES_OPTIONS);
  INIT_OLD(preview_options, PREVIEW_OPTIONS);
  INIT_OLD(grid_read_options, GRID_READ_OPTIONS);
  INIT_OLD(grid_geometry, GRID_GEOMETRY); INIT_OLD(terrain_options, TERRAIN_OPTIONS);
  INIT_OLD(grid_deviation, GRID_DEVIATION); INIT_OLD(contours_read_options, CONTOURS_READ_OPTIONS);
  INIT_OLD(contours_grid_options, CONTOURS_GRID_OPTIONS); INIT_OLD(contours_grid_report, CONTOURS_GRID_REPORT);
  INIT_OLD(contour_terrain_options, CONTOUR_TERRAIN_OPTIONS);
  INIT_OLD(contour_terrain_report, CONTOUR_TERRAIN_REPORT);
  INIT_OLD(footprints_read_options, FOOTPRINTS_READ_OPTIONS); INIT_OLD(extrude_options, EXTRUDE_OPTIONS);
  INIT_OLD(solid_options, SOLID_OPTIONS); INIT_OLD(solid_report, SOLID_REPORT); INIT_OLD(ustar_report, USTAR_REPORT);
  INIT_OLD(union_options, UNION_OPTIONS); INIT_OLD(union_report, UNION_REPORT);
  INIT_OLD(cluster_options, CLUSTER_OPTIONS); INIT_OLD(triangulate_options, TRIANGULATE_OPTIONS);
  INIT_OLD(simplify_report, SIMPLIFY_REPORT); INIT_OLD(simplify_options, SIMPLIFY_OPTIONS);
}

/* Grids, their terrain, its deviation, mesh and grid files, the check. */
static void grids_meshes_and_checks(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = make_grid(ctx);
  tbld_grid_geometry *geom = OLD(tbld_grid_geometry, TBLD_GRID_GEOMETRY_INIT);
  assert_int_equal(tbld_grid_get_geometry(ctx, g, geom), TBLD_OK);
  assert_true(geom->version == 1 && geom->nx == 21 && geom->dx == 1.0);
  tbld_mesh *t = make_terrain(ctx, g), *back = NULL;
  tbld_grid_deviation *d = OLD(tbld_grid_deviation, TBLD_GRID_DEVIATION_INIT);
  assert_int_equal(tbld_grid_deviation_measure(ctx, g, t, d), TBLD_OK);
  assert_true(d->version == 1 && d->covered == 21 * 21 && d->max_error < 1e-9);

  tbld_check_options *co = OLD(tbld_check_options, TBLD_CHECK_OPTIONS_INIT);
  tbld_check_report *cr = OLD(tbld_check_report, TBLD_CHECK_REPORT_INIT);
  assert_int_equal(tbld_mesh_check(ctx, t, co, cr), TBLD_OK);
  assert_true(cr->version == 1 && cr->valid && cr->triangles == 800 && cr->boundary_loops == 1 && cr->slivers == 0);
  char *json = NULL;
  assert_int_equal(tbld_check_report_json(ctx, cr, &json), TBLD_OK);
  assert_non_null(strstr(json, "\"triangles\":800"));
  tbld_free(json);

  char *ply = tt_tmp(".ply"), *asc = tt_tmp(".asc");
  tbld_write_options *wo = OLD(tbld_write_options, TBLD_WRITE_OPTIONS_INIT);
  assert_int_equal(tbld_mesh_write(ctx, t, ply, wo), TBLD_OK);
  tbld_read_options *ro = OLD(tbld_read_options, TBLD_READ_OPTIONS_INIT);
  assert_int_equal(tbld_mesh_read(ctx, ply, ro, &back), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, back), 800);
  tbld_edges_options *eo = OLD(tbld_edges_options, TBLD_EDGES_OPTIONS_INIT);
  tbld_edges *edges = NULL;
  assert_int_equal(tbld_mesh_edges(ctx, t, eo, &edges), TBLD_OK); /* a hill: edges between its facets */
  assert_true(tbld_edges_count(ctx, edges) > 0);
  tbld_edges_free(edges);
  char *png = tt_tmp(".png");
  tbld_preview_options *po = OLD(tbld_preview_options, TBLD_PREVIEW_OPTIONS_INIT);
  po->width = po->height = 64;
  assert_int_equal(tbld_mesh_preview(ctx, t, png, po), TBLD_OK);
  assert_int_equal(access(png, F_OK), 0);
  unlink(png), free(png);
  char *scene = tt_tmp(".scene"), cmd[1100];
  tbld_scene_options *so = OLD(tbld_scene_options, TBLD_SCENE_OPTIONS_INIT);
  assert_int_equal(tbld_scene_write_mitsuba(ctx, t, scene, so), TBLD_OK);
  snprintf(cmd, sizeof cmd, "test -f '%s/scene.json' && rm -r '%s'", scene, scene);
  assert_int_equal(system(cmd), 0);
  free(scene);
  assert_int_equal(tbld_grid_write(ctx, g, asc), TBLD_OK);
  tbld_grid_read_options *gro = OLD(tbld_grid_read_options, TBLD_GRID_READ_OPTIONS_INIT);
  tbld_grid *g2 = NULL;
  assert_int_equal(tbld_grid_read(ctx, asc, gro, &g2), TBLD_OK);
  assert_int_equal(tbld_grid_get_geometry(ctx, g2, geom), TBLD_OK);
  assert_true(geom->nx == 21 && geom->ny == 21);
  unlink(ply), unlink(asc), free(ply), free(asc);
  tbld_grid_free(g2), tbld_mesh_free(back), tbld_mesh_free(t), tbld_grid_free(g);
}

/* Contours sliced from the terrain, written, read, to a TIN and to a grid (the TIN's options by pointer). */
static void contours(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = make_grid(ctx);
  tbld_mesh *t = make_terrain(ctx, g), *tin = NULL;
  tbld_contours *c = NULL, *c2 = NULL;
  assert_int_equal(tbld_mesh_slice(ctx, t, 0.0, 1.0, &c), TBLD_OK);
  char *txt = tt_tmp(".txt");
  assert_int_equal(tbld_contours_write(ctx, c, txt, TBLD_CONTOURS_TEXT, NULL), TBLD_OK);
  tbld_contours_read_options *cro = OLD(tbld_contours_read_options, TBLD_CONTOURS_READ_OPTIONS_INIT);
  assert_int_equal(tbld_contours_read(ctx, txt, cro, &c2), TBLD_OK);
  assert_int_equal(tbld_contours_count(ctx, c2), tbld_contours_count(ctx, c));
  tbld_contour_terrain_options *cto = OLD(tbld_contour_terrain_options, TBLD_CONTOUR_TERRAIN_OPTIONS_INIT);
  tbld_contour_terrain_report *ctr = OLD(tbld_contour_terrain_report, TBLD_CONTOUR_TERRAIN_REPORT_INIT);
  assert_int_equal(tbld_terrain_from_contours(ctx, c2, cto, &tin, ctr), TBLD_OK);
  assert_true(ctr->version == 1 && ctr->contours > 0 && ctr->interval == 1.0);
  tbld_contours_grid_options *cgo = OLD(tbld_contours_grid_options, TBLD_CONTOURS_GRID_OPTIONS_INIT);
  cgo->cell = 2, cgo->terrain = cto;
  tbld_contours_grid_report *cgr = OLD(tbld_contours_grid_report, TBLD_CONTOURS_GRID_REPORT_INIT);
  tbld_grid *cg = NULL;
  assert_int_equal(tbld_contours_to_grid(ctx, c2, cgo, &cg, cgr), TBLD_OK);
  assert_true(cgr->version == 1 && cgr->nx == 11 && cgr->ny == 11);
  unlink(txt), free(txt);
  tbld_grid_free(cg), tbld_mesh_free(tin), tbld_contours_free(c2), tbld_contours_free(c);
  tbld_mesh_free(t), tbld_grid_free(g);
}

static const char footprint[] =
    "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":\"EPSG:32633\"}},"
    "\"features\":[{\"type\":\"Feature\",\"properties\":{\"height\":\"6\"},\"geometry\":{\"type\":\"Polygon\","
    "\"coordinates\":[[[4,4],[9,4],[9,8],[4,8],[4,4]]]}},"
    "{\"type\":\"Feature\",\"properties\":{\"height\":\"9\"},\"geometry\":{\"type\":\"Polygon\","
    "\"coordinates\":[[[8,6],[12,6],[12,11],[8,11],[8,6]]]}}]}";

/* Footprints read and extruded, joined, closed again, cut into the terrain by U*. */
static void buildings(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = make_grid(ctx);
  tbld_mesh *t = make_terrain(ctx, g), *b = NULL, *un = NULL, *solid = NULL, *scene = NULL;
  char *path = TT_WRITE_STR(".geojson", footprint);
  tbld_footprints_read_options *fro = OLD(tbld_footprints_read_options, TBLD_FOOTPRINTS_READ_OPTIONS_INIT);
  fro->keep_geographic = 1;
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_read(ctx, path, fro, &fp), TBLD_OK);
  assert_int_equal(tbld_footprints_count(ctx, fp), 2);
  tbld_extrude_options *eo = OLD(tbld_extrude_options, TBLD_EXTRUDE_OPTIONS_INIT);
  assert_int_equal(tbld_buildings_extrude(ctx, fp, g, NULL, eo, &b), TBLD_OK);
  tbld_union_options *uo = OLD(tbld_union_options, TBLD_UNION_OPTIONS_INIT);
  tbld_union_report *ur = OLD(tbld_union_report, TBLD_UNION_REPORT_INIT);
  assert_int_equal(tbld_solids_union(ctx, b, uo, &un, ur), TBLD_OK);
  assert_true(ur->version == 1 && ur->solids == 1 && ur->pieces == 1); /* the footprints overlap: merged already */
  tbld_solid_options *so = OLD(tbld_solid_options, TBLD_SOLID_OPTIONS_INIT);
  tbld_solid_report *sr = OLD(tbld_solid_report, TBLD_SOLID_REPORT_INIT);
  assert_int_equal(tbld_solid_from_mesh(ctx, un, so, &solid, sr), TBLD_OK);
  assert_true(sr->version == 1 && sr->holes == 0);
  tbld_ustar_report *us = OLD(tbld_ustar_report, TBLD_USTAR_REPORT_INIT);
  assert_int_equal(tbld_ustar(ctx, t, solid, TBLD_SIDE_POS, TBLD_SIDE_POS, &scene, us), TBLD_OK);
  assert_true(us->version == 1 && us->kept_b > 0 && us->faces_a > 0);
  unlink(path), free(path);
  tbld_mesh_free(scene), tbld_mesh_free(solid), tbld_mesh_free(un), tbld_mesh_free(b), tbld_footprints_free(fp);
  tbld_mesh_free(t), tbld_grid_free(g);
}

/* Clustering, triangulation and simplification (the nested options by pointer, each of version 1). */
static void simplification(void **state) {
  tbld_context *ctx = *state;
  tbld_grid *g = make_grid(ctx);
  tbld_mesh *t = make_terrain(ctx, g), *tri = NULL, *simple = NULL;
  tbld_cluster_options *clo = OLD(tbld_cluster_options, TBLD_CLUSTER_OPTIONS_INIT);
  clo->label_tol[TBLD_LABEL_UNKNOWN] = 0.5;
  tbld_polyset *ps = NULL;
  assert_int_equal(tbld_mesh_cluster(ctx, t, clo, &ps), TBLD_OK);
  tbld_triangulate_options *tro = OLD(tbld_triangulate_options, TBLD_TRIANGULATE_OPTIONS_INIT);
  tbld_simplify_report *r1 = OLD(tbld_simplify_report, TBLD_SIMPLIFY_REPORT_INIT);
  assert_int_equal(tbld_polyset_triangulate(ctx, ps, t, tro, &tri, r1), TBLD_OK);
  assert_true(r1->version == 1 && r1->faces_in == 800 && r1->faces_out < 800 && r1->faces_out > 0);
  tbld_simplify_options *smo = OLD(tbld_simplify_options, TBLD_SIMPLIFY_OPTIONS_INIT);
  smo->cluster = clo, smo->quality = tro;
  tbld_simplify_report *r2 = OLD(tbld_simplify_report, TBLD_SIMPLIFY_REPORT_INIT);
  assert_int_equal(tbld_mesh_simplify(ctx, t, smo, &simple, r2), TBLD_OK);
  assert_true(r2->version == 1 && r2->faces_out == r1->faces_out);
  tbld_polyset_free(ps), tbld_mesh_free(simple), tbld_mesh_free(tri), tbld_mesh_free(t), tbld_grid_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test_setup_teardown(library_is_the_later_version, setup, teardown),
      cmocka_unit_test_setup_teardown(inits, setup, teardown),
      cmocka_unit_test_setup_teardown(grids_meshes_and_checks, setup, teardown),
      cmocka_unit_test_setup_teardown(contours, setup, teardown),
      cmocka_unit_test_setup_teardown(buildings, setup, teardown),
      cmocka_unit_test_setup_teardown(simplification, setup, teardown),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
