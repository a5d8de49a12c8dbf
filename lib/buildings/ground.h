/* Internal interface of the terrain sampler used under footprints (lib/buildings/ground.c). */
#ifndef TBLD_BUILDINGS_GROUND_H
#define TBLD_BUILDINGS_GROUND_H

#include "../model/footprints_internal.h"

/* min, mean, max, median or a percentile (TBLD_GROUND_*) of n heights; sorts z when it needs ranks. */
double tbld__ground_ref(double *z, size_t n, int ground, double percentile);

enum { TBLD__OUTSIDE = 1, TBLD__NOMEM = 2 };

/* Heights of a terrain given as a grid (its full-resolution TIN) or as a mesh (bucketed faces). */
typedef struct tbld__sampler {
  const tbld_grid *g;
  const tbld_mesh *m;
  double bx0, by0, cell; /* mesh buckets */
  size_t ncx, ncy;
  size_t *off, *fill;
  uint32_t *items;
  uint32_t *stamp, cur;  /* mesh vertices already taken for the current footprint */
  double *zs;            /* the samples of the last polygon */
  size_t nz, capz;
} tbld__sampler;

/* Exactly one of g and m; returns 0 on out of memory. */
int tbld__sampler_init(tbld__sampler *s, const tbld_grid *g, const tbld_mesh *m);
void tbld__sampler_free(tbld__sampler *s);
/* Terrain height at (x, y); 0 if not over the terrain. */
int tbld__sampler_z(const tbld__sampler *s, double x, double y, double *z);
/* Heights at the footprint's points and the terrain points inside it (in s->zs), and *zlow, a height at or
 * below the terrain everywhere under it. TBLD_OK, TBLD__OUTSIDE (a point not over the terrain) or
 * TBLD__NOMEM. */
int tbld__sampler_polygon(tbld__sampler *s, const tbld__footprint *f, double *zlow);

#endif
