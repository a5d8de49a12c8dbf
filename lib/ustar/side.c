/* U*: the side of a point against a shell, by the angle-weighted pseudo-normal at its nearest point. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "ustar_internal.h"

int tbld__sider_init(tbld_context *ctx, tbld__sider *s, const tbld_mesh *m) {
  memset(s, 0, sizeof *s);
  s->m = m;
  s->fn = tbld__malloc(3 * m->nt + 1, sizeof(double));
  s->vn = tbld__malloc(3 * m->nv + 1, sizeof(double));
  s->adj = tbld__malloc(3 * m->nt + 1, sizeof(int64_t));
  if (!s->fn || !s->vn || !s->adj) return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  int rc = tbld_locator_new(ctx, m, &s->loc);
  if (rc == TBLD_OK) rc = tbld_mesh_face_normals(ctx, m, s->fn, 3 * m->nt);
  if (rc == TBLD_OK) rc = tbld_mesh_vertex_normals(ctx, m, s->vn, 3 * m->nv);
  if (rc == TBLD_OK) rc = tbld_mesh_face_adjacency(ctx, m, s->adj, 3 * m->nt);
  return rc;
}

void tbld__sider_free(tbld__sider *s) {
  tbld_locator_free(s->loc);
  free(s->fn), free(s->vn), free(s->adj);
}

int tbld__side_of(tbld_context *ctx, const tbld__sider *s, const double p[3], int *side, double nout[3]) {
  uint32_t f;
  double q[3], d;
  int rc = tbld_locator_nearest(ctx, s->loc, p, &f, q, &d);
  if (rc != TBLD_OK) return rc;
  const uint32_t *t = s->m->tri + 3 * (size_t)f;
  const double *a = s->m->xyz + 3 * (size_t)t[0], *b = s->m->xyz + 3 * (size_t)t[1], *c = s->m->xyz + 3 * (size_t)t[2];
  double l[3]; /* barycentric of q */
  double ab[3], ac[3], aq[3];
  for (int k = 0; k < 3; k++) ab[k] = b[k] - a[k], ac[k] = c[k] - a[k], aq[k] = q[k] - a[k];
  double d00 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2], d01 = ab[0] * ac[0] + ab[1] * ac[1] + ab[2] * ac[2];
  double d11 = ac[0] * ac[0] + ac[1] * ac[1] + ac[2] * ac[2], d20 = aq[0] * ab[0] + aq[1] * ab[1] + aq[2] * ab[2];
  double d21 = aq[0] * ac[0] + aq[1] * ac[1] + aq[2] * ac[2], den = d00 * d11 - d01 * d01;
  l[1] = den > 0 ? (d11 * d20 - d01 * d21) / den : 0, l[2] = den > 0 ? (d00 * d21 - d01 * d20) / den : 0;
  l[0] = 1 - l[1] - l[2];
  const double eps = 1e-9;
  double n[3] = {s->fn[3 * (size_t)f], s->fn[3 * (size_t)f + 1], s->fn[3 * (size_t)f + 2]};
  int small = 0, at = -1;
  for (int k = 0; k < 3; k++)
    if (l[k] < eps) small++, at = k;
  if (small == 2) { /* at the vertex whose weight is ~1 */
    for (int k = 0; k < 3; k++)
      if (l[k] >= eps) memcpy(n, s->vn + 3 * (size_t)t[k], sizeof n);
  } else if (small == 1) { /* on the edge opposite corner `at`: tri[at+1] -> tri[at+2] */
    int64_t g = s->adj[3 * (size_t)f + (at + 1) % 3];
    if (g >= 0)
      for (int k = 0; k < 3; k++) n[k] += s->fn[3 * (size_t)g + k];
  }
  double dot = (p[0] - q[0]) * n[0] + (p[1] - q[1]) * n[1] + (p[2] - q[2]) * n[2];
  double scale = 1e-12 * (1 + fabs(p[0]) + fabs(p[1]) + fabs(p[2]));
  if (nout) memcpy(nout, n, sizeof n);
  *side = d <= scale ? 0 : dot > 0 ? 1 : dot < 0 ? -1 : 0;
  return TBLD_OK;
}
