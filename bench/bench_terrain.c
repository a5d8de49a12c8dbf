/* bench_terrain: grid -> TIN against the anchors, the bound verified per sample: a bare loop, hmm's library
 * call (hmm_bench of ../shared/anchors/hmm) and the npm packages martini and delatin (bench/tin_js.mjs under
 * node) on the same grid, each in its own process, alternating with our call.
 * Usage: bench_terrain FUJI.asc [RAINIER.tif] [--hmm DIR] [--js NODE_MODULES]   (Fuji is padded to 513 x 513
 * as hmm's grids are; DIR: what ../shared/anchors/hmm/build.sh prints; NODE_MODULES: where
 * `npm install @mapbox/martini delatin` put them) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <terrabld.h>

#include "bench_util.h"

enum { REPEAT = 7 };

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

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

/* An anchor run alternating with ours: its name, its command, and its median ms and triangles. */
typedef struct {
  const char *name;
  char cmd[1024]; /* printf format of the command, taking the max error */
  double ms[REPEAT], med;
  size_t tris;
} anchor;

enum { MAX_ANCHORS = 3 };

/* The anchor once: its ms (triangles into *tris), or -1 when it did not run. */
static double anchor_once(const anchor *a, double max_error, size_t *tris) {
  char cmd[1100], line[256];
  snprintf(cmd, sizeof cmd, a->cmd, max_error);
  FILE *p = popen(cmd, "r");
  double ms = -1;
  while (p && fgets(line, sizeof line, p)) {
    size_t np = 0;
    if (sscanf(line, "%*s lib err %*g: %zu points, %zu triangles, ms median %lf", &np, tris, &ms) != 3) ms = -1;
  }
  if (p) pclose(p);
  return ms;
}

/* Our call REPEAT times (the median), each followed by one run of each anchor (their medians too). */
static result run(tbld_context *ctx, const tbld_grid *g, double max_error, anchor *a, int na) {
  result r = {0, 0, 0, 0};
  double ours[REPEAT];
  tbld_terrain_options o = TBLD_TERRAIN_OPTIONS_INIT;
  o.max_error = max_error;
  tbld_mesh *m = NULL;
  for (int k = 0; k < REPEAT; k++) {
    tbld_mesh_free(m);
    double t0 = now();
    if (tbld_terrain_from_grid(ctx, g, &o, &m) != TBLD_OK) die(ctx, "terrain");
    ours[k] = 1e3 * (now() - t0);
    for (int i = 0; i < na; i++)
      if ((a[i].ms[k] = anchor_once(&a[i], max_error, &a[i].tris)) < 0) {
        fprintf(stderr, "bench_terrain: the anchor did not run: %s\n", a[i].cmd);
        exit(2);
      }
  }
  qsort(ours, REPEAT, sizeof *ours, cmp_double);
  r.ms = ours[REPEAT / 2];
  for (int i = 0; i < na; i++) qsort(a[i].ms, REPEAT, sizeof(double), cmp_double), a[i].med = a[i].ms[REPEAT / 2];
  r.tris = tbld_mesh_num_triangles(ctx, m);
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  if (tbld_grid_deviation_measure(ctx, g, m, &d) != TBLD_OK) die(ctx, "deviation");
  r.max_err = d.max_error;
  r.uncovered = d.uncovered;
  tbld_mesh_free(m);
  return r;
}

/* The grid as hmm reads it: raw little-endian float32, row-major, north first. */
static void write_f32(tbld_context *ctx, const tbld_grid *g, const char *path) {
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &G);
  const double *z = tbld_grid_values(ctx, g);
  FILE *f = fopen(path, "wb");
  if (!f) die(ctx, path);
  for (size_t j = G.ny; j-- > 0;)
    for (size_t i = 0; i < G.nx; i++) {
      float v = (float)z[j * G.nx + i];
      fwrite(&v, sizeof v, 1, f);
    }
  fclose(f);
}

static void line(const char *what, result r, const char *anchor) {
  printf("| %-30s | %9zu | %9.2f | %11.4f | %9zu | %s |\n", what, r.tris, r.ms, r.max_err, r.uncovered, anchor);
}

static void table_head(const char *title) {
  printf("\n%s\n\n", title);
  printf("| %-30s | %9s | %9s | %11s | %9s | %s |\n", "run", "triangles", "ms (median)", "true max err",
         "uncovered", "anchors (same grid, same run): triangles (vs ours), ms median (their ms / ours)");
  printf("|--------------------------------|-----------|-----------|-------------|-----------|------------------------------------|\n");
}

int main(int argc, char **argv) {
  const char *paths[2] = {NULL, NULL}, *hmm = NULL, *js = NULL;
  for (int i = 1, n = 0; i < argc; i++)
    if (!strcmp(argv[i], "--hmm") && i + 1 < argc) hmm = argv[++i];
    else if (!strcmp(argv[i], "--js") && i + 1 < argc) js = argv[++i];
    else if (n < 2) paths[n++] = argv[i];
  if (!paths[0]) {
    fprintf(stderr, "usage: bench_terrain FUJI.asc [RAINIER.tif] [--hmm DIR] [--js NODE_MODULES]\n");
    return 2;
  }
  tbld_context *ctx = NULL;
  tbld_context_new(&ctx);
  tbld_grid *raw = NULL;
  if (tbld_grid_read_asc(ctx, paths[0], &raw) != TBLD_OK) die(ctx, paths[0]);
  tbld_grid *g = pad_513(ctx, raw);
  tbld_grid_free(raw);
  char f32[256];
  snprintf(f32, sizeof f32, "%s/fuji_513.f32", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
  if (hmm || js) write_f32(ctx, g, f32);
  /* each anchor on the same grid, one timed call per run (and one untimed before it) */
  static anchor a[MAX_ANCHORS];
  int na = 0;
  if (hmm) {
    a[na].name = "hmm";
    snprintf(a[na].cmd, sizeof a->cmd, "%s/hmm_bench %s 513 513 1 %%g", hmm, f32);
    na++;
  }
  for (int t = 0; js && t < 2; t++, na++) {
    a[na].name = t ? "delatin" : "martini";
    snprintf(a[na].cmd, sizeof a->cmd, "node %s/tin_js.mjs %s %s %s 513 513 1 %%g", TBLD_BENCH_DIR, a[na].name, js, f32);
  }

  double sink = 0, bare = 1e30;
  for (int k = 0; k < REPEAT; k++) bare = fmin(bare, bare_loop(g, ctx, &sink));
  table_head("Fuji 513 x 513 (pixel units, heights in m)");
  result f = run(ctx, g, 0.0, NULL, 0);
  char buf[64];
  snprintf(buf, sizeof buf, "bare loop %.2f ms (ratio %.2f)", 1e3 * bare, f.ms / (1e3 * bare));
  line("full resolution", f, buf);
  static const double err[3] = {1.0, 5.0, 20.0};
  for (int t = 0; t < 2; t++) { /* all threads; then one, the strips one after the other: the speed per core */
    tbld_context_set_threads(ctx, t ? 1 : 0);
    for (int k = 0; k < 3; k++) {
      result r = run(ctx, g, err[k], a, na);
      char what[48], anc[512] = "";
      snprintf(what, sizeof what, "%s, max error %g m", t ? "one thread" : "adaptive", err[k]);
      for (int i = 0, n = 0; i < na; i++)
        n += snprintf(anc + n, sizeof anc - (size_t)n, "%s%s %zu (%+.1f%%), %.1f ms (%.2fx)", i ? "; " : "", a[i].name,
                      a[i].tris, 100.0 * ((double)a[i].tris / (double)r.tris - 1.0), a[i].med, a[i].med / r.ms);
      line(what, r, anc);
    }
  }
  tbld_context_set_threads(ctx, 0);
  tbld_grid_free(g);

  if (paths[1]) {
    tbld_grid *rg = NULL;
    if (tbld_grid_read(ctx, paths[1], NULL, &rg) != TBLD_OK) die(ctx, paths[1]);
    tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
    tbld_grid_get_geometry(ctx, rg, &G);
    char title[128];
    snprintf(title, sizeof title, "SRTM Mt Rainier, reprojected to UTM: %zu x %zu samples, %.1f m cells", G.nx, G.ny,
             G.dx);
    table_head(title);
    line("full resolution", run(ctx, rg, 0.0, NULL, 0), "");
    for (int k = 0; k < 3; k++) {
      char what[48];
      snprintf(what, sizeof what, "adaptive, max error %g m", err[k]);
      line(what, run(ctx, rg, err[k], NULL, 0), "");
    }
    tbld_grid_free(rg);
  }
  printf("\n(checksum %g)\n", sink);
  tbld_context_free(ctx);
  return 0;
}
