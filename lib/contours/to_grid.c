/* tbld_contours_to_grid: a grid from contours, by sampling the contour TIN or by ordinary kriging of its
 * points. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/grid_internal.h"
#include "kriging.h"
#include "ctin.h"
#include "../core/versioned.h"

/* Linear interpolation in every triangle at the samples it covers (edges included). */
static void sample_tin(const tbld_mesh *m, const tbld_grid_geometry *G, double *z) {
  for (size_t t = 0; t < m->nt; t++) {
    const double *a = m->xyz + 3 * (size_t)m->tri[3 * t], *b = m->xyz + 3 * (size_t)m->tri[3 * t + 1],
                 *c = m->xyz + 3 * (size_t)m->tri[3 * t + 2];
    double det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (!(det > 0)) continue;
    double xlo = fmin(a[0], fmin(b[0], c[0])), xhi = fmax(a[0], fmax(b[0], c[0]));
    double ylo = fmin(a[1], fmin(b[1], c[1])), yhi = fmax(a[1], fmax(b[1], c[1]));
    double i0 = fmax(0.0, ceil((xlo - G->x0) / G->dx - 1e-9)), i1 = fmin((double)G->nx - 1, floor((xhi - G->x0) / G->dx + 1e-9));
    double j0 = fmax(0.0, ceil((ylo - G->y0) / G->dy - 1e-9)), j1 = fmin((double)G->ny - 1, floor((yhi - G->y0) / G->dy + 1e-9));
    double eps = -1e-12 * det;
    for (double j = j0; j <= j1; j++)
      for (double i = i0; i <= i1; i++) {
        double x = G->x0 + i * G->dx, y = G->y0 + j * G->dy;
        double wa = (b[0] - x) * (c[1] - y) - (b[1] - y) * (c[0] - x);
        double wb = (c[0] - x) * (a[1] - y) - (c[1] - y) * (a[0] - x);
        double wc = det - wa - wb;
        if (wa < eps || wb < eps || wc < eps) continue;
        z[(size_t)j * G->nx + (size_t)i] = (wa * a[2] + wb * b[2] + wc * c[2]) / det;
      }
  }
}

static int to_grid_body(tbld_context *ctx, const tbld_contours *c, const tbld_contours_grid_options *opts,
                        tbld_grid **out, tbld_contours_grid_report *report) {
  tbld_contours_grid_options o;
  tbld_contour_terrain_options to;
  if (tbld__take_contours_grid_options(ctx, opts, &o) != TBLD_OK ||
      tbld__take_contour_terrain_options(ctx, o.terrain, &to) != TBLD_OK ||
      tbld__check_contours_grid_report(ctx, report) != TBLD_OK)
    return TBLD_EINVAL;
  if (o.method != TBLD_GRID_BY_TIN && o.method != TBLD_GRID_BY_KRIGING)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_contours_to_grid: unknown method %d", o.method);
  if (!(o.cell > 0) || isinf(o.cell))
    return tbld__error(ctx, TBLD_EINVAL, "tbld_contours_to_grid: cell size %g must be positive and finite", o.cell);
  double t0 = tbld__now();
  if (o.use_bounds) to.use_bounds = 1, memcpy(to.bounds, o.bounds, sizeof to.bounds);
  tbld_mesh *tin = NULL;
  int rc = tbld_terrain_from_contours(ctx, c, &to, &tin, NULL);
  if (rc == TBLD_OK) rc = tbld__progress(ctx, 0.3); /* the TIN; the samples are the rest */
  if (rc != TBLD_OK) {
    tbld_mesh_free(tin);
    return rc;
  }
  double box[6];
  tbld_mesh_bbox(ctx, tin, box);
  if (o.use_bounds) box[0] = o.bounds[0], box[1] = o.bounds[1], box[3] = o.bounds[2], box[4] = o.bounds[3];
  tbld_grid_geometry G = TBLD_GRID_GEOMETRY_INIT;
  double nx = floor((box[3] - box[0]) / o.cell + 1e-9) + 1, ny = floor((box[4] - box[1]) / o.cell + 1e-9) + 1;
  if (nx * ny > 4e9) {
    tbld_mesh_free(tin);
    return tbld__error(ctx, TBLD_EINVAL, "tbld_contours_to_grid: cell %g gives %.0f x %.0f samples; too many",
                       o.cell, nx, ny);
  }
  G.nx = (size_t)nx, G.ny = (size_t)ny, G.x0 = box[0], G.y0 = box[1], G.dx = G.dy = o.cell;
  tbld_grid *g = NULL;
  if ((rc = tbld__grid_alloc(ctx, &G, &g)) != TBLD_OK) {
    tbld_mesh_free(tin);
    return rc;
  }
  size_t n = G.nx * G.ny;
  for (size_t i = 0; i < n; i++) g->z[i] = NAN;
  tbld__variogram_model vm = {0, 0, 0, 0, 0, 0};
  if (o.method == TBLD_GRID_BY_TIN) {
    sample_tin(tin, &G, g->z);
  } else { /* the TIN's vertices: contour points, corners and the points that lift flat triangles */
    double *xy = tbld__malloc(2 * tin->nv + 1, sizeof(double)), *z = tbld__malloc(tin->nv + 1, sizeof(double));
    if (!xy || !z) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for kriging");
    for (size_t v = 0; xy && z && v < tin->nv; v++)
      xy[2 * v] = tin->xyz[3 * v], xy[2 * v + 1] = tin->xyz[3 * v + 1], z[v] = tin->xyz[3 * v + 2];
    tbld__progress_jobs(ctx, 0.3, 1.0);
    if (rc == TBLD_OK) rc = tbld__krige(ctx, xy, z, tin->nv, &G, o.neighbours, g->z, &vm);
    free(xy), free(z);
    const double *P = to.boundary;
    for (size_t j = 0; rc == TBLD_OK && P && j < G.ny; j++) /* outside the boundary polygon: voids */
      for (size_t i = 0; i < G.nx; i++)
        if (!tbld__point_in_ring(P, to.boundary_points, G.x0 + (double)i * G.dx, G.y0 + (double)j * G.dy))
          g->z[j * G.nx + i] = NAN;
  }
  size_t voids = 0;
  for (size_t i = 0; i < n; i++) voids += isnan(g->z[i]);
  g->nvoid = voids;
  if (rc == TBLD_OK && c->crs && !(g->crs = tbld__strdup(c->crs))) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  size_t npts = tin->nv;
  tbld_mesh_free(tin);
  if (rc != TBLD_OK) {
    tbld_grid_free(g);
    return rc;
  }
  static const char *const names[] = {"spherical", "exponential", "power"};
  if (o.method == TBLD_GRID_BY_KRIGING)
    tbld__log(ctx, TBLD_LOG_INFO, "kriging: %zu points, %s variogram nugget %g sill %g range %g exponent %g (fit rms %g)",
              npts, names[vm.model % 3], vm.nugget, vm.sill, vm.range, vm.exponent, vm.fit_rms);
  tbld_contours_grid_report r = TBLD_CONTOURS_GRID_REPORT_INIT;
  r.nx = G.nx, r.ny = G.ny, r.points = npts, r.model = vm.model, r.nugget = vm.nugget, r.sill = vm.sill;
  r.range = vm.range, r.exponent = vm.exponent, r.fit_rms = vm.fit_rms, r.seconds = tbld__now() - t0;
  tbld__give_contours_grid_report(report, &r);
  *out = g;
  return tbld__ok(ctx);
}

int tbld_contours_to_grid(tbld_context *ctx, const tbld_contours *c, const tbld_contours_grid_options *opts,
                          tbld_grid **out, tbld_contours_grid_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, c && opts, "contours or options is NULL");
  return TBLD__STAGE(ctx, "grid from contours", to_grid_body(ctx, c, opts, out, report));
}
