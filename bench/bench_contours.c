/* bench_contours: contours -> TIN (time, flat triangles) on OS Terrain 50 SK00, and the Fuji round trip
 * (grid -> contours every DZ -> TIN and kriging -> compared with the grid at every sample). Writes the
 * contours it triangulates as text files into DIR, for the bare CDT anchor (bench/bench_contours.py).
 * Usage: bench_contours SK00_contours.dxf FUJI.asc DIR */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <terrabld.h>

#include "bench_util.h"

enum { REPEAT = 7 }; /* the machine is shared: the best of several runs */

static void die(tbld_context *ctx, const char *what) { bench_die("bench_contours", ctx, what); }

static size_t npoints(tbld_context *ctx, const tbld_contours *c) {
  size_t n = 0, k;
  for (size_t i = 0; i < tbld_contours_count(ctx, c); i++) tbld_contours_points(ctx, c, i, &k), n += k;
  return n;
}

/* Best of REPEAT runs of the contour TIN; the last mesh and report are kept. */
static double tin(tbld_context *ctx, const tbld_contours *c, const tbld_contour_terrain_options *o, tbld_mesh **m,
                  tbld_contour_terrain_report *r) {
  double best = INFINITY;
  for (int k = 0; k < REPEAT; k++) {
    tbld_mesh_free(*m);
    *m = NULL;
    double t0 = now();
    if (tbld_terrain_from_contours(ctx, c, o, m, r) != TBLD_OK) die(ctx, "contour TIN");
    best = fmin(best, now() - t0);
  }
  return best;
}

/* One table row; the same contours are also timed without flat removal (cleaning, CDT, checks, heights). */
static void row(const char *name, size_t pts, double secs, const tbld_contour_terrain_report *r, const tbld_mesh *m,
                tbld_context *ctx, const tbld_contours *c, const tbld_contour_terrain_options *o, const char *txt,
                const double *b) {
  tbld_contour_terrain_options k = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
  if (o) k = *o;
  k.remove_flat = 0;
  tbld_mesh *m2 = NULL;
  tbld_contour_terrain_report r2 = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  double keep = tin(ctx, c, &k, &m2, &r2);
  tbld_mesh_free(m2);
  printf("TIN %s|%zu|%zu|%.3f|%.3f|%zu|%zu|%zu|%s|%.17g,%.17g,%.17g,%.17g\n", name, pts,
         tbld_mesh_num_triangles(ctx, m), secs, keep, r->flat_found, r->flat_left, r->inserted, txt, b[0], b[1], b[2],
         b[3]);
}

int main(int argc, char **argv) {
  if (argc < 4) {
    fprintf(stderr, "usage: bench_contours SK00_contours.dxf FUJI.asc DIR\n");
    return 2;
  }
  tbld_context *ctx = NULL;
  tbld_context_new(&ctx);
  char path[1024];
  /* 1. OS Terrain 50 SK00 */
  tbld_contours *c = NULL;
  double t0 = now();
  if (tbld_contours_read(ctx, argv[1], NULL, &c) != TBLD_OK) die(ctx, argv[1]);
  double tread = now() - t0;
  tbld_mesh *m = NULL;
  tbld_contour_terrain_report r = TBLD_CONTOUR_TERRAIN_REPORT_INIT;
  double secs = tin(ctx, c, NULL, &m, &r);
  double bb[6];
  tbld_mesh_bbox(ctx, m, bb);
  double b4[4] = {bb[0], bb[1], bb[3], bb[4]};
  snprintf(path, sizeof path, "%s/sk00.txt", argv[3]);
  if (tbld_contours_write(ctx, c, path, TBLD_CONTOURS_TEXT, NULL) != TBLD_OK) die(ctx, path);
  printf("READ SK00 DXF %.3f s\n", tread);
  row("SK00 (DXF)", npoints(ctx, c), secs, &r, m, ctx, c, NULL, path, b4);
  tbld_mesh_free(m), m = NULL;
  tbld_contours_free(c);
  /* 2. Fuji round trip */
  tbld_grid *g = NULL;
  if (tbld_grid_read(ctx, argv[2], NULL, &g) != TBLD_OK) die(ctx, argv[2]);
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  tbld_grid_get_geometry(ctx, g, &G);
  const double *z0 = tbld_grid_values(ctx, g);
  tbld_mesh *full = NULL;
  if (tbld_terrain_from_grid(ctx, g, NULL, &full) != TBLD_OK) die(ctx, "full TIN");
  double bounds[4] = {G.x0, G.y0, G.x0 + (double)(G.nx - 1) * G.dx, G.y0 + (double)(G.ny - 1) * G.dy};
  double dzs[2] = {5, 20};
  for (int k = 0; k < 2; k++) {
    double dz = dzs[k];
    if (tbld_mesh_slice(ctx, full, 0.0, dz, &c) != TBLD_OK) die(ctx, "slice");
    snprintf(path, sizeof path, "%s/fuji_%g.txt", argv[3], dz);
    if (tbld_contours_write(ctx, c, path, TBLD_CONTOURS_TEXT, NULL) != TBLD_OK) die(ctx, path);
    tbld_contour_terrain_options o = TBLD_CONTOUR_TERRAIN_OPTIONS_INIT;
    o.use_bounds = 1;
    memcpy(o.bounds, bounds, sizeof bounds);
    secs = tin(ctx, c, &o, &m, &r);
    char name[64];
    snprintf(name, sizeof name, "Fuji %g m contours", dz);
    row(name, npoints(ctx, c), secs, &r, m, ctx, c, &o, path, bounds);
    tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
    if (tbld_grid_deviation_measure(ctx, g, m, &d) != TBLD_OK) die(ctx, "deviation");
    printf("RT %g|TIN|%.3f|%.3f|%.3f|%zu|%.3f\n", dz, d.rms_error, d.max_error, d.rms_error / dz, d.uncovered, secs);
    tbld_mesh_free(m), m = NULL;
    tbld_contours_grid_options go = TBLD_CONTOURS_GRID_OPTIONS_INIT;
    go.method = TBLD_GRID_BY_KRIGING, go.cell = G.dx, go.use_bounds = 1;
    memcpy(go.bounds, bounds, sizeof bounds);
    tbld_contours_grid_report gr = TBLD_CONTOURS_GRID_REPORT_INIT;
    tbld_grid *kg = NULL;
    t0 = now();
    if (tbld_contours_to_grid(ctx, c, &go, &kg, &gr) != TBLD_OK) die(ctx, "kriging");
    double tk = now() - t0;
    tbld_grid_geometry K = TBLD_GRID_GEOMETRY_INIT;
    tbld_grid_get_geometry(ctx, kg, &K);
    if (K.nx != G.nx || K.ny != G.ny) die(ctx, "kriging grid size");
    const double *zk = tbld_grid_values(ctx, kg);
    double se = 0, mx = 0;
    size_t n = 0;
    for (size_t i = 0; i < G.nx * G.ny; i++)
      if (!isnan(z0[i]) && !isnan(zk[i])) {
        double e = zk[i] - z0[i];
        se += e * e, mx = fmax(mx, fabs(e)), n++;
      }
    static const char *const models[] = {"spherical", "exponential", "power"};
    printf("RT %g|kriging (%s, %zu points)|%.3f|%.3f|%.3f|%zu|%.3f\n", dz, models[gr.model % 3], gr.points,
           sqrt(se / (double)n), mx, sqrt(se / (double)n) / dz, G.nx * G.ny - n, tk);
    tbld_grid_free(kg);
    tbld_contours_free(c);
  }
  tbld_mesh_free(full);
  tbld_grid_free(g);
  tbld_context_free(ctx);
  return 0;
}
