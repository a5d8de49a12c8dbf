/* Ordinary kriging of scattered points onto a grid, with a fitted variogram (lib/contours/kriging.c). */
#ifndef TBLD_CONTOURS_KRIGING_H
#define TBLD_CONTOURS_KRIGING_H

#include "../core/internal.h"

typedef struct {
  int model;  /* TBLD_VARIOGRAM_* */
  double nugget, sill, range, exponent;
  double fit_rms;
} tbld__variogram_model;

/* gamma(h) of the model. */
double tbld__variogram(const tbld__variogram_model *v, double h);
/* Kriges the n points (xy, z) at every sample of G into out (row-major, southern row first): per sample the
 * nearest per_quadrant points in each quadrant within 4x the usual nearest-point distance; *model gets the
 * variogram fitted (the best of spherical, exponential and power to the empirical semivariogram at the
 * neighbourhood scale). Samples with no point near are NaN. */
int tbld__krige(tbld_context *ctx, const double *xy, const double *z, size_t n, const tbld_grid_geometry *G,
                size_t per_quadrant, double *out, tbld__variogram_model *model);

#endif
