/* Internal: polygons with holes cut by a rectangle (the cells of a tile), the points on its sides computed the
 * same way whichever side of the line the polygon lies on, so neighbouring tiles share them bit for bit. */
#ifndef TBLD_BUILDINGS_CLIP_H
#define TBLD_BUILDINGS_CLIP_H

#include "../core/internal.h"

/* One polygon: nrings rings (outer CCW first, then holes CW) of sizes[r] points (x, y) in xy, not closed. */
typedef struct {
  double *xy;
  size_t *sizes;
  size_t nrings, npts;
} tbld__poly;

/* A list of polygons, grown by the clipper. */
typedef struct {
  tbld__poly *p;
  size_t n, cap;
} tbld__polys;

void tbld__polys_free(tbld__polys *ps);

/* The parts of polygon (xy, sizes, nrings) inside rect (xmin, ymin, xmax, ymax), appended to out. A side of
 * rect is a cut only where the polygon crosses it; a point on a side is a crossing point computed from its
 * segment's ends in their sorted order. TBLD_OK, TBLD_ENOMEM, or TBLD_EDEGENERATE when a point of the polygon
 * lies exactly on a side the polygon crosses (the cut would be ambiguous). */
int tbld__clip_rect(const double *xy, const size_t *sizes, size_t nrings, const double rect[4], tbld__polys *out);

#endif
