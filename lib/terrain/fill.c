/* Smooth void filling: a push-pull pyramid gives every void a value, Gauss-Seidel sweeps smooth it. */
#include <math.h>
#include <stdlib.h>

#include "terrain_internal.h"

enum { SWEEPS = 8 };

/* Fills the NaN samples of z (nx * ny, at least one finite) in place; returns 0 on out of memory. */
static int fill_level(double *z, size_t nx, size_t ny) {
  size_t n = nx * ny, nvoid = 0;
  for (size_t i = 0; i < n; i++) nvoid += isnan(z[i]) != 0;
  if (!nvoid) return 1;
  size_t *voids = tbld__malloc(nvoid, sizeof(size_t));
  size_t cx = (nx + 1) / 2, cy = (ny + 1) / 2;
  double *c = tbld__malloc(cx * cy, sizeof(double));
  int ok = voids && c;
  if (ok) {
    nvoid = 0;
    for (size_t i = 0; i < n; i++)
      if (isnan(z[i])) voids[nvoid++] = i;
    for (size_t J = 0; J < cy; J++) /* pull: mean of the known samples of each 2 x 2 block */
      for (size_t I = 0; I < cx; I++) {
        double s = 0.0;
        int k = 0;
        for (size_t j = 2 * J; j < 2 * J + 2 && j < ny; j++)
          for (size_t i = 2 * I; i < 2 * I + 2 && i < nx; i++)
            if (!isnan(z[j * nx + i])) s += z[j * nx + i], k++;
        c[J * cx + I] = k ? s / k : NAN;
      }
    ok = fill_level(c, cx, cy);
  }
  if (ok) {
    for (size_t k = 0; k < nvoid; k++) { /* push: bilinear from the coarse level, block centres at 2I+0.5 */
      size_t i = voids[k] % nx, j = voids[k] / nx;
      double u = fmin(fmax(((double)i - 0.5) / 2.0, 0.0), (double)(cx - 1));
      double v = fmin(fmax(((double)j - 0.5) / 2.0, 0.0), (double)(cy - 1));
      size_t I = (size_t)u, J = (size_t)v;
      size_t I1 = I + 1 < cx ? I + 1 : I, J1 = J + 1 < cy ? J + 1 : J;
      double fu = u - (double)I, fv = v - (double)J;
      z[voids[k]] = (1 - fv) * ((1 - fu) * c[J * cx + I] + fu * c[J * cx + I1]) +
                    fv * ((1 - fu) * c[J1 * cx + I] + fu * c[J1 * cx + I1]);
    }
    for (int s = 0; s < SWEEPS; s++) /* relax: each void towards the mean of its 4 neighbours */
      for (size_t k = 0; k < nvoid; k++) {
        size_t i = voids[k] % nx, j = voids[k] / nx;
        double sum = 0.0;
        int m = 0;
        if (i > 0) sum += z[voids[k] - 1], m++;
        if (i + 1 < nx) sum += z[voids[k] + 1], m++;
        if (j > 0) sum += z[voids[k] - nx], m++;
        if (j + 1 < ny) sum += z[voids[k] + nx], m++;
        if (m) z[voids[k]] = sum / m;
      }
  }
  free(voids);
  free(c);
  return ok;
}

int tbld__fill_voids(tbld_context *ctx, double *z, size_t nx, size_t ny) {
  size_t n = nx * ny, known = 0;
  for (size_t i = 0; i < n; i++) known += !isnan(z[i]);
  if (!known) return tbld__error(ctx, TBLD_EINVAL, "the grid has no sample to fill its voids from (all nodata)");
  if (!fill_level(z, nx, ny)) return tbld__error(ctx, TBLD_ENOMEM, "out of memory filling the voids of a grid");
  return TBLD_OK;
}
