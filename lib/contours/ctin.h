/* Internal interface of the contour TIN: the cleaned contours, the TIN container (ctin.c), its regions, flat
 * faces and the distance index. */
#ifndef TBLD_CONTOURS_CTIN_H
#define TBLD_CONTOURS_CTIN_H

#include "../core/geom.h"
#include "../model/contours_internal.h"

/* Contours after cleaning: points one polyline after another (xy), each polyline's level, closed flag and
 * the input polyline it starts with; the boundary rectangle and the snapping distance used. */
/* A point of a cleaned contour that lies on the boundary: on edge `edge` at parameter t in [0, 1). */
typedef struct {
  uint32_t point, edge;
  double t;
} tbld__on_edge;

typedef struct {
  size_t n, np;
  size_t *off;
  double *xy;
  double *elev;
  uint8_t *closed;
  size_t *src;
  double *poly;       /* the boundary polygon, counter-clockwise, npoly x, y pairs */
  size_t npoly;
  int user_poly;      /* 1: a polygon given by the caller (maybe not convex), 0: a rectangle */
  tbld__on_edge *on;  /* contour points on the boundary */
  size_t non;
  double box[4];      /* the polygon's bounding rectangle */
  double snap;
} tbld__clean;

/* Cleans c (lib/contours/clean.c): drops repeated points, joins fragments of one level meeting end to end,
 * snaps open ends onto the boundary (poly when npoly >= 3, else the rectangle bounds, else the bounding
 * rectangle of c) and splits segments longer than densify (> 0). Counts go to r. */
int tbld__contours_clean(tbld_context *ctx, const tbld_contours *c, const double *bounds, const double *poly,
                         size_t npoly, double snap, double densify, tbld__clean *out, tbld_contour_terrain_report *r);
void tbld__clean_free(tbld__clean *k);
/* The nearest point of the polygon's boundary: its edge, parameter and distance. */
double tbld__poly_nearest(const double *poly, size_t n, double x, double y, size_t *edge, double *t);

/* Nearest contour segment of a given level (lib/contours/distance.c): per level, a bucket grid over its
 * segments. */
typedef struct {
  double level, x0, y0, cell;
  size_t nx, ny;
  size_t first, nseg; /* its segments in the index's sorted order */
  size_t *start;      /* nx*ny+1 offsets into items */
  uint32_t *items;
} tbld__level_grid;
#define TBLD__SEG_STRIDE 5
typedef struct {
  double *ends;       /* TBLD__SEG_STRIDE per segment, sorted by level: x0, y0, x1, y1, 1 / squared length */
  size_t nseg, nlev;
  tbld__level_grid *lev;
  tbld__level_grid all; /* every segment, whatever its level */
} tbld__seg_index;

int tbld__seg_index_build(tbld__seg_index *ix, const double *xy, const uint32_t *seg, const double *level,
                          size_t nseg);
/* The segments found nearest to the last points asked about, per level (queries in order along a path). */
#define TBLD__SEG_CACHE 4
typedef struct {
  double level[TBLD__SEG_CACHE];
  size_t seg[TBLD__SEG_CACHE];
  int n, next;
} tbld__seg_cache;
/* Distances from (x, y) to the nearest segment at each of nl levels (INFINITY when there is none). bound (NULL:
 * none) holds an upper bound on each, the distance to a point known to lie on that level; cache (NULL: none,
 * else zeroed before the first query) remembers segments from one query to the next, whose distances bound
 * the search too. Both only cut the search: the distances are the same. */
void tbld__seg_index_nearest(const tbld__seg_index *ix, double x, double y, const double *levels, int nl,
                             const double *bound, tbld__seg_cache *cache, double *d);
void tbld__seg_index_free(tbld__seg_index *ix);
/* Distance from (x, y) to the nearest segment of any level, and that level (NAN when there is none). */
double tbld__seg_index_nearest_any(const tbld__seg_index *ix, double x, double y, double *level);

/* The triangulation being built (lib/contours/ctin.c, filled by tin.c) and its regions (lib/contours/regions.c). */
enum { TBLD__PT_BOUNDARY = -1, TBLD__PT_SPOT = -2, TBLD__PT_INSERTED = -3, TBLD__PT_UNUSED = -4 };
typedef struct {
  size_t np, cap;
  double *xy, *z;
  int32_t *kind;      /* the cleaned contour a point is on, or TBLD__PT_* */
  uint32_t *tri;      /* the faces as tbld_shim_cdt_faces gives them, then grown by tbld__ctin_insert */
  int64_t *nbr;
  uint8_t *cons;
  size_t nt;
  uint32_t *region;   /* per face */
  size_t nreg;
  double *lo, *hi;    /* per region: lowest and highest level on its contour edges (NAN: none) */
  uint8_t *multi;     /* per region: more than two levels (contours ending inside it do not split it) */
  int8_t *dir;        /* per region with one level: +1 above it, -1 below, 0 not known */
  double *dmax;       /* per region with one level: largest distance to the level among its points */
  uint8_t *border;    /* per region: touches the boundary */
  uint32_t *vreg;     /* per point not on a contour: its region (UINT32_MAX: none) */
  uint32_t *bpos;     /* per point: its place around the boundary (UINT32_MAX: not on it) */
  size_t nb;          /* points around the boundary */
  int drop_outside;   /* the boundary is the caller's polygon: faces outside it are dropped */
  double interval;
} tbld__ctin;

/* True if a and b are consecutive points of one cleaned contour (a contour segment). */
int tbld__ctin_is_segment(const tbld__ctin *T, const tbld__clean *K, uint32_t a, uint32_t b);
/* Labels the regions of the faces, their levels and, for one-level regions, whether they are above or below
 * (from spot heights, neighbours, else the documented rule); counts go to r. */
int tbld__ctin_regions(tbld_context *ctx, tbld__ctin *T, const tbld__clean *K, tbld_contour_terrain_report *r);
/* Adds a point (ctin.c); 0: out of memory. */
int tbld__ctin_add_point(tbld__ctin *T, double x, double y, double z, int32_t kind);
/* Frees T's arrays (ctin.c). */
void tbld__ctin_free(tbld__ctin *T);
/* Inserts points [first, np) into the faces in place (lib/contours/insert.c), point first + i into face[i]:
 * constrained Delaunay insertion (Bowyer-Watson), the new faces in the cavity's region; touched (zeroed, room
 * for nt + 2 per point) gets a 1 for every face slot written. A point whose face an earlier one took, or that
 * would land on a constraint, is left out: left[i] = 1 (else 0). Reads only the points' places, so heights
 * can be found beside it. */
int tbld__ctin_insert(tbld__ctin *T, size_t first, const uint32_t *face, uint8_t *touched, uint8_t *left);
/* The first round of flat-face removal (lib/contours/flat.c), from the faces alone: it needs neither the regions
 * nor the boundary's heights, so it can run beside tbld__ctin_regions (it reads what they do not write). */
typedef struct {
  uint32_t *cand; /* flat faces whose corners all have their heights (on contours, spot heights) */
  size_t n, cap;
  uint32_t *open; /* faces with a corner on the boundary: flat or not once its height is known */
  size_t nopen;
  double *xy;     /* the points chosen for cand (when removing), in the order of their faces */
  uint32_t *face;
  size_t m;
} tbld__flat_first;
int tbld__ctin_flat_first(const tbld__ctin *T, int remove, tbld__flat_first *F);
void tbld__flat_first_free(tbld__flat_first *F);
/* Removes the flat faces when remove is set, else counts them: points inserted, their heights, up to four
 * rounds, the first from F (the open faces found flat join the next); flat_found, flat_left and inserted go
 * to r. */
int tbld__ctin_remove_flat(tbld_context *ctx, tbld__ctin *T, const tbld__seg_index *ix, int remove,
                           tbld__flat_first *F, tbld_contour_terrain_report *r);
/* Heights of points [first, np) (not on contours) from their regions' rules (vreg must be set for them);
 * hint (NULL: none) gives for point first + i a level and an upper bound on its distance to it (2i, 2i + 1);
 * beside (when not NULL) runs on one of the threads meanwhile, on user. */
int tbld__ctin_heights(tbld_context *ctx, tbld__ctin *T, const tbld__seg_index *ix, size_t first,
                       const double *hint, int (*beside)(void *), void *user);

#endif
