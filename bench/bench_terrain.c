/* bench_terrain: grid -> TIN against the anchors (bare loop, hmm counts), the bound verified per sample.
 * Usage: bench_terrain FUJI.asc [RAINIER.tif]   (Fuji is padded to 513 x 513 as the anchors were) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <terrabld.h>

#include "bench_util.h"

enum { REPEAT = 7 };

static void die(tbld_context *ctx, const char *what) { bench_die("bench_terrain", ctx, what); }

/* The anchors' 513 x 513 grid: the last row and column copied once more. */
static tbld_grid *pad_513(tbld_context *ctx, const tbld_grid *g) {
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &G);
  size_t nx = G.nx + 1, ny = G.ny + 1;
  double *v = malloc(nx * ny * sizeof *v);
  const double *z = tbld_grid_values(ctx, g);
  for (size_t j = 0; j < ny; j++) /* the copied last PNG row is the southern one */
    for (size_t i = 0; i < nx; i++) {
      size_t sj = j == 0 ? 0 : j - 1, si = i < G.nx ? i : G.nx - 1;
      v[j * nx + i] = z[sj * G.nx + si];
    }
  G.nx = nx, G.ny = ny, G.y0 -= G.dy;
  tbld_grid *out = NULL;
  if (tbld_grid_new(ctx, &G, v, nx, TBLD_ROWS_SOUTH_FIRST, NULL, &out) != TBLD_OK) die(ctx, "pad");
  free(v);
  return out;
}

/* The floor: a bare loop writing double vertices and uint32 indices of the full grid into fresh buffers. */
static double bare_loop(const tbld_grid *g, tbld_context *ctx, double *sink) {
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &G);
  const double *z = tbld_grid_values(ctx, g);
  double t0 = now();
  size_t nx = G.nx, ny = G.ny;
  double *xyz = malloc(3 * nx * ny * sizeof *xyz);
  uint32_t *tri = malloc(6 * (nx - 1) * (ny - 1) * sizeof *tri);
  for (size_t j = 0; j < ny; j++)
    for (size_t i = 0; i < nx; i++) {
      double *p = xyz + 3 * (j * nx + i);
      p[0] = G.x0 + i * G.dx, p[1] = G.y0 + j * G.dy, p[2] = z[j * nx + i];
    }
  uint32_t *t = tri;
  for (size_t j = 0; j + 1 < ny; j++)
    for (size_t i = 0; i + 1 < nx; i++, t += 6) {
      uint32_t a = (uint32_t)(j * nx + i), b = a + 1, c = a + (uint32_t)nx, d = c + 1;
      t[0] = a, t[1] = b, t[2] = d, t[3] = a, t[4] = d, t[5] = c;
    }
  double dt = now() - t0;
  *sink += xyz[3 * nx * ny - 1] + tri[6 * (nx - 1) * (ny - 1) - 1];
  free(xyz), free(tri);
  return dt;
}

typedef struct {
  double ms;
  size_t tris;
  double max_err;
  size_t uncovered;
} result;

static result run(tbld_context *ctx, const tbld_grid *g, double max_error) {
  result r = {1e30, 0, 0, 0};
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  o.max_error = max_error;
  tbld_mesh *m = NULL;
  for (int k = 0; k < REPEAT; k++) {
    tbld_mesh_free(m);
    double t0 = now();
    if (tbld_terrain_from_grid(ctx, g, &o, &m) != TBLD_OK) die(ctx, "terrain");
    double dt = 1e3 * (now() - t0);
    if (dt < r.ms) r.ms = dt;
  }
  r.tris = tbld_mesh_num_triangles(ctx, m);
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  if (tbld_grid_deviation_measure(ctx, g, m, &d) != TBLD_OK) die(ctx, "deviation");
  r.max_err = d.max_error;
  r.uncovered = d.uncovered;
  tbld_mesh_free(m);
  return r;
}

static void line(const char *what, result r, const char *anchor) {
  printf("| %-30s | %9zu | %9.2f | %11.4f | %9zu | %-34s |\n", what, r.tris, r.ms, r.max_err, r.uncovered, anchor);
}

static void table_head(const char *title) {
  printf("\n%s\n\n", title);
  printf("| %-30s | %9s | %9s | %11s | %9s | %-34s |\n", "run", "triangles", "ms (best)", "true max err",
         "uncovered", "anchor (same grid)");
  printf("|--------------------------------|-----------|-----------|-------------|-----------|------------------------------------|\n");
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: bench_terrain FUJI.asc [RAINIER.tif]\n");
    return 2;
  }
  tbld_context *ctx = NULL;
  tbld_context_new(&ctx);
  tbld_grid *raw = NULL;
  if (tbld_grid_read_asc(ctx, argv[1], &raw) != TBLD_OK) die(ctx, argv[1]);
  tbld_grid *g = pad_513(ctx, raw);
  tbld_grid_free(raw);

  double sink = 0, bare = 1e30;
  for (int k = 0; k < REPEAT; k++) bare = fmin(bare, bare_loop(g, ctx, &sink));
  table_head("Fuji 513 x 513 (pixel units, heights in m)");
  result f = run(ctx, g, 0.0);
  char buf[64];
  snprintf(buf, sizeof buf, "bare loop %.2f ms (ratio %.2f)", 1e3 * bare, f.ms / (1e3 * bare));
  line("full resolution", f, buf);
  static const double err[3] = {1.0, 5.0, 20.0};
  static const size_t hmm_tris[3] = {378237, 123966, 20554};
  static const double hmm_ms[3] = {479.0, 170.0, 33.0};
  for (int k = 0; k < 3; k++) {
    result r = run(ctx, g, err[k]);
    char what[48], anc[96];
    snprintf(what, sizeof what, "adaptive, max error %g m", err[k]);
    snprintf(anc, sizeof anc, "hmm %zu (%+.2f%%), %.0f ms (%.1fx)", hmm_tris[k],
             100.0 * ((double)r.tris / (double)hmm_tris[k] - 1.0), hmm_ms[k], hmm_ms[k] / r.ms);
    line(what, r, anc);
  }
  tbld_context_set_threads(ctx, 1); /* the same strips one after the other: the speed per core against hmm's */
  for (int k = 0; k < 3; k++) {
    result r = run(ctx, g, err[k]);
    char what[48], anc[96];
    snprintf(what, sizeof what, "one thread, max error %g m", err[k]);
    snprintf(anc, sizeof anc, "hmm %.0f ms, one thread (%.1fx)", hmm_ms[k], hmm_ms[k] / r.ms);
    line(what, r, anc);
  }
  tbld_context_set_threads(ctx, 0);
  tbld_grid_free(g);

  if (argc > 2) {
    tbld_grid *rg = NULL;
    if (tbld_grid_read(ctx, argv[2], NULL, &rg) != TBLD_OK) die(ctx, argv[2]);
    tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
    tbld_grid_get_geometry(ctx, rg, &G);
    char title[128];
    snprintf(title, sizeof title, "SRTM Mt Rainier, reprojected to UTM: %zu x %zu samples, %.1f m cells", G.nx, G.ny,
             G.dx);
    table_head(title);
    line("full resolution", run(ctx, rg, 0.0), "");
    for (int k = 0; k < 3; k++) {
      char what[48];
      snprintf(what, sizeof what, "adaptive, max error %g m", err[k]);
      line(what, run(ctx, rg, err[k]), "");
    }
    tbld_grid_free(rg);
  }
  printf("\n(checksum %g)\n", sink);
  tbld_context_free(ctx);
  return 0;
}
