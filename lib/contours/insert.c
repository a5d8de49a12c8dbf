/* Points inserted into the contour triangulation in place (Bowyer-Watson, constraints kept): the points
 * that remove flat faces, with exact predicates (through the shim) but without a CGAL triangulation. */
#include <stdlib.h>

#include "../shim/shim.h"
#include "ctin.h"

/* A border edge of a cavity: its ends (counter-clockwise seen from inside), the face outside, constrained. */
typedef struct {
  uint32_t a, b;
  int64_t out;
  uint8_t cons;
} border_edge;

typedef struct {
  tbld__ctin *T;
  uint32_t *cav, *stamp, *start; /* the cavity's faces; per face: the point that took it; per vertex: the
                                    new face whose outer edge starts there */
  size_t ncav, capcav, capedge;
  border_edge *edge;
  uint8_t *touched;              /* per face: rewritten by an insertion of this call (the caller's) */
} inserter;

static int cav_push(inserter *s, uint32_t f, uint32_t tag) {
  if (!tbld__grow((void **)&s->cav, &s->capcav, s->ncav + 1, sizeof *s->cav)) return 0;
  s->cav[s->ncav++] = f, s->stamp[f] = tag;
  return 1;
}

/* The cavity of p from face t0: faces reached across free edges whose circumcircle holds p, grown until p
 * sees every edge of its border (rounding) and it is a disk. 1: found, 0: p cannot go in here, -1: OOM. */
static int cavity(inserter *s, const double *p, uint32_t t0, uint32_t tag) {
  tbld__ctin *T = s->T;
  s->ncav = 0;
  if (!cav_push(s, t0, tag)) return -1;
  for (size_t i = 0; i < s->ncav; i++) {
    uint32_t f = s->cav[i];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * (size_t)f + k];
      if (n < 0 || (T->cons[f] >> k & 1) || s->stamp[n] == tag) continue;
      const uint32_t *w = T->tri + 3 * (size_t)n;
      if (tbld_shim_in_circle(T->xy + 2 * (size_t)w[0], T->xy + 2 * (size_t)w[1], T->xy + 2 * (size_t)w[2], p) &&
          !cav_push(s, (uint32_t)n, tag))
        return -1;
    }
  }
  size_t border;
  for (int grown = 1; grown;) { /* every border edge must have p strictly on its inner side */
    grown = 0, border = 0;
    for (size_t i = 0; i < s->ncav; i++) {
      uint32_t f = s->cav[i];
      for (int k = 0; k < 3; k++) {
        int64_t n = T->nbr[3 * (size_t)f + k];
        if (n >= 0 && s->stamp[n] == tag) continue;
        border++;
        const uint32_t *v = T->tri + 3 * (size_t)f;
        if (tbld_shim_orient2d(T->xy + 2 * (size_t)v[(k + 1) % 3], T->xy + 2 * (size_t)v[(k + 2) % 3], p) > 0) continue;
        if (n < 0 || (T->cons[f] >> k & 1)) return 0; /* on or past a constraint or the hull */
        if (!cav_push(s, (uint32_t)n, tag)) return -1;
        grown = 1;
      }
    }
  }
  return border == s->ncav + 2; /* a disk without inner vertices (Euler) */
}

/* Replaces the cavity of point v (tag v) by the fan of faces from v to its border edges: they take the
 * cavity's slots and two new ones. 0: out of memory. */
static int fan(inserter *s, uint32_t v) {
  tbld__ctin *T = s->T;
  size_t m = s->ncav, nb = 0;
  if (!tbld__grow((void **)&s->edge, &s->capedge, m + 2, sizeof *s->edge)) return 0;
  for (size_t i = 0; i < m; i++) { /* the border, read before any slot is rewritten */
    uint32_t f = s->cav[i];
    for (int k = 0; k < 3; k++) {
      int64_t n = T->nbr[3 * (size_t)f + k];
      if (n >= 0 && s->stamp[n] == v) continue;
      const uint32_t *w = T->tri + 3 * (size_t)f;
      s->edge[nb++] = (border_edge){w[(k + 1) % 3], w[(k + 2) % 3], n, (uint8_t)(T->cons[f] >> k & 1)};
    }
  }
  uint32_t region = T->region[s->cav[0]];
  if (!cav_push(s, (uint32_t)T->nt, v) || !cav_push(s, (uint32_t)T->nt + 1, v)) return 0;
  T->nt += 2;
  for (size_t i = 0; i < nb; i++) { /* face i: v, a, b; its edge 0 (a-b) outward */
    const border_edge *e = s->edge + i;
    uint32_t g = s->cav[i], *w = T->tri + 3 * (size_t)g;
    w[0] = v, w[1] = e->a, w[2] = e->b;
    T->cons[g] = e->cons;
    T->region[g] = region;
    T->nbr[3 * (size_t)g] = e->out;
    s->start[e->a] = g;
    s->touched[g] = 1;
    if (e->out >= 0) { /* the outer face points back at the new one */
      int64_t *o = T->nbr + 3 * (size_t)e->out;
      const uint32_t *u = T->tri + 3 * (size_t)e->out;
      for (int k = 0; k < 3; k++)
        if (u[(k + 1) % 3] == e->b && u[(k + 2) % 3] == e->a) o[k] = g;
    }
  }
  for (size_t i = 0; i < nb; i++) { /* around v: edge 1 (b-v) to the face starting at b, whose edge 2 is v-b */
    uint32_t g = s->cav[i], h = s->start[s->edge[i].b];
    T->nbr[3 * (size_t)g + 1] = h;
    T->nbr[3 * (size_t)h + 2] = g;
  }
  return 1;
}

int tbld__ctin_insert(tbld__ctin *T, size_t first, const uint32_t *face, uint8_t *touched, uint8_t *left) {
  size_t n = T->np - first, cap = T->nt + 2 * n;
  uint32_t *tri = realloc(T->tri, 3 * (cap + 1) * sizeof *tri);
  if (tri) T->tri = tri;
  int64_t *nbr = tri ? realloc(T->nbr, 3 * (cap + 1) * sizeof *nbr) : NULL;
  if (nbr) T->nbr = nbr;
  uint8_t *cons = nbr ? realloc(T->cons, cap + 1) : NULL;
  if (cons) T->cons = cons;
  uint32_t *region = cons ? realloc(T->region, (cap + 1) * sizeof *region) : NULL;
  if (region) T->region = region;
  /* stamps start at 0, and every tag (a point's number) is above it */
  inserter s = {T, NULL, tbld__calloc(cap + 1, sizeof(uint32_t)), tbld__malloc(T->np + 1, sizeof(uint32_t)), 0, 0, 0,
                NULL, touched};
  int rc = region && s.stamp && s.start && first > 0 ? TBLD_OK : TBLD_ENOMEM;
  for (size_t i = 0; i < n && rc == TBLD_OK; i++) {
    uint32_t v = (uint32_t)(first + i), t0 = face[i];
    const double *p = T->xy + 2 * (size_t)v;
    int found = s.touched[t0] ? 0 : cavity(&s, p, t0, v); /* a face an earlier point took: next round */
    if (found < 0) rc = TBLD_ENOMEM;
    left[i] = found == 0;
    if (found <= 0) continue;
    if (!fan(&s, v)) rc = TBLD_ENOMEM;
  }
  free(s.cav), free(s.stamp), free(s.start), free(s.edge);
  return rc;
}
