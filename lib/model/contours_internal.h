/* Internal layout of the contour set and its builder (the data model): shared by the readers, the slicer, the
 * cleaner, the contour TIN and the contour writers. */
#ifndef TBLD_MODEL_CONTOURS_INTERNAL_H
#define TBLD_MODEL_CONTOURS_INTERNAL_H

#include "../core/internal.h"

struct tbld_contours {
  size_t n;        /* polylines */
  size_t *off;     /* n+1 offsets into xyz, in points */
  double *xyz;     /* 3 * off[n] */
  double *elev;    /* n */
  uint8_t *closed; /* n */
  size_t nspots;   /* spot heights */
  double *spots;   /* 3 * nspots */
  char *crs;       /* WKT or NULL */
};

/* A contour set grown point by point: points go to the open polyline until tbld__cb_end closes it. */
typedef struct {
  tbld_contours *c;
  size_t cap_lines, cap_off, cap_pts, cap_spots;
  size_t start; /* points of the polyline being built (after off[n]) */
} tbld__cbuild;

/* Starts an empty set; TBLD_ENOMEM recorded on failure. */
int tbld__cb_init(tbld_context *ctx, tbld__cbuild *b);
int tbld__cb_point(tbld_context *ctx, tbld__cbuild *b, double x, double y, double z);
/* Ends the polyline being built (dropped if it has no point) with its elevation and closed flag. */
int tbld__cb_end(tbld_context *ctx, tbld__cbuild *b, double elev, int closed);
/* Drops the points of the polyline being built. */
void tbld__cb_cancel(tbld__cbuild *b);
int tbld__cb_spot(tbld_context *ctx, tbld__cbuild *b, double x, double y, double z);
/* Hands over the set (trimmed); the builder is empty afterwards. */
tbld_contours *tbld__cb_finish(tbld__cbuild *b);
void tbld__cb_abort(tbld__cbuild *b);

#endif
