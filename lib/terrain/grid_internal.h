/* Internal layout of the elevation grid, shared by the grid module and its readers. */
#ifndef TBLD_TERRAIN_GRID_INTERNAL_H
#define TBLD_TERRAIN_GRID_INTERNAL_H

#include "../core/internal.h"

struct tbld_grid {
  tbld_grid_geometry geom;
  double *z;     /* nx*ny, row-major, southern row first, NaN = void */
  size_t nvoid;
  char *crs;     /* WKT, or NULL when unknown */
};

/* True if the grid's CRS is geographic (degrees). */
int tbld__grid_is_geographic(const tbld_grid *g);

/* Validates geom and allocates a grid with uninitialised values; records the error on failure. */
int tbld__grid_alloc(tbld_context *ctx, const tbld_grid_geometry *geom, tbld_grid **out);

#endif
