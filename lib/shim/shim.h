/* The C entry points of the C++17 shim (CGAL/OpenMesh); every body runs behind the exception firewall. */
#ifndef TBLD_SHIM_H
#define TBLD_SHIM_H

#include "terrabld.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Exact degeneracy of every face (repeated index or collinear corners): deg[f] = 1 if degenerate. */
int tbld_shim_degenerate_faces(tbld_context *ctx, const double *xyz, const uint32_t *tri, size_t nt,
                               uint8_t *deg);

/* Result of the exact self-intersection test. */
typedef struct {
  uint64_t pairs;     /* intersecting face pairs found */
  int stopped;        /* 1 if counting stopped at max_pairs */
  uint32_t first[2];  /* the first pair found (UINT32_MAX if none) */
} tbld_shim_si;

/* Counts pairs of non-degenerate faces that meet other than in their shared vertices or edge, with exact
 * predicates (CGAL box intersection + Epick). Faces with deg[f] set are skipped. max_pairs 0: no limit. */
int tbld_shim_self_intersections(tbld_context *ctx, const double *xyz, const uint32_t *tri, size_t nt,
                                 const uint8_t *deg, uint64_t max_pairs, tbld_shim_si *out);

/* Counts boundary vertices lying strictly inside a boundary edge they are not an end of (T-junctions).
 * bedges holds 2 vertex indices per edge; example: vertex, edge start, edge end. */
int tbld_shim_tjunctions(tbld_context *ctx, const double *xyz, const uint32_t *bverts, size_t nbv,
                         const uint32_t *bedges, size_t nbe, uint64_t *count, uint32_t example[3]);

#ifdef __cplusplus
}
#endif

#endif /* TBLD_SHIM_H */
