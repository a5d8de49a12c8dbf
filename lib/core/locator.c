/* Nearest-face queries: a bounding volume hierarchy over the faces and exact-order closest-point search. */
#include <float.h>
#include <stdlib.h>
#include <string.h>

#include "geom.h"
#include "select.h"

typedef struct {
  double lo[3], hi[3];
  uint32_t first, count; /* leaf: faces order[first..first+count); inner: count == 0, children first, first+1 */
} node;

struct tbld_locator {
  const tbld_mesh *mesh;
  node *nodes;
  size_t nnodes;
  uint32_t *order;
};

enum { LEAF_SIZE = 4 };

static void face_box(const tbld_mesh *m, uint32_t f, double *lo, double *hi) {
  for (int k = 0; k < 3; k++) {
    lo[k] = INFINITY;
    hi[k] = -INFINITY;
  }
  for (int c = 0; c < 3; c++) {
    const double *p = tbld__vtx(m, f, c);
    for (int k = 0; k < 3; k++) {
      if (p[k] < lo[k]) lo[k] = p[k];
      if (p[k] > hi[k]) hi[k] = p[k];
    }
  }
}


/* Builds the tree iteratively: a stack of (node, first, count) ranges split at the median on the longest
 * axis of the centroids' bounds (nth_element by quickselect). */
typedef struct {
  const double *cent;
  int axis;
} by_axis;
#define CENTROID(f, user) (((const by_axis *)(user))->cent[3 * (size_t)(f) + (size_t)((const by_axis *)(user))->axis])
TBLD__SELECT(select_nth, uint32_t, CENTROID)

int tbld_locator_new(tbld_context *ctx, const tbld_mesh *m, tbld_locator **out) {
  TBLD_CHECK_ARG(ctx, m && out, "mesh or out is NULL");
  *out = NULL;
  if (m->nt == 0) return tbld__error(ctx, TBLD_EINVAL, "tbld_locator_new: the mesh has no faces");
  tbld_locator *L = calloc(1, sizeof *L);
  double *cent = tbld__malloc(m->nt, 3 * sizeof(double));
  size_t maxnodes = 2 * m->nt;
  if (L) {
    L->nodes = tbld__malloc(maxnodes, sizeof(node));
    L->order = tbld__malloc(m->nt, sizeof(uint32_t));
  }
  size_t *stack = tbld__malloc(maxnodes, sizeof(size_t));
  if (!L || !cent || !L->nodes || !L->order || !stack) {
    free(cent);
    free(stack);
    tbld_locator_free(L);
    return tbld__error(ctx, TBLD_ENOMEM, "tbld_locator_new: out of memory for %zu faces", m->nt);
  }
  L->mesh = m;
  for (uint32_t f = 0; f < m->nt; f++) {
    L->order[f] = f;
    for (int k = 0; k < 3; k++)
      cent[3 * f + k] = (tbld__vtx(m, f, 0)[k] + tbld__vtx(m, f, 1)[k] + tbld__vtx(m, f, 2)[k]) / 3.0;
  }
  L->nnodes = 1;
  L->nodes[0].first = 0;
  L->nodes[0].count = (uint32_t)m->nt;
  size_t sp = 0;
  stack[sp++] = 0;
  while (sp) {
    node *nd = &L->nodes[stack[--sp]];
    uint32_t first = nd->first, count = nd->count;
    double clo[3] = {INFINITY, INFINITY, INFINITY}, chi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < 3; k++) {
      nd->lo[k] = INFINITY;
      nd->hi[k] = -INFINITY;
    }
    for (uint32_t i = first; i < first + count; i++) {
      double lo[3], hi[3];
      face_box(m, L->order[i], lo, hi);
      for (int k = 0; k < 3; k++) {
        if (lo[k] < nd->lo[k]) nd->lo[k] = lo[k];
        if (hi[k] > nd->hi[k]) nd->hi[k] = hi[k];
        double c = cent[3 * L->order[i] + k];
        if (c < clo[k]) clo[k] = c;
        if (c > chi[k]) chi[k] = c;
      }
    }
    if (count <= LEAF_SIZE) continue;
    int axis = 0;
    for (int k = 1; k < 3; k++)
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    uint32_t half = count / 2;
    select_nth(L->order + first, count, half, &(by_axis){cent, axis});
    size_t c0 = L->nnodes;
    L->nnodes += 2;
    L->nodes[c0].first = first;
    L->nodes[c0].count = half;
    L->nodes[c0 + 1].first = first + half;
    L->nodes[c0 + 1].count = count - half;
    nd->first = (uint32_t)c0;
    nd->count = 0;
    stack[sp++] = c0;
    stack[sp++] = c0 + 1;
  }
  free(stack);
  free(cent);
  *out = L;
  return tbld__ok(ctx);
}

void tbld_locator_free(tbld_locator *L) {
  if (!L) return;
  free(L->nodes);
  free(L->order);
  free(L);
}

static double box_dist2(const node *n, const double *p) {
  double d = 0;
  for (int k = 0; k < 3; k++) {
    double t = p[k] < n->lo[k] ? n->lo[k] - p[k] : (p[k] > n->hi[k] ? p[k] - n->hi[k] : 0);
    d += t * t;
  }
  return d;
}

/* Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5). */
static void closest_on_tri(const double *p, const double *a, const double *b, const double *c, double *q) {
  double ab[3], ac[3], ap[3], bp[3], cp[3];
  tbld__sub(b, a, ab);
  tbld__sub(c, a, ac);
  tbld__sub(p, a, ap);
  double d1 = tbld__dot(ab, ap), d2 = tbld__dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) { memcpy(q, a, 3 * sizeof *q); return; }
  tbld__sub(p, b, bp);
  double d3 = tbld__dot(ab, bp), d4 = tbld__dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) { memcpy(q, b, 3 * sizeof *q); return; }
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    for (int k = 0; k < 3; k++) q[k] = a[k] + v * ab[k];
    return;
  }
  tbld__sub(p, c, cp);
  double d5 = tbld__dot(ab, cp), d6 = tbld__dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) { memcpy(q, c, 3 * sizeof *q); return; }
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    for (int k = 0; k < 3; k++) q[k] = a[k] + w * ac[k];
    return;
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    for (int k = 0; k < 3; k++) q[k] = b[k] + w * (c[k] - b[k]);
    return;
  }
  double denom = va + vb + vc;
  if (denom == 0) { /* degenerate triangle: nearest of its three edges' endpoints handled above */
    memcpy(q, a, 3 * sizeof *q);
    return;
  }
  double v = vb / denom, w = vc / denom;
  for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
}

int tbld_locator_nearest(tbld_context *ctx, const tbld_locator *L, const double p[3], uint32_t *out_face,
                         double out_point[3], double *out_dist) {
  TBLD_CHECK_ARG(ctx, L && p, "locator or point is NULL");
  TBLD_CHECK_ARG(ctx, isfinite(p[0]) && isfinite(p[1]) && isfinite(p[2]), "the query point is not finite");
  const tbld_mesh *m = L->mesh;
  double best = INFINITY, bestq[3] = {0, 0, 0};
  uint32_t bestf = UINT32_MAX;
  size_t stack[128];
  size_t sp = 0;
  stack[sp++] = 0;
  while (sp) {
    const node *n = &L->nodes[stack[--sp]];
    if (box_dist2(n, p) > best) continue;
    if (n->count) {
      for (uint32_t i = n->first; i < n->first + n->count; i++) {
        uint32_t f = L->order[i];
        double q[3], d[3];
        closest_on_tri(p, tbld__vtx(m, f, 0), tbld__vtx(m, f, 1), tbld__vtx(m, f, 2), q);
        tbld__sub(q, p, d);
        double dd = tbld__dot(d, d);
        if (dd < best || (dd == best && f < bestf)) {
          best = dd;
          bestf = f;
          memcpy(bestq, q, sizeof bestq);
        }
      }
    } else {
      const node *a = &L->nodes[n->first], *b = &L->nodes[n->first + 1];
      double da = box_dist2(a, p), db = box_dist2(b, p);
      /* push the farther first so the nearer is searched first */
      if (sp + 2 > sizeof stack / sizeof *stack)
        return tbld__error(ctx, TBLD_EINTERNAL, "tbld_locator_nearest: tree deeper than expected");
      if (da <= db) {
        stack[sp++] = n->first + 1;
        stack[sp++] = n->first;
      } else {
        stack[sp++] = n->first;
        stack[sp++] = n->first + 1;
      }
    }
  }
  if (out_face) *out_face = bestf;
  if (out_point) memcpy(out_point, bestq, sizeof bestq);
  if (out_dist) *out_dist = sqrt(best);
  return tbld__ok(ctx);
}
