/* Internal: what the footprint overlay does at the vertices of its arrangement (lib/buildings/corners.c):
 * pinch cells and the vertex copies of corner touches. */
#ifndef TBLD_BUILDINGS_CORNERS_H
#define TBLD_BUILDINGS_CORNERS_H

#include "../core/internal.h"
#include "../shim/shim.h"

/* An arrangement's DCEL with the coverage of its faces (overlay.c). */
typedef struct {
  tbld_shim_dcel d;
  uint32_t *bid; /* per face: its index among the bounded faces (UINT32_MAX: the unbounded face) */
  size_t nb;     /* bounded faces */
  int32_t *fp;   /* per bounded face: the covering footprint with the highest roof (-1: uncovered) */
} tbld__arr_cover;

/* Whether face f (a DCEL index) is bounded and covered. */
static inline int tbld__arr_covered(const tbld__arr_cover *A, uint32_t f) {
  return A->bid[f] != UINT32_MAX && A->fp[A->bid[f]] >= 0;
}

/* Where the cells around a vertex would pinch a block's shell (four walls at one vertical edge), a small cell
 * at the highest roof there, as one more footprint aliased to the highest one, added to arr as a ring
 * (corners.c). roof and alias (*nroof entries) grow by one per cell; *added says how many. */
int tbld__overlay_pinch_cells(tbld_context *ctx, tbld_shim_arr *arr, const tbld__arr_cover *A, double **roof,
                              int32_t **alias, size_t *nroof, size_t *added);

/* The copies of a vertex (its point 1 mm into the wedge) for the faces of every wedge but the first where
 * covered cells meet around it only in separate wedges (buildings touching at a corner). */
typedef struct {
  uint32_t face; /* a bounded face index */
  uint32_t id;   /* the copy's vertex id */
  int32_t next;  /* the vertex's next copy, -1: none */
} tbld__vcopy;
typedef struct {
  int32_t *head; /* per arrangement vertex: its first copy, -1: none */
  tbld__vcopy *c;
  size_t n, cap;
  double *xy;    /* the vertices' points, then the copies' */
  size_t nxy, capxy;
} tbld__vcopies;
/* Makes the copies of every vertex (corners.c); returns 0 on out of memory. */
int tbld__overlay_corner_copies(const tbld__arr_cover *A, tbld__vcopies *V);
/* The id face f (bounded index) uses for vertex v. */
static inline uint32_t tbld__vcopy_id(const tbld__vcopies *V, uint32_t v, uint32_t f) {
  for (int32_t k = V->head[v]; k >= 0; k = V->c[k].next)
    if (V->c[k].face == f) return V->c[k].id;
  return v;
}

#endif
