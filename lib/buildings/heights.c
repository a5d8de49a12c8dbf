/* Building heights from a surface model: a percentile of DSM - DEM at the samples inside each footprint. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/grid_internal.h"
#include "ground.h"


static int from_surface(tbld_context *ctx, tbld_footprints *fp, const tbld_grid *dsm, const tbld_grid *dem,
                        double percentile, int all_of_them) {
  const tbld_grid_geometry *A = &dsm->geom, *B = &dem->geom;
  if (A->nx != B->nx || A->ny != B->ny || A->x0 != B->x0 || A->y0 != B->y0 || A->dx != B->dx || A->dy != B->dy)
    return tbld__error(ctx, TBLD_EINVAL, "the DSM (%zu x %zu) and the DEM (%zu x %zu) are not on the same grid",
                       A->nx, A->ny, B->nx, B->ny);
  if (!(percentile >= 0 && percentile <= 100))
    return tbld__error(ctx, TBLD_EINVAL, "percentile %g is not in 0-100", percentile);
  double *d = tbld__malloc(A->nx * A->ny, sizeof(double));
  if (!d) return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  size_t done = 0, none = 0, outside = 0;
  for (size_t i = 0; i < fp->n; i++) {
    if (i % 256 == 0 && tbld__progress(ctx, (double)i / (double)fp->n) != TBLD_OK) {
      free(d);
      return TBLD_ECANCELED;
    }
    tbld__footprint *f = fp->items + i;
    if (!all_of_them && f->rule != TBLD_HEIGHT_UNKNOWN) continue;
    double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
    for (size_t k = 0; k < f->sizes[0]; k++)
      x0 = fmin(x0, f->xy[2 * k]), x1 = fmax(x1, f->xy[2 * k]), y0 = fmin(y0, f->xy[2 * k + 1]), y1 = fmax(y1, f->xy[2 * k + 1]);
    if (x0 < A->x0 || y0 < A->y0 || x1 > A->x0 + (double)(A->nx - 1) * A->dx || y1 > A->y0 + (double)(A->ny - 1) * A->dy) {
      outside++; /* not wholly over the grids: the terrain step refuses it, or skips it (skip_outside) */
      continue;
    }
    double i0 = fmax(ceil((x0 - A->x0) / A->dx), 0), i1 = fmin(floor((x1 - A->x0) / A->dx), (double)A->nx - 1);
    double j0 = fmax(ceil((y0 - A->y0) / A->dy), 0), j1 = fmin(floor((y1 - A->y0) / A->dy), (double)A->ny - 1);
    size_t n = 0;
    for (double jj = j0; jj <= j1; jj++)
      for (double ii = i0; ii <= i1; ii++) {
        size_t s = (size_t)jj * A->nx + (size_t)ii;
        if (isnan(dsm->z[s]) || isnan(dem->z[s])) continue;
        if (tbld__point_in_footprint(f, A->x0 + ii * A->dx, A->y0 + jj * A->dy)) d[n++] = dsm->z[s] - dem->z[s];
      }
    for (size_t k = 0; !n && k < f->sizes[0] && k < A->nx * A->ny; k++) { /* smaller than a cell: the samples nearest its corners */
      double ii = floor((f->xy[2 * k] - A->x0) / A->dx + 0.5), jj = floor((f->xy[2 * k + 1] - A->y0) / A->dy + 0.5);
      if (ii < 0 || jj < 0 || ii > (double)A->nx - 1 || jj > (double)A->ny - 1) continue;
      size_t sidx = (size_t)jj * A->nx + (size_t)ii;
      if (!isnan(dsm->z[sidx]) && !isnan(dem->z[sidx])) d[n++] = dsm->z[sidx] - dem->z[sidx];
    }
    double h = n ? tbld__ground_ref(d, n, TBLD_GROUND_PERCENTILE, percentile) : NAN;
    if (n && h > 0 && h <= 1000) {
      f->height = h, f->rule = TBLD_HEIGHT_SURFACE, done++;
      if (f->min_height >= h) f->min_height = 0;
    } else {
      none++;
      tbld__log(ctx, TBLD_LOG_WARNING, "footprint '%s': no height from the surface model (%zu samples inside)", f->id, n);
    }
  }
  free(d);
  tbld__log(ctx, TBLD_LOG_INFO, "heights from DSM - DEM: %zu footprints, %zu without a usable value, %zu not wholly "
            "over the grids (left to the terrain step)", done, none, outside);
  return tbld__ok(ctx);
}

int tbld_footprints_heights_from_surface(tbld_context *ctx, tbld_footprints *fp, const tbld_grid *dsm,
                                         const tbld_grid *dem, double percentile, int all_of_them) {
  TBLD_CHECK_ARG(ctx, fp && dsm && dem, "footprints, dsm or dem is NULL");
  return TBLD__STAGE(ctx, "heights from surface", from_surface(ctx, fp, dsm, dem, percentile, all_of_them));
}

int tbld_footprints_default_heights(tbld_context *ctx, tbld_footprints *fp, double h) {
  TBLD_CHECK_ARG(ctx, fp, "footprints is NULL");
  if (!(h > 0 && h <= 1000)) return tbld__error(ctx, TBLD_EINVAL, "default height %g m is not usable", h);
  for (size_t i = 0; i < fp->n; i++)
    if (fp->items[i].rule == TBLD_HEIGHT_UNKNOWN) {
      fp->items[i].height = h, fp->items[i].rule = TBLD_HEIGHT_DEFAULT;
      if (fp->items[i].min_height >= h) fp->items[i].min_height = 0;
    }
  return tbld__ok(ctx);
}
