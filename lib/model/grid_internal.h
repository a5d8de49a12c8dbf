/* Internal layout of the elevation grid (the data model), shared by the grid module, its readers and writers,
 * the terrain and the buildings' ground. */
#ifndef TBLD_MODEL_GRID_INTERNAL_H
#define TBLD_MODEL_GRID_INTERNAL_H

#include <math.h>

#include "../core/internal.h"

struct tbld_grid {
  tbld_grid_geometry geom;
  double *z;     /* nx*ny, row-major, southern row first, NaN = void */
  size_t nvoid;
  char *crs;     /* WKT, or NULL when unknown */
};

/* The full-resolution diagonal rule: a cell with corners SW, SE, NW, NE is split SW-NE when those
 * ends' heights differ no more than the other pair's (so the ground under buildings matches the TIN). */
static inline int tbld__diagonal_sw_ne(double sw, double se, double nw, double ne) {
  return fabs(sw - ne) <= fabs(se - nw);
}

/* True if the grid's CRS is geographic (degrees). */
int tbld__grid_is_geographic(const tbld_grid *g);

/* Validates geom and allocates a grid with uninitialised values; records the error on failure. */
int tbld__grid_alloc(tbld_context *ctx, const tbld_grid_geometry *geom, tbld_grid **out);

#endif
