/* Shared setup of the cmocka unit tests: a context per test, temporary files, small meshes. */
#ifndef TBLD_TEST_H
#define TBLD_TEST_H

#if defined(__GNUC__)
#  define TT_UNUSED __attribute__((unused))
#else
#  define TT_UNUSED
#endif

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cmocka.h>
#include <terrabld.h>

#include "../../lib/core/test_knobs.h" /* the library's private test knobs */

/* cmocka fixtures: *state becomes a fresh context. */
TT_UNUSED static int tt_setup(void **state) {
  tbld_context *ctx = NULL;
  if (tbld_context_new(&ctx) != TBLD_OK) return -1;
  *state = ctx;
  return 0;
}
TT_UNUSED static int tt_teardown(void **state) {
  tbld_context_free(*state);
  return 0;
}
#define TT(fn) cmocka_unit_test_setup_teardown(fn, tt_setup, tt_teardown)

/* Skips the test under valgrind (TBLD_UNDER_VALGRIND): CGAL's interval filters need the rounding modes that
 * valgrind ignores, so exact predicates there give other answers. */
#define TT_SKIP_UNDER_VALGRIND() \
  do {                            \
    if (getenv("TBLD_UNDER_VALGRIND")) { \
      skip();                     \
      return;                     \
    }                             \
  } while (0)

/* A temporary file path (in TBLD_TMPDIR or /tmp) ending in suffix; the caller frees it. */
TT_UNUSED static char *tt_tmp(const char *suffix) {
  const char *dir = getenv("TBLD_TMPDIR");
  if (!dir || !*dir) dir = "/tmp";
  char tmpl[512];
  snprintf(tmpl, sizeof tmpl, "%s/tbldtestXXXXXX", dir);
  char mk[600];
  snprintf(mk, sizeof mk, "mkdir -p '%s'", dir);
  if (system(mk) != 0) return NULL;
  int fd = mkstemp(tmpl);
  if (fd < 0) return NULL;
  close(fd);
  unlink(tmpl);
  char *p = malloc(strlen(tmpl) + strlen(suffix) + 1);
  strcpy(p, tmpl);
  strcat(p, suffix);
  return p;
}

/* Writes text to a new temporary file with the given suffix; returns its path (caller frees/unlinks). */
TT_UNUSED static char *tt_write(const char *suffix, const void *data, size_t n) {
  char *p = tt_tmp(suffix);
  FILE *f = fopen(p, "wb");
  assert_non_null(f);
  assert_int_equal(fwrite(data, 1, n, f), n);
  fclose(f);
  return p;
}
#define TT_WRITE_STR(suffix, s) tt_write((suffix), (s), strlen(s))

TT_UNUSED static int tt_exists(const char *path) { return access(path, F_OK) == 0; }

/* Unit cube with outward normals (12 faces); labels and objects set for round trips. */
static const double tt_cube_xyz[] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
static const uint32_t tt_cube_tri[] = {0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4,
                                       1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7};
static const uint8_t tt_cube_lab[] = {4, 4, 3, 3, 2, 2, 2, 2, 2, 2, 2, 2};
static const int32_t tt_cube_obj[] = {7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7, 7};

TT_UNUSED static tbld_mesh *tt_cube(tbld_context *ctx, size_t nfaces) {
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, tt_cube_xyz, 8, tt_cube_tri, nfaces, tt_cube_lab, tt_cube_obj, &m), TBLD_OK);
  return m;
}

/* A regular grid terrain of nx*ny vertices over [0,nx-1]x[0,ny-1] with z = f(x, y), normals up. */
TT_UNUSED static tbld_mesh *tt_grid(tbld_context *ctx, int nx, int ny, double (*f)(double, double)) {
  size_t nv = (size_t)nx * ny, nt = 2 * (size_t)(nx - 1) * (ny - 1);
  double *xyz = malloc(3 * nv * sizeof *xyz);
  uint32_t *tri = malloc(3 * nt * sizeof *tri);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      size_t v = (size_t)j * nx + i;
      xyz[3 * v] = i;
      xyz[3 * v + 1] = j;
      xyz[3 * v + 2] = f ? f(i, j) : 0.0;
    }
  size_t t = 0;
  for (int j = 0; j + 1 < ny; j++)
    for (int i = 0; i + 1 < nx; i++) {
      uint32_t a = (uint32_t)(j * nx + i), b = a + 1, c = a + (uint32_t)nx + 1, d = a + (uint32_t)nx;
      uint32_t q[6] = {a, b, c, a, c, d};
      memcpy(tri + 3 * t, q, sizeof q);
      t += 2;
    }
  tbld_mesh *m = NULL;
  assert_int_equal(tbld_mesh_new(ctx, xyz, nv, tri, nt, NULL, NULL, &m), TBLD_OK);
  free(xyz);
  free(tri);
  return m;
}

/* What the progress callback was told during one call: how many stages and the last one's name, how many
 * reports, whether the fractions rose from 0 (set rising to 1 first), the last fraction and the largest one
 * below 1; it cancels the call once the fraction passes cancel_at (when set below 1). */
typedef struct {
  char stage[32];
  int stages, reports, rising;
  double last, below_end, cancel_at;
} tt_progress;

TT_UNUSED static int tt_on_progress(void *user, double f, const char *stage) {
  tt_progress *p = user;
  if (!p->stages || strcmp(p->stage, stage)) {
    snprintf(p->stage, sizeof p->stage, "%s", stage);
    p->stages++;
    if (f != 0) p->rising = 0;
  } else if (f < p->last) p->rising = 0;
  if (f < 1 && f > p->below_end) p->below_end = f;
  p->last = f;
  p->reports++;
  return p->cancel_at > 0 && p->cancel_at < 1 && f > p->cancel_at;
}

#endif
