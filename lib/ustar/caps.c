/* Rounding caps of a stitched shell: a face whose corner lies on its opposite edge (all three corners on an
 * intersection curve, rounded onto one line) gives that edge to the neighbour across it, by an edge flip. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "ustar_internal.h"

#define CAP_ANGLE 3.1414926535897931 /* pi - 1e-4: a corner this open (179.994 degrees) makes a cap */

static uint64_t ekey(uint32_t a, uint32_t b) { return a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a; }

static int has_edge(const tbld__edges *e, uint32_t a, uint32_t b) {
  uint64_t key = ekey(a, b);
  size_t lo = 0, hi = e->nhe;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (e->he[mid].key < key) lo = mid + 1;
    else hi = mid;
  }
  return lo < e->nhe && e->he[lo].key == key;
}

static void face_cross(const double *p, const double *q, const double *r, double *n) {
  double u[3], v[3];
  tbld__sub(q, p, u), tbld__sub(r, p, v), tbld__cross(u, v, n);
}

/* The corner of face f that makes it a cap, or -1. */
static int cap_corner(const tbld_mesh *m, size_t f) {
  double ang[3];
  tbld__tri_angles(m, f, ang);
  for (int k = 0; k < 3; k++)
    if (ang[k] > CAP_ANGLE) return k;
  return -1;
}

/* Flips the edge of cap f (corner k) with face g across it when that leaves two faces facing as g does and
 * no edge twice; returns 1 when flipped. */
static int flip(tbld_mesh *m, const tbld__edges *e, size_t f, int k, size_t g) {
  uint32_t *tf = m->tri + 3 * f, *tg = m->tri + 3 * g;
  uint32_t r = tf[k], p = tf[(k + 1) % 3], q = tf[(k + 2) % 3], s = UINT32_MAX;
  for (int j = 0; j < 3; j++)
    if (tg[j] != p && tg[j] != q) s = tg[j];
  if (s == UINT32_MAX || s == r || has_edge(e, r, s)) return 0;
  const double *R = m->xyz + 3 * (size_t)r, *P = m->xyz + 3 * (size_t)p, *Q = m->xyz + 3 * (size_t)q,
               *S = m->xyz + 3 * (size_t)s;
  double ng[3], n1[3], n2[3];
  tbld__tri_cross(m, g, ng);
  face_cross(R, P, S, n1), face_cross(R, S, Q, n2);
  if (!(tbld__dot(n1, ng) > 0 && tbld__dot(n2, ng) > 0)) return 0;
  tf[0] = r, tf[1] = p, tf[2] = s; /* the quad r p s q, cut along r-s */
  tg[0] = r, tg[1] = s, tg[2] = q;
  return 1;
}

int tbld__ustar_flip_caps(tbld_mesh *m, size_t *flipped) {
  *flipped = 0;
  uint8_t *used = tbld__calloc(m->nv + 1, 1);
  int64_t *adj = tbld__malloc(3 * m->nt + 1, sizeof(int64_t));
  int rc = used && adj ? TBLD_OK : TBLD_ENOMEM;
  for (int pass = 0; pass < 8 && rc == TBLD_OK; pass++) { /* a flip per quad and pass: the table stays right */
    tbld__edges e;
    if ((rc = tbld__edges_build(m, &e)) != TBLD_OK) break;
    tbld__edges_adjacency(&e, m->nt, adj);
    memset(used, 0, m->nv);
    size_t n = 0;
    for (size_t f = 0; f < m->nt; f++) {
      int k = cap_corner(m, f);
      if (k < 0) continue;
      int64_t g = adj[3 * f + (k + 1) % 3]; /* across the edge opposite corner k */
      const uint32_t *t = m->tri + 3 * f;
      if (g < 0 || m->label[g] != m->label[f] || m->object[g] != m->object[f] ||
          m->material[g] != m->material[f])
        continue;
      if (used[t[0]] || used[t[1]] || used[t[2]]) continue;
      const uint32_t *u = m->tri + 3 * (size_t)g;
      if (used[u[0]] || used[u[1]] || used[u[2]]) continue;
      if (!flip(m, &e, f, k, (size_t)g)) continue;
      for (int j = 0; j < 3; j++) used[t[j]] = used[u[j]] = 1;
      n++;
    }
    tbld__edges_free(&e);
    *flipped += n;
    if (!n) break;
  }
  free(used), free(adj);
  return rc;
}
