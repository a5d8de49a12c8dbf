/* Grid-to-mesh deviation: every triangle rasterised over the grid, each sample's vertical error kept. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/grid_internal.h"
#include "../core/versioned.h"

static int measure(tbld_context *ctx, const tbld_grid *g, const tbld_mesh *m, tbld_grid_deviation *out) {
  const tbld_grid_geometry *G = &g->geom;
  size_t nx = G->nx, ny = G->ny;
  double *best = tbld__malloc(nx * ny, sizeof(double));
  if (!best) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a %zu x %zu deviation map", nx, ny);
  for (size_t i = 0; i < nx * ny; i++) best[i] = INFINITY;
  for (size_t f = 0; f < m->nt; f++) {
    if (tbld__progress_items(ctx, 0, 0.9, f, m->nt) != TBLD_OK) {
      free(best);
      return TBLD_ECANCELED;
    }
    double u[3], v[3], z[3];
    for (int k = 0; k < 3; k++) {
      const double *p = m->xyz + 3 * (size_t)m->tri[3 * f + k];
      u[k] = (p[0] - G->x0) / G->dx, v[k] = (p[1] - G->y0) / G->dy, z[k] = p[2];
    }
    double det = (u[1] - u[0]) * (v[2] - v[0]) - (v[1] - v[0]) * (u[2] - u[0]);
    if (det < 0) {
      free(best);
      return tbld__error(ctx, TBLD_EINVAL, "triangle %zu faces down (clockwise seen from above)", f);
    }
    if (det == 0) continue;
    /* Samples on an edge belong to both faces: a relative tolerance keeps them covered despite rounding. */
    const double eps = 1e-9;
    double umin = fmin(u[0], fmin(u[1], u[2])), umax = fmax(u[0], fmax(u[1], u[2]));
    double vmin = fmin(v[0], fmin(v[1], v[2])), vmax = fmax(v[0], fmax(v[1], v[2]));
    double i0 = fmax(ceil(umin - 1e-6), 0.0), i1 = fmin(floor(umax + 1e-6), (double)nx - 1);
    double j0 = fmax(ceil(vmin - 1e-6), 0.0), j1 = fmin(floor(vmax + 1e-6), (double)ny - 1);
    for (double jj = j0; jj <= j1; jj++)
      for (double ii = i0; ii <= i1; ii++) {
        double l1 = ((ii - u[0]) * (v[2] - v[0]) - (jj - v[0]) * (u[2] - u[0])) / det;
        double l2 = ((u[1] - u[0]) * (jj - v[0]) - (v[1] - v[0]) * (ii - u[0])) / det;
        double l0 = 1.0 - l1 - l2;
        if (l0 < -eps || l1 < -eps || l2 < -eps) continue;
        size_t s = (size_t)jj * nx + (size_t)ii;
        if (isnan(g->z[s])) continue;
        double e = fabs(l0 * z[0] + l1 * z[1] + l2 * z[2] - g->z[s]);
        if (e < best[s]) best[s] = e;
      }
  }
  tbld_grid_deviation d = TBLD_GRID_DEVIATION_INIT;
  double sum2 = 0.0;
  for (size_t s = 0; s < nx * ny; s++) {
    if (isnan(g->z[s])) continue;
    if (isinf(best[s])) {
      d.uncovered++;
      continue;
    }
    d.covered++;
    sum2 += best[s] * best[s];
    if (best[s] > d.max_error || d.covered == 1) d.max_error = best[s], d.worst_sample = s;
  }
  d.rms_error = d.covered ? sqrt(sum2 / (double)d.covered) : 0.0;
  free(best);
  tbld__give_grid_deviation(out, &d);
  return tbld__ok(ctx);
}

int tbld_grid_deviation_measure(tbld_context *ctx, const tbld_grid *g, const tbld_mesh *m, tbld_grid_deviation *out) {
  TBLD_CHECK_ARG(ctx, g && m && out, "grid, mesh or out is NULL");
  if (tbld__check_grid_deviation(ctx, out) != TBLD_OK) return TBLD_EINVAL;
  return TBLD__STAGE(ctx, "deviation", measure(ctx, g, m, out));
}
