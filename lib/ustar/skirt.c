/* U*: the vertical skirt along an open shell's border, so that B is cut where it leaves A's domain. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "ustar_internal.h"

int tbld__ustar_skirt(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int dir, tbld_mesh **out) {
  *out = NULL;
  double ba[6], bb[6];
  tbld__bbox(a->xyz, a->nv, ba);
  tbld__bbox(b->xyz, b->nv, bb);
  int64_t *adj = tbld__malloc(3 * a->nt + 1, sizeof(int64_t));
  uint32_t *top = tbld__malloc(a->nv + 1, sizeof(uint32_t));
  if (!adj || !top) {
    free(adj), free(top);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for the skirt of A");
  }
  int rc = tbld_mesh_face_adjacency(ctx, a, adj, 3 * a->nt);
  /* the border edges whose xy box meets B's (with a margin), and their vertices */
  double ext = fmax(fmax(bb[3] - bb[0], bb[4] - bb[1]), fmax(ba[3] - ba[0], ba[4] - ba[1]));
  double tol = 1e-9 * (1 + ext + fabs(bb[0]) + fabs(bb[1]));
  size_t ne = 0, ntop = 0;
  memset(top, 0xff, (a->nv + 1) * sizeof(uint32_t));
  for (size_t f = 0; rc == TBLD_OK && f < a->nt; f++)
    for (int k = 0; k < 3; k++) {
      if (adj[3 * f + k] >= 0) continue;
      const double *p = a->xyz + 3 * (size_t)a->tri[3 * f + k], *q = a->xyz + 3 * (size_t)a->tri[3 * f + (k + 1) % 3];
      if (fmax(p[0], q[0]) < bb[0] - tol || fmin(p[0], q[0]) > bb[3] + tol || fmax(p[1], q[1]) < bb[1] - tol ||
          fmin(p[1], q[1]) > bb[4] + tol) {
        adj[3 * f + k] = -2; /* a border edge B does not reach */
        continue;
      }
      ne++;
      for (int j = 0; j < 2; j++) {
        uint32_t v = a->tri[3 * f + (k + j) % 3];
        if (top[v] == UINT32_MAX) top[v] = (uint32_t)(a->nv + ntop++);
      }
    }
  tbld_mesh *m = NULL;
  if (rc == TBLD_OK && ne && !(m = tbld__mesh_alloc(a->nv + ntop, a->nt + 2 * ne)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for the skirt of A (%zu border edges)", ne);
  if (rc == TBLD_OK && m) {
    double margin = fmax(1.0, 0.01 * (ext + fabs(bb[5] - bb[2])));
    double zend = dir > 0 ? fmax(ba[5], bb[5]) + margin : fmin(ba[2], bb[2]) - margin;
    memcpy(m->xyz, a->xyz, 3 * a->nv * sizeof(double));
    memcpy(m->tri, a->tri, 3 * a->nt * sizeof(uint32_t));
    tbld__faces_copy(m, 0, a, 0, a->nt);
    for (size_t v = 0; v < a->nv; v++)
      if (top[v] != UINT32_MAX) {
        double *t = m->xyz + 3 * (size_t)top[v];
        t[0] = a->xyz[3 * v], t[1] = a->xyz[3 * v + 1], t[2] = zend;
      }
    size_t t = a->nt;
    for (size_t f = 0; f < a->nt; f++)
      for (int k = 0; k < 3; k++) {
        if (adj[3 * f + k] != -1) continue;
        /* A's face runs u -> v along the border, so the skirt runs v -> u: consistently oriented with A */
        uint32_t u = a->tri[3 * f + k], v = a->tri[3 * f + (k + 1) % 3];
        const uint32_t q[6] = {v, u, top[u], v, top[u], top[v]};
        memcpy(m->tri + 3 * t, q, sizeof q);
        m->label[t] = m->label[t + 1] = TBLD_LABEL_UNKNOWN;
        m->object[t] = m->object[t + 1] = -1;
        t += 2;
      }
    *out = m;
  }
  free(adj), free(top);
  return rc;
}
