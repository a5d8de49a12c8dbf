/* Internal: the exact self-intersection tests of a triangle soup, the box tree's pairs shared out over the
 * context's threads and tested by the shim's exact predicates. */
#ifndef TBLD_CORE_SELFINT_H
#define TBLD_CORE_SELFINT_H

#include "../shim/shim.h"
#include "internal.h"

/* Counts the pairs of faces (deg[f] set: skipped; deg may be NULL) that meet other than in the vertices or the
 * edge they share, up to max (0: no limit; then out->stopped). out->first: the smallest such pair found. The
 * same figures for any thread count. */
int tbld__self_intersections(tbld_context *ctx, const double *xyz, size_t nv, const uint32_t *tri, size_t nt,
                             const uint8_t *deg, uint64_t max, tbld_shim_si *out);

/* Sets hit[f] for each face of such a pair with at least one face in focus (NULL: all); hit has nt entries. */
int tbld__intersecting_faces(tbld_context *ctx, const double *xyz, size_t nv, const uint32_t *tri, size_t nt,
                             const uint8_t *deg, const uint8_t *focus, uint8_t *hit);

#endif
