/* bench_core: times the foundation on a synthetic terrain grid and prints a table (no assertions).
 * Usage: bench_core [N]   (an N x N vertex grid, default 513: 2*512*512 = 524,288 triangles) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <terrabld.h>

#include "bench_util.h"

static void row(const char *what, size_t n, double s) {
  printf("| %-38s | %10zu | %9.1f | %9.2f |\n", what, n, 1e3 * s, n / s / 1e6);
}

int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 513;
  if (n < 2) n = 513;
  size_t nv = (size_t)n * n, nt = 2 * (size_t)(n - 1) * (n - 1);
  double *xyz = malloc(3 * nv * sizeof *xyz);
  uint32_t *tri = malloc(3 * nt * sizeof *tri);
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      double *p = xyz + 3 * ((size_t)j * n + i);
      p[0] = 500000 + 10.0 * i; /* UTM-like coordinates, 10 m cells */
      p[1] = 6000000 + 10.0 * j;
      p[2] = 100 * sin(0.01 * i) * cos(0.013 * j) + 3 * sin(0.3 * i + 0.2 * j);
    }
  size_t t = 0;
  for (int j = 0; j + 1 < n; j++)
    for (int i = 0; i + 1 < n; i++) {
      uint32_t a = (uint32_t)(j * n + i), b = a + 1, c = a + (uint32_t)n + 1, d = a + (uint32_t)n;
      uint32_t q[6] = {a, b, c, a, c, d};
      memcpy(tri + 3 * t, q, sizeof q);
      t += 2;
    }
  tbld_context *ctx;
  tbld_context_new(&ctx);
  printf("libterrabld %s, grid %d x %d (%zu triangles)\n\n", tbld_version_string(), n, n, nt);
  printf("| %-38s | %10s | %9s | %9s |\n", "operation", "triangles", "ms", "M tri/s");
  printf("|%s|%s|%s|%s|\n", "----------------------------------------", "------------", "-----------", "-----------");
  tbld_mesh *m = NULL;
  double t0 = now();
  tbld_mesh_new(ctx, xyz, nv, tri, nt, NULL, NULL, &m);
  row("tbld_mesh_new (copy arrays)", nt, now() - t0);
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  co.self_intersections = 0;
  t0 = now();
  tbld_mesh_check(ctx, m, &co, &r);
  row("check, topology only", nt, now() - t0);
  co.self_intersections = 1;
  t0 = now();
  tbld_mesh_check(ctx, m, &co, &r);
  row("check, with exact self-intersections", nt, now() - t0);
  if (!r.valid || !r.single_border) printf("unexpected: the grid is not valid with one border\n");
  tbld_lists *l = NULL;
  t0 = now();
  tbld_mesh_boundary_loops(ctx, m, &l);
  row("boundary loops", nt, now() - t0);
  tbld_lists_free(l);
  const char *exts[] = {"ply", "obj", "off", "stl"};
  char path[256];
  for (int e = 0; e < 4; e++) {
    snprintf(path, sizeof path, "/tmp/bench_core_%d.%s", (int)getpid(), exts[e]);
    char label[64];
    t0 = now();
    tbld_mesh_write(ctx, m, path, NULL);
    snprintf(label, sizeof label, "write %s", exts[e]);
    row(label, nt, now() - t0);
    tbld_mesh *back = NULL;
    t0 = now();
    tbld_mesh_read(ctx, path, NULL, &back);
    snprintf(label, sizeof label, "read %s%s", exts[e], e == 3 ? " (+weld)" : "");
    row(label, nt, now() - t0);
    tbld_mesh_free(back);
    remove(path);
  }
  tbld_locator *loc = NULL;
  t0 = now();
  tbld_locator_new(ctx, m, &loc);
  row("locator build", nt, now() - t0);
  size_t q = 100000;
  srand(1);
  t0 = now();
  for (size_t i = 0; i < q; i++) {
    double p[3] = {500000 + 10.0 * (n - 1) * rand() / RAND_MAX, 6000000 + 10.0 * (n - 1) * rand() / RAND_MAX, 50};
    uint32_t f;
    tbld_locator_nearest(ctx, loc, p, &f, NULL, NULL);
  }
  double dt = now() - t0;
  printf("| %-38s | %10zu | %9.1f | %9.2f |  (queries, M/s)\n", "nearest-face queries", q, 1e3 * dt, q / dt / 1e6);
  tbld_locator_free(loc);
  tbld_mesh_free(m);
  tbld_context_free(ctx);
  free(xyz);
  free(tri);
  return 0;
}
