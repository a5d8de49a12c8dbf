/* Internal interfaces of the grid triangulators: the working lattice, void filling, the greedy TIN. */
#ifndef TBLD_TERRAIN_INTERNAL_H
#define TBLD_TERRAIN_INTERNAL_H

#include "../model/grid_internal.h"

/* The part of a grid being triangulated: nx * ny samples, southern row first, copied out of the grid. */
typedef struct tbld__lattice {
  size_t nx, ny;     /* samples in the window */
  size_t i0, j0;     /* column and row of the window's south-west sample in the grid */
  double *z;         /* nx*ny heights, NaN for voids (filled when voids are filled) */
  size_t nvoid;      /* NaN samples left in z */
  uint8_t *cell_ok;  /* (nx-1)*(ny-1): 1 if the four corners are samples; NULL when nvoid == 0 */
} tbld__lattice;

/* A triangulation of lattice samples: point p is sample pt[p] (row-major index), triangles CCW. */
typedef struct tbld__lattice_tin {
  size_t npt, ntri;
  uint32_t *pt;
  uint32_t *tri;
} tbld__lattice_tin;

/* Fills the NaN samples of z (nx*ny) smoothly from the others (pyramid push-pull, then relaxation).
 * Returns TBLD_OK, TBLD_ENOMEM or TBLD_EINVAL (no sample at all); records errors on ctx. */
int tbld__fill_voids(tbld_context *ctx, double *z, size_t nx, size_t ny);

/* Greedy insertion over the lattice: stops when every sample of a kept cell is within max_error of its
 * triangle, or at max_triangles (0: none); the borders of the valid cells are always present, and with
 * keep_border every sample on the lattice's sides. Triangles outside the valid cells are dropped. */
int tbld__greedy_tin(tbld_context *ctx, const tbld__lattice *L, double max_error, size_t max_triangles,
                     int keep_border, tbld__lattice_tin *out);

/* Builds the output mesh from lattice points/triangles of grid g (label TERRAIN, object -1). */
int tbld__lattice_mesh(tbld_context *ctx, const tbld_grid *g, const tbld__lattice *L, const tbld__lattice_tin *t,
                       tbld_mesh **out);

#endif
