/* Readers and writers: round trips per format, labels/ids, origin, atomic output, malformed files. */
#include <dirent.h>
#include <math.h>
#include <sys/stat.h>

#include "tbld_test.h"

static tbld_mesh *roundtrip(tbld_context *ctx, const tbld_mesh *m, const char *suffix, const tbld_write_options *wo,
                            char **path_out) {
  char *p = tt_tmp(suffix);
  assert_int_equal(tbld_mesh_write(ctx, m, p, wo), TBLD_OK);
  tbld_mesh *r = NULL;
  int rc = tbld_mesh_read(ctx, p, NULL, &r);
  if (rc != TBLD_OK) fprintf(stderr, "%s\n", tbld_context_errmsg(ctx));
  assert_int_equal(rc, TBLD_OK);
  if (path_out) *path_out = p;
  else {
    unlink(p);
    free(p);
  }
  return r;
}

/* A cube far from the origin, with coordinates float32 cannot hold. */
static tbld_mesh *utm_cube(tbld_context *ctx) {
  tbld_mesh *c = tt_cube(ctx, 12), *t = NULL;
  assert_int_equal(tbld_mesh_translate(ctx, c, 500000.123456789, 6000000.987654321, 12.345678901, &t), TBLD_OK);
  tbld_mesh_free(c);
  return t;
}

static void assert_same_mesh(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int labels) {
  assert_int_equal(tbld_mesh_num_vertices(ctx, a), tbld_mesh_num_vertices(ctx, b));
  assert_int_equal(tbld_mesh_num_triangles(ctx, a), tbld_mesh_num_triangles(ctx, b));
  assert_memory_equal(tbld_mesh_vertices(ctx, a), tbld_mesh_vertices(ctx, b), 3 * sizeof(double) * tbld_mesh_num_vertices(ctx, a));
  if (labels) {
    assert_memory_equal(tbld_mesh_labels(ctx, a), tbld_mesh_labels(ctx, b), tbld_mesh_num_triangles(ctx, a));
    assert_memory_equal(tbld_mesh_objects(ctx, a), tbld_mesh_objects(ctx, b), 4 * tbld_mesh_num_triangles(ctx, a));
  }
}

static void ply_keeps_doubles_labels_objects(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = utm_cube(ctx), *r = roundtrip(ctx, m, ".ply", NULL, NULL);
  assert_same_mesh(ctx, m, r, 1);
  assert_memory_equal(tbld_mesh_triangles(ctx, m), tbld_mesh_triangles(ctx, r), sizeof tt_cube_tri);
  tbld_mesh_free(r);
  tbld_mesh_free(m);
}

static void ply_float32_with_origin_is_exact_enough(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = utm_cube(ctx);
  tbld_write_options wo;
  assert_int_equal(tbld_write_options_init(&wo, TBLD_WRITE_OPTIONS_VERSION), TBLD_OK);
  wo.float32 = 1;
  wo.use_origin = 1;
  wo.origin[0] = 500000;
  wo.origin[1] = 6000000;
  wo.origin[2] = 0;
  char *p = NULL;
  tbld_mesh *r = roundtrip(ctx, m, ".ply", &wo, &p);
  const double *a = tbld_mesh_vertices(ctx, m), *b = tbld_mesh_vertices(ctx, r);
  for (int i = 0; i < 24; i++) assert_true(fabs(a[i] - b[i]) < 1e-5); /* float32 of the local part */
  /* without applying the origin the local coordinates come back */
  tbld_read_options ro = TBLD_READ_OPTIONS_INIT;
  ro.apply_origin = 0;
  tbld_mesh *loc = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, &ro, &loc), TBLD_OK);
  assert_true(fabs(tbld_mesh_vertices(ctx, loc)[0] - 0.123456789) < 1e-6);
  /* float32 without an origin loses the centimetres: that is why the origin exists */
  wo.use_origin = 0;
  tbld_mesh *lossy = roundtrip(ctx, m, ".ply", &wo, NULL);
  assert_true(fabs(tbld_mesh_vertices(ctx, lossy)[1] - a[1]) > 1e-3);
  tbld_mesh_free(lossy);
  tbld_mesh_free(loc);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  tbld_mesh_free(m);
}

static void obj_off_keep_full_precision(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = utm_cube(ctx);
  tbld_mesh *obj = roundtrip(ctx, m, ".obj", NULL, NULL), *off = roundtrip(ctx, m, ".off", NULL, NULL);
  assert_same_mesh(ctx, m, obj, 1); /* OBJ groups carry label and object */
  assert_same_mesh(ctx, m, off, 0);
  tbld_mesh_free(obj);
  tbld_mesh_free(off);
  /* OBJ with an origin: recorded and applied back */
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  wo.use_origin = 1;
  wo.origin[0] = 500000;
  wo.origin[1] = 6000000;
  tbld_mesh *o2 = roundtrip(ctx, m, ".obj", &wo, NULL);
  const double *a = tbld_mesh_vertices(ctx, m), *b = tbld_mesh_vertices(ctx, o2);
  for (int i = 0; i < 24; i++) assert_true(fabs(a[i] - b[i]) < 1e-9);
  tbld_mesh_free(o2);
  tbld_mesh_free(m);
}

static void stl_is_welded_back(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  char *p = NULL;
  tbld_mesh *r = roundtrip(ctx, m, ".stl", NULL, &p);
  assert_int_equal(tbld_mesh_num_vertices(ctx, r), 8);
  assert_int_equal(tbld_mesh_num_triangles(ctx, r), 12);
  tbld_check_report rep = TBLD_CHECK_REPORT_INIT;
  assert_int_equal(tbld_mesh_check(ctx, r, NULL, &rep), TBLD_OK);
  assert_true(rep.closed);
  struct stat st;
  assert_int_equal(stat(p, &st), 0);
  assert_int_equal(st.st_size, 84 + 50 * 12);
  FILE *f = fopen(p, "rb");
  char head[5];
  assert_int_equal(fread(head, 1, 5, f), 5);
  fclose(f);
  assert_memory_not_equal(head, "solid", 5);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  /* ASCII STL */
  const char *ascii = "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n"
                      "  endloop\n endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 1 0 0\n   vertex 1 1 0\n"
                      "   vertex 0 1 0\n  endloop\n endfacet\nendsolid t\n";
  p = TT_WRITE_STR(".stl", ascii);
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  assert_int_equal(tbld_mesh_num_vertices(ctx, r), 4);
  assert_int_equal(tbld_mesh_num_triangles(ctx, r), 2);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  tbld_mesh_free(m);
}

/* Materials: names both ways, the label defaults, a copy with materials, and the round trip through PLY (the
 * material property and colours) and OBJ (usemtl and the MTL beside it, also as Sionna's "itu_" names). */
static void materials_round_trip(void **state) {
  tbld_context *ctx = *state;
  assert_string_equal(tbld_material_name(TBLD_MATERIAL_VERY_DRY_GROUND), "very_dry_ground");
  assert_null(tbld_material_name(TBLD_MATERIAL_COUNT));
  for (int k = 1; k < TBLD_MATERIAL_COUNT; k++) assert_int_equal(tbld_material_from_name(tbld_material_name(k)), k);
  assert_int_equal(tbld_material_from_name("none"), -1);
  assert_int_equal(tbld_material_from_name("Marble"), -1);
  assert_int_equal(tbld_material_of_label(TBLD_LABEL_ROOF), TBLD_MATERIAL_METAL);
  assert_int_equal(tbld_material_of_label(TBLD_LABEL_TERRAIN), TBLD_MATERIAL_MEDIUM_DRY_GROUND);
  tbld_mesh *m = tt_cube(ctx, 12), *g = NULL;
  assert_int_equal(tbld_mesh_materials(ctx, m)[0], TBLD_MATERIAL_NONE);
  uint8_t mat[12] = {0, 0, 11, 11, 2, 2, 5, 5, 9, 9, 4, 4};
  mat[0] = TBLD_MATERIAL_COUNT;
  assert_int_equal(tbld_mesh_with_materials(ctx, m, mat, &g), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "face 0 has material 15"));
  mat[0] = 0;
  assert_int_equal(tbld_mesh_with_materials(ctx, m, mat, &g), TBLD_OK);
  const uint8_t want[12] = {1, 1, 11, 11, 2, 2, 5, 5, 9, 9, 4, 4}; /* NONE written as its label's default */
  for (int k = 0; k < 2; k++) {
    char *p = tt_tmp(k ? ".obj" : ".ply");
    assert_int_equal(tbld_mesh_write(ctx, g, p, NULL), TBLD_OK);
    tbld_mesh *r = NULL;
    assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
    assert_memory_equal(tbld_mesh_materials(ctx, r), want, 12);
    assert_memory_equal(tbld_mesh_labels(ctx, r), tt_cube_lab, 12);
    tbld_mesh_free(r);
    if (k) { /* the MTL names each material used once, with a colour */
      char mtl[4096];
      strcpy(mtl, p);
      strcpy(mtl + strlen(mtl) - 4, ".mtl");
      FILE *f = fopen(mtl, "rb");
      assert_non_null(f);
      char buf[4096];
      size_t n = fread(buf, 1, sizeof buf - 1, f);
      fclose(f);
      buf[n] = 0;
      assert_non_null(strstr(buf, "newmtl glass\nKa 0 0 0\nKd "));
      assert_null(strstr(strstr(buf, "newmtl metal") + 1, "newmtl metal"));
      assert_null(strstr(buf, "newmtl plywood"));
      unlink(mtl);
    }
    unlink(p);
    free(p);
  }
  static const char obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\ng wall\nusemtl itu_brick\nf 1 2 3\nusemtl Red\nf 1 3 2\n"
                            "usemtl roof\nf 1 2 3\n";
  char *p = tt_tmp(".obj");
  FILE *f = fopen(p, "wb");
  fputs(obj, f);
  fclose(f);
  tbld_mesh *r = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  const uint8_t wm[3] = {TBLD_MATERIAL_BRICK, TBLD_MATERIAL_NONE, TBLD_MATERIAL_NONE}, wl[3] = {2, 2, 3};
  assert_memory_equal(tbld_mesh_materials(ctx, r), wm, 3);
  assert_memory_equal(tbld_mesh_labels(ctx, r), wl, 3);
  tbld_mesh_free(r), tbld_mesh_free(g), tbld_mesh_free(m);
  unlink(p);
  free(p);
}

static void vrml_has_colour_per_material(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  char *p = tt_tmp(".wrl");
  assert_int_equal(tbld_mesh_write(ctx, m, p, NULL), TBLD_OK);
  FILE *f = fopen(p, "rb");
  char buf[8192];
  size_t n = fread(buf, 1, sizeof buf - 1, f);
  fclose(f);
  buf[n] = '\0';
  assert_memory_equal(buf, "#VRML V2.0 utf8\n", 16);
  assert_non_null(strstr(buf, "IndexedFaceSet"));
  assert_non_null(strstr(buf, "colorPerVertex FALSE"));
  assert_non_null(strstr(buf, "colorIndex [\n      1,\n      1,\n      11,")); /* base concrete, roof metal */
  tbld_mesh *r = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_EUNSUPPORTED);
  unlink(p);
  free(p);
  tbld_mesh_free(m);
}

static void polygons_and_foreign_files(void **state) {
  tbld_context *ctx = *state;
  /* an ASCII PLY with a quad, extra properties and another element: the quad becomes two triangles */
  const char *ply = "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 4\r\nproperty float x\r\n"
                    "property float y\r\nproperty float z\r\nproperty uchar red\r\nelement face 1\r\n"
                    "property list uchar int vertex_indices\r\nelement extra 1\r\nproperty int v\r\nend_header\r\n"
                    "0 0 0 255\r\n1 0 0 255\r\n1 1 0 255\r\n0 1 0 255\r\n4 0 1 2 3\r\n42\r\n";
  char *p = TT_WRITE_STR(".ply", ply);
  tbld_mesh *r = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, r), 2);
  assert_int_equal(tbld_mesh_labels(ctx, r)[0], TBLD_LABEL_UNKNOWN);
  assert_int_equal(tbld_mesh_objects(ctx, r)[1], -1);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  /* a big-endian binary PLY */
  unsigned char be[512];
  const char *h = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                  "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  size_t n = strlen(h);
  memcpy(be, h, n);
  double v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 2.5};
  for (int i = 0; i < 9; i++) {
    uint64_t u;
    memcpy(&u, &v[i], 8);
    for (int k = 0; k < 8; k++) be[n++] = (unsigned char)(u >> (56 - 8 * k));
  }
  be[n++] = 3;
  for (uint32_t i = 0; i < 3; i++) {
    be[n++] = 0; be[n++] = 0; be[n++] = 0; be[n++] = (unsigned char)i;
  }
  p = tt_write(".ply", be, n);
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  assert_true(tbld_mesh_vertices(ctx, r)[8] == 2.5);
  assert_int_equal(tbld_mesh_triangles(ctx, r)[2], 2);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  /* OBJ with slashes, negative indices and a quad; COFF with colours */
  const char *obj = "# test\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nv 0 1 0\ng roof\nf 1/1/1 2/1/1 3/1/1 -1/1/1\n";
  p = TT_WRITE_STR(".obj", obj);
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, r), 2);
  assert_int_equal(tbld_mesh_triangles(ctx, r)[5], 3);
  assert_int_equal(tbld_mesh_labels(ctx, r)[1], TBLD_LABEL_ROOF);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
  const char *coff = "COFF\n# c\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2 128 128 128\n";
  p = TT_WRITE_STR(".off", coff);
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &r), TBLD_OK);
  assert_int_equal(tbld_mesh_num_triangles(ctx, r), 1);
  unlink(p);
  free(p);
  tbld_mesh_free(r);
}

typedef struct {
  const char *suffix, *content, *want;
  int code;
  size_t len; /* bytes of content when it holds NULs (0: strlen) */
} bad_case;

static void malformed_files_give_clear_errors(void **state) {
  tbld_context *ctx = *state;
  const bad_case cases[] = {
      {".ply", "plx\nformat ascii 1.0\nend_header\n", "no 'ply' magic", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 3\n", "no end_header", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 2.0x\nend_header\n", "", TBLD_OK, 0},
      {".ply", "ply\nformat weird 1.0\nend_header\n", "unknown PLY format", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n",
       "line 9: element 'vertex' #1", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
       "vertex index 7 is out of range", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 zero 0\n",
       "malformed", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float y\nproperty float z\nend_header\n0 0\n",
       "lacks an x", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty double x\nproperty double y\n"
               "property double z\nend_header\n\1\2\3",
       "truncated", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 nan 0\n",
       "non-finite", TBLD_EFORMAT, 0},
      /* an element without properties: nothing bounds its count (a fuzzer's input ran for ever) */
      {".ply", "ply\nformat binary_big_endian 1.0\nelement vert 3333333333133\nend_header\n",
       "element 'vert' has 3333333333133 rows but no property", TBLD_EFORMAT, 0},
      {".ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\n"
               "element empty 2\nend_header\n\n\n",
       "element 'empty' has 2 rows but no property", TBLD_EFORMAT, 0},
      {".off", "OFF\n4 1 0\n0 0 0\n1 0 0\n", "ends after 2 of 4 vertices", TBLD_EFORMAT, 0},
      {".off", "OFF\n-5 99999999999 0\n", "bad OFF counts", TBLD_EFORMAT, 0},
      {".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range", TBLD_EFORMAT, 0},
      {".off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "ends after 1 of 2 faces", TBLD_EFORMAT, 0},
      {".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "bad vertex count", TBLD_EFORMAT, 0},
      {".off", "OFF BINARY\n", "binary OFF", TBLD_EUNSUPPORTED, 0},
      {".off", "", "no OFF keyword", TBLD_EFORMAT, 0},
      {".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n", "line 4", TBLD_EFORMAT, 0},
      {".obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", "face index 9 is out of range", TBLD_EFORMAT, 0},
      {".obj", "v 0 0\n", "line 1: a vertex needs three numbers", TBLD_EFORMAT, 0},
      {".obj", "v 0 0 0\nv 1 0 0\nf 1 2\n", "fewer than 3", TBLD_EFORMAT, 0},
      {".stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "three 'vertex", TBLD_EFORMAT, 0},
      {".stl", "an 80-byte header that does not start with the s-word, then a count of 1 triangl\1\0\0\0",
       "header says 1 triangles", TBLD_EFORMAT, 84},
      {".stl", "tiny", "too short", TBLD_EFORMAT, 0},
      {".xyz", "0 0 0\n", "unknown mesh format", TBLD_EFORMAT, 0},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    char *p = tt_write(cases[i].suffix, cases[i].content, cases[i].len ? cases[i].len : strlen(cases[i].content));
    tbld_mesh *m = (tbld_mesh *)1;
    int rc = tbld_mesh_read(ctx, p, NULL, &m);
    if (rc != cases[i].code || !strstr(tbld_context_errmsg(ctx), cases[i].want))
      fprintf(stderr, "case %zu: rc %d msg '%s'\n", i, rc, tbld_context_errmsg(ctx));
    assert_int_equal(rc, cases[i].code);
    if (rc != TBLD_OK) {
      assert_null(m);
      assert_non_null(strstr(tbld_context_errmsg(ctx), p)); /* names the file */
      assert_non_null(strstr(tbld_context_errmsg(ctx), cases[i].want));
    }
    tbld_mesh_free(rc == TBLD_OK ? m : NULL);
    unlink(p);
    free(p);
  }
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, "/nonexistent/dir/x.ply", NULL, &m), TBLD_EIO);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "/nonexistent/dir/x.ply: cannot open"));
  assert_int_equal(tbld_mesh_read(ctx, "/tmp", NULL, &m), TBLD_EIO);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "is a directory"));
}

/* Every truncation and many byte flips of valid files: no crash, no leak, OK or a clean error. */
static void truncated_and_corrupted_files_never_crash(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  const char *suffixes[] = {".ply", ".obj", ".off", ".stl"};
  for (int s = 0; s < 4; s++) {
    char *p = tt_tmp(suffixes[s]);
    assert_int_equal(tbld_mesh_write(ctx, m, p, NULL), TBLD_OK);
    FILE *f = fopen(p, "rb");
    unsigned char data[8192];
    size_t n = fread(data, 1, sizeof data, f);
    fclose(f);
    char *q = tt_tmp(suffixes[s]);
    srand(77 + s);
    for (size_t len = 0; len <= n; len++) {
      for (int flip = 0; flip < 3; flip++) {
        unsigned char copy[8192];
        memcpy(copy, data, n);
        if (flip && len) copy[(size_t)rand() % len] ^= (unsigned char)(1 + rand() % 255);
        FILE *g = fopen(q, "wb");
        fwrite(copy, 1, len, g);
        fclose(g);
        tbld_mesh *r = NULL;
        int rc = tbld_mesh_read(ctx, q, NULL, &r);
        assert_true(rc == TBLD_OK || rc == TBLD_EFORMAT || rc == TBLD_EUNSUPPORTED);
        if (rc == TBLD_OK) {
          /* whatever was read is a well-formed mesh the checker can take */
          tbld_check_report rep = TBLD_CHECK_REPORT_INIT;
          assert_int_equal(tbld_mesh_check(ctx, r, NULL, &rep), TBLD_OK);
        } else {
          assert_null(r);
        }
        tbld_mesh_free(r);
      }
    }
    unlink(q);
    unlink(p);
    free(q);
    free(p);
  }
  tbld_mesh_free(m);
}

/* The temporaries left beside `path` (its name followed by ".tmp."); other tests
   running at the same time write their own into the same folder. */
static int count_tmp_files(const char *path) {
  char dir[512], prefix[512];
  snprintf(dir, sizeof dir, "%s", path);
  *strrchr(dir, '/') = '\0';
  snprintf(prefix, sizeof prefix, "%s.tmp.", strrchr(path, '/') + 1);
  DIR *d = opendir(dir);
  int n = 0;
  struct dirent *e;
  while ((e = readdir(d)))
    if (strncmp(e->d_name, prefix, strlen(prefix)) == 0) n++;
  closedir(d);
  return n;
}

static void output_is_atomic(void **state) {
  tbld_context *ctx = *state;
  tbld_mesh *m = tt_cube(ctx, 12);
  /* a directory that does not exist: an error, nothing created */
  assert_int_equal(tbld_mesh_write(ctx, m, "/nonexistent-dir/out.ply", NULL), TBLD_EIO);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "/nonexistent-dir/out.ply"));
  assert_false(tt_exists("/nonexistent-dir/out.ply"));
  /* an unknown extension: refused before anything is written; an existing file is left alone */
  char *p = TT_WRITE_STR(".mesh", "keep me");
  assert_int_equal(tbld_mesh_write(ctx, m, p, NULL), TBLD_EUNSUPPORTED);
  FILE *f = fopen(p, "rb");
  char buf[16] = {0};
  assert_int_equal(fread(buf, 1, sizeof buf, f), 7);
  fclose(f);
  assert_string_equal(buf, "keep me");
  /* an origin that does not fit an STL header: an error, and the old file is untouched */
  char *stl = TT_WRITE_STR(".stl", "old");
  tbld_write_options wo = TBLD_WRITE_OPTIONS_INIT;
  wo.use_origin = 1;
  wo.origin[0] = 1.2345678901234567e+300;
  wo.origin[1] = -1.2345678901234567e-300;
  wo.origin[2] = 9.8765432109876543e+200;
  assert_int_equal(tbld_mesh_write(ctx, m, stl, &wo), TBLD_EINVAL);
  f = fopen(stl, "rb");
  memset(buf, 0, sizeof buf);
  assert_int_equal(fread(buf, 1, sizeof buf, f), 3);
  fclose(f);
  assert_string_equal(buf, "old");
  /* and no temporaries are left behind, after failures or success */
  assert_int_equal(tbld_mesh_write(ctx, m, stl, NULL), TBLD_OK);
  assert_int_equal(count_tmp_files(stl), 0);
  assert_int_equal(count_tmp_files(p), 0);
  unlink(stl);
  unlink(p);
  free(stl);
  free(p);
  tbld_mesh_free(m);
}

/* Reading and writing a mesh of 180k faces are one stage each ("reading mesh", "writing mesh"), whose
 * fraction rises from 0 to 1 through more than 3 reports, in every format; a callback that cancels half-way
 * stops the call with TBLD_ECANCELED, no output file and no mesh. */
static void progress_reading_and_writing(void **state) {
  tbld_context *ctx = *state;
  TT_SKIP_UNDER_VALGRIND();
  tbld_mesh *m = tt_grid(ctx, 301, 301, NULL);
  const char *ext[] = {".ply", ".obj", ".off", ".stl", ".wrl"};
  for (size_t i = 0; i < sizeof ext / sizeof *ext; i++) {
    char *path = tt_tmp(ext[i]);
    tt_progress p = {.rising = 1};
    tbld_context_set_progress(ctx, tt_on_progress, &p);
    assert_int_equal(tbld_mesh_write(ctx, m, path, NULL), TBLD_OK);
    assert_int_equal(p.stages, 1);
    assert_string_equal(p.stage, "writing mesh");
    assert_true(p.rising && p.last == 1 && p.reports > 3);
    if (strcmp(ext[i], ".wrl")) {
      tbld_mesh *r = NULL;
      memset(&p, 0, sizeof p), p.rising = 1;
      assert_int_equal(tbld_mesh_read(ctx, path, NULL, &r), TBLD_OK);
      assert_int_equal(p.stages, 1);
      assert_string_equal(p.stage, "reading mesh");
      assert_true(p.rising && p.last == 1 && p.reports > 3);
      assert_int_equal(tbld_mesh_num_triangles(ctx, r), tbld_mesh_num_triangles(ctx, m));
      tbld_mesh_free(r);
      memset(&p, 0, sizeof p), p.rising = 1, p.cancel_at = 0.5;
      r = NULL;
      assert_int_equal(tbld_mesh_read(ctx, path, NULL, &r), TBLD_ECANCELED);
      assert_null(r);
      assert_true(p.last > 0.5 && p.last < 1);
    }
    unlink(path);
    memset(&p, 0, sizeof p), p.rising = 1, p.cancel_at = 0.5;
    assert_int_equal(tbld_mesh_write(ctx, m, path, NULL), TBLD_ECANCELED);
    assert_non_null(strstr(tbld_context_errmsg(ctx), "canceled"));
    assert_false(tt_exists(path));
    assert_int_equal(count_tmp_files(path), 0);
    tbld_context_set_progress(ctx, NULL, NULL);
    free(path);
  }
  tbld_mesh_free(m);
}

/* A PLY with data after its last element is refused, ASCII or binary; trailing blank lines are not data. */
static void ply_junk_after_the_last_element(void **state) {
  tbld_context *ctx = *state;
  static const char head[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  char text[512];
  snprintf(text, sizeof text, "%s\n  \n", head);
  char *p = tt_write(".ply", text, strlen(text));
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &m), TBLD_OK);
  tbld_mesh_free(m), m = NULL, unlink(p), free(p);
  snprintf(text, sizeof text, "%s3 0 2 1\n", head);
  p = tt_write(".ply", text, strlen(text));
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &m), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "8 bytes after the last element the header declares"));
  unlink(p), free(p);
  tbld_mesh *cube = tt_cube(ctx, 12);
  char *bin = tt_tmp(".ply");
  assert_int_equal(tbld_mesh_write(ctx, cube, bin, NULL), TBLD_OK);
  FILE *f = fopen(bin, "ab");
  fputs("junk", f);
  fclose(f);
  assert_int_equal(tbld_mesh_read(ctx, bin, NULL, &m), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "4 bytes after the last element"));
  unlink(bin), free(bin), tbld_mesh_free(cube);
}

/* An STL without a triangle, and a vertex at 1e300 m, are malformed, named so. */
static void empty_stl_and_absurd_coordinates(void **state) {
  tbld_context *ctx = *state;
  unsigned char stl[84] = {0};
  char *p = tt_write(".stl", stl, sizeof stl);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &m), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "the STL has no triangle"));
  unlink(p), free(p);
  static const char off[] = "OFF\n3 1 0\n0 0 0\n1e300 0 0\n0 1 0\n3 0 1 2\n";
  p = tt_write(".off", off, strlen(off));
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &m), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "vertex 1 has an absurd (beyond 1e9 m) coordinate (1e+300)"));
  unlink(p), free(p);
}

/* Grids whose origin or values are no place on Earth (xllcorner 1e300, a sample of 1e308) are refused, naming
 * the file and the place: they gave "valid" terrains of infinite area. */
static void absurd_grids_refused(void **state) {
  tbld_context *ctx = *state;
  static const char a1[] = "ncols 2\nnrows 2\nxllcorner 1e300\nyllcorner 0\ncellsize 1\n1 2\n3 4\n";
  static const char a2[] = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 -1e308\n3 4\n";
  char *p1 = tt_write(".asc", a1, strlen(a1)), *p2 = tt_write(".asc", a2, strlen(a2));
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_read(ctx, p1, NULL, &g), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), p1));
  assert_non_null(strstr(tbld_context_errmsg(ctx), "is absurd (coordinates beyond 1e9)"));
  assert_int_equal(tbld_grid_read(ctx, p2, NULL, &g), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "row 0, column 1 is absurd for a height"));
  const double z[4] = {1, 2, 3, 1e308};
  tbld_grid_geometry geom = TBLD_GRID_GEOMETRY_INIT;
  geom.nx = geom.ny = 2;
  assert_int_equal(tbld_grid_new(ctx, &geom, z, 2, TBLD_ROWS_SOUTH_FIRST, NULL, &g), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "grid value 1e+308 at row 1, column 1 is absurd"));
  assert_null(g);
  unlink(p1), unlink(p2), free(p1), free(p2);
}

/* Messages that said something else: a contour file without an extension ("unknown contour format 0"), and
 * an ASCII PLY whose vertex count is larger than its vertex lines ("more values than the header declares"). */
static void messages_say_what_is_wrong(void **state) {
  tbld_context *ctx = *state;
  tbld_contours *c = NULL;
  assert_int_equal(tbld_contours_read(ctx, "/tmp/contours_without_extension", NULL, &c), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "no extension to tell the contour format by"));
  static const char ply[] = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  char *p = tt_write(".ply", ply, strlen(ply));
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, p, NULL, &m), TBLD_EFORMAT);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "or the header's element counts do not match the file"));
  unlink(p), free(p);
}

/* /dev/zero, which never ends, is refused once it has sent the pipe limit (a knob: 4 MiB here, 1 GiB in use). */
static void endless_input_refused(void **state) {
  tbld_context *ctx = *state;
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_PIPE_LIMIT, 4 << 20), TBLD_OK);
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_read(ctx, "/dev/zero", NULL, &m), TBLD_EFORMAT);
  assert_null(m);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "/dev/zero: not a regular file, and it sent more than 4 MiB"));
  assert_int_equal(tbld_test_set(ctx, TBLD_TEST_PIPE_LIMIT, 0), TBLD_OK);
}

static void format_from_path(void **state) {
  (void)state;
  assert_int_equal(tbld_format_from_path("a/b.PLY"), TBLD_FORMAT_PLY);
  assert_int_equal(tbld_format_from_path("x.obj"), TBLD_FORMAT_OBJ);
  assert_int_equal(tbld_format_from_path("x.Stl"), TBLD_FORMAT_STL);
  assert_int_equal(tbld_format_from_path("x.off"), TBLD_FORMAT_OFF);
  assert_int_equal(tbld_format_from_path("x.wrl"), TBLD_FORMAT_VRML);
  assert_int_equal(tbld_format_from_path("dir.ply/noext"), TBLD_FORMAT_AUTO);
  assert_int_equal(tbld_format_from_path("x.plyx"), TBLD_FORMAT_AUTO);
  assert_int_equal(tbld_format_from_path(NULL), TBLD_FORMAT_AUTO);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      TT(ply_keeps_doubles_labels_objects), TT(ply_float32_with_origin_is_exact_enough),
      TT(obj_off_keep_full_precision), TT(stl_is_welded_back), TT(vrml_has_colour_per_material), TT(materials_round_trip),
      TT(polygons_and_foreign_files), TT(malformed_files_give_clear_errors),
      TT(truncated_and_corrupted_files_never_crash), TT(output_is_atomic), TT(progress_reading_and_writing), TT(format_from_path),
      TT(endless_input_refused), TT(ply_junk_after_the_last_element),
      TT(empty_stl_and_absurd_coordinates), TT(absurd_grids_refused), TT(messages_say_what_is_wrong),
  };
  return cmocka_run_group_tests_name("io", tests, NULL, NULL);
}
