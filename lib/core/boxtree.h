/* Internal: a bounding-volume tree over axis-aligned boxes (faces' boxes of a mesh), for finding the pairs of
 * boxes that overlap: the broad phase of the exact self-intersection and crossing tests. */
#ifndef TBLD_CORE_BOXTREE_H
#define TBLD_CORE_BOXTREE_H

#include <stddef.h>
#include <stdint.h>

/* A box in float, rounded outwards from doubles taken relative to the tree's origin (so that float keeps
 * about a millionth of the extent: UTM coordinates would lose half a metre). */
typedef struct {
  float lo[3], hi[3];
} tbld__fbox;

/* The boxes in Morton order of their centres, LEAF to a leaf, over an implicit perfect binary tree of leaves. */
typedef struct {
  size_t n;          /* boxes */
  tbld__fbox *box;   /* n, sorted */
  uint32_t *id;      /* n: the face of each sorted box */
  tbld__fbox *node;  /* 2 * nleaf: node k's children are 2k and 2k + 1, the leaves nleaf.. 2 nleaf - 1 */
  size_t nleaf;
} tbld__boxtree;

/* The tree of the boxes of the faces of (xyz, tri, nt) with skip[f] unset (skip may be NULL). TBLD_OK or
 * TBLD_ENOMEM; free with tbld__boxtree_free. */
int tbld__boxtree_faces(const double *xyz, size_t nv, const uint32_t *tri, size_t nt, const uint8_t *skip,
                        tbld__boxtree *t);
void tbld__boxtree_free(tbld__boxtree *t);

/* Calls fn(user, p, q) for every pair of overlapping (closed) boxes at sorted places p < q with p in
 * [from, to); stops at the first non-zero return of fn and returns it, 0 when all were seen. So the pairs are
 * shared out by ranges of p, each pair seen once. */
int tbld__boxtree_pairs(const tbld__boxtree *t, size_t from, size_t to, int (*fn)(void *user, size_t p, size_t q),
                        void *user);

/* The same for the pairs with at least one box kept (keep: per sorted place), each once: fn(user, p, q) with p
 * kept and in [from, to), q after p when both are kept. Only the kept boxes search the tree. */
int tbld__boxtree_pairs_kept(const tbld__boxtree *t, size_t from, size_t to, const uint8_t *keep,
                             int (*fn)(void *user, size_t p, size_t q), void *user);

#endif
