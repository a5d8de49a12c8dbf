/* The elevation grid: creation from double or float arrays (voids as NaN), geometry and value views. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "grid_internal.h"
#include "../core/versioned.h"

void tbld_grid_free(tbld_grid *g) {
  if (!g) return;
  free(g->z);
  free(g->crs);
  free(g);
}

int tbld__grid_alloc(tbld_context *ctx, const tbld_grid_geometry *caller_geom, tbld_grid **out) {
  *out = NULL;
  TBLD_CHECK_ARG(ctx, caller_geom, "geometry is NULL");
  tbld_grid_geometry G, *geom = &G;
  if (tbld__take_grid_geometry(ctx, caller_geom, &G) != TBLD_OK) return TBLD_EINVAL;
  if (geom->nx == 0 || geom->ny == 0 || geom->nx > UINT32_MAX / geom->ny)
    return tbld__error(ctx, TBLD_EINVAL, "grid of %zu x %zu samples: sizes must be positive and nx*ny < 2^32",
                       geom->nx, geom->ny);
  if (!(geom->dx > 0) || !(geom->dy > 0) || !isfinite(geom->dx) || !isfinite(geom->dy))
    return tbld__error(ctx, TBLD_EINVAL, "grid spacing (%g, %g) must be positive and finite", geom->dx, geom->dy);
  if (!isfinite(geom->x0) || !isfinite(geom->y0))
    return tbld__error(ctx, TBLD_EINVAL, "grid origin (%g, %g) is not finite", geom->x0, geom->y0);
  double xe = geom->x0 + (double)geom->nx * geom->dx, ye = geom->y0 + (double)geom->ny * geom->dy;
  if (fabs(geom->x0) > TBLD__MAX_COORD || fabs(geom->y0) > TBLD__MAX_COORD || fabs(xe) > TBLD__MAX_COORD ||
      fabs(ye) > TBLD__MAX_COORD)
    return tbld__error(ctx, TBLD_EINVAL, "grid from (%g, %g) to (%g, %g) is absurd (coordinates beyond 1e9)",
                       geom->x0, geom->y0, xe, ye);
  tbld_grid *g = calloc(1, sizeof *g);
  if (g) g->z = tbld__malloc(geom->nx * geom->ny, sizeof(double));
  if (!g || !g->z) {
    tbld_grid_free(g);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a %zu x %zu grid", geom->nx, geom->ny);
  }
  g->geom = G;
  *out = g;
  return TBLD_OK;
}

/* Copies one value into the south-first layout, or fails on an infinity. */
#define TBLD_GRID_FILL(T)                                                                                  \
  do {                                                                                                     \
    for (size_t r = 0; r < geom->ny; r++) {                                                                \
      const T *src = values + r * row_stride;                                                              \
      size_t j = row_order == TBLD_ROWS_SOUTH_FIRST ? r : geom->ny - 1 - r;                                \
      double *dst = g->z + j * geom->nx;                                                                   \
      for (size_t i = 0; i < geom->nx; i++) {                                                              \
        double v = (double)src[i];                                                                         \
        if (isinf(v)) {                                                                                    \
          tbld_grid_free(g);                                                                               \
          return tbld__error(ctx, TBLD_EINVAL, "grid value at row %zu, column %zu is infinite", r, i);     \
        }                                                                                                  \
        if ((nodata && src[i] == *nodata) || isnan(v)) {                                                   \
          v = NAN;                                                                                         \
          g->nvoid++;                                                                                      \
        } else if (fabs(v) > TBLD__MAX_ELEVATION) {                                                        \
          tbld_grid_free(g);                                                                               \
          return tbld__error(ctx, TBLD_EINVAL, "grid value %g at row %zu, column %zu is absurd for a height " \
                             "(beyond 1e7; mark voids as nodata)", v, r, i);                               \
        }                                                                                                  \
        dst[i] = v;                                                                                        \
      }                                                                                                    \
    }                                                                                                      \
  } while (0)

static int check_args(tbld_context *ctx, const tbld_grid_geometry *geom, const void *values, size_t row_stride,
                      int row_order, tbld_grid **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, geom && values, "geometry or values is NULL");
  TBLD_CHECK_ARG(ctx, row_order == TBLD_ROWS_NORTH_FIRST || row_order == TBLD_ROWS_SOUTH_FIRST, "unknown row order");
  if (row_stride < geom->nx)
    return tbld__error(ctx, TBLD_EINVAL, "row stride %zu is smaller than the %zu columns", row_stride, geom->nx);
  return TBLD_OK;
}

int tbld_grid_new(tbld_context *ctx, const tbld_grid_geometry *geom, const double *values, size_t row_stride,
                  int row_order, const double *nodata, tbld_grid **out) {
  int rc = check_args(ctx, geom, values, row_stride, row_order, out);
  tbld_grid *g = NULL;
  if (rc == TBLD_OK) rc = tbld__grid_alloc(ctx, geom, &g);
  if (rc != TBLD_OK) return rc;
  TBLD_GRID_FILL(double);
  *out = g;
  return tbld__ok(ctx);
}

int tbld_grid_new_f32(tbld_context *ctx, const tbld_grid_geometry *geom, const float *values, size_t row_stride,
                      int row_order, const float *nodata, tbld_grid **out) {
  int rc = check_args(ctx, geom, values, row_stride, row_order, out);
  tbld_grid *g = NULL;
  if (rc == TBLD_OK) rc = tbld__grid_alloc(ctx, geom, &g);
  if (rc != TBLD_OK) return rc;
  TBLD_GRID_FILL(float);
  *out = g;
  return tbld__ok(ctx);
}

int tbld_grid_get_geometry(tbld_context *ctx, const tbld_grid *g, tbld_grid_geometry *out) {
  TBLD_CHECK_ARG(ctx, g && out, "grid or out is NULL");
  if (tbld__check_grid_geometry(ctx, out) != TBLD_OK) return TBLD_EINVAL;
  tbld__give_grid_geometry(out, &g->geom);
  return tbld__ok(ctx);
}

const double *tbld_grid_values(tbld_context *ctx, const tbld_grid *g) {
  (void)ctx;
  return g ? g->z : NULL;
}

size_t tbld_grid_num_voids(tbld_context *ctx, const tbld_grid *g) {
  (void)ctx;
  return g ? g->nvoid : 0;
}

const char *tbld_grid_crs(tbld_context *ctx, const tbld_grid *g) {
  (void)ctx;
  return g && g->crs ? g->crs : "";
}

int tbld_grid_set_crs(tbld_context *ctx, tbld_grid *g, const char *crs) {
  TBLD_CHECK_ARG(ctx, g, "grid is NULL");
  int rc = tbld__crs_replace(ctx, &g->crs, crs);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld__grid_is_geographic(const tbld_grid *g) { return g->crs && tbld__crs_is_geographic(g->crs); }
