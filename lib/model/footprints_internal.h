/* Internal layout of the footprint set (the data model), shared by its readers and the buildings modules
 * (heights, extrusion); ring geometry and the untangling of self-crossing rings (untangle.c). */
#ifndef TBLD_MODEL_FOOTPRINTS_INTERNAL_H
#define TBLD_MODEL_FOOTPRINTS_INTERNAL_H

#include "../core/geom.h"
#include "../core/internal.h"

typedef struct tbld__footprint {
  char *id;
  double *xy;     /* the rings one after another, (x, y) per point, not closed */
  size_t *sizes;  /* points per ring; ring 0 outer (CCW), then holes (CW) */
  size_t nrings;
  double height;  /* above the ground, NaN if unknown */
  double min_height;
  int rule;       /* TBLD_HEIGHT_* */
  uint8_t wall_material, roof_material; /* TBLD_MATERIAL_* of its walls (and base) and roof; NONE: the labels' */
} tbld__footprint;

struct tbld_footprints {
  size_t n, cap;
  tbld__footprint *items;
  char *crs;      /* WKT or NULL */
};

/* Points of f, all rings. */
size_t tbld__footprint_npoints(const tbld__footprint *f);
/* Signed area of a ring (CCW positive). */
double tbld__ring_area(const double *p, size_t n);
/* Ring p (n points) cut at the points where its segments cross into simple loops (lib/model/untangle.c):
 * *out (malloc'd) holds *nloops loops of (*sizes)[k] points each (loops of fewer than 3 points dropped). */
int tbld__ring_loops(const double *p, size_t n, double **out, size_t **sizes, size_t *nloops);
/* Appends a copy of f to fp: TBLD_OK or TBLD_ENOMEM. */
int tbld__footprints_append(tbld_footprints *fp, const tbld__footprint *f);
/* Inside the outer ring and outside every hole of f. */
int tbld__point_in_footprint(const tbld__footprint *f, double x, double y);


#endif
