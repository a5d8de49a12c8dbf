/* Elevation grids: creation from arrays (orders, strides, voids) and the ESRI ASCII reader, good and bad. */
#include <math.h>

#include "tbld_test.h"

static void arrays_in_both_row_orders(void **state) {
  tbld_context *ctx = *state;
  tbld_grid_geometry g = TBLD_GRID_GEOMETRY_INIT;
  g.nx = 3;
  g.ny = 2;
  g.x0 = 100;
  g.y0 = 200;
  g.dx = 2;
  g.dy = 5;
  /* north row first, with a stride of 4 (one padding value per row) and -9 as nodata */
  const double north[] = {1, 2, 3, 0, 4, -9, 6, 0};
  const double south[] = {4, -9, 6, 1, 2, 3};
  double nod = -9;
  tbld_grid *a = NULL, *b = NULL;
  assert_int_equal(tbld_grid_new(ctx, &g, north, 4, TBLD_ROWS_NORTH_FIRST, &nod, &a), TBLD_OK);
  assert_int_equal(tbld_grid_new(ctx, &g, south, 3, TBLD_ROWS_SOUTH_FIRST, &nod, &b), TBLD_OK);
  const double *za = tbld_grid_values(ctx, a), *zb = tbld_grid_values(ctx, b);
  for (int i = 0; i < 6; i++) assert_true((isnan(za[i]) && isnan(zb[i])) || za[i] == zb[i]);
  assert_true(za[0] == 4 && isnan(za[1]) && za[3] == 1); /* southern row first */
  assert_int_equal(tbld_grid_num_voids(ctx, a), 1);
  tbld_grid_geometry out = TBLD_GRID_GEOMETRY_INIT;
  assert_int_equal(tbld_grid_get_geometry(ctx, a, &out), TBLD_OK);
  assert_true(out.nx == 3 && out.ny == 2 && out.x0 == 100 && out.dy == 5);
  const float f32[] = {1, 2, 3, 4, 5, 6};
  tbld_grid *c = NULL;
  assert_int_equal(tbld_grid_new_f32(ctx, &g, f32, 3, TBLD_ROWS_SOUTH_FIRST, NULL, &c), TBLD_OK);
  assert_true(tbld_grid_values(ctx, c)[5] == 6.0);
  assert_int_equal(tbld_grid_num_voids(ctx, c), 0);
  tbld_grid_free(a);
  tbld_grid_free(b);
  tbld_grid_free(c);
}

static void bad_arrays_are_refused(void **state) {
  tbld_context *ctx = *state;
  tbld_grid_geometry g = TBLD_GRID_GEOMETRY_INIT;
  g.nx = g.ny = 2;
  const double v[] = {0, 1, INFINITY, 3};
  tbld_grid *out = NULL;
  assert_int_equal(tbld_grid_new(ctx, &g, v, 2, TBLD_ROWS_SOUTH_FIRST, NULL, &out), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "row 1, column 0 is infinite"));
  const double ok[] = {0, 1, 2, 3};
  assert_int_equal(tbld_grid_new(ctx, &g, ok, 1, TBLD_ROWS_SOUTH_FIRST, NULL, &out), TBLD_EINVAL);
  g.dx = -1;
  assert_int_equal(tbld_grid_new(ctx, &g, ok, 2, TBLD_ROWS_SOUTH_FIRST, NULL, &out), TBLD_EINVAL);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "spacing"));
  g.dx = 1;
  g.version = 5;
  assert_int_equal(tbld_grid_new(ctx, &g, ok, 2, TBLD_ROWS_SOUTH_FIRST, NULL, &out), TBLD_EINVAL);
  assert_null(out);
}

static void asc_tolerant_header(void **state) {
  tbld_context *ctx = *state;
  /* CRLF, mixed case, extra blanks, xllcenter, no NODATA_value */
  const char *text = "NCOLS 3\r\n  nrows\t2\r\nXLLCENTER 10\r\nyllcenter   20\r\ncellsize 0.5\r\n"
                     "1 2 3\r\n  4   5 6  \r\n\r\n";
  char *p = TT_WRITE_STR(".asc", text);
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_read_asc(ctx, p, &g), TBLD_OK);
  tbld_grid_geometry geo = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &geo);
  assert_true(geo.nx == 3 && geo.ny == 2 && geo.x0 == 10 && geo.y0 == 20 && geo.dx == 0.5);
  const double *z = tbld_grid_values(ctx, g);
  assert_true(z[0] == 4 && z[2] == 6 && z[3] == 1); /* the file's last row is the southern one */
  tbld_grid_free(g);
  unlink(p);
  free(p);
  /* xllcorner: samples at cell centres */
  p = TT_WRITE_STR(".asc", "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 2\nnodata_value -1\n1 -1\n3 4\n");
  assert_int_equal(tbld_grid_read_asc(ctx, p, &g), TBLD_OK);
  tbld_grid_get_geometry(ctx, g, &geo);
  assert_true(geo.x0 == 1 && geo.y0 == 1);
  assert_int_equal(tbld_grid_num_voids(ctx, g), 1);
  assert_true(isnan(tbld_grid_values(ctx, g)[3]));
  tbld_grid_free(g);
  unlink(p);
  free(p);
}

static void asc_bad_input(void **state) {
  tbld_context *ctx = *state;
  const char *H = "ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\n";
  struct { const char *body, *want; } cases[] = {
      {"1 2\n3\n", "the data ends at row 1, column 1"},
      {"1 2\n3 4\n5\n", "line 8: more values than the 2 x 2"},
      {"1 2\nnan 4\n", "row 1, column 0 is NaN"},
      {"1 2\n3 x\n", "line 7: row 1, column 1 is not a number"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
    char text[512];
    snprintf(text, sizeof text, "%s%s", H, cases[i].body);
    char *p = TT_WRITE_STR(".asc", text);
    tbld_grid *g = (tbld_grid *)1;
    assert_int_equal(tbld_grid_read_asc(ctx, p, &g), TBLD_EFORMAT);
    assert_null(g);
    if (!strstr(tbld_context_errmsg(ctx), cases[i].want)) fprintf(stderr, "%s\n", tbld_context_errmsg(ctx));
    assert_non_null(strstr(tbld_context_errmsg(ctx), cases[i].want));
    assert_non_null(strstr(tbld_context_errmsg(ctx), p));
    unlink(p);
    free(p);
  }
  const char *headers[][2] = {
      {"ncols 1\nnrows 1\nxllcorner 0\nyllcorner 0\ncellsize 1\n5\n", "at least 2 x 2"},
      {"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize -1\n1 2\n3 4\n", "cellsize -1 must be positive"},
      {"ncols 2\nnrows 2\nxllcorner 0\ncellsize 1\n1 2\n3 4\n", "lacks one of"},
      {"ncols 2\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 1\nbogus 3\n1 2\n3 4\n", "unknown header key 'bogus'"},
      {"ncols 50000\nnrows 50000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n", "too short"},
      {"ncols 100000\nnrows 100000\nxllcorner 0\nyllcorner 0\ncellsize 1\n1 2\n",
       "10000000000 samples: a grid holds fewer than 2^32"},
      {"", "lacks one of"},
  };
  for (size_t i = 0; i < sizeof headers / sizeof *headers; i++) {
    char *p = TT_WRITE_STR(".asc", headers[i][0]);
    tbld_grid *g = NULL;
    assert_int_equal(tbld_grid_read_asc(ctx, p, &g), TBLD_EFORMAT);
    if (!strstr(tbld_context_errmsg(ctx), headers[i][1])) fprintf(stderr, "%s\n", tbld_context_errmsg(ctx));
    assert_non_null(strstr(tbld_context_errmsg(ctx), headers[i][1]));
    unlink(p);
    free(p);
  }
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_read_asc(ctx, "/nonexistent/dem.asc", &g), TBLD_EIO);
  assert_non_null(strstr(tbld_context_errmsg(ctx), "/nonexistent/dem.asc"));
}

static void real_dems(void **state) {
  tbld_context *ctx = *state;
  char path[1024];
  snprintf(path, sizeof path, "%s/fuji/fuji_512x512.asc", TBLD_SHARED_DATA);
  if (!tt_exists(path)) {
    fprintf(stderr, "skipped: %s not present\n", path);
    skip();
  }
  tbld_grid *g = NULL;
  assert_int_equal(tbld_grid_read_asc(ctx, path, &g), TBLD_OK);
  tbld_grid_geometry geo = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &geo);
  assert_true(geo.nx == 512 && geo.ny == 512 && geo.x0 == 0.5);
  const double *z = tbld_grid_values(ctx, g);
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < 512 * 512; i++) lo = fmin(lo, z[i]), hi = fmax(hi, z[i]);
  assert_float_equal(lo, 13.7, 1e-9); /* the README's range */
  assert_float_equal(hi, 3751.0, 1e-9);
  assert_true(z[511 * 512] == 497.8); /* the file's first value is the north-west sample */
  assert_int_equal(tbld_grid_num_voids(ctx, g), 0);
  tbld_grid_free(g);
  snprintf(path, sizeof path, "%s/landlab-colorado-asc/west_bijou_gully.asc", TBLD_SHARED_DATA);
  assert_int_equal(tbld_grid_read_asc(ctx, path, &g), TBLD_OK);
  assert_true(tbld_grid_num_voids(ctx, g) > 0); /* its large nodata region */
  tbld_grid_free(g);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      TT(arrays_in_both_row_orders), TT(bad_arrays_are_refused), TT(asc_tolerant_header), TT(asc_bad_input),
      TT(real_dems),
  };
  return cmocka_run_group_tests_name("grid", tests, NULL, NULL);
}
