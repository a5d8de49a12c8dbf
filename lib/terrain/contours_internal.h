/* Internal layout of the contour set, shared by the slicer and the contour writers. */
#ifndef TBLD_TERRAIN_CONTOURS_INTERNAL_H
#define TBLD_TERRAIN_CONTOURS_INTERNAL_H

#include "../core/internal.h"

struct tbld_contours {
  size_t n;        /* polylines */
  size_t *off;     /* n+1 offsets into xyz, in points */
  double *xyz;     /* 3 * off[n] */
  double *elev;    /* n */
  uint8_t *closed; /* n */
};

#endif
