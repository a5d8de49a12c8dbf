/* The box tree: faces' boxes in float, sorted along a Morton curve, a perfect binary tree over leaves of LEAF
 * boxes, and the self-join that reports each overlapping pair once. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "boxtree.h"
#include "internal.h"
#include "topo.h"

enum { LEAF = 4 };

void tbld__boxtree_free(tbld__boxtree *t) {
  free(t->box), free(t->id), free(t->node);
  memset(t, 0, sizeof *t);
}

/* v - o in float, rounded down (up > 0: up). */
static float rounded(double v, double o, int up) {
  double d = v - o;
  float f = (float)d;
  if (up ? (double)f < d : (double)f > d) f = nextafterf(f, up ? INFINITY : -INFINITY);
  return f;
}

/* 10 bits spread out to every third bit. */
static uint32_t spread(uint32_t x) {
  x &= 0x3ff;
  x = (x | x << 16) & 0x30000ff;
  x = (x | x << 8) & 0x300f00f;
  x = (x | x << 4) & 0x30c30c3;
  return (x | x << 2) & 0x9249249;
}

static void box_empty(tbld__fbox *b) {
  for (int d = 0; d < 3; d++) b->lo[d] = INFINITY, b->hi[d] = -INFINITY;
}

static void box_add(tbld__fbox *b, const tbld__fbox *c) {
  for (int d = 0; d < 3; d++) b->lo[d] = fminf(b->lo[d], c->lo[d]), b->hi[d] = fmaxf(b->hi[d], c->hi[d]);
}

static int overlap(const tbld__fbox *a, const tbld__fbox *b) {
  return a->lo[0] <= b->hi[0] && b->lo[0] <= a->hi[0] && a->lo[1] <= b->hi[1] && b->lo[1] <= a->hi[1] &&
         a->lo[2] <= b->hi[2] && b->lo[2] <= a->hi[2];
}

/* The boxes of the faces kept, in face order, into box (n of them) with their faces in id. */
static size_t face_boxes(const double *xyz, size_t nv, const uint32_t *tri, size_t nt, const uint8_t *skip,
                         tbld__fbox *box, uint32_t *id) {
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY}, o[3] = {0, 0, 0};
  for (size_t v = 0; v < nv; v++)
    for (int d = 0; d < 3; d++) lo[d] = fmin(lo[d], xyz[3 * v + d]), hi[d] = fmax(hi[d], xyz[3 * v + d]);
  for (int d = 0; nv && d < 3; d++) o[d] = 0.5 * (lo[d] + hi[d]);
  size_t n = 0;
  for (size_t f = 0; f < nt; f++) {
    if (skip && skip[f]) continue;
    tbld__fbox *b = &box[n];
    for (int d = 0; d < 3; d++) {
      double a = xyz[3 * (size_t)tri[3 * f] + d], c = xyz[3 * (size_t)tri[3 * f + 1] + d], e = xyz[3 * (size_t)tri[3 * f + 2] + d];
      b->lo[d] = rounded(fmin(a, fmin(c, e)), o[d], 0), b->hi[d] = rounded(fmax(a, fmax(c, e)), o[d], 1);
    }
    id[n++] = (uint32_t)f;
  }
  return n;
}

/* Sorts the n boxes (and their ids) along the Morton curve of their centres. */
static int morton_sort(tbld__fbox *box, uint32_t *id, size_t n) {
  tbld__fbox all;
  box_empty(&all);
  for (size_t i = 0; i < n; i++) box_add(&all, &box[i]);
  tbld__hekey *k = tbld__malloc(n + 1, sizeof *k), *tmp = tbld__malloc(n + 1, sizeof *tmp);
  tbld__fbox *sb = tbld__malloc(n + 1, sizeof *sb);
  uint32_t *sid = tbld__malloc(n + 1, sizeof *sid);
  int rc = k && tmp && sb && sid ? TBLD_OK : TBLD_ENOMEM;
  for (size_t i = 0; rc == TBLD_OK && i < n; i++) {
    uint32_t c[3];
    for (int d = 0; d < 3; d++) {
      double w = (double)all.hi[d] - all.lo[d], m = 0.5 * ((double)box[i].lo[d] + box[i].hi[d]) - all.lo[d];
      double t = w > 0 ? m / w * 1024 : 0;
      c[d] = !(t > 0) ? 0 : t > 1023 ? 1023 : (uint32_t)t;
    }
    k[i].key = spread(c[0]) | spread(c[1]) << 1 | spread(c[2]) << 2, k[i].he = (uint32_t)i;
  }
  if (rc == TBLD_OK) rc = tbld__radix_sort(k, tmp, n);
  for (size_t i = 0; rc == TBLD_OK && i < n; i++) sb[i] = box[k[i].he], sid[i] = id[k[i].he];
  if (rc == TBLD_OK) memcpy(box, sb, n * sizeof *box), memcpy(id, sid, n * sizeof *id);
  free(k), free(tmp), free(sb), free(sid);
  return rc;
}

int tbld__boxtree_faces(const double *xyz, size_t nv, const uint32_t *tri, size_t nt, const uint8_t *skip,
                        tbld__boxtree *t) {
  memset(t, 0, sizeof *t);
  t->box = tbld__malloc(nt + 1, sizeof *t->box), t->id = tbld__malloc(nt + 1, sizeof *t->id);
  if (!t->box || !t->id) goto oom;
  t->n = face_boxes(xyz, nv, tri, nt, skip, t->box, t->id);
  if (morton_sort(t->box, t->id, t->n) != TBLD_OK) goto oom;
  t->nleaf = 1;
  while (t->nleaf * LEAF < t->n) t->nleaf *= 2;
  if (!(t->node = tbld__malloc(2 * t->nleaf, sizeof *t->node))) goto oom;
  for (size_t l = 0; l < t->nleaf; l++) {
    tbld__fbox *b = &t->node[t->nleaf + l];
    box_empty(b);
    for (size_t k = l * LEAF; k < (l + 1) * LEAF && k < t->n; k++) box_add(b, &t->box[k]);
  }
  for (size_t v = t->nleaf - 1; v >= 1; v--) t->node[v] = t->node[2 * v], box_add(&t->node[v], &t->node[2 * v + 1]);
  return TBLD_OK;
oom:
  tbld__boxtree_free(t);
  return TBLD_ENOMEM;
}

/* The pairs (p, q > p) of box p: down the tree, past the subtrees wholly before p's leaf. */
static int pairs_of(const tbld__boxtree *t, size_t p, int (*fn)(void *, size_t, size_t), void *user) {
  const tbld__fbox *b = &t->box[p];
  size_t stack[128], span[128], sp = 0, pleaf = p / LEAF; /* node, and how many leaves are under it */
  stack[sp] = 1, span[sp++] = t->nleaf;
  while (sp) {
    size_t v = stack[--sp], w = span[sp], last = (v + 1) * w - 1 - t->nleaf; /* its last leaf */
    if (last < pleaf || !overlap(&t->node[v], b)) continue;
    if (v < t->nleaf) {
      stack[sp] = 2 * v + 1, span[sp++] = w / 2, stack[sp] = 2 * v, span[sp++] = w / 2;
      continue;
    }
    size_t l = v - t->nleaf, k1 = (l + 1) * LEAF < t->n ? (l + 1) * LEAF : t->n;
    for (size_t k = l * LEAF > p + 1 ? l * LEAF : p + 1; k < k1; k++)
      if (overlap(&t->box[k], b)) {
        int r = fn(user, p, k);
        if (r) return r;
      }
  }
  return 0;
}

/* Every box q != p that overlaps box p, when q is not kept or comes after p: the whole tree searched. */
static int pairs_around(const tbld__boxtree *t, size_t p, const uint8_t *keep, int (*fn)(void *, size_t, size_t),
                        void *user) {
  const tbld__fbox *b = &t->box[p];
  size_t stack[128], sp = 0;
  stack[sp++] = 1;
  while (sp) {
    size_t v = stack[--sp];
    if (!overlap(&t->node[v], b)) continue;
    if (v < t->nleaf) {
      stack[sp++] = 2 * v + 1, stack[sp++] = 2 * v;
      continue;
    }
    size_t l = v - t->nleaf, k1 = (l + 1) * LEAF < t->n ? (l + 1) * LEAF : t->n;
    for (size_t k = l * LEAF; k < k1; k++)
      if (k != p && (!keep[k] || k > p) && overlap(&t->box[k], b)) {
        int r = fn(user, p, k);
        if (r) return r;
      }
  }
  return 0;
}

int tbld__boxtree_pairs_kept(const tbld__boxtree *t, size_t from, size_t to, const uint8_t *keep,
                             int (*fn)(void *, size_t, size_t), void *user) {
  for (size_t p = from; p < to && p < t->n; p++) {
    int r = keep[p] ? pairs_around(t, p, keep, fn, user) : 0;
    if (r) return r;
  }
  return 0;
}

int tbld__boxtree_pairs(const tbld__boxtree *t, size_t from, size_t to, int (*fn)(void *, size_t, size_t), void *user) {
  for (size_t p = from; p < to && p < t->n; p++) {
    int r = pairs_of(t, p, fn, user);
    if (r) return r;
  }
  return 0;
}
