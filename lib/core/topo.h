/* Internal edge table of a mesh (half-edges grouped by undirected edge), used by the queries and the check. */
#ifndef TBLD_CORE_TOPO_H
#define TBLD_CORE_TOPO_H

#include "internal.h"

typedef struct {
  uint64_t key; /* (min vertex << 32) | max vertex */
  uint32_t he;  /* half-edge 3*face + corner: from corner to corner+1 */
} tbld__hekey;

typedef struct {
  tbld__hekey *he;  /* half-edges sorted by key; self-loops (repeated index) left out */
  size_t nhe;
  size_t nedges;
  size_t *start;    /* nedges+1 offsets into he: the half-edges of edge e are he[start[e]..start[e+1]) */
} tbld__edges;

static inline uint32_t tbld__he_from(const tbld_mesh *m, uint32_t he) { return m->tri[he]; }
static inline uint32_t tbld__he_to(const tbld_mesh *m, uint32_t he) {
  return m->tri[he - he % 3 + (he % 3 + 1) % 3];
}

/* Builds the table; TBLD_ENOMEM on failure (nothing to free then). */
int tbld__edges_build(const tbld_mesh *m, tbld__edges *e);
void tbld__edges_free(tbld__edges *e);

/* The face across each half-edge 3 f + k (tbld_mesh_face_adjacency's out, 3 nt entries) from the table. */
void tbld__edges_adjacency(const tbld__edges *e, size_t nt, int64_t *out);

/* Sorts n (key, value) pairs by key (stable LSD radix sort); tmp has room for n. */
int tbld__radix_sort(tbld__hekey *a, tbld__hekey *tmp, size_t n);

/* Component id of every face (through shared edges), numbered by smallest face; returns the count or
 * SIZE_MAX on OOM. */
size_t tbld__face_components(const tbld_mesh *m, const tbld__edges *e, uint32_t *comp);


/* Ordered boundary walks as lists of vertices. */
int tbld__boundary_loops(const tbld_mesh *m, const tbld__edges *e, tbld_lists **out);

#endif /* TBLD_CORE_TOPO_H */
