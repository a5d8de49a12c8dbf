/* The scene writers for ray tracers: the Sionna RT / Mitsuba 3 scene (its files, shapes, origin, atomicity) and
 * the glTF 2.0 binary. */
#include <dirent.h>
#include <math.h>
#include <sys/stat.h>

#include "tbld_test.h"

/* Two cubes (objects 7 and 8) far from (0, 0), with materials on one of them. */
static tbld_mesh *two_cubes(tbld_context *ctx) {
  tbld_mesh *a = tt_cube(ctx, 12), *b = NULL, *c = NULL, *d = NULL, *e = NULL;
  assert_int_equal(tbld_mesh_translate(ctx, a, 2, 0, 0, &b), TBLD_OK);
  int32_t *obj = (int32_t *)tbld_mesh_objects(ctx, b);
  for (int f = 0; f < 12; f++) obj[f] = 8;
  const uint8_t mat[12] = {0, 0, 11, 11, 2, 2, 2, 2, 5, 5, 5, 5};
  assert_int_equal(tbld_mesh_with_materials(ctx, b, mat, &c), TBLD_OK);
  assert_int_equal(tbld_mesh_append(ctx, a, c, 0, &d), TBLD_OK);
  assert_int_equal(tbld_mesh_translate(ctx, d, 500000.25, 6000000.5, 100, &e), TBLD_OK);
  tbld_mesh_free(a), tbld_mesh_free(b), tbld_mesh_free(c), tbld_mesh_free(d);
  return e;
}

static int count_files(const char *dir) {
  DIR *d = opendir(dir);
  int n = 0;
  struct dirent *e;
  while (d && (e = readdir(d))) n += e->d_name[0] != '.';
  if (d) closedir(d);
  return n;
}

/* Removes a scene folder the test made. */
static void remove_tree(char *dir) {
  char cmd[1100];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  assert_int_equal(system(cmd), 0);
  free(dir);
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  assert_non_null(f);
  static char buf[1 << 16];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = 0;
  return buf;
}

/* Grouped by object and material: one shape per (object, material), every face in one, each shape's float32
 * vertices plus the recorded origin on the double mesh's, and the XML naming each file and material once. */
static void mitsuba_shapes_and_origin(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = two_cubes(ctx);
  char *dir = tt_tmp(".scene");
  tbld_scene_options o = TBLD_SCENE_OPTIONS_INIT;
  o.group = TBLD_GROUP_OBJECT, o.crs = "EPSG:32633";
  assert_int_equal(tbld_scene_write_mitsuba(ctx, m, dir, &o), TBLD_OK);
  char path[1024];
  snprintf(path, sizeof path, "%s/meshes", dir);
  assert_int_equal(count_files(path), 6); /* 7: concrete (base, walls), metal (roof); 8: concrete (base), metal,
                                              brick, glass */
  snprintf(path, sizeof path, "%s/scene.xml", dir);
  const char *xml = read_text(path);
  assert_non_null(strstr(xml, "<!-- tbld_origin 500002 6000001 0:")); /* centre 500001.75, 6000001 */
  assert_non_null(strstr(xml, "<!-- crs: EPSG:32633 -->"));
  assert_non_null(strstr(xml, "<bsdf type=\"itu-radio-material\" id=\"glass\">\n\t\t<string name=\"type\" value=\"glass\"/>"));
  assert_non_null(strstr(xml, "value=\"meshes/mesh-8-brick.ply\"/>"));
  assert_non_null(strstr(xml, "value=\"meshes/mesh-7-concrete.ply\"/>"));
  const char *metal = "material\" id=\"metal\"";
  assert_null(strstr(strstr(xml, metal) + 1, metal)); /* one bsdf per material */
  const double *V = tbld_mesh_vertices(ctx, m);
  const char *ids[] = {"7-concrete", "7-metal", "8-metal", "8-brick", "8-glass", "8-concrete"};
  const size_t nf[] = {10, 2, 2, 4, 4, 2};
  size_t total = 0;
  for (int i = 0; i < 6; i++) {
    snprintf(path, sizeof path, "%s/meshes/mesh-%s.ply", dir, ids[i]);
    tbld_mesh *r = NULL;
    assert_int_equal(tbld_mesh_read(ctx, path, NULL, &r), TBLD_OK);
    assert_int_equal(tbld_mesh_num_triangles(ctx, r), nf[i]);
    total += nf[i];
    const double *R = tbld_mesh_vertices(ctx, r);
    for (size_t v = 0; v < tbld_mesh_num_vertices(ctx, r); v++) { /* on a vertex of the mesh within 1 mm */
      double best = INFINITY;
      for (size_t w = 0; w < tbld_mesh_num_vertices(ctx, m); w++) {
        double dx = R[3 * v] + 500002 - V[3 * w], dy = R[3 * v + 1] + 6000001 - V[3 * w + 1], dz = R[3 * v + 2] - V[3 * w + 2];
        best = fmin(best, sqrt(dx * dx + dy * dy + dz * dz));
      }
      assert_true(best < 1e-3);
    }
    tbld_mesh_free(r);
  }
  assert_int_equal(total, 24);
  snprintf(path, sizeof path, "%s/scene.json", dir);
  const char *js = read_text(path);
  assert_non_null(strstr(js, "\"origin\": [500002, 6000001, 0]"));
  assert_non_null(strstr(js, "\"crs\": \"EPSG:32633\""));
  assert_non_null(strstr(js, "{\"id\": \"mesh-8-glass\", \"file\": \"meshes/mesh-8-glass.ply\", \"material\": \"glass\", "
                             "\"object\": 8, \"faces\": 4, \"vertices\": 6}"));
  tbld_mesh_free(m);
  remove_tree(dir);
}

/* Bad options and a cancelled write leave no file at all: no XML, no sidecar, no mesh, no temporary. */
static void mitsuba_whole_or_nothing(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = two_cubes(ctx);
  char *dir = tt_tmp(".scene"), path[1024];
  tbld_scene_options o = TBLD_SCENE_OPTIONS_INIT;
  o.thickness = -1;
  assert_int_equal(tbld_scene_write_mitsuba(ctx, m, dir, &o), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "thickness -1"));
  o.thickness = 0.1, o.group = 7;
  assert_int_equal(tbld_scene_write_mitsuba(ctx, m, dir, &o), TBLD_EINVAL);
  assert_false(tt_exists(dir));
  o.group = TBLD_GROUP_MATERIAL;
  tt_progress p = {.rising = 1, .cancel_at = 0.3};
  tbld_context_set_progress(ctx, tt_on_progress, &p);
  assert_int_equal(tbld_scene_write_mitsuba(ctx, m, dir, &o), TBLD_ECANCELED);
  assert_string_equal(p.stage, "writing scene");
  assert_int_equal(count_files(dir), 1); /* the meshes folder, empty */
  snprintf(path, sizeof path, "%s/meshes", dir);
  assert_int_equal(count_files(path), 0);
  memset(&p, 0, sizeof p), p.rising = 1;
  snprintf(path, sizeof path, "%s/city.xml", dir); /* an XML path: the sidecar city.json beside it */
  assert_int_equal(tbld_scene_write_mitsuba(ctx, m, path, &o), TBLD_OK);
  assert_true(p.rising && p.last == 1);
  tbld_context_set_progress(ctx, NULL, NULL);
  assert_int_equal(count_files(dir), 3);
  snprintf(path, sizeof path, "%s/city.json", dir);
  assert_true(tt_exists(path));
  snprintf(path, sizeof path, "%s/meshes", dir);
  assert_int_equal(count_files(path), 4); /* by material: concrete, metal, brick, glass */
  const uint8_t glass[24] = {5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5};
  tbld_mesh *g = NULL;
  assert_int_equal(tbld_mesh_with_materials(ctx, m, glass, &g), TBLD_OK);
  snprintf(path, sizeof path, "%s/city.xml", dir); /* again, all glass: the earlier scene's other meshes go */
  assert_int_equal(tbld_scene_write_mitsuba(ctx, g, path, &o), TBLD_OK);
  snprintf(path, sizeof path, "%s/meshes", dir);
  assert_int_equal(count_files(path), 1);
  snprintf(path, sizeof path, "%s/meshes/mesh-glass.ply", dir);
  assert_true(tt_exists(path));
  tbld_mesh_free(g);
  tbld_mesh_free(m);
  remove_tree(dir);
}

static uint32_t u32_at(const unsigned char *p) {
  return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

/* The .glb: magic, version, lengths that add up, a JSON chunk (origin and CRS in the asset's extras, a mesh per
 * object with a primitive per material, POSITION bounds in glTF's y-up axes) and a binary chunk holding every
 * position and index; bad options leave no file. */
static void gltf_binary(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = two_cubes(ctx);
  char *path = tt_tmp(".glb");
  tbld_scene_options o = TBLD_SCENE_OPTIONS_INIT;
  o.group = 9;
  assert_int_equal(tbld_scene_write_gltf(ctx, m, path, &o), TBLD_EINVAL);
  assert_false(tt_exists(path));
  o.group = TBLD_GROUP_OBJECT, o.crs = "EPSG:32633";
  assert_int_equal(tbld_scene_write_gltf(ctx, m, path, &o), TBLD_OK);
  FILE *f = fopen(path, "rb");
  static unsigned char b[1 << 16];
  size_t n = fread(b, 1, sizeof b, f);
  fclose(f);
  assert_memory_equal(b, "glTF", 4);
  assert_int_equal(u32_at(b + 4), 2);
  assert_int_equal(u32_at(b + 8), n);
  size_t jn = u32_at(b + 12), bn = u32_at(b + 20 + jn);
  assert_memory_equal(b + 16, "JSON", 4);
  assert_memory_equal(b + 24 + jn, "BIN", 4);
  assert_int_equal(28 + jn + bn, n);
  char *js = malloc(jn + 1);
  memcpy(js, b + 20, jn), js[jn] = 0;
  size_t nv = 0, nacc = 0; /* the positions' counts: 12 bytes each, then 3 indices of 4 bytes a face */
  const char *key = "\"componentType\":5126,\"count\":";
  for (const char *q = strstr(js, key); q; q = strstr(q + 1, key)) nv += strtoul(q + strlen(key), NULL, 10), nacc++;
  assert_int_equal(nacc, 6);
  assert_int_equal(bn, 12 * nv + 24 * 12);
  assert_non_null(strstr(js, "\"tbld_origin\":[500002,6000001,0],\"crs\":\"EPSG:32633\""));
  assert_non_null(strstr(js, "{\"name\":\"object_8\",\"primitives\":[{"));
  assert_non_null(strstr(js, "{\"name\":\"glass\",\"pbrMetallicRoughness\":{\"baseColorFactor\":["));
  /* the first shape (object 7, concrete: the base and walls of the cube at x 500000.25..500001.25, y 6000000.5
   * ..6000001.5, z 100..101) in glTF axes: x - 500002, z - 0 up, 6000001 - y */
  assert_non_null(strstr(js, "\"min\":[-1.75,100,-0.5],\"max\":[-0.75,101,0.5]"));
  free(js);
  unlink(path);
  free(path);
  tbld_mesh_free(m);
}

/* A 4 x 6 x 5 m box on flat ground at z 10, joined and simplified as tbld-scene does. */
static tbld_mesh *box_on_flat_ground(tbld_context *ctx) {
  double z[21 * 21];
  for (int k = 0; k < 21 * 21; k++) z[k] = 10;
  tbld_grid_geometry geom = TBLD_GRID_GEOMETRY_INIT;
  geom.nx = geom.ny = 21;
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_new(ctx, &geom, z, 21, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_OK);
  tbld_mesh *t = NULL, *s = NULL, *u = NULL, *out = NULL;
  assert_int_equal(tbld_terrain_from_grid(ctx, g, NULL, &t), TBLD_OK);
  tbld_footprints *fp = NULL;
  assert_int_equal(tbld_footprints_new(ctx, NULL, &fp), TBLD_OK);
  const double xy[] = {8, 7, 12, 7, 12, 13, 8, 13};
  const size_t n = 4;
  assert_int_equal(tbld_footprints_add(ctx, fp, "box", xy, &n, 1, 5.0, 0.0), TBLD_OK);
  assert_int_equal(tbld_buildings_extrude(ctx, fp, NULL, t, NULL, &s), TBLD_OK);
  assert_int_equal(tbld_ustar(ctx, t, s, TBLD_SIDE_POS, TBLD_SIDE_POS, &u, NULL), TBLD_OK);
  assert_int_equal(tbld_mesh_simplify(ctx, u, NULL, &out, NULL), TBLD_OK);
  tbld_mesh_free(t), tbld_mesh_free(s), tbld_mesh_free(u), tbld_footprints_free(fp), tbld_grid_free(g);
  return out;
}

/* The box's edges: its 4 eaves and 4 vertical corners convex (270 degrees of air), its 4 feet concave (90), each
 * with its faces' labels and materials; the flat roof's, walls' and ground's diagonals and the ground's rim are
 * none. Written as CSV and JSON. */
static void edges_of_a_box_on_flat_ground(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = box_on_flat_ground(ctx);
  tbld_edges *E = NULL;
  assert_int_equal(tbld_mesh_edges(ctx, m, NULL, &E), TBLD_OK);
  assert_int_equal(tbld_edges_count(ctx, E), 12);
  int eaves = 0, corners = 0, feet = 0;
  const tbld_edge *e = tbld_edges_items(ctx, E);
  for (size_t i = 0; i < 12; i++, e++) {
    double len = hypot(hypot(e->p[1][0] - e->p[0][0], e->p[1][1] - e->p[0][1]), e->p[1][2] - e->p[0][2]);
    int l0 = e->label[0], l1 = e->label[1], roof = l0 == TBLD_LABEL_ROOF || l1 == TBLD_LABEL_ROOF;
    int ground = l0 == TBLD_LABEL_TERRAIN || l1 == TBLD_LABEL_TERRAIN;
    if (roof && fabs(e->wedge_deg - 270) < 1e-9 && e->p[0][2] == 15 && e->p[1][2] == 15) eaves++;
    else if (ground && fabs(e->wedge_deg - 90) < 1e-9 && e->p[0][2] == 10 && e->p[1][2] == 10) feet++;
    else if (l0 == TBLD_LABEL_WALL && l1 == TBLD_LABEL_WALL && fabs(e->wedge_deg - 270) < 1e-9 && fabs(len - 5) < 1e-12)
      corners++;
    for (int k = 0; k < 2; k++) { /* no material given: the labels' defaults (metal roof, concrete walls) */
      assert_int_equal(e->material[k], tbld_material_of_label(e->label[k]));
      assert_true(fabs(hypot(hypot(e->normal[k][0], e->normal[k][1]), e->normal[k][2]) - 1) < 1e-12);
    }
  }
  assert_int_equal(eaves, 4), assert_int_equal(corners, 4), assert_int_equal(feet, 4);
  tbld_edges_options o = TBLD_EDGES_OPTIONS_INIT;
  o.min_turn_deg = 180;
  tbld_edges *bad = NULL;
  assert_int_equal(tbld_mesh_edges(ctx, m, &o, &bad), TBLD_EINVAL);
  char *csv = tt_tmp(".csv"), *js = tt_tmp(".json");
  assert_int_equal(tbld_edges_write(ctx, E, csv), TBLD_OK);
  assert_int_equal(tbld_edges_write(ctx, E, js), TBLD_OK);
  const char *text = read_text(csv);
  assert_memory_equal(text, "x0,y0,z0,x1,y1,z1,wedge_deg,label0,label1,", 42);
  int rows = 0;
  for (const char *q = text; *q; q++) rows += *q == '\n';
  assert_int_equal(rows, 13);
  assert_non_null(strstr(text, ",270,roof,wall,metal,concrete,") ? strstr(text, ",270,roof,wall,metal,concrete,")
                                                                  : strstr(text, ",270,wall,roof,concrete,metal,"));
  text = read_text(js);
  assert_non_null(strstr(text, "\"count\":12,\"edges\":["));
  assert_int_equal(tbld_edges_write(ctx, E, "x.txt"), TBLD_EUNSUPPORTED);
  unlink(csv), unlink(js), free(csv), free(js);
  tbld_edges_free(E), tbld_mesh_free(m);
}

int main(void) {
  const struct CMUnitTest tests[] = {TT(mitsuba_shapes_and_origin), TT(mitsuba_whole_or_nothing), TT(gltf_binary),
                                     TT(edges_of_a_box_on_flat_ground)};
  return cmocka_run_group_tests_name("scene", tests, NULL, NULL);
}
