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
/* The empirical semivariogram of the points up to max_lag (a deterministic sample of pairs), and the model
 * of the three kinds that fits it best (weighted least squares over nugget, sill and range or exponent). */
int tbld__variogram_fit(tbld_context *ctx, const double *xy, const double *z, size_t n, double max_lag,
                        tbld__variogram_model *out);
/* Kriges the n points (xy, z) at every sample of G into out (row-major, southern row first): per sample the
 * nearest per_quadrant points in each quadrant within 4x the usual nearest-point distance; *model gets the
 * variogram fitted. Samples with no point near are NaN. */
int tbld__krige(tbld_context *ctx, const double *xy, const double *z, size_t n, const tbld_grid_geometry *G,
                size_t per_quadrant, double *out, tbld__variogram_model *model);

#endif
